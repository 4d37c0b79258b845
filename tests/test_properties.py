"""Properties of random valid and invalid scenes (hypothesis).

Valid scenes: 1 to 3 spheres or tori with small counts (3 to 24), random
radii, centres, rotations, named ramps and styles; a light direction that is
not zero; random camera angles (and sometimes a zoom and origin); canvases
of 40 to 160 px; an optional ground; precision 0 to 2. Every render is a
well-formed SVG with no 'nan'/'inf', every number of every path's data is an
integer (coordinates are integer viewBox units), and rendering twice gives
identical bytes.

Invalid scenes: a valid scene dict with one key corrupted (a wrong type,
NaN or an infinity, a negative value where sizes and counts must be
positive, or an unknown key) always raises SceneError from
scene_from_dict, never another exception.

Profiles (tests/conftest.py): 'ci' (30 examples, the default) and 'dev'
(300), chosen by the environment variable HYPOTHESIS_PROFILE.
"""

from __future__ import annotations

import copy
import math
import re
import warnings
import xml.etree.ElementTree as ET

from hypothesis import HealthCheck, event, given, settings, strategies as st

import svgfacets
from svgfacets import SceneError
from svgfacets.colors import RAMPS
from svgfacets.scene import scene_from_dict
from svgfacets import prepare

SVG_NS = "{http://www.w3.org/2000/svg}"


def real(low, high):
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def vector(n, low, high):
    return st.lists(real(low, high), min_size=n, max_size=n)


COUNT = st.integers(3, 24)
COMMON = {
    "center": vector(3, -2, 2),
    "rotate": vector(3, -180, 180),
    "ramp": st.sampled_from(sorted(RAMPS)),
    "style": st.sampled_from(["shaded", "wireframe"]),
}
SPHERES = st.fixed_dictionaries(
    {"kind": st.just("sphere"), "meridians": COUNT, "parallels": st.integers(1, 24)},
    optional={**COMMON, "radius": real(0.05, 2), "cap": real(0, 45)})
TORI = st.fixed_dictionaries(
    {"kind": st.just("torus"), "steps": st.lists(COUNT, min_size=2, max_size=2)},
    optional={**COMMON, "major_radius": real(0.1, 2), "minor_radius": real(0.02, 1.5)})
#: Never zero: one component (chosen at random) is at least 0.05 in size.
DIRECTIONS = st.builds(lambda v, i, big: [big if j == i else x for j, x in enumerate(v)],
                       vector(3, -1, 1), st.integers(0, 2), st.one_of(real(0.05, 1), real(-1, -0.05)))
POLYGONS = st.lists(vector(2, -3, 3), min_size=3, max_size=6)

SCENES = st.fixed_dictionaries(
    {
        "canvas": st.fixed_dictionaries(
            {"width": st.integers(40, 160), "height": st.integers(40, 160), "precision": st.integers(0, 2)},
            optional={"margin": real(0, 16), "background": st.sampled_from(["#140000", "white", "rgb(1, 2, 3)"])}),
        "camera": st.fixed_dictionaries(
            {"alpha": real(-90, 90), "azimuth": real(-360, 720)},
            optional={"zoom": real(1, 100), "origin": vector(2, 0, 160)}),
        "light": st.fixed_dictionaries(
            {"direction": DIRECTIONS},
            optional={"unlit": st.sampled_from(["auto", "background", "ambient"]), "ambient": real(0, 60)}),
        "shape": st.lists(st.one_of(SPHERES, TORI), min_size=1, max_size=3),
    },
    optional={"ground": st.fixed_dictionaries(
        {}, optional={"z": real(-3, 0), "corners": POLYGONS, "shadow": st.booleans()})})

PATH_DATA = re.compile(r"[Mmlz0-9 \-]*")
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


@given(SCENES)
@settings(suppress_health_check=[HealthCheck.too_slow])
def test_random_valid_scenes_render_well_formed_integer_svg_deterministically(data):
    scene = scene_from_dict(data)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        text = svgfacets.render(scene)
    assert svgfacets.render(scene) == text
    lowered = text.lower()
    assert "nan" not in lowered and "inf" not in lowered
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == f"{SVG_NS}svg"
    assert [int(v) for v in re.split(r"[ ,]+", root.get("viewBox"))] == [
        0, 0, scene.canvas.width * prepare(scene).units, scene.canvas.height * prepare(scene).units]
    # (A margin wider than half the canvas can shrink the figure to nothing
    # at precision 0, so paths may be empty; a wireframe then even writes a
    # <path> without d, see tests/test_hard_cases.py.)
    for path in root.iter(f"{SVG_NS}path"):
        d = path.get("d")
        if d is None:
            continue
        assert PATH_DATA.fullmatch(d), d
        for number in NUMBER.findall(d):
            assert re.fullmatch(r"-?\d+", number), (number, d)


# --------------------------------------------------------------------------
# Invalid scenes: one key corrupted

#: Keys whose value must be positive (or >= 0): a negative value is refused.
POSITIVE = {"width", "height", "margin", "precision", "zoom", "ambient", "radius", "meridians",
            "parallels", "cap", "major_radius", "minor_radius", "steps"}
UNKNOWN = ["bogus_key", "Width", "radious", "colour", "zz"]
WRONG = ["x", "", [1], {"a": 1}, True]


def leaves(value, path=()):
    """(path, leaf) for every scalar in nested dicts and lists."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield from leaves(item, path + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from leaves(item, path + (index,))
    else:
        yield path, value


def tables(data):
    """Paths of every table: the top level, each [table] and each [[shape]]."""
    yield ()
    for name, value in data.items():
        if isinstance(value, dict):
            yield (name,)
    for index in range(len(data["shape"])):
        yield ("shape", index)


def put(data, path, value):
    target = data
    for step in path[:-1]:
        target = target[step]
    target[path[-1]] = value


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


@st.composite
def corrupted(draw):
    data = copy.deepcopy(draw(SCENES))
    how = draw(st.sampled_from(["wrong type", "non-finite", "negative", "unknown key"]))
    everything = list(leaves(data))
    if how == "wrong type":
        path, value = draw(st.sampled_from(everything))
        if is_number(value):
            bad = draw(st.sampled_from(WRONG))
        elif isinstance(value, bool):
            bad = draw(st.sampled_from(["yes", 1, [True]]))
        else:                                    # strings: kind, ramp, style, unlit, background
            bad = draw(st.sampled_from([5, 2.5, False, {"a": 1}]))
        # a whole vector or table replaced by a scalar also counts
        if len(path) > 1 and isinstance(path[-1], int) and draw(st.booleans()):
            path, bad = path[:-1], draw(st.sampled_from(["x", 5, True]))
        put(data, path, bad)
    elif how == "non-finite":
        numbers = [path for path, value in everything if is_number(value)]
        put(data, draw(st.sampled_from(numbers)), draw(st.sampled_from([math.nan, math.inf, -math.inf])))
    elif how == "negative":
        table = draw(st.sampled_from([("canvas",), ("camera",), ("light",)]
                                     + [("shape", i) for i in range(len(data["shape"]))]))
        allowed = {"canvas": ["width", "height", "margin", "precision"], "camera": ["zoom"],
                   "light": ["ambient", "diffuse", "specular_gain", "background_index"]}
        if table[0] == "shape":
            entry = data["shape"][table[1]]
            allowed = (["radius", "meridians", "parallels", "cap"] if entry["kind"] == "sphere"
                       else ["major_radius", "minor_radius", "steps"])
        else:
            allowed = allowed[table[0]]
        key = draw(st.sampled_from(allowed))
        bad = -draw(st.integers(1, 10 ** 6))
        put(data, table + (key,), [bad, 8] if key == "steps" else bad)
    else:
        table = draw(st.sampled_from(list(tables(data))))
        put(data, table + (draw(st.sampled_from(UNKNOWN)),), 1)
    return how, data


@given(corrupted())
@settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
def test_random_corrupted_scenes_raise_scene_error_only(case):
    how, data = case
    event(how)
    try:
        scene_from_dict(data)
    except SceneError as error:
        assert "\n" not in str(error)
        assert error.key
        return
    raise AssertionError(f"{how}: accepted {data!r}")
