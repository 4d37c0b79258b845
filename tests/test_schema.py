"""``svgfacets schema``: the scene file's JSON Schema, checked by an independent validator.

jsonschema (the test extra) checks the schema against the draft 2020-12
meta-schema, accepts every gallery scene and the README's example, and
refuses the bad-input cases of tests/test_bad_input.py that a schema can
see (unknown keys, wrong types, strings outside the allowed set, numbers
out of range), each at the key path (or above it) that the loader's own
one-line error names; and each range it gives is the loader's, probed at
the bound and just beyond.
"""

from __future__ import annotations

import dataclasses
import json
import re
import tomllib
from pathlib import Path

import pytest

from svgfacets import cli, scene, shapes
from svgfacets.schema import scene_schema, schema_text

from test_bad_input import CONTROL_KEYS, OUT_OF_RANGE, OUT_OF_SET, UNKNOWN_KEYS, WRONG_TYPES

jsonschema = pytest.importorskip("jsonschema", reason="jsonschema is in the test extra: pip install '.[test]'")

REPO = Path(__file__).resolve().parents[1]
GALLERY = sorted((REPO / "gallery").glob("*.toml"))

#: Out-of-range cases that a schema cannot see: they need more than one key
#: (a ramp's stops increasing, in 0 to 255) or a vector's length (not zero).
ACROSS_KEYS = {"light.direction", "shape[0].ramp", "shape[0].ramp[1][0]"}

BAD = ([(text, key) for text, key, _ in WRONG_TYPES] + [(text, key) for text, key, _ in UNKNOWN_KEYS]
       + [(text, key) for text, key, _ in OUT_OF_SET] + [(text, None) for text in CONTROL_KEYS]
       + [(text, key) for text, key, _ in OUT_OF_RANGE if key not in ACROSS_KEYS])


@pytest.fixture(scope="module")
def validator():
    schema = scene_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def key_path(key: str) -> list:
    """``shape[0].steps[1]`` -> ``['shape', 0, 'steps', 1]``, as jsonschema's error paths."""
    parts = []
    for name, index in re.findall(r"([^.\[\]]+)|\[(\d+)\]", key):
        parts.append(int(index) if index else name)
    return parts


def test_the_gallery_has_scenes():
    assert len(GALLERY) >= 20


@pytest.mark.parametrize("path", GALLERY, ids=[p.stem for p in GALLERY])
def test_every_gallery_scene_validates(validator, path):
    data = tomllib.loads(path.read_text())
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(data)]
    assert not errors, errors
    scene.load_scene(path)                   # and the loader agrees


def test_the_readme_example_validates(validator):
    readme = (REPO / "README.md").read_text()
    example = re.search(r"## Scene files.*?```toml\n(.*?)```", readme, re.S).group(1)
    data = tomllib.loads(example)
    assert "shape" in data and "ground" in data
    validator.validate(data)
    scene.scene_from_dict(data)


@pytest.mark.parametrize("text, key", BAD, ids=[f"{k}-{i}" for i, (_, k) in enumerate(BAD)])
def test_schema_checkable_bad_input_is_refused_where_the_loader_says(validator, text, key):
    data = tomllib.loads(text)
    with pytest.raises(scene.SceneError):
        scene.scene_from_dict(data)          # the loader refuses it ...
    errors = list(validator.iter_errors(data))
    assert errors, "the schema accepts it"                 # ... and so does the schema
    if key is not None:
        paths = [list(e.absolute_path) for e in errors]
        assert any(key_path(key)[:len(p)] == p for p in paths), (key, [e.message for e in errors])


def test_every_key_of_every_table_is_in_the_schema():
    """Read the other way: from the dataclasses to the schema."""
    schema = scene_schema()
    top = schema["properties"]
    assert set(top) == set(scene.FILE_KEYS)
    for name, cls in [*scene.TABLES.items(), ("animation", scene.Animation)]:
        assert set(top[name]["properties"]) == {f.name for f in dataclasses.fields(cls)}
    branches = top["shape"]["items"]["oneOf"]
    assert [b["properties"]["kind"]["enum"] for b in branches] == [[k] for k in shapes.KINDS]
    for branch, (kind, cls) in zip(branches, shapes.KINDS.items()):
        expected = {"kind"} | {f.name for f in dataclasses.fields(cls)} | set(scene.LOADER_KEYS.get(kind, ()))
        assert set(branch["properties"]) == expected
        assert branch["additionalProperties"] is False
    sphere = branches[list(shapes.KINDS).index("sphere")]["properties"]
    assert sphere["style"]["enum"] == list(shapes.STYLES)
    assert sphere["meridians"] == {"type": "integer", "minimum": 3, "default": 150}
    assert sphere["radius"] == {"type": "number", "exclusiveMinimum": 0, "default": 1.0}
    assert sphere["center"] == {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3,
                                "default": [0.0, 0.0, 0.0]}
    assert top["order"]["enum"] == list(scene.ORDERS)


def test_the_command_prints_and_writes_it(tmp_path, capsys):
    assert cli.main(["schema"]) == 0
    out = capsys.readouterr().out
    assert json.loads(out) == scene_schema()
    assert out == schema_text()
    target = tmp_path / "scene.schema.json"
    assert cli.main(["schema", "-o", str(target)]) == 0
    assert target.read_text() == out
    assert cli.main(["schema", "-o", str(tmp_path / "missing" / "s.json")]) == 2
    assert "does not exist" in capsys.readouterr().err


def bounded_keys(schema):
    """``(table, kind, key, index, default, type, limits)`` for every number with a range in the
    schema: a key's, or (``index`` not None) the item ``index`` of a list key whose default is ``default``."""
    top = schema["properties"]
    tables = [(name, None, top[name]) for name in ("canvas", "camera", "light", "ground", "animation")]
    tables += [("shape", b["properties"]["kind"]["enum"][0], b) for b in top["shape"]["items"]["oneOf"]]
    tables += [(None, None, {"properties": {"pair_budget": top["pair_budget"]}})]
    names = ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum")
    for table, kind, part in tables:
        for key, value in part["properties"].items():
            for option in value.get("anyOf", [value]):
                if option.get("type") == "array":
                    items = option.get("prefixItems") or [option["items"]] * option.get("maxItems", 0)
                    numbered = [(i, item) for i, item in enumerate(items)]
                else:
                    numbered = [(None, option)]
                for index, number in numbered:
                    limits = {k: number[k] for k in names if isinstance(number, dict) and k in number}
                    if limits:
                        yield table, kind, key, index, value.get("default"), number["type"], limits


#: What a shape of these kinds needs beyond its defaults.
REQUIRED = {"mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]},
            "grid": {"z": [[0, 1], [1, 2]]}, "bezier": {"model": "teapot"}}


def file_with(table, kind, key, index, default, value):
    if index is not None:
        value = [value if i == index else v for i, v in enumerate(default)]
    if table is None:
        return {key: value}
    if table == "shape":
        return {"shape": [{"kind": kind, key: value}]}
    return {table: {key: value}}


def test_every_range_in_the_schema_is_the_loaders(validator):
    probed = 0
    for table, kind, key, index, default, kind_of_number, limits in bounded_keys(scene_schema()):
        step = 1 if kind_of_number == "integer" else 0.5
        where = key if table is None else f"{table}.{key}" if table != "shape" else f"shape[0].{key}"
        if index is not None:
            where += f"[{index}]"
        inside, outside = [], []
        if "minimum" in limits:
            inside.append(limits["minimum"])
            outside.append(limits["minimum"] - step)
        if "exclusiveMinimum" in limits:
            outside.append(limits["exclusiveMinimum"])
            inside.append(limits["exclusiveMinimum"] + step)
        if "exclusiveMaximum" in limits:
            outside.append(limits["exclusiveMaximum"])
            inside.append(limits["exclusiveMaximum"] - step)
        if "maximum" in limits:
            outside.append(limits["maximum"] + step)
            if (kind, key) != ("pyramids", "level"):     # 4^10 tetrahedra: over the facet budget
                inside.append(limits["maximum"])
        for value in inside:
            data = file_with(table, kind, key, index, default, value)
            if table == "shape":
                data["shape"][0].update(REQUIRED.get(kind, {}))
            assert validator.is_valid(data), data
            scene.scene_from_dict(data)                        # accepted by both
        for value in outside:
            data = file_with(table, kind, key, index, default, value)
            assert not validator.is_valid(data), data
            with pytest.raises(scene.SceneError) as info:     # refused by both, at that key
                scene.scene_from_dict(data)
            assert info.value.key == where, (data, str(info.value))
            probed += 1
    assert probed >= 40
