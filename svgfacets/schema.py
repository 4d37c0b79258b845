"""The scene file's JSON Schema (draft 2020-12), generated from the scene's own definitions.

``svgfacets schema`` prints it, for TOML editors (Taplo, Even Better TOML)
to validate and complete scene files. Nothing in it is written by hand:

- the top-level keys are :data:`svgfacets.scene.FILE_KEYS`; each table's
  keys are the fields of its dataclass (:class:`~svgfacets.scene.Canvas`,
  ..., one shape class per ``kind`` of :data:`svgfacets.shapes.KINDS`),
  plus the keys the loader reads itself (:data:`svgfacets.scene.LOADER_KEYS`);
- each key's type is its field's annotation: ``Literal[...]`` gives the
  allowed strings (the tuples the validators check against, such as
  ``STYLES`` and ``ORDERS``), ``tuple[float, float, float]`` a list of
  three numbers, ``Annotated[int, Bounds(1, 100_000)]`` a range (the same
  :class:`~svgfacets.validate.Bounds` the field's check reads, through
  :func:`~svgfacets.validate.checked`), ``Annotated[str, Meaning(...)]`` a
  description;
- each key's default is its field's default, each table's description the
  first paragraph of its class's docstring.

Parts of an annotation that a TOML file cannot hold (a numpy array, a
Python function) are left out. What the schema cannot say is left to the
loader, whose one-line errors say what is allowed: colour syntax, checks
across keys (a torus's ``steps`` against the facet budget, a ramp's stops
increasing) and the bound of +-1e12 on every
number. The schema keeps to keywords that most tools read alike (``enum``
rather than ``const``, no ``$ref``), except ``prefixItems`` for the
``[index, colour]`` stops of a ramp, and ``exclusiveMinimum`` and
``exclusiveMaximum`` (numbers, as in drafts 6 and later) for the keys that
must be > 0 or < 1.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
import types
import typing

from .elements import ELEMENTS, Axes
from .scene import FILE_KEYS, LOADER_KEYS, Scene
from .shapes import KINDS
from .validate import Bounds, Meaning

DRAFT = "https://json-schema.org/draft/2020-12/schema"


def scene_schema() -> dict:
    """The JSON Schema of a scene file, as a dict."""
    hints = typing.get_type_hints(Scene, include_extras=True)
    fields = {f.name: f for f in dataclasses.fields(Scene)}
    properties = {}
    for key in FILE_KEYS:
        if key == "shape":
            properties[key] = {"type": "array", "description": "the shapes, one [[shape]] entry each",
                               "items": {"oneOf": [shape_schema(kind, cls) for kind, cls in KINDS.items()]}}
        elif key in ELEMENTS:
            properties[key] = {"type": "array", "description": f"[[{key}]] entries: {first_paragraph(ELEMENTS[key])}",
                               "items": table_schema(ELEMENTS[key])}
        elif key == "axes":
            properties[key] = table_schema(Axes)
        else:
            properties[key] = with_default(type_schema(hints[key]), fields[key])
    return {"$schema": DRAFT, "title": "svgfacets scene file", "description": first_paragraph(Scene),
            "type": "object", "properties": properties, "additionalProperties": False}


def schema_text() -> str:
    """The schema as JSON text, keys in the definitions' order, ending with a newline."""
    return json.dumps(scene_schema(), indent=2, ensure_ascii=False) + "\n"


def shape_schema(kind: str, cls) -> dict:
    """A ``[[shape]]`` entry of one kind: ``kind``, the shape's fields, the loader's keys."""
    table = table_schema(cls)
    extra = {name: type_schema(hint) for name, hint in LOADER_KEYS.get(kind, {}).items()}
    table["properties"] = {"kind": {"enum": [kind]}, **table["properties"], **extra}
    table["required"] = ["kind"]
    table["title"] = kind
    return table


def table_schema(cls) -> dict:
    """A TOML table of the dataclass ``cls``: one key per field, no others."""
    hints = typing.get_type_hints(cls, include_extras=True)
    properties = {}
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        part = type_schema(hints[f.name])
        if part is not None:
            properties[f.name] = with_default(part, f)
    return {"type": "object", "description": first_paragraph(cls), "properties": properties,
            "additionalProperties": False}


def type_schema(hint) -> dict | None:
    """The schema of a value of type ``hint``, or ``None`` when a TOML file cannot hold one."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is typing.Annotated:
        part = type_schema(args[0])
        if part is None:
            return None
        for bounds in (a for a in args[1:] if isinstance(a, Bounds)):
            part = bounded(part, bounds)
        meanings = [a.text for a in args[1:] if isinstance(a, Meaning)]
        if meanings:
            part = {**part, "description": "; ".join(meanings)}
        return part
    if origin is typing.Literal:
        kinds = {type(a) for a in args}
        part = {"enum": list(args)}
        if kinds == {str}:
            part = {"type": "string", **part}
        return part
    if origin in (typing.Union, types.UnionType):
        options = [type_schema(a) for a in args if a is not type(None)]   # TOML has no null: None is "left out"
        options = [o for o in options if o is not None]
        if not options:
            return None
        return options[0] if len(options) == 1 else {"anyOf": options}
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            items = type_schema(args[0])
            return None if items is None else {"type": "array", "items": items}
        parts = [type_schema(a) for a in args]
        if any(p is None for p in parts):
            return None
        size = {"minItems": len(parts), "maxItems": len(parts)}
        if all(p == parts[0] for p in parts):
            return {"type": "array", "items": parts[0], **size}
        return {"type": "array", "prefixItems": parts, "items": False, **size}
    if origin is dict:
        values = type_schema(args[1])
        return None if values is None else {"type": "object", "additionalProperties": values}
    if dataclasses.is_dataclass(hint):
        return table_schema(hint)
    return {bool: {"type": "boolean"}, int: {"type": "integer"}, float: {"type": "number"},
            str: {"type": "string"}}.get(hint)


def bounded(part: dict, bounds: Bounds) -> dict:
    """A number's schema with its range, or a list's with the range of each item."""
    if part.get("type") == "array":
        return {**part, "items": bounded(part["items"], bounds)}
    limits = {}
    if bounds.low is not None:
        limits["exclusiveMinimum" if bounds.low_open else "minimum"] = bounds.low
    if bounds.high is not None:
        limits["exclusiveMaximum" if bounds.high_open else "maximum"] = bounds.high
    return {**part, **limits}


def with_default(part: dict, f: dataclasses.Field) -> dict:
    """``part`` with the field's default, when JSON can say it (not ``None``, not a table)."""
    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:
        value = f.default_factory()
    else:
        return part
    value = json_value(value)
    return part if value is None else {**part, "default": value}


def json_value(value):
    if isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (tuple, list)):
        items = [json_value(v) for v in value]
        return None if any(i is None for i in items) else items
    if isinstance(value, dict):
        items = {k: json_value(v) for k, v in value.items()}
        return None if any(i is None for i in items.values()) else items
    return None


def first_paragraph(cls) -> str:
    return " ".join(inspect.cleandoc(cls.__doc__ or cls.__name__).split("\n\n")[0].split())
