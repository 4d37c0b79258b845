"""The scene API: defaults, TOML loading, SceneError messages, determinism."""

from __future__ import annotations

import dataclasses
import math
import re
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import svgfacets
from svgfacets import Camera, Canvas, Ground, Light, Scene, SceneError, Sphere, Torus
from svgfacets.scene import load_scene, scene_from_dict, seed_scene

SVG_NS = "{http://www.w3.org/2000/svg}"


def small_sphere(**params) -> Sphere:
    return svgfacets.sphere(meridians=12, parallels=6, **params)


def small_scene(**changes) -> Scene:
    scene = Scene([small_sphere()], canvas=Canvas(width=120, height=120))
    return scene.replace(**changes) if changes else scene


def svg_root(text: str) -> ET.Element:
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == f"{SVG_NS}svg"
    return root


# --------------------------------------------------------------------------
# Defaults: the seed's values

def test_camera_defaults():
    camera = Camera()
    assert camera.alpha == 45.0
    assert camera.azimuth == 225.0
    assert camera.zoom is None and camera.origin is None


def test_light_defaults():
    light = Light()
    s = 1 / math.sqrt(2)
    assert light.direction == pytest.approx((0.0, -s, s), abs=1e-15)
    assert math.isclose(math.hypot(*light.direction), 1.0)
    assert light.ambient == 25.0
    assert light.diffuse == 180.0
    assert light.specular_threshold == 0.92
    assert light.specular_gain == 55.0
    assert light.background_index == 20
    assert light.unlit == "auto"


def test_ground_defaults():
    ground = Ground()
    assert ground.z == -1.0
    assert ground.corners == ((2.0, 3.0), (-2.0, 3.0), (-2.0, -2.0), (2.0, -2.0))
    assert ground.shadow is True
    polygon = ground.polygon()
    assert polygon.shape == (4, 3)
    assert polygon[:, 2].tolist() == [-1.0] * 4
    assert polygon[:, :2].tolist() == [[2, 3], [-2, 3], [-2, -2], [2, -2]]


def test_canvas_and_shape_defaults():
    canvas = Canvas()
    assert (canvas.width, canvas.height, canvas.precision) == (800, 800, None)
    assert svgfacets.prepare(svgfacets.Scene([], canvas=canvas)).units == 10           # one decimal unless a tolerance asks
    sphere = Sphere()
    assert (sphere.radius, sphere.meridians, sphere.parallels) == (1.0, 150, 150)
    assert sphere.center == (0.0, 0.0, 0.0) and sphere.ramp == "red" and sphere.style == "shaded"
    torus = Torus()
    assert (torus.major_radius, torus.minor_radius, torus.steps) == (1.0, 0.4, (96, 48))


def test_seed_scene():
    scene = seed_scene()
    assert scene.shapes == (Sphere(),)
    assert scene.ground == Ground()
    assert scene.camera == Camera() and scene.light == Light()
    assert isinstance(scene.shapes, tuple)


def test_empty_toml_is_the_default_scene(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("")
    assert load_scene(path) == Scene()


def test_light_direction_is_normalised():
    assert Light(direction=[3, 0, 4]).direction == pytest.approx((0.6, 0.0, 0.8))
    assert Light(direction=(0, 0, 1e-3)).direction == (0.0, 0.0, 1.0)


def test_values_are_coerced_and_frozen():
    sphere = Sphere(meridians=12.0, parallels=6, radius=2)
    assert sphere.meridians == 12 and isinstance(sphere.meridians, int)
    assert sphere.radius == 2.0 and isinstance(sphere.radius, float)
    assert Sphere(center=[1, 2, 3]).center == (1.0, 2.0, 3.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sphere.radius = 3.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        Light().ambient = 0


def test_scene_wraps_one_shape_and_replace():
    scene = Scene(small_sphere())
    assert scene.shapes == (small_sphere(),)
    wider = scene.replace(canvas=Canvas(width=300))
    assert wider.canvas.width == 300 and wider.shapes == scene.shapes
    assert scene.canvas.width == 800


# --------------------------------------------------------------------------
# A full scene file using every documented key

FULL = """\
[canvas]
width = 160
height = 120
background = "rgb(10, 20, 30)"
title = "Full & <complete> scene"
description = "every key"
precision = 2
margin = 8

[camera]
alpha = 30
azimuth = 200
zoom = 25
origin = [80, 70]

[light]
direction = [1, -2, 2]
ambient = 30
diffuse = 170
specular_threshold = 0.9
specular_gain = 50
background_index = 10
unlit = "ambient"

[ground]
z = -1.5
corners = [[3, 3], [-3, 3], [-3, -3], [3, -3.5]]
color = "darkgreen"
shadow_color = "#030"
shadow = true

[[shape]]
kind = "sphere"
center = [0, 0, 0.2]
radius = 0.9
meridians = 12
parallels = 6
cap = 10
ramp = "gold"
style = "shaded"
rotate = [10, 20, 30]

[[shape]]
kind = "torus"
center = [1, 1, -0.5]
major_radius = 1.2
minor_radius = 0.3
steps = [16, 8]
ramp = [[0, "#000000"], [205, "teal"], [255, "white"]]
style = "wireframe"
rotate = [45, 0, 0]

[[shape]]
kind = "torus"
steps = [12, 6]
ramp = ["black", "#f80", "white"]
"""


@pytest.fixture
def full_path(tmp_path) -> Path:
    path = tmp_path / "full.toml"
    path.write_text(FULL)
    return path


def test_full_scene_loads_every_key(full_path):
    scene = load_scene(full_path)
    assert scene.canvas == Canvas(width=160, height=120, background="rgb(10, 20, 30)",
                                  title="Full & <complete> scene", description="every key",
                                  precision=2, margin=8.0)
    assert scene.camera == Camera(alpha=30, azimuth=200, zoom=25, origin=(80, 70))
    assert scene.light.direction == pytest.approx((1 / 3, -2 / 3, 2 / 3))
    assert (scene.light.ambient, scene.light.diffuse) == (30.0, 170.0)
    assert (scene.light.specular_threshold, scene.light.specular_gain) == (0.9, 50.0)
    assert (scene.light.background_index, scene.light.unlit) == (10, "ambient")
    assert scene.ground == Ground(z=-1.5, corners=((3, 3), (-3, 3), (-3, -3), (3, -3.5)),
                                  color="darkgreen", shadow_color="#030", shadow=True)
    sphere, wire, plain = scene.shapes
    assert sphere == Sphere(center=(0, 0, 0.2), radius=0.9, meridians=12, parallels=6, cap=10,
                            ramp="gold", style="shaded", rotate=(10, 20, 30))
    assert isinstance(wire, Torus) and wire.steps == (16, 8) and wire.style == "wireframe"
    assert wire.ramp == ((0, "#000000"), (205, "teal"), (255, "white"))
    assert (wire.major_radius, wire.minor_radius, wire.center) == (1.2, 0.3, (1.0, 1.0, -0.5))
    assert plain.ramp == ("black", "#f80", "white")


def test_full_scene_renders(full_path, tmp_path):
    scene = load_scene(full_path)
    out = tmp_path / "full.svg"
    text = svgfacets.render(scene, out)
    assert out.read_text(encoding="utf-8") == text
    root = svg_root(text)
    assert (root.get("width"), root.get("height")) == ("160", "120")
    assert root.get("viewBox") == "0,0,16000,12000"                # precision 2
    assert root.find(f"{SVG_NS}title").text == "Full & <complete> scene"
    assert root.find(f"{SVG_NS}desc").text == "every key"
    assert root.find(f"{SVG_NS}rect").get("fill") == "#0a141e"      # the background
    fills = {p.get("fill") for p in root.iter(f"{SVG_NS}path")}
    assert "#006400" in fills                                       # darkgreen ground
    assert "#003300" in fills                                       # the shadow
    # Paints are attributes of each path (no CSS, README "Use in documents and tests").
    assert root.find(f"{SVG_NS}style") is None and not [p for p in root.iter() if p.get("class")]
    strokes = {p.get("stroke") for p in root.iter(f"{SVG_NS}path")}
    assert "#008080" in strokes                                     # the wireframe torus: ramp[205]
    # several shapes: painter order, wireframe paths carry their own width
    assert any(p.get("stroke-width") for p in root.iter(f"{SVG_NS}path"))
    assert [g for g in root.iterfind(f"{SVG_NS}defs/{SVG_NS}g") if re.fullmatch(r"sf[0-9a-f]{8}-facets", g.get("id"))]


def test_rendered_svg_has_no_coordinates_outside_integers():
    text = svgfacets.render(small_scene())
    root = svg_root(text)
    for path in root.find(f"{SVG_NS}defs/{SVG_NS}g").iter(f"{SVG_NS}path"):
        assert "." not in path.get("d")


# --------------------------------------------------------------------------
# SceneError: bare keys from the API, file and key path from files

@pytest.mark.parametrize("make, key, words", [
    (lambda: Sphere(radius=-1), "radius", "must be > 0, got -1"),
    (lambda: Sphere(radius="big"), "radius", "must be a number, got 'big'"),
    (lambda: Sphere(radius=True), "radius", "must be a number, got True"),
    (lambda: Sphere(radius=float("nan")), "radius", "must be a finite number, got nan"),
    (lambda: Sphere(meridians=0), "meridians", "must be >= 3, got 0"),
    (lambda: Sphere(meridians=12.5), "meridians", "must be an integer, got 12.5"),
    (lambda: Sphere(center=(1, 2)), "center", "must be a list of 3 numbers, got 2 items"),
    (lambda: Sphere(center=(0, float("inf"), 0)), "center[1]", "must be a finite number, got inf"),
    (lambda: Sphere(style="dotted"), "style", "'dotted'"),
    (lambda: Sphere(ramp="purple"), "ramp", "'purple'"),
    (lambda: Torus(steps=(2, 8)), "steps[0]", "must be >= 3, got 2"),
    (lambda: Camera(alpha=91), "alpha", "must be <= 90, got 91"),
    (lambda: Camera(zoom=0), "zoom", "must be > 0, got 0"),
    (lambda: Light(direction=(0, 0, 0)), "direction", "non-zero"),
    (lambda: Light(specular_threshold=1), "specular_threshold", "must be < 1"),
    (lambda: Light(unlit="never"), "unlit", "'never'"),
    (lambda: Canvas(background="nope"), "background", "'nope'"),
    (lambda: Canvas(width=0), "width", "must be >= 1, got 0"),
    (lambda: Ground(color="grass"), "color", "'grass'"),
    (lambda: Ground(corners=((0, 0), (1, 0))), "corners", "at least 3"),
    (lambda: Ground(shadow="yes"), "shadow", "true or false"),
    (lambda: Scene(["sphere"]), "shape[0]", "must be a shape"),
    (lambda: Scene(light="bright"), "light", "must be a Light"),
])
def test_api_errors_name_the_bare_key(make, key, words):
    with pytest.raises(SceneError) as info:
        make()
    error = info.value
    assert isinstance(error, ValueError)
    assert error.key == key
    assert error.file is None
    assert str(error).startswith(f"{key}: ")
    assert words in str(error)
    assert "\n" not in str(error)


def test_dict_errors_name_the_key_path():
    data = {"shape": [{"kind": "sphere"}, {"kind": "torus", "center": [0, 0]}]}
    with pytest.raises(SceneError) as info:
        scene_from_dict(data)
    assert info.value.key == "shape[1].center"
    assert info.value.file is None
    assert str(info.value) == "shape[1].center: must be a list of 3 numbers, got 2 items"
    with pytest.raises(SceneError) as info:
        scene_from_dict({"camera": {"alpah": 3}}, "inline.toml")
    assert str(info.value).startswith("inline.toml: camera.alpah: unknown key; did you mean 'alpha'?")


@pytest.mark.parametrize("text, key, words", [
    ("[[shape]]\nkind = 'sphere'\nradius = -2\n", "shape[0].radius", "must be > 0"),
    ("[[shape]]\nkind = 'sphere'\n[[shape]]\nkind = 'sphere'\nradius = 'x'\n", "shape[1].radius",
     "must be a number"),
    ("[light]\ndirection = [0, 0, 0]\n", "light.direction", "non-zero"),
    ("[ground]\ncorners = [[0, 0], [1, 0], [1]]\n", "ground.corners[2]", "2 numbers"),
    ("[canvas]\nprecision = 4\n", "canvas.precision", "<= 3"),
    ("[camera]\nalpah = 30\n", "camera.alpah", "did you mean 'alpha'?"),
    ("[[shape]]\nkind = 'cube'\n", "shape[0].kind", "got 'cube'"),
    ("[[shape]]\nmeridians = 12\n", "shape[0].kind", "is missing"),
    ("[[shape]]\nkind = 'sphere'\nramp = [[0, '#000'], [100, 'nope'], [255, '#fff']]\n",
     "shape[0].ramp[1][1]", "'nope'"),
    ("[[shape]]\nkind = 'sphere'\nramp = [[0, '#000'], [300, '#fff']]\n", "shape[0].ramp[1][0]", "0 to 255"),
    ("[[shape]]\nkind = 'sphere'\nmeridians = 10000000\nparallels = 10000000\n", "shape[0].meridians",
     "facet budget"),
    ("shape = 'sphere'\n", "shape", "[[shape]]"),
    ("[[shape]]\nkind = 'sphere'\nradius = \n", "toml", "malformed TOML"),
])
def test_file_errors_name_the_file_and_key_path(tmp_path, text, key, words):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    with pytest.raises(SceneError) as info:
        load_scene(path)
    error = info.value
    assert error.key == key
    assert error.file == str(path)
    assert str(error).startswith(f"{path}: {key}: ")
    assert words in error.message
    assert "\n" not in str(error)


def test_missing_and_non_utf8_files(tmp_path):
    with pytest.raises(SceneError) as info:
        load_scene(tmp_path / "nowhere.toml")
    assert str(info.value) == f"{tmp_path / 'nowhere.toml'}: file: does not exist"
    latin = tmp_path / "latin.toml"
    latin.write_bytes(b"[canvas]\ntitle = 'caf\xe9'\n")
    with pytest.raises(SceneError) as info:
        load_scene(latin)
    assert info.value.key == "toml" and info.value.file == str(latin)


def test_facet_budget_fails_fast_from_the_api():
    started = time.process_time()
    with pytest.raises(SceneError) as info:
        Sphere(meridians=10_000_000, parallels=10_000_000)
    assert time.process_time() - started < 1.0
    assert info.value.key == "meridians"
    assert "100,000,020,000,000 facets" in info.value.message
    with pytest.raises(SceneError) as info:
        Torus(steps=(100_000, 100_000))
    assert info.value.key == "steps"


def test_facet_budget_environment_variable(monkeypatch):
    monkeypatch.setenv("SVGFACETS_MAX_FACETS", "95")
    with pytest.raises(SceneError, match="asks for 96 facets, over the facet budget of 95"):
        small_sphere()
    monkeypatch.setenv("SVGFACETS_MAX_FACETS", "96")
    assert small_sphere().meridians == 12
    monkeypatch.setenv("SVGFACETS_MAX_FACETS", "lots")
    with pytest.raises(SceneError) as info:
        small_sphere()
    assert info.value.key == "SVGFACETS_MAX_FACETS"


# --------------------------------------------------------------------------
# _repr_svg_ and determinism

def test_repr_svg_returns_svg_text():
    scene = small_scene(ground=Ground())
    text = scene._repr_svg_()
    assert isinstance(text, str)
    assert text.startswith('<?xml version="1.0" encoding="utf-8"?>\n<svg')
    root = svg_root(text)
    assert root.get("width") == "120"
    assert text == svgfacets.render(scene)


def test_same_scene_renders_identical_bytes(tmp_path):
    scene = small_scene(ground=Ground())
    first, second = svgfacets.render(scene), svgfacets.render(scene)
    assert first == second
    # an equal scene built afresh gives the same bytes too
    assert svgfacets.render(small_scene(ground=Ground())) == first
    # and so do the files, in every format
    for suffix in (".svg", ".png"):
        a, b = tmp_path / f"a{suffix}", tmp_path / f"b{suffix}"
        svgfacets.render(scene, a)
        svgfacets.render(scene, b)
        assert a.read_bytes() == b.read_bytes()
    assert (tmp_path / "a.svg").read_bytes() == first.encode("utf-8")


def test_loading_and_rendering_a_file_twice_is_identical(full_path, tmp_path):
    outputs = []
    for name in ("one.svg", "two.svg"):
        out = tmp_path / name
        svgfacets.render(load_scene(full_path), out)
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1]
    assert load_scene(full_path) == load_scene(full_path)


def test_render_stats_are_consistent():
    from svgfacets import Stats
    stats = Stats()
    svgfacets.render(small_scene(), stats=stats)
    assert stats.facets == 96
    assert stats.dropped + stats.culled + stats.drawn == stats.facets
    assert stats.order == "cull (one closed convex shape)"


def test_empty_scene_renders_background_only():
    root = svg_root(svgfacets.render(Scene(canvas=Canvas(width=120, height=120))))
    assert root.find(f"{SVG_NS}rect").get("fill") == "#140000"
    assert root.findall(f".//{SVG_NS}path") == []


# --------------------------------------------------------------------------
# Regressions: bugs found while writing these tests, now fixed

def test_light_direction_with_large_components():
    light = Light(direction=(1e11, 1e11, 1e11))
    assert light.direction == pytest.approx((1 / math.sqrt(3),) * 3)
    light = Light(direction=(1e-300, 1e-300, 1e-300))      # tiny but not zero: no underflow
    assert light.direction == pytest.approx((1 / math.sqrt(3),) * 3)
    with pytest.raises(SceneError, match=r"direction\[0\]: must lie between"):
        Light(direction=(1e200, 1e200, 1e200))


def test_facet_budget_applies_to_the_whole_scene(monkeypatch):
    monkeypatch.setenv("SVGFACETS_MAX_FACETS", "150")
    shapes = [small_sphere(), small_sphere(center=(3, 0, 0))]      # 96 facets each, 192 in all
    with pytest.raises(SceneError, match="facet budget"):
        Scene(shapes)


def test_numpy_numbers_are_the_numbers_they_hold():
    """Scientists' numbers come out of numpy: np.float32, np.int64, 0-d and 1-d arrays give the same
    scene (and bytes) as the Python numbers and lists; numpy's booleans and non-whole floats for
    counts are refused as Python's are."""
    import numpy as np

    def scene(n, v):
        return svgfacets.Scene([svgfacets.sphere(radius=n(2.0), meridians=v(8), parallels=v(4), center=n([0, 0, 1]))],
                               canvas=svgfacets.Canvas(width=v(100), height=v(90)),
                               camera=svgfacets.Camera(alpha=n(30.0)), light=svgfacets.Light(direction=n([1.0, 1, 1])),
                               ground=svgfacets.Ground(z=n(-1.0)),
                               marks=(svgfacets.label("x", at=n([0, 0, 3])), svgfacets.point(at=n([1.0, 1, 1]))))

    plain = svgfacets.render(scene(lambda x: x, int))
    assert svgfacets.render(scene(np.float32, np.int64)) == plain
    assert svgfacets.render(scene(np.asarray, lambda x: np.asarray(x, dtype=np.uint16))) == plain
    with pytest.raises(SceneError, match="radius: must be a number, got True"):
        svgfacets.sphere(radius=np.bool_(True))
    with pytest.raises(SceneError, match="meridians: must be an integer, got 20.5"):
        svgfacets.sphere(meridians=np.float64(20.5))
