"""Fuzzing what strangers send (issue 22): scene dictionaries and mutated mesh
and data files, driven by hypothesis.

The invariant, for every input: one clean :class:`SceneError` line (or
:class:`OutputError`), or a well-formed SVG; never another exception, never
an example that runs past the deadline, never a file opened outside the
scene's folder, and never an old output changed by a failed render. Files
opened are watched by an audit hook (``sys.addaudithook``: every ``open``
of the interpreter, numpy and trimesh included).

The examples are derandomised, so CI runs the same ones each time;
``HYPOTHESIS_PROFILE=dev`` runs ten times as many, from a random seed.
"""

from __future__ import annotations

import io
import os
import struct
import sys
import tempfile
import warnings
import xml.etree.ElementTree as ET
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from datetime import timedelta
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import svgfacets as sf
from svgfacets import cli
from svgfacets.ordering import PairBudgetWarning
from svgfacets.scene import scene_from_dict
from svgfacets.shapes import KINDS
from svgfacets.writer import OutputError

DEV = os.environ.get("HYPOTHESIS_PROFILE") == "dev"
FUZZ = settings(max_examples=1500 if DEV else 150, derandomize=not DEV, deadline=timedelta(seconds=10),
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
#: The files a scene may name: what the watch reports when one outside is opened.
WATCHED = (".csv", ".npy", ".obj", ".stl", ".ply", ".off", ".glb", ".toml", ".txt", ".svg")

_opened: list[str] | None = None


def _watch(event, args):
    if event == "open" and _opened is not None and isinstance(args[0], (str, bytes, os.PathLike)):
        path = os.fsdecode(args[0])
        if path.lower().endswith(WATCHED):
            _opened.append(os.path.realpath(path))


sys.addaudithook(_watch)


@contextmanager
def opened_files():
    """The real paths of the scene-like files opened inside the block."""
    global _opened
    _opened = []
    try:
        yield _opened
    finally:
        _opened = None


@pytest.fixture(autouse=True)
def small_budgets(monkeypatch):
    # every example stays small: a fuzzed resolution of 10**6 is refused, not drawn for minutes
    monkeypatch.setenv("SVGFACETS_MAX_FACETS", "20000")
    monkeypatch.setenv("SVGFACETS_MAX_PAIRS", "20000")


def check(render):
    """``render()`` gives an SVG (checked well-formed) or one clean error line."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PairBudgetWarning)      # the small budget's fallback, by design
            text = render()
    except (sf.SceneError, OutputError) as error:
        assert "\n" not in str(error) and str(error).strip(), repr(str(error))
        event("refused")
        return None
    ET.fromstring(text.encode())
    event("rendered")
    return text


# --------------------------------------------------------------------------
# Scene dictionaries

SCALARS = st.one_of(
    st.integers(-3, 300), st.integers(-2**70, 2**70),
    st.floats(allow_nan=True, allow_infinity=True), st.floats(-1e3, 1e3), st.booleans(),
    st.sampled_from(["", "2*pi", "x*y", "sin(u)", "__import__('os')", "().__class__", "red", "#12345",
                     "url(javascript:alert(1))", "<script>", "]]>", "nan", "1e999", "auto", "exact",
                     "../outside.csv", "/etc/passwd", "h.csv", "m.off", "link.csv", "h.npy", "viridis"]),
)
JUNK = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=5) | st.dictionaries(
    st.sampled_from(["a", "x", "t", "radius", "u"]), inner, max_size=3), max_leaves=12)
#: Values a real scene would hold, so that about half the examples get past the checks and are drawn.
PLAUSIBLE = st.one_of(
    st.integers(1, 12), st.floats(0.05, 3), st.lists(st.floats(-2, 2), min_size=2, max_size=3),
    st.sampled_from(["red", "blue", "#336699", "x", "z", "values", "sin(x)*cos(y)", "2*pi", "outline",
                     "all", "h.csv", "h.npy", "m.off", "link.csv", "../outside.csv", True, False, [0, "2*pi"],
                     [[0, 0, 0], [1, 1, 1]], [[0, 1], [1, 0]], [1, 2, 3, 4]]))
VALUES = st.one_of(PLAUSIBLE, JUNK)
SHAPE_KEYS = sorted({f for cls in KINDS.values() for f in cls.__dataclass_fields__} | {"file", "data"})
TABLE_KEYS = {"canvas": ["width", "height", "background", "title", "precision", "margin"],
              "camera": ["alpha", "azimuth", "zoom", "origin", "projection", "distance", "target"],
              "light": ["direction", "ambient", "diffuse", "unlit"],
              "ground": ["z", "corners", "color", "shadow"]}


@st.composite
def scene_dicts(draw):
    data = {}
    for table, keys in TABLE_KEYS.items():
        if draw(st.booleans()):
            data[table] = draw(st.dictionaries(st.sampled_from(keys), VALUES, max_size=3))
    data.setdefault("canvas", {}).update(width=60, height=60)
    if draw(st.booleans()):
        data = {"canvas": {"width": 60, "height": 60}}      # half of the time only the shapes are fuzzed
    shapes = []
    for _ in range(draw(st.integers(1, 2))):
        entry = {"kind": draw(st.sampled_from(sorted(KINDS) + ["cube"]))}
        if entry["kind"] in ("grid", "mesh") and draw(st.booleans()):
            entry["data" if entry["kind"] == "grid" else "file"] = draw(st.sampled_from(
                ["h.csv", "h.npy", "m.off", "link.csv", "../outside.csv", "/etc/passwd", "sub/../h.csv"]))
        own = sorted(KINDS[entry["kind"]].__dataclass_fields__) if entry["kind"] in KINDS else SHAPE_KEYS
        keys = st.sampled_from(own) if draw(st.integers(0, 4)) else st.sampled_from(SHAPE_KEYS)
        entry.update(draw(st.dictionaries(keys, VALUES, max_size=draw(st.integers(0, 3)))))
        shapes.append(entry)
    data["shape"] = shapes
    if draw(st.booleans()):
        data["line"] = [draw(st.dictionaries(st.sampled_from(["points", "x", "y", "z", "t", "color", "samples"]),
                                             VALUES, max_size=4))]
    if draw(st.booleans()):
        data[draw(st.sampled_from(["order", "pair_budget", "axes", "label", "nonsense"]))] = draw(VALUES)
    return data


@pytest.fixture(scope="module")
def scene_folder():
    """A scene folder with files a fuzzed scene may name, a link out of it, and a file outside."""
    with tempfile.TemporaryDirectory() as base:
        base = Path(base)
        inside = base / "scenes"
        inside.mkdir()
        (base / "outside.csv").write_text("1,2\n3,4\n")
        (inside / "h.csv").write_text("0,1,2\n1,2,3\n2,3,4\n")
        np.save(inside / "h.npy", np.arange(9.0).reshape(3, 3))
        (inside / "m.off").write_text("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
        (inside / "link.csv").symlink_to(base / "outside.csv")
        yield inside


@FUZZ
@given(data=scene_dicts())
def test_fuzzed_scenes_render_or_fail_in_one_line(scene_folder, data):
    scene_file = str(scene_folder / "fuzzed.toml")          # never written: names the folder
    with opened_files() as opened:
        check(lambda: sf.render(scene_from_dict(data, scene_file)))
    outside = [path for path in opened if not Path(path).is_relative_to(scene_folder)
               and not Path(path).is_relative_to(Path(sf.__file__).parent)]
    assert not outside, outside


# --------------------------------------------------------------------------
# Mutated mesh and data files

BASES = {
    "off": b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    "obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    "ply": (b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
            b"element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
            b"3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
    "stl": (b"solid t\n" + b"".join(b"facet normal 0 0 0\nouter loop\nvertex %d 0 0\nvertex 0 %d 0\nvertex 0 0 1\n"
                                    b"endloop\nendfacet\n" % (i, i + 1) for i in range(3)) + b"endsolid t\n"),
    "binstl": (b"\0" * 80 + struct.pack("<I", 2) + b"".join(struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, i, 0)
                                                             for i in range(2))),
    "csv": b"0,1,2,3\n1,2,3,4\n2,3,4,5\n",
    "npy": None,      # made below: numpy's own bytes
}
_npy = io.BytesIO()
np.save(_npy, np.arange(12.0).reshape(3, 4))
BASES["npy"] = _npy.getvalue()
SUFFIX = {"binstl": ".stl"}
INSERTS = [b"nan", b"inf", b"-inf", b"1e309", b"99999999999", b"-1", b"0", b"\xff\xfe", b"\0" * 8, b"\n",
           b"4294967295", b"#", b",", b"/", b"f 0 0 0\n", b"element face 2000000000\n", b"OFF 9 9 9\n"]


@st.composite
def mutated(draw):
    kind = draw(st.sampled_from(sorted(BASES)))
    data = bytearray(BASES[kind])
    for _ in range(draw(st.integers(1, 3))):
        how = draw(st.sampled_from(["truncate", "flip", "insert", "replace-number", "duplicate"]))
        at = draw(st.integers(0, max(len(data) - 1, 0)))
        if how == "truncate":
            del data[at:]
        elif how == "flip" and data:
            data[at] = draw(st.integers(0, 255))
        elif how == "insert":
            data[at:at] = draw(st.sampled_from(INSERTS) | st.binary(max_size=6))
        elif how == "replace-number":
            numbers = [i for i, b in enumerate(data) if chr(b).isdigit()]
            if numbers:
                i = draw(st.sampled_from(numbers))
                data[i:i + 1] = draw(st.sampled_from([b"0", b"9" * 12, b"nan", b"-7", b"1e400", b"x"]))
        elif data:
            data[at:at] = data[at:at + draw(st.integers(1, 40))]
    if not data:
        data = bytearray(BASES[kind][:draw(st.integers(0, 8))])
    return kind, bytes(data)


@FUZZ
@given(case=mutated())
def test_mutated_files_render_or_fail_in_one_line(case):
    pytest.importorskip("trimesh")
    kind, data = case
    suffix = SUFFIX.get(kind, f".{kind}")
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        (folder / f"in{suffix}").write_bytes(data)
        key = "data" if suffix in (".csv", ".npy") else "file"
        (folder / "s.toml").write_text(f'[canvas]\nwidth = 60\nheight = 60\n[[shape]]\n'
                                       f'kind = "{"grid" if key == "data" else "mesh"}"\n{key} = "in{suffix}"\n')
        out = folder / "out.svg"
        out.write_bytes(b"old")
        err = io.StringIO()
        with opened_files() as opened, redirect_stderr(err), redirect_stdout(io.StringIO()):
            status = cli.main(["render", str(folder / "s.toml"), "-o", str(out)])
        assert status in (0, 2), err.getvalue()
        event("rendered" if status == 0 else "refused")
        if status == 2:
            assert err.getvalue().count("\n") == 1 and "Traceback" not in err.getvalue(), err.getvalue()
            assert out.read_bytes() == b"old"
        else:
            ET.fromstring(out.read_bytes())
        assert sorted(p.name for p in folder.iterdir()) == sorted(["s.toml", f"in{suffix}", "out.svg"])
        assert all(Path(p).is_relative_to(folder.resolve()) or Path(p).is_relative_to(Path(sf.__file__).parent)
                   for p in opened), opened
