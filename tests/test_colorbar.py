"""The colour bar: ticks where the analytic mapping of values puts them, its colours in a
raster, its room beside the canvas, its text, and bad input."""

from __future__ import annotations

import re
import tomllib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import svgfacets as sf
from svgfacets.colorbar import nice_ticks, tick_labels
from svgfacets.scene import Colorbar, scene_from_dict
from svgfacets.validate import SceneError

from test_bad_input import cli_fails

SVG = "{http://www.w3.org/2000/svg}"
W, H = 160, 120


def bar_scene(position="right", colormap="gray", **bar):
    """A plane coloured by x over a range given, so the bar's mapping is known exactly."""
    surface = sf.surface(z="0", x=(-1, 1), y=(-1, 1), resolution=(4, 4), color_by="x", colormap=colormap,
                         range=(-2.0, 3.0))
    return sf.Scene([surface], canvas=sf.Canvas(width=W, height=H, background="#ffffff"),
                    colorbar=Colorbar(position=position, **bar))


def tick_marks(text):
    """Tick segments of the SVG, px: the stroked path that is not the outline (a closed box)."""
    root = ET.fromstring(text.split("\n", 1)[1])
    paths = [p for p in root.iter(f"{SVG}path") if p.get("fill") == "none" and "L" in p.get("d", "")]
    (path,) = paths
    numbers = [int(v) for v in re.findall(r"-?\d+", path.get("d"))]
    return np.array(numbers, float).reshape(-1, 4) / 10.0           # units: 10 per px (precision 1)


def labels(text):
    root = ET.fromstring(text.split("\n", 1)[1])
    return [(float(t.get("x")) / 10, float(t.get("y")) / 10, t.text, t.get("transform")) for t in root.iter(f"{SVG}text")]


@pytest.mark.parametrize("position", ["right", "left", "top", "bottom"])
def test_ticks_lie_where_the_range_maps_their_values(position):
    """Value v lies at t = (v - low) / (high - low) along the bar, of length 0.7 of the canvas
    side, centred on it: y = (H - L) / 2 + L (1 - t) upright, x = (W - L) / 2 + L t lying."""
    text = sf.render(bar_scene(position, ticks=[-2, -1, 0, 0.5, 3, 7]))      # 7: outside, not drawn
    values = np.array([-2, -1, 0, 0.5, 3])
    t = (values + 2) / 5
    marks = tick_marks(text)
    assert len(marks) == len(values)
    if position in ("right", "left"):
        length = round(0.7 * H)
        expected = (H - length) / 2 + length * (1 - t)
        assert np.abs(marks[:, 1] - expected).max() <= 0.05 and np.array_equal(marks[:, 1], marks[:, 3])
        assert np.all(marks[:, 0] >= W if position == "right" else marks[:, 0] <= 0)
    else:
        length = round(0.7 * W)
        expected = (W - length) / 2 + length * t
        assert np.abs(marks[:, 0] - expected).max() <= 0.05 and np.array_equal(marks[:, 0], marks[:, 2])
        assert np.all(marks[:, 1] >= H if position == "bottom" else marks[:, 1] <= 0)
    assert [text for _, _, text, _ in labels(text)] == ["\u22122", "\u22121", "0", "0.5", "3"]


def test_the_svg_grows_by_the_bar_and_the_figure_keeps_its_place():
    plain = bar_scene().replace(colorbar=None)
    base = sf.rasterize(sf.render(plain))
    for position in ("right", "left", "top", "bottom"):
        text = sf.render(bar_scene(position, label="x (m)"))
        root = ET.fromstring(text.split("\n", 1)[1])
        width, height = float(root.get("width")), float(root.get("height"))
        x0, y0, w, h = (float(v) / 10 for v in root.get("viewBox").split(","))
        assert (w, h) == (width, height)
        assert (width > W) == (position in ("right", "left")) and (height > H) == (position in ("top", "bottom"))
        rgba = sf.rasterize(text)
        crop = rgba[int(-y0):int(-y0) + H, int(-x0):int(-x0) + W]
        assert np.array_equal(crop, base), position                  # the figure, pixel for pixel


def test_the_bars_colours_in_a_raster():
    """A gray bar: each pixel row shows 255 t of its centre, within 2 levels (one level's width
    is 0.33 px here); a two-colour bar changes colour at t = 1/2."""
    text = sf.render(bar_scene("right", size=[20, 84]))
    rgba = sf.rasterize(text).astype(int)
    top = (H - 84) / 2
    x = W + 12 + 10                                                      # the bar's middle column
    rows = np.arange(int(top) + 2, int(top + 84) - 2)
    t = 1 - (rows + 0.5 - top) / 84
    assert np.abs(rgba[rows, x, 0] - 255 * t).max() <= 2
    assert np.all(rgba[rows, x, 0] == rgba[rows, x, 1])
    halves = [[0, "#ff0000"], [127, "#ff0000"], [128, "#0000ff"], [255, "#0000ff"]]
    rgba = sf.rasterize(sf.render(bar_scene("bottom", colormap=halves, size=[20, 100]))).astype(int)
    left, y = (W - 100) / 2, H + 12 + 10
    assert rgba[y, int(left + 49), :3].tolist() == [255, 0, 0] and rgba[y, int(left + 50), :3].tolist() == [0, 0, 255]


def test_nice_ticks_and_their_labels():
    assert nice_ticks(0, 1, 5) == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert nice_ticks(-0.0076, 1.0, 5) == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert nice_ticks(-3.7, 12.2, 6) == [-2.5, 0.0, 2.5, 5.0, 7.5, 10.0]
    assert nice_ticks(-3.7, 12.2, 4) == [0.0, 5.0, 10.0]
    assert nice_ticks(0.12, 0.18, 2) == [0.15]
    assert nice_ticks(0, 1, 0) == []
    for low, high, count in ((0.3, 7.1, 5), (-1e6, 3e6, 4), (1e-6, 3e-6, 5), (-0.43, 1.0, 7)):
        ticks = nice_ticks(low, high, count)
        assert 1 <= len(ticks) <= count and all(low <= v <= high for v in ticks)
        steps = np.diff(ticks)
        assert np.allclose(steps, steps[0]) if len(steps) else True
    assert tick_labels([0.0, 0.25, 0.5], False) == ["0.00", "0.25", "0.50"]
    assert tick_labels([-0.5, -0.0, 0.5], False) == ["\u22120.5", "0.0", "0.5"]      # U+2212, as the axes
    assert tick_labels([-0.0, 5.0, 10.0], False) == ["0", "5", "10"]
    assert tick_labels([0.0, 2e6, 4e6], False) == ["0", "2e+06", "4e+06"]


def test_the_label_is_escaped_and_the_fonts_are_listed():
    text = sf.render(bar_scene(label='T < 5 & "hot"'))
    assert "T &lt; 5 &amp;" in text
    root = ET.fromstring(text.split("\n", 1)[1])
    group = next(g for g in root.iter(f"{SVG}g") if g.get("font-family"))
    assert group.get("font-family").startswith("DejaVu Sans") and group.get("font-family").endswith("sans-serif")
    (turned,) = [t for t in labels(text) if t[3]]
    assert turned[2] == 'T < 5 & "hot"' and turned[3].startswith("rotate(-90")
    assert group.get("fill") == "#000000"                            # black on white
    dark = sf.render(bar_scene().replace(canvas=sf.Canvas(width=W, height=H)))
    assert 'fill="#ffffff" font-family' in dark                     # white on the seed's dark background


def test_the_bar_follows_the_shape_it_names():
    first = sf.surface(resolution=(2, 2))
    valued = sf.surface(resolution=(2, 2), color_by="z", colormap="magma", center=(3, 0, 0))
    scene = sf.Scene([first, valued], colorbar=Colorbar())
    assert scene.colorbar_shape == 1
    with pytest.raises(SceneError) as info:
        sf.Scene([first, valued], colorbar=Colorbar(shape=0))
    assert info.value.key == "colorbar.shape" and "(1)" in info.value.message


@pytest.mark.parametrize("text, key, pieces", [
    ('[colorbar]\n', "colorbar", ["color_by"]),
    ('[colorbar]\nposition = "middle"\n', "colorbar.position", ["'right', 'left', 'top', 'bottom'"]),
    ('[colorbar]\nticks = 51\n', "colorbar.ticks", ["<= 50"]),
    ('[colorbar]\nticks = [1, "a"]\n', "colorbar.ticks[1]", ["a number"]),
    ('[colorbar]\nsize = [0, 10]\n', "colorbar.size[0]", [">= 1"]),
    ('[colorbar]\nshape = 3\n', "colorbar.shape", ["there are 1 shapes"]),
    ('[colorbar]\ncolour = "red"\n', "colorbar.colour", ["did you mean 'color'"]),
], ids=lambda v: v if isinstance(v, str) and v.startswith("colorbar") else None)
def test_bad_colorbars_are_one_line_errors(tmp_path, capsys, text, key, pieces):
    shape = '[[shape]]\nkind = "surface"\nresolution = [2, 2]\n' + ("" if key == "colorbar" else 'color_by = "z"\n')
    with pytest.raises(SceneError) as info:
        scene_from_dict(tomllib.loads(text + shape))
    assert info.value.key == key, str(info.value)
    for piece in pieces:
        assert piece in info.value.message, (piece, str(info.value))
    cli_fails(tmp_path, capsys, text + shape, [key] + pieces)


def test_the_schema_says_what_the_loader_does():
    jsonschema = pytest.importorskip("jsonschema", reason="jsonschema is in the test extra")
    from svgfacets.schema import scene_schema
    validator = jsonschema.Draft202012Validator(scene_schema())
    shape = {"kind": "surface", "resolution": [2, 2], "color_by": "z", "colormap": "magma", "lit": True,
             "range": [0, 1], "opacity": 0.5, "values": None}
    del shape["values"]
    good = {"shape": [shape], "colorbar": {"position": "left", "ticks": [0, 0.5], "size": [10, 50], "label": "z"}}
    validator.validate(good)
    scene_from_dict(good)
    for table, key, value in (("shape", "colormap", "jet"), ("shape", "opacity", 2), ("shape", "color_by", "w"),
                              ("colorbar", "ticks", 51), ("colorbar", "font_size", 0), ("colorbar", "position", "up")):
        data = {"shape": [dict(shape)], "colorbar": {}}
        target = data["shape"][0] if table == "shape" else data["colorbar"]
        target[key] = value
        assert not validator.is_valid(data), (key, value)
        with pytest.raises(SceneError):
            scene_from_dict(data)
