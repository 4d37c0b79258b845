"""Bad input, through the CLI in-process and through the API.

Adds to tests/test_cli.py and tests/test_scene.py (which already cover one
malformed header, the unknown table 'lights', unknown camera and shape keys,
unknown and missing kinds, a string radius, a short center, radius -1,
meridians 0, NaN radius, inf zoom, -inf ambient, NaN in a center, a zero
light direction, 'grass' and '#12345' as colours, a bad ramp colour, a zero
minor radius, the facet budgets with meridians and parallels both 10**7, a
missing output directory and unknown extensions through the CLI, and
--debug on one unknown key).

For every CLI case: exit status 2, nothing on stdout, one stderr line naming
the file and the key path, no traceback, no output file created, an existing
one left byte-identical and no temporary file left beside it. For every API
case: a SceneError (or OutputError) whose key is the key path.
"""

from __future__ import annotations

import json
import os
import re
import select
import signal
import subprocess
import sys
import time
import tomllib
import tracemalloc
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import svgfacets
from svgfacets import Canvas, Ground, Scene, SceneError, cli
from svgfacets.scene import scene_from_dict
from svgfacets.writer import OutputError

REPO = Path(__file__).resolve().parents[1]
SVG_NS = "{http://www.w3.org/2000/svg}"
XLINK_HREF = "{http://www.w3.org/1999/xlink}href"
SENTINEL = b"sentinel: an earlier render that must survive a failed one\n"
SMALL_SHAPE = '[[shape]]\nkind = "sphere"\nmeridians = 12\nparallels = 6\n'
SMALL_CANVAS = "[canvas]\nwidth = 120\nheight = 120\n"


def small_scene(**canvas):
    return Scene([svgfacets.sphere(meridians=12, parallels=6)], canvas=Canvas(width=120, height=120, **canvas))


def cli_fails(tmp_path, capsys, text, pieces, suffix=".svg", extra=()):
    """Run the CLI on scene ``text``: fails cleanly, twice (no output / a sentinel)."""
    scene = tmp_path / "scene.toml"
    scene.write_text(text, encoding="utf-8")
    out = tmp_path / f"out{suffix}"
    lines = []
    for existing in (False, True):
        if existing:
            out.write_bytes(SENTINEL)
        status = cli.main(["render", str(scene), "-o", str(out), *extra])
        captured = capsys.readouterr()
        assert status == 2
        assert captured.out == ""
        assert "Traceback" not in captured.err
        assert captured.err.endswith("\n") and captured.err.count("\n") == 1, captured.err
        line = captured.err.rstrip("\n")
        assert line.startswith(f"svgfacets: error: {scene}: ")
        for piece in pieces:
            assert piece in line, (piece, line)
        if existing:
            assert out.read_bytes() == SENTINEL
        else:
            assert not out.exists()
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted({"scene.toml"} | ({out.name} if existing else set()))
        lines.append(line)
    assert lines[0] == lines[1]
    return lines[0]


def api_fails(text, key, pieces=()):
    """The same scene through tomllib + scene_from_dict: a SceneError naming ``key``."""
    with pytest.raises(SceneError) as info:
        scene_from_dict(tomllib.loads(text))
    error = info.value
    assert error.key == key, str(error)
    assert "\n" not in str(error)
    for piece in pieces:
        assert piece in error.message, (piece, str(error))
    return error


def constructor_fails(text, key):
    """The scene's one table built directly from the API: the bare key."""
    data = tomllib.loads(text)
    (table, value), = data.items()
    if table == "shape":
        params = dict(value[0])
        cls = svgfacets.shapes.KINDS[params.pop("kind")]
        bare = key.removeprefix("shape[0].")
    else:
        cls = svgfacets.scene.TABLES[table]
        params = value
        bare = key.removeprefix(f"{table}.")
    with pytest.raises(SceneError) as info:
        cls(**params)
    assert info.value.key == bare, str(info.value)


# --------------------------------------------------------------------------
# Malformed TOML

@pytest.mark.parametrize("text, where", [
    ('[canvas]\ntitle = "a sphere\nwidth = 100\n', "line 2"),              # unterminated string
    ("[canvas]\ntitle = '''never closed\n", "end of document"),            # unterminated multi-line string
    ("[camera]\nalpha = 30\nalpha = 40\n", "line 3"),                      # duplicate key
    ("[camera]\nalpha = 30\n\n[camera]\nazimuth = 10\n", "line 4"),        # duplicate table
    ('[[shape]]\nkind = "sphere"\ncenter = [1, 2,, 3]\n', "line 3"),       # bad array
    ('[[shape]]\nkind = "sphere"\ncenter = [1 2 3]\n', "line 3"),          # array without commas
    ('[[shape]]\nkind = "sphere"\ncenter = [1, 2, 3\n', "end of document"),  # unclosed array
    ("\ufeff[canvas]\nwidth = 100\n", "line 1"),                           # a byte order mark
    ("[canvas]\nwidth = 0x\n", "line 2"),                                  # bad number
], ids=["unterminated-string", "unterminated-multiline", "duplicate-key", "duplicate-table",
        "double-comma", "no-commas", "unclosed-array", "bom", "bad-number"])
def test_malformed_toml(tmp_path, capsys, text, where):
    line = cli_fails(tmp_path, capsys, text, ["toml: malformed TOML", where])
    assert "Traceback" not in line
    path = tmp_path / "api.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SceneError) as info:
        svgfacets.load_scene(path)
    assert info.value.key == "toml" and where in info.value.message


# --------------------------------------------------------------------------
# Unknown tables and keys, with a suggestion

UNKNOWN_KEYS = [
    ("[canvs]\nwidth = 100\n", "canvs", "canvas"),
    ("[grond]\nz = 0\n", "grond", "ground"),
    ("[canvas]\nwidht = 100\n", "canvas.widht", "width"),
    ("[light]\nambiant = 30\n", "light.ambiant", "ambient"),
    ("[ground]\ncolour = '#00a000'\n", "ground.colour", "color"),
    ("[ground]\nshadow_colour = '#004000'\n", "ground.shadow_colour", "shadow_color"),
    ("[[shape]]\nkind = 'torus'\nminor_radus = 0.3\n", "shape[0].minor_radus", "minor_radius"),
    ("[[shape]]\nkind = 'sphere'\nparalels = 6\n", "shape[0].paralels", "parallels"),
]


@pytest.mark.parametrize("text, key, near", UNKNOWN_KEYS)
def test_unknown_key_suggests_the_nearest(tmp_path, capsys, text, key, near):
    words = [f"{key}: unknown key; did you mean '{near}'?", "(valid: "]
    cli_fails(tmp_path, capsys, text, words)
    api_fails(text, key, [f"did you mean '{near}'?"])


def test_unknown_key_without_a_near_name_lists_the_valid_ones(tmp_path, capsys):
    line = cli_fails(tmp_path, capsys, "[camera]\nxyzzy = 1\n", ["camera.xyzzy: unknown key (valid: "])
    assert "did you mean" not in line
    for name in ("alpha", "azimuth", "origin", "zoom"):
        assert name in line


CONTROL_KEYS = ['[canvas]\n"wid\\nth" = 1\n', '["a\\nb"]\nx = 1\n',
                '[[shape]]\nkind = "sphere"\n"rad\\u001b[31mius" = 1\n']


@pytest.mark.parametrize("text", CONTROL_KEYS, ids=["newline-in-key", "newline-in-table", "escape-in-key"])
def test_unknown_key_with_control_characters_stays_one_printable_line(tmp_path, capsys, text):
    line = cli_fails(tmp_path, capsys, text, ["unknown key"])
    assert line.isprintable()


# --------------------------------------------------------------------------
# Wrong types

WRONG_TYPES = [
    # string for number
    ("[canvas]\nwidth = '800'\n", "canvas.width", ["must be an integer", "'800'"]),
    ("[camera]\nalpha = '45'\n", "camera.alpha", ["must be a number", "'45'"]),
    ("[light]\ndirection = ['0', -1, 1]\n", "light.direction[0]", ["must be a number", "'0'"]),
    ("[ground]\ncorners = [[2, 3], [-2, '3'], [-2, -2]]\n", "ground.corners[1][1]", ["must be a number"]),
    ("[[shape]]\nkind = 'torus'\nsteps = ['96', 48]\n", "shape[0].steps[0]", ["must be an integer"]),
    # bool and list for number
    ("[canvas]\nwidth = true\n", "canvas.width", ["must be an integer", "True"]),
    ("[ground]\nz = false\n", "ground.z", ["must be a number", "False"]),
    ("[[shape]]\nkind = 'sphere'\nradius = [1]\n", "shape[0].radius", ["must be a number", "[1]"]),
    ("[light]\nambient = {value = 25}\n", "light.ambient", ["must be a number"]),
    # number for string
    ("[canvas]\ntitle = 5\n", "canvas.title", ["must be a string", "5"]),
    ("[canvas]\ndescription = [1, 2]\n", "canvas.description", ["must be a string"]),
    ("[[shape]]\nkind = 5\n", "shape[0].kind", ["must be one of", "'sphere'", "got 5"]),
    ("[[shape]]\nkind = 'sphere'\nstyle = 1\n", "shape[0].style", ["'shaded'", "'wireframe'", "got 1"]),
    ("[light]\nunlit = 0\n", "light.unlit", ["'background'", "'ambient'", "got 0"]),
    ("[ground]\nshadow = 1\n", "ground.shadow", ["true or false", "1"]),
    ("[ground]\nshadow = 'yes'\n", "ground.shadow", ["true or false", "'yes'"]),
    # table for list, list for table
    ("[[shape]]\nkind = 'sphere'\ncenter = {x = 1}\n", "shape[0].center", ["must be a list of 3 numbers"]),
    ("[ground]\ncorners = {a = 1}\n", "ground.corners", ["at least 3"]),
    ("[ground]\ncorners = 'square'\n", "ground.corners", ["at least 3"]),
    ("[[shape]]\nkind = 'torus'\nsteps = 96\n", "shape[0].steps", ["must be a list of 2 numbers", "96"]),
    ("[camera]\norigin = 'middle'\n", "camera.origin", ["must be a list of 2 numbers", "'middle'"]),
    ("[[shape]]\nkind = 'sphere'\nramp = {red = 1}\n", "shape[0].ramp", ["ramp name or a list"]),
    ("canvas = 5\n", "canvas", ["must be a table"]),
    ("ground = [1, 2]\n", "ground", ["must be a table"]),
    ("[shape]\nkind = 'sphere'\n", "shape", ["array of tables", "[[shape]]"]),
    ("shape = [1, 2]\n", "shape[0]", ["must be a table"]),
    ("[[shape]]\nkind = 'grid'\nz = 'x*y'\n", "shape[0].z", ["rows of numbers"]),
    ("[[shape]]\nkind = 'grid'\nz = [[0, 1], [1, 2]]\nx = 'wide'\n", "shape[0].x", ["a list of numbers"]),
    ("[[shape]]\nkind = 'parametric'\nu = 3\n", "shape[0].u", ["[start, end]"]),
    ("[[shape]]\nkind = 'bezier'\npatches = 'teapot'\n", "shape[0].patches", ["16 [x, y, z] control points"]),
]


@pytest.mark.parametrize("text, key, pieces", WRONG_TYPES, ids=[f"{k}-{i}" for i, (_, k, _) in enumerate(WRONG_TYPES)])
def test_wrong_types(tmp_path, capsys, text, key, pieces):
    cli_fails(tmp_path, capsys, text, [f"{key}: ", *pieces])
    api_fails(text, key, pieces)


#: Strings outside the set a key allows.
OUT_OF_SET = [
    ("[[shape]]\nkind = 'cube'\n", "shape[0].kind", ["must be one of", "'sphere'", "got 'cube'"]),
    ("[[shape]]\nkind = 'sphere'\nstyle = 'dotted'\n", "shape[0].style", ["'shaded'", "'wireframe'", "'dotted'"]),
    ("[light]\nunlit = 'never'\n", "light.unlit", ["'background'", "'ambient'", "got 'never'"]),
    ("order = 'random'\n", "order", ["'exact'", "'painter'", "got 'random'"]),
    ("[[shape]]\nkind = 'sphere'\nramp = 'purple'\n", "shape[0].ramp", ["'gold'", "'purple'"]),
    ("[[shape]]\nkind = 'mesh'\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nfaces = [[0, 1, 2]]\n"
     "closed = 'maybe'\n", "shape[0].closed", ["\"auto\"", "'maybe'"]),
    ("[[shape]]\nkind = 'bezier'\nmodel = 'coffeepot'\n", "shape[0].model", ["'teapot'", "'coffeepot'"]),
]


@pytest.mark.parametrize("text, key, pieces", OUT_OF_SET, ids=[k for _, k, _ in OUT_OF_SET])
def test_strings_outside_the_allowed_set(tmp_path, capsys, text, key, pieces):
    cli_fails(tmp_path, capsys, text, [f"{key}: ", *pieces])
    api_fails(text, key, pieces)


@pytest.mark.parametrize("text, key", [
    ("[[shape]]\nkind = 'sphere'\ncenter = {x = 1, y = 2, z = 3}\n", "shape[0].center"),
    ("[light]\ndirection = {x = 1, y = 0, z = 0}\n", "light.direction"),
    ("[ground]\ncorners = {a = [0, 0], b = [1, 0], c = [1, 1]}\n", "ground.corners"),
], ids=["center", "direction", "corners"])
def test_a_table_of_the_right_size_is_not_a_list(text, key):
    api_fails(text, key, ["list"])


# --------------------------------------------------------------------------
# Lists of the wrong length

@pytest.mark.parametrize("text, key, pieces", [
    ("[light]\ndirection = [0, 1]\n", "light.direction", ["3 numbers", "2 items"]),
    ("[light]\ndirection = []\n", "light.direction", ["3 numbers", "0 items"]),
    ("[camera]\norigin = [1, 2, 3]\n", "camera.origin", ["2 numbers", "3 items"]),
    ("[[shape]]\nkind = 'torus'\nsteps = [3]\n", "shape[0].steps", ["2 numbers", "1 items"]),
    ("[[shape]]\nkind = 'torus'\nrotate = [1, 2, 3, 4]\n", "shape[0].rotate", ["3 numbers", "4 items"]),
    ("[ground]\ncorners = [[0, 0], [1, 0]]\n", "ground.corners", ["at least 3"]),
    ("[ground]\ncorners = [[0, 0, 0], [1, 0], [1, 1]]\n", "ground.corners[0]", ["2 numbers", "3 items"]),
    ("[[shape]]\nkind = 'sphere'\nramp = ['#000000']\n", "shape[0].ramp", ["at least two"]),
])
def test_lists_of_the_wrong_length(tmp_path, capsys, text, key, pieces):
    cli_fails(tmp_path, capsys, text, [f"{key}: ", *pieces])
    api_fails(text, key, pieces)


# --------------------------------------------------------------------------
# NaN and infinities in every documented numeric key

NUMERIC_KEYS = [
    ("[canvas]\nwidth = {v}\n", "canvas.width"),
    ("[canvas]\nheight = {v}\n", "canvas.height"),
    ("[canvas]\nprecision = {v}\n", "canvas.precision"),
    ("[canvas]\nmargin = {v}\n", "canvas.margin"),
    ("[camera]\nalpha = {v}\n", "camera.alpha"),
    ("[camera]\nazimuth = {v}\n", "camera.azimuth"),
    ("[camera]\nzoom = {v}\n", "camera.zoom"),
    ("[camera]\norigin = [{v}, 0]\n", "camera.origin[0]"),
    ("[camera]\norigin = [0, {v}]\n", "camera.origin[1]"),
    ("[light]\ndirection = [{v}, -1, 1]\n", "light.direction[0]"),
    ("[light]\ndirection = [0, {v}, 1]\n", "light.direction[1]"),
    ("[light]\ndirection = [0, -1, {v}]\n", "light.direction[2]"),
    ("[light]\nambient = {v}\n", "light.ambient"),
    ("[light]\ndiffuse = {v}\n", "light.diffuse"),
    ("[light]\nspecular_threshold = {v}\n", "light.specular_threshold"),
    ("[light]\nspecular_gain = {v}\n", "light.specular_gain"),
    ("[light]\nbackground_index = {v}\n", "light.background_index"),
    ("[ground]\nz = {v}\n", "ground.z"),
    ("[ground]\ncorners = [[2, 3], [{v}, 3], [-2, -2]]\n", "ground.corners[1][0]"),
    ("[ground]\ncorners = [[2, 3], [-2, 3], [-2, {v}]]\n", "ground.corners[2][1]"),
] + [
    (f"[[shape]]\nkind = '{kind}'\n{key} = [{', '.join('{v}' if j == i else '0' for j in range(3))}]\n",
     f"shape[0].{key}[{i}]")
    for kind in ("sphere", "torus") for key in ("center", "rotate") for i in range(3)
] + [
    ("[[shape]]\nkind = 'sphere'\nradius = {v}\n", "shape[0].radius"),
    ("[[shape]]\nkind = 'sphere'\nmeridians = {v}\n", "shape[0].meridians"),
    ("[[shape]]\nkind = 'sphere'\nparallels = {v}\n", "shape[0].parallels"),
    ("[[shape]]\nkind = 'sphere'\ncap = {v}\n", "shape[0].cap"),
    ("[[shape]]\nkind = 'sphere'\nramp = [[0, '#000000'], [{v}, '#ff0000'], [255, '#ffffff']]\n",
     "shape[0].ramp[1][0]"),
    ("[[shape]]\nkind = 'torus'\nmajor_radius = {v}\n", "shape[0].major_radius"),
    ("[[shape]]\nkind = 'torus'\nminor_radius = {v}\n", "shape[0].minor_radius"),
    ("[[shape]]\nkind = 'torus'\nsteps = [{v}, 8]\n", "shape[0].steps[0]"),
    ("[[shape]]\nkind = 'torus'\nsteps = [8, {v}]\n", "shape[0].steps[1]"),
]
#: Already covered elsewhere (tests/test_cli.py, tests/test_scene.py).
COVERED = {("shape[0].radius", "nan"), ("camera.zoom", "inf"), ("light.ambient", "-inf")}
NON_FINITE = [(template, key, value) for template, key in NUMERIC_KEYS for value in ("nan", "inf", "-inf")
              if (key, value) not in COVERED]


@pytest.mark.parametrize("template, key, value", NON_FINITE, ids=[f"{k}={v}" for _, k, v in NON_FINITE])
def test_non_finite_numbers_in_every_numeric_key(tmp_path, capsys, template, key, value):
    text = template.replace("{v}", value)
    cli_fails(tmp_path, capsys, text, [f"{key}: must be", f"got {value}"])
    api_fails(text, key, [f"got {value}"])
    constructor_fails(text, key)


def test_every_documented_numeric_key_is_in_the_matrix():
    """The README's tables list these keys; each is tried with NaN and infinities."""
    readme = (REPO / "README.md").read_text()
    tried = {re.sub(r"\[\d+\]", "", key).split(".")[-1] for _, key in NUMERIC_KEYS}
    for name in ("width", "height", "precision", "margin", "alpha", "azimuth", "zoom", "origin",
                 "direction", "ambient", "diffuse", "specular_threshold", "specular_gain",
                 "background_index", "z", "corners", "center", "rotate", "radius", "meridians",
                 "parallels", "cap", "major_radius", "minor_radius", "steps", "ramp"):
        assert f"`{name}`" in readme
        assert name in tried


# --------------------------------------------------------------------------
# Negative and zero sizes and counts, and other values out of range

OUT_OF_RANGE = [
    ("[canvas]\nwidth = 0\n", "canvas.width", [">= 1", "got 0"]),
    ("[canvas]\nheight = -5\n", "canvas.height", [">= 1", "got -5"]),
    ("[canvas]\nwidth = 100001\n", "canvas.width", ["<= 100000"]),
    ("[canvas]\nwidth = 12.5\n", "canvas.width", ["must be an integer", "12.5"]),
    ("[canvas]\nmargin = -1\n", "canvas.margin", [">= 0", "-1"]),
    ("[canvas]\nprecision = -1\n", "canvas.precision", [">= 0"]),
    ("[camera]\nzoom = -1\n", "camera.zoom", ["> 0", "-1"]),
    ("[camera]\nalpha = -91\n", "camera.alpha", [">= -90"]),
    ("[camera]\nazimuth = 721\n", "camera.azimuth", ["<= 720"]),
    ("[camera]\nazimuth = -361\n", "camera.azimuth", [">= -360"]),
    ("[light]\nambient = 256\n", "light.ambient", ["<= 255"]),
    ("[light]\ndiffuse = -1\n", "light.diffuse", [">= 0"]),
    ("[light]\nspecular_threshold = -1.5\n", "light.specular_threshold", [">= -1"]),
    ("[light]\nspecular_gain = -1\n", "light.specular_gain", [">= 0"]),
    ("[light]\nbackground_index = 256\n", "light.background_index", ["<= 255"]),
    ("[light]\nbackground_index = 1.5\n", "light.background_index", ["must be an integer"]),
    ("[light]\ndirection = [-0.0, 0.0, -0.0]\n", "light.direction", ["non-zero"]),
    ("[[shape]]\nkind = 'sphere'\nmeridians = 2\n", "shape[0].meridians", [">= 3", "got 2"]),
    ("[[shape]]\nkind = 'sphere'\nmeridians = -12\n", "shape[0].meridians", [">= 3"]),
    ("[[shape]]\nkind = 'sphere'\nparallels = 0\n", "shape[0].parallels", [">= 1", "got 0"]),
    ("[[shape]]\nkind = 'sphere'\ncap = -1\n", "shape[0].cap", [">= 0"]),
    ("[[shape]]\nkind = 'sphere'\ncap = 46\n", "shape[0].cap", ["<= 45"]),
    ("[[shape]]\nkind = 'sphere'\nradius = 0\n", "shape[0].radius", ["> 0", "got 0"]),
    ("[[shape]]\nkind = 'torus'\nsteps = [2, 3]\n", "shape[0].steps[0]", [">= 3", "got 2"]),
    ("[[shape]]\nkind = 'torus'\nsteps = [3, 0]\n", "shape[0].steps[1]", [">= 3", "got 0"]),
    ("[[shape]]\nkind = 'torus'\nminor_radius = 0\n", "shape[0].minor_radius", ["> 0", "got 0"]),
    ("[[shape]]\nkind = 'torus'\nmajor_radius = -1\n", "shape[0].major_radius", ["> 0", "got -1"]),
    ("[[shape]]\nkind = 'torus'\nmajor_radius = 0\n", "shape[0].major_radius", ["> 0", "got 0"]),
    ("[[shape]]\nkind = 'sphere'\nramp = [[0, '#000000'], [300, '#ffffff']]\n", "shape[0].ramp[1][0]",
     ["0 to 255"]),
    ("[[shape]]\nkind = 'sphere'\nramp = [[0, '#000000'], [200, '#ff0000'], [100, '#ffffff']]\n",
     "shape[0].ramp", ["increase from 0 to 255"]),
]


@pytest.mark.parametrize("text, key, pieces", OUT_OF_RANGE, ids=[f"{k}-{i}" for i, (_, k, _) in enumerate(OUT_OF_RANGE)])
def test_negative_zero_and_out_of_range(tmp_path, capsys, text, key, pieces):
    cli_fails(tmp_path, capsys, text, [f"{key}: ", *pieces])
    api_fails(text, key, pieces)
    constructor_fails(text, key)


# --------------------------------------------------------------------------
# Colours that are not colours, in every colour key

NOT_COLOURS = ["grass", "#12345", "#ggg", "#ff00000", "rgb(256, 0, 0)", "rgb(1, 2)", "rgb(-1, 0, 0)", "", " ",
               "transparent", "#ff000080", "rgba(0, 0, 0, 0.5)", "hsl(0, 150%, 50%)", "lab(50% 40 59)",
               "currentcolor", "rgb(100%, 0, 0)"]
COLOUR_KEYS = [
    ("[canvas]\nbackground = {c}\n", "canvas.background"),
    ("[ground]\ncolor = {c}\n", "ground.color"),
    ("[ground]\nshadow_color = {c}\n", "ground.shadow_color"),
    ("[[shape]]\nkind = 'sphere'\nramp = ['#000000', {c}]\n", "shape[0].ramp[1]"),
    ("[[shape]]\nkind = 'torus'\nramp = [[0, '#000000'], [128, {c}], [255, 'white']]\n", "shape[0].ramp[1][1]"),
]
COLOUR_CASES = [(t, k, c) for t, k in COLOUR_KEYS for c in NOT_COLOURS
                if (k, c) not in {("canvas.background", "#12345"), ("ground.color", "grass")}]


@pytest.mark.parametrize("template, key, colour", COLOUR_CASES, ids=[f"{k}={c!r}" for _, k, c in COLOUR_CASES])
def test_colours_that_are_not_colours(tmp_path, capsys, template, key, colour):
    text = template.replace("{c}", repr(colour))
    cli_fails(tmp_path, capsys, text, [f"{key}: must be a colour", repr(colour)])
    api_fails(text, key, [repr(colour)])


@pytest.mark.parametrize("template, key", COLOUR_KEYS, ids=[k for _, k in COLOUR_KEYS])
def test_a_number_is_not_a_colour(tmp_path, capsys, template, key):
    text = template.replace("{c}", "255")
    if key == "shape[0].ramp[1]":
        # ['#000000', 255] is neither a list of colours nor of stops
        cli_fails(tmp_path, capsys, text, ["shape[0].ramp: must be a list of colours or of [index, colour] pairs"])
        api_fails(text, "shape[0].ramp")
        return
    cli_fails(tmp_path, capsys, text, [f"{key}: must be a colour", "255"])
    api_fails(text, key)


def test_huge_radius_is_one_line_or_a_clean_render(tmp_path, capsys):
    scene = tmp_path / "scene.toml"
    scene.write_text(SMALL_CANVAS + SMALL_SHAPE + "radius = 1e200\n")
    out = tmp_path / "out.svg"
    status = cli.main(["render", str(scene), "-o", str(out)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if status == 2:
        assert err.count("\n") == 1 and "shape[0].radius" in err and not out.exists()
    else:
        assert status == 0 and ET.fromstring(out.read_bytes()) is not None


# --------------------------------------------------------------------------
# Facet budget

def test_budget_meridians_alone_fails_fast_before_allocating(tmp_path, capsys):
    tracemalloc.start()
    started = time.process_time()
    try:
        with pytest.raises(SceneError) as info:
            svgfacets.sphere(meridians=10 ** 7)
        cli_fails(tmp_path, capsys, "[[shape]]\nkind = 'sphere'\nmeridians = 10000000\n",
                  ["shape[0].meridians: asks for 1,520,000,000 facets", "facet budget of 2,000,000",
                   "SVGFACETS_MAX_FACETS"])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert time.process_time() - started < 1.0
    assert peak < 20_000_000
    assert info.value.key == "meridians"


def test_budget_of_the_whole_scene_from_a_file(tmp_path, capsys):
    # Two spheres of 1,002,000 facets each: each fits, together they do not.
    text = "[[shape]]\nkind = 'sphere'\nmeridians = 1000\nparallels = 1000\n" * 2
    started = time.process_time()
    cli_fails(tmp_path, capsys, text, ["asks for 2,004,000 facets", "facet budget"])
    assert time.process_time() - started < 1.0


def test_budget_of_the_whole_scene_names_the_files_key():
    text = "[[shape]]\nkind = 'sphere'\nmeridians = 1000\nparallels = 1000\n" * 2
    api_fails(text, "shape", ["facet budget"])


# --------------------------------------------------------------------------
# Output paths

def test_api_output_in_a_missing_directory(tmp_path):
    out = tmp_path / "missing" / "out.svg"
    with pytest.raises(OutputError) as info:
        svgfacets.render(small_scene(), out)
    assert str(info.value).startswith(f"{out}: directory") and "does not exist" in str(info.value)
    assert "\n" not in str(info.value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["out.jpg", "out.svg.bak", "out"])
def test_api_unknown_extension(tmp_path, name):
    out = tmp_path / name
    with pytest.raises(OutputError, match="unknown output extension"):
        svgfacets.render(small_scene(), out)
    assert not out.exists()
    out.write_bytes(SENTINEL)
    with pytest.raises(OutputError):
        svgfacets.render(small_scene(), out)
    assert out.read_bytes() == SENTINEL
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_api_output_is_a_directory(tmp_path):
    out = tmp_path / "out.png"
    out.mkdir()
    with pytest.raises(OutputError, match="is a directory"):
        svgfacets.render(small_scene(), out)
    assert out.is_dir() and list(out.iterdir()) == []


@pytest.mark.parametrize("suffix", [".svg", ".png"])
def test_read_only_directory(tmp_path, capsys, suffix):
    folder = tmp_path / "locked"
    folder.mkdir()
    out = folder / f"out{suffix}"
    out.write_bytes(SENTINEL)
    folder.chmod(0o500)
    try:
        if os.access(folder, os.W_OK):
            pytest.skip("running as root: a 0o500 directory is still writable")
        scene = tmp_path / "scene.toml"
        scene.write_text(SMALL_CANVAS + SMALL_SHAPE)
        status = cli.main(["render", str(scene), "-o", str(out)])
        err = capsys.readouterr().err
        assert status == 2 and err.count("\n") == 1 and "Traceback" not in err
        assert f"{out}: directory" in err and "not writable" in err
        with pytest.raises(OutputError, match="not writable"):
            svgfacets.render(small_scene(), out)
        assert out.read_bytes() == SENTINEL
        assert [p.name for p in folder.iterdir()] == [out.name]
    finally:
        folder.chmod(0o700)


def test_debug_shows_the_traceback_of_an_output_error(tmp_path, capsys):
    scene = tmp_path / "scene.toml"
    scene.write_text(SMALL_CANVAS + SMALL_SHAPE)
    assert cli.main(["render", str(scene), "-o", str(tmp_path / "out.gif"), "--debug"]) == 2
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "OutputError" in err
    assert err.splitlines()[-1].startswith("svgfacets: error: ") and "unknown output extension" in err


# --------------------------------------------------------------------------
# Text that ends up in the SVG is escaped; no external references

HOSTILE = "</title></svg><script>alert(1)</script> & <b>bold</b> ]]> \"quoted\" 'single'"


def check_svg_is_safe(data: bytes, title: str, description: str):
    root = ET.fromstring(data)
    assert root.tag == f"{SVG_NS}svg"
    assert root.find(f"{SVG_NS}title").text == title
    assert root.find(f"{SVG_NS}desc").text == description
    for element in root.iter():
        assert not element.tag.lower().endswith("script")
        assert not element.tag.lower().endswith("foreignobject")
        for name, value in element.attrib.items():
            if name in ("href", XLINK_HREF):
                assert value.startswith("#"), (name, value)
            assert not name.lower().startswith("on"), name           # no event handlers
            for url in re.findall(r"url\(([^)]*)\)", value):
                assert url.startswith("#"), value
    text = data.decode("utf-8")
    assert "<script" not in text.lower()
    assert not re.search(r"(?:https?|file|data|javascript):", text.replace("http://www.w3.org/", ""))


def test_hostile_title_and_description_through_the_api(tmp_path):
    scene = Scene([svgfacets.sphere(meridians=12, parallels=6), svgfacets.torus(steps=[12, 6], style="wireframe")],
                  ground=Ground(), canvas=Canvas(width=120, height=120, title=HOSTILE, description=HOSTILE + " 2"))
    text = svgfacets.render(scene, tmp_path / "out.svg")
    check_svg_is_safe(text.encode("utf-8"), HOSTILE, HOSTILE + " 2")
    assert (tmp_path / "out.svg").read_bytes() == text.encode("utf-8")


def test_hostile_title_and_description_through_the_cli(tmp_path, capsys):
    scene = tmp_path / "scene.toml"
    # json.dumps writes a TOML basic string (the same escapes).
    scene.write_text(f"[canvas]\nwidth = 120\nheight = 120\ntitle = {json.dumps(HOSTILE)}\n"
                     f"description = {json.dumps(HOSTILE + ' & more')}\n\n[ground]\n\n" + SMALL_SHAPE,
                     encoding="utf-8")
    out = tmp_path / "out.svg"
    assert cli.main(["render", str(scene), "-o", str(out)]) == 0
    assert capsys.readouterr().err == ""
    check_svg_is_safe(out.read_bytes(), HOSTILE, HOSTILE + " & more")


def test_default_figures_have_no_external_references():
    for scene in (small_scene(), svgfacets.seed_scene().replace(canvas=Canvas(width=160, height=160)),
                  Scene([svgfacets.torus(steps=[12, 6])], ground=Ground(z=-0.5),
                        canvas=Canvas(width=120, height=120))):
        text = svgfacets.render(scene)
        check_svg_is_safe(text.encode("utf-8"), scene.canvas.title,
                          ET.fromstring(text.encode()).find(f"{SVG_NS}desc").text)


@pytest.mark.parametrize("title", ["a\x01b", "a\x00b", "a\x1bb", "a\ufffeb", "a\ud800b"],
                         ids=["U+0001", "U+0000", "ESC", "U+FFFE", "surrogate"])
def test_title_with_characters_xml_cannot_hold(title):
    try:
        scene = small_scene(title=title)
    except SceneError as error:
        assert error.key == "title"
        return
    ET.fromstring(svgfacets.render(scene).encode("utf-8", "surrogatepass"))


def test_title_with_a_control_character_from_a_file(tmp_path, capsys):
    scene = tmp_path / "scene.toml"
    scene.write_text('[canvas]\nwidth = 120\nheight = 120\ntitle = "bell\\u0007"\n' + SMALL_SHAPE)
    out = tmp_path / "out.svg"
    status = cli.main(["render", str(scene), "-o", str(out)])
    if status == 2:
        assert "canvas.title" in capsys.readouterr().err and not out.exists()
        return
    ET.fromstring(out.read_bytes())


# --------------------------------------------------------------------------
# Nothing lost: a render killed or interrupted leaves the old output intact

BIG = "[canvas]\nwidth = 200\nheight = 200\n\n[[shape]]\nkind = 'sphere'\nmeridians = 1500\nparallels = 1500\n"
PART = re.compile(r"\.out\.png\..+\.part")


#: The command, run by a child that says on a pipe when the render has begun:
#: ``main()`` is then inside its ``try`` (so SIGINT gives exit 130) and busy
#: for about 20 s. The test waits on that line, not on a clock, so a machine
#: busy with other jobs only makes it wait longer.
CHILD = """\
import importlib, os, sys
pipeline = importlib.import_module("svgfacets.render")    # the module (svgfacets.render is the function)
prepare = pipeline.prepare
def signalling(scene):
    os.write({fd}, b"rendering\\n")
    os.close({fd})
    return prepare(scene)
pipeline.prepare = signalling
from svgfacets.cli import main
raise SystemExit(main(sys.argv[1:]))
"""


def start_big_render(tmp_path):
    """``svgfacets render`` of a 2,253,000-facet sphere (about 20 s), once it is rendering."""
    scene = tmp_path / "big.toml"
    scene.write_text(BIG)
    env = dict(os.environ, SVGFACETS_MAX_FACETS="3000000")
    ready, told = os.pipe()
    try:
        process = subprocess.Popen([sys.executable, "-c", CHILD.format(fd=told), "render", str(scene), "-o",
                                    str(tmp_path / "out.png")], cwd=REPO, env=env, pass_fds=(told,),
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    finally:
        os.close(told)
    try:
        # A generous bound for a child that hangs; a normal one writes within seconds.
        readable, _, _ = select.select([ready], [], [], 300)
        line = os.read(ready, 64) if readable else b""
    finally:
        os.close(ready)
    if line != b"rendering\n":                      # the child died (or hung) before rendering
        process.kill()
        raise AssertionError(f"the child never started rendering: {process.communicate()}")
    assert process.poll() is None
    return process


def test_killed_render_leaves_the_old_output_intact(tmp_path):
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)
    process = start_big_render(tmp_path)
    process.kill()                                  # SIGKILL: no cleanup can run
    process.communicate(timeout=30)
    assert process.returncode == -signal.SIGKILL
    assert out.read_bytes() == SENTINEL
    stray = [p.name for p in tmp_path.iterdir() if p.name not in ("big.toml", "out.png")]
    # Killed before the write, nothing is left; killed during the atomic
    # write, its temporary '.out.png.*.part' may remain (see the next test).
    assert all(PART.fullmatch(name) for name in stray), stray


def test_killed_during_the_atomic_write_leaves_only_a_part_file(tmp_path):
    """Killed between the temporary file's creation and the rename (deterministically,
    in os.fsync): the target is intact, and the writer's '.part' file is left behind."""
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)
    code = ("import os, signal, sys\nfrom pathlib import Path\nfrom svgfacets import writer\n"
            "os.fsync = lambda fd: os.kill(os.getpid(), signal.SIGKILL)\n"
            "writer.write_atomic(Path(sys.argv[1]), b'new bytes' * 1000)\n")
    result = subprocess.run([sys.executable, "-c", code, str(out)], cwd=REPO, capture_output=True, timeout=60)
    assert result.returncode == -signal.SIGKILL, result.stderr
    assert out.read_bytes() == SENTINEL
    left = [p.name for p in tmp_path.iterdir() if p.name != "out.png"]
    assert len(left) == 1 and PART.fullmatch(left[0]), left     # observed: the .part file stays


def test_interrupted_render_exits_130_and_writes_nothing(tmp_path):
    process = start_big_render(tmp_path)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr.decode()
    assert stdout == b""
    assert stderr.decode().splitlines() == ["svgfacets: interrupted; no file written"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.toml"]
