"""Picture comparison (svgfacets.measure.metrics) and ``svgfacets compare``.

Small canvases throughout. The distances are checked against brute force
and against geometry whose answer is known: a tessellated sphere's
silhouette lies inside the true circle by the chord sagitta, and a picture
moved by k px has outlines k px apart.
"""

from __future__ import annotations

import dataclasses
import json
import math
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

import svgfacets
from svgfacets.writer import encode
from svgfacets import cli, prepare
from svgfacets.measure import metrics
from svgfacets.measure.metrics import ImageError

REPO = Path(__file__).resolve().parents[1]
SIZE = 240


# --------------------------------------------------------------------------
# Scenes and pictures

def sphere_scene(meridians=96, camera=None, size=SIZE):
    """A red sphere on white: every pixel of it differs from the background."""
    return svgfacets.Scene([svgfacets.sphere(meridians=meridians, parallels=24)],
                           canvas=svgfacets.Canvas(width=size, height=size, background="#ffffff"),
                           camera=camera or svgfacets.Camera())


@pytest.fixture(scope="module")
def view():
    """The camera fitted to the 96-meridian sphere; every render below uses it."""
    scene = sphere_scene()
    return prepare(scene).view


def fixed(view, meridians=96, dx=0.0, dy=0.0) -> str:
    camera = svgfacets.Camera(zoom=view.zoom, origin=(view.origin[0] + dx, view.origin[1] + dy))
    return svgfacets.render(sphere_scene(meridians, camera))


@pytest.fixture(scope="module")
def reference(view) -> str:
    return fixed(view)


@pytest.fixture(scope="module")
def reference_image(reference) -> np.ndarray:
    """The reference rasterised once (cairosvg takes most of these tests' time)."""
    return svgfacets.rasterize(reference)


def small_scene(meridians=24, size=96):
    return svgfacets.Scene([svgfacets.sphere(meridians=meridians, parallels=12)],
                           canvas=svgfacets.Canvas(width=size, height=size))


def flat_svg(fill, size=(80, 60), rect=(20, 10, 40, 30), background="#ffffff") -> str:
    """A background and one axis-aligned rectangle on whole pixels (no antialiasing)."""
    w, h = size
    x, y, rw, rh = rect
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}">'
            f'<rect width="{w}" height="{h}" fill="{background}"/>'
            f'<rect x="{x}" y="{y}" width="{rw}" height="{rh}" fill="{fill}"/></svg>')


def brute_distance(mask: np.ndarray) -> np.ndarray:
    points = np.argwhere(mask)
    if len(points) == 0:
        return np.full(mask.shape, np.inf)
    yy, xx = np.indices(mask.shape)
    return np.sqrt(((yy[..., None] - points[:, 0]) ** 2 + (xx[..., None] - points[:, 1]) ** 2).min(axis=-1))


# --------------------------------------------------------------------------
# compare(): known answers

def test_identical_svgs_give_all_zeros(reference, reference_image):
    result = svgfacets.compare(reference, reference_image)
    assert (result.silhouette_pixels, result.silhouette_hausdorff_px, result.shading_mean,
            result.shading_p95, result.differing_pixels) == (0, 0.0, 0.0, 0.0, 0)
    assert result.total_pixels == SIZE * SIZE
    assert result.worst == 0.0 and result.ok(0)


@pytest.mark.parametrize("meridians", [8, 12, 16])
def test_tessellation_hausdorff_is_the_chord_sagitta(view, reference_image, meridians):
    # Both spheres under the same camera: the coarse silhouette lies inside
    # the circle of radius rho by up to the sagitta rho (1 - cos(pi / n))
    # (the 96-meridian one by 0.05 px).
    rho = view.zoom * 1.0                      # the sphere's radius in px
    sagitta = rho * (1 - math.cos(math.pi / meridians))
    result = svgfacets.compare(fixed(view, meridians), reference_image)
    assert abs(result.silhouette_hausdorff_px - sagitta) <= 1.5, (result, sagitta)
    assert result.silhouette_pixels > 0


@pytest.mark.parametrize("dx, dy", [(1, 0), (3, 0), (7, 0), (0, 4), (3, 3)])
def test_a_shift_by_k_px_gives_hausdorff_k(view, reference_image, dx, dy):
    shifted = fixed(view, dx=dx, dy=dy)
    result = svgfacets.compare(reference_image, shifted)
    assert abs(result.silhouette_hausdorff_px - math.hypot(dx, dy)) <= 1
    # A convex silhouette moved by k along x gains and loses k pixels in each
    # of its rows: 2 k rows, i.e. (2 / pi) * perimeter * k for a disc.
    mask = metrics.masks(reference_image)
    rows, columns = mask.any(axis=1).sum(), mask.any(axis=0).sum()
    if dy == 0:
        assert result.silhouette_pixels == 2 * dx * rows
    if dx == 0:
        assert result.silhouette_pixels == 2 * dy * columns
    perimeter = 2 * math.pi * view.zoom
    k = math.hypot(dx, dy)
    assert result.silhouette_pixels == pytest.approx(2 / math.pi * perimeter * k, rel=0.03)


@pytest.mark.parametrize("one, other, expected", [
    ("#804020", "#8a4a2a", 10), ("#804020", "#8c3c20", 12), ("#102030", "#132030", 3), ("#ff0000", "#00ff00", 255),
])
def test_shading_of_two_flat_colours_is_their_channel_difference(one, other, expected):
    result = svgfacets.compare(flat_svg(one), flat_svg(other))
    assert result.silhouette_pixels == 0 and result.silhouette_hausdorff_px == 0
    assert result.shading_mean == expected and result.shading_p95 == expected
    assert result.differing_pixels == (40 * 30 if expected > metrics.DIFF_LEVELS else 0)
    assert result.total_pixels == 80 * 60
    assert result.worst == pytest.approx(expected / 255 * 100)


def test_silhouette_of_moved_rectangles_is_exact():
    a = svgfacets.compare(flat_svg("#000000"), flat_svg("#000000", rect=(25, 10, 40, 30)))
    assert a.silhouette_pixels == 2 * 5 * 30
    assert a.silhouette_hausdorff_px == 5
    assert a.shading_mean == 0 and a.differing_pixels == 2 * 5 * 30


def test_hausdorff_is_between_outlines_not_areas():
    # A hole in the middle of a square: the areas are 2 px apart (from the
    # hole's centre to the nearest filled pixel), but the hole's edge is
    # 6 px from the square's outline.
    a = np.zeros((21, 21, 4), np.uint8)
    a[..., 3] = 255
    a[2:19, 2:19, :3] = 200                    # a 17 x 17 square, rows and columns 2 to 18
    b = a.copy()
    b[9:12, 9:12, :3] = 0                      # a 3 x 3 hole
    result = svgfacets.compare(a, b)
    assert result.silhouette_pixels == 9
    assert result.silhouette_hausdorff_px == 6     # (8, 10), above the hole, to row 2
    assert metrics.hausdorff(metrics.masks(a), metrics.masks(b)) == 2


def test_empty_pictures():
    empty = flat_svg("#ffffff")
    both = svgfacets.compare(empty, empty)
    assert both.silhouette_hausdorff_px == 0 and both.worst == 0
    one = svgfacets.compare(empty, flat_svg("#000000"))
    assert one.silhouette_hausdorff_px == math.inf and one.silhouette_pixels == 40 * 30
    assert one.shading_mean == 0 and not one.ok(1e9)


def test_arrays_bytes_paths_and_png_inputs_agree(tmp_path):
    text = svgfacets.render(small_scene())
    svg_path = tmp_path / "a.svg"
    svg_path.write_text(text)
    png_path = tmp_path / "a.png"
    png_path.write_bytes(encode(text, ".png"))     # cairosvg's PNG of the SVG (render paints its own: test_paint.py)
    raster = svgfacets.rasterize(text)
    for other in (raster, text.encode(), svg_path, str(svg_path), png_path, png_path.read_bytes(),
                  raster[..., :3]):
        assert svgfacets.compare(text, other).worst == 0, type(other)


def test_different_sizes():
    small, large = flat_svg("#000000"), flat_svg("#000000", size=(160, 120), rect=(40, 20, 80, 60))
    # b is rasterised at a's size: the same picture
    assert svgfacets.compare(small, large).worst == 0
    assert svgfacets.compare(svgfacets.rasterize(small), large).worst == 0
    assert svgfacets.compare(large, svgfacets.rasterize(small)).total_pixels == 80 * 60
    with pytest.raises(ValueError, match=r"different sizes: .*80 x 60 px.*160 x 120 px"):
        svgfacets.compare(svgfacets.rasterize(small), svgfacets.rasterize(large))


def test_bad_inputs_are_refused_with_their_reason(tmp_path):
    (tmp_path / "scene.toml").write_text("[canvas]\nwidth = 10\n")
    (tmp_path / "page.svg").write_text("<html><body/></html>")
    (tmp_path / "empty.svg").write_text("")
    good = flat_svg("#000000")
    for name, message in (("scene.toml", "not an SVG or PNG file"), ("page.svg", "root element is <html>"),
                          ("empty.svg", "is empty")):
        with pytest.raises(ImageError, match=message):
            svgfacets.compare(tmp_path / name, good)
    with pytest.raises(FileNotFoundError):
        svgfacets.compare(tmp_path / "missing.svg", good)
    with pytest.raises(ImageError, match=r"\(h, w, 4\)"):
        svgfacets.compare(np.zeros((4, 4)), good)
    with pytest.raises(ValueError, match="tolerance"):
        svgfacets.compare(good, good, tolerance=-1)
    with pytest.raises(ValueError, match="background"):
        svgfacets.compare(good, good, background="nonsense")


# --------------------------------------------------------------------------
# Masks, outlines, distances

def test_masks_threshold_and_background():
    image = np.zeros((10, 12, 4), np.uint8)
    image[...] = (20, 0, 0, 255)
    image[3, 4, 0] = 28                        # 8 levels: background
    image[3, 5, 1] = 9                         # 9 levels: silhouette
    image[6, 6] = (20, 0, 0, 0)                # transparent
    mask = metrics.masks(image)
    assert mask.sum() == 2 and mask[3, 5] and mask[6, 6]
    assert np.array_equal(metrics.masks(image, "#140000"), mask)
    assert np.array_equal(metrics.masks(image, (20, 0, 0)), mask)
    assert metrics.masks(image, "#ffffff").all()
    # the border's most common colour wins, wherever the inside is
    image[2:8, 2:10] = (0, 0, 255, 255)
    assert metrics.masks(image).sum() == 6 * 8


def test_outline_is_the_inner_ring():
    mask = np.zeros((9, 9), bool)
    mask[2:7, 1:8] = True
    ring = mask.copy()
    ring[3:6, 2:7] = False
    assert np.array_equal(metrics.outline(mask), ring)
    assert metrics.outline(np.ones((3, 4), bool)).sum() == 10       # beyond the picture is outside


def test_distance_transform_matches_brute_force():
    rng = np.random.default_rng(7)
    for _ in range(300):
        h, w = rng.integers(1, 16, size=2)
        mask = rng.random((h, w)) < rng.random() ** 2
        assert np.array_equal(metrics.distance_transform(mask), brute_distance(mask)), mask.astype(int)


def test_hausdorff_matches_brute_force():
    rng = np.random.default_rng(11)
    for _ in range(200):
        shape = tuple(rng.integers(1, 14, size=2))
        a, b = rng.random(shape) < 0.15, rng.random(shape) < 0.15
        if not (a.any() and b.any()):
            continue
        pa, pb = np.argwhere(a), np.argwhere(b)
        pairwise = np.sqrt(((pa[:, None] - pb[None]) ** 2).sum(-1))
        expected = max(pairwise.min(axis=1).max(), pairwise.min(axis=0).max())
        assert metrics.hausdorff(a, b) == pytest.approx(expected, abs=1e-12)


def test_distance_transform_of_a_large_sparse_mask_is_fast():
    import time
    mask = np.zeros((600, 600), bool)
    mask[[5, 300, 590], [7, 300, 2]] = True
    started = time.process_time()
    distances = metrics.distance_transform(mask)
    assert time.process_time() - started < 2.0
    assert distances[0, 0] == math.hypot(5, 7)
    assert distances[599, 599] == pytest.approx(math.hypot(299, 299))


# --------------------------------------------------------------------------
# The result object

def test_comparison_is_frozen_and_reports(reference_image):
    result = svgfacets.compare(reference_image, reference_image, tolerance=0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.shading_mean = 1.0
    record = result.as_dict()
    assert record["worst"] == 0 and record["ok"] is True and record["tolerance"] == 0.5
    assert set(record) >= {"silhouette_pixels", "silhouette_hausdorff_px", "shading_mean", "shading_p95",
                           "differing_pixels", "total_pixels"}
    lines = result.table().splitlines()
    assert lines[0].startswith("| metric") and len({len(line) for line in lines}) == 1
    assert "0.50: ok" in result.table()
    with pytest.raises(ValueError, match="needs a tolerance"):
        svgfacets.compare(reference_image, reference_image).ok()


def test_worst_is_the_larger_of_px_and_percent():
    result = metrics.Comparison(10, 2.0, 1.0, 25.5, 3, 100)
    assert result.worst == 10.0                # 25.5 levels = 10 %
    assert not result.ok(9.99) and result.ok(10)
    assert metrics.Comparison(1, 12.5, 0, 0, 0, 100).worst == 12.5


def test_rms_of_a_known_difference():
    # One rectangle of 40 x 30 of the 80 x 60 pixels differs by 40 levels in
    # one channel of three: rms = sqrt(1200 * 40^2 / (4800 * 3)).
    a = svgfacets.rasterize(flat_svg("#804020"))
    b = svgfacets.rasterize(flat_svg("#a84020"))
    assert metrics.compare(a, b).rms == pytest.approx(math.sqrt(1200 * 40 ** 2 / (4800 * 3)))
    assert metrics.compare(a, a).rms == 0.0


def test_rms_is_matplotlibs(reference_image, view):
    """The number pytest-mpl's tolerance bounds: matplotlib's own calculate_rms
    of the two RGB pictures (an independent implementation)."""
    mpl_compare = pytest.importorskip("matplotlib.testing.compare")
    other = svgfacets.rasterize(fixed(view, meridians=12, dx=2))
    expected = mpl_compare.calculate_rms(reference_image[..., :3].astype(np.int16), other[..., :3].astype(np.int16))
    assert expected > 1
    assert metrics.compare(reference_image, other).rms == pytest.approx(expected, rel=1e-12)


def test_exceeded_names_each_metric_over_its_tolerance():
    result = metrics.Comparison(10, 2.0, 1.0, 25.5, 3, 100, rms=4.0)
    assert result.exceeded({"rms": 4, "silhouette_hausdorff_px": 2}) == []
    assert result.exceeded({"rms": 3.5, "shading_p95": 30, "worst": 9}) == [("rms", 4.0, 3.5), ("worst", 10.0, 9.0)]
    assert metrics.Comparison(0, math.inf, 0, 0, 0, 1, rms=0).exceeded({"silhouette_hausdorff_px": 1e9}) != []
    with pytest.raises(ValueError, match="rms: not measured"):
        metrics.Comparison(0, 0, 0, 0, 0, 1).exceeded({"rms": 1})


@pytest.mark.parametrize("tolerances, message", [
    ({"hausdorff": 1}, "unknown tolerance 'hausdorff' (allowed: rms, silhouette_hausdorff_px, shading_mean, "
                       "shading_p95, silhouette_pixels, differing_pixels, worst)"),
    ({"rms": -1}, "tolerance rms: must be a number >= 0 (levels), got -1"),
    ({"rms": "2"}, "tolerance rms: must be a number >= 0"),
    ({"rms": math.nan}, "tolerance rms: must be a number >= 0"),
    ({"rms": True}, "tolerance rms: must be a number >= 0"),
    ([("rms", 1)], "must be a mapping"),
])
def test_bad_tolerances_are_refused_by_name(tolerances, message):
    with pytest.raises(ValueError) as info:
        metrics.check_tolerances(tolerances)
    assert message in str(info.value) and "\n" not in str(info.value)
    assert metrics.check_tolerances({"rms": np.float32(1.5), "silhouette_pixels": np.int64(3)}) == {
        "rms": 1.5, "silhouette_pixels": 3.0}


def test_diff_image_marks_differences_in_red():
    a = svgfacets.rasterize(flat_svg("#804020"))
    b = svgfacets.rasterize(flat_svg("#804020", rect=(20, 10, 41, 30)))
    image = metrics.diff_image(a, b)
    assert image.shape == a.shape and image.dtype == np.uint8 and (image[..., 3] == 255).all()
    red = (image[..., 0] >= 128) & (image[..., 1] == 0) & (image[..., 2] == 0)
    assert red.sum() == 30 and red[10:40, 60].all()
    grey = ~red
    assert (image[grey, 0] == image[grey, 1]).all() and (image[grey, 1] == image[grey, 2]).all()


# --------------------------------------------------------------------------
# PNG, through Pillow

def test_png_round_trips_random_arrays(tmp_path):
    rng = np.random.default_rng(3)
    for shape in ((1, 1), (1, 17), (13, 1), (31, 47), (64, 64)):
        image = rng.integers(0, 256, size=shape + (4,), dtype=np.uint8)
        assert np.array_equal(metrics.decode_png(metrics.encode_png(image)), image)
        path = metrics.write_png(tmp_path / "r.png", image)
        assert np.array_equal(metrics.read_png(path), image)
    rgb = rng.integers(0, 256, size=(5, 6, 3), dtype=np.uint8)
    decoded = metrics.decode_png(metrics.encode_png(rgb))
    assert np.array_equal(decoded[..., :3], rgb) and (decoded[..., 3] == 255).all()
    assert not list(tmp_path.glob(".*.part"))          # written atomically, nothing left behind


def _filter_rows(image: np.ndarray, filters) -> bytes:
    """The PNG row filters, written out one pixel at a time (the spec's definitions)."""
    h, w, c = image.shape
    data = image.astype(int).reshape(h, w * c)
    out = bytearray()
    for y, kind in enumerate(filters):
        out.append(kind)
        for i in range(w * c):
            a = data[y, i - c] if i >= c else 0
            b = data[y - 1, i] if y > 0 else 0
            d = data[y - 1, i - c] if (y > 0 and i >= c) else 0
            if kind == 0:
                predictor = 0
            elif kind == 1:
                predictor = a
            elif kind == 2:
                predictor = b
            elif kind == 3:
                predictor = (a + b) // 2
            else:
                p = a + b - d
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - d)
                predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else d)
            out.append((data[y, i] - predictor) % 256)
    return bytes(out)


def _png(width, height, raw: bytes, depth=8, colour_type=6, interlace=0, split=1) -> bytes:
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    packed = zlib.compress(raw)
    cut = len(packed) // split + 1
    idat = b"".join(chunk(b"IDAT", packed[i:i + cut]) for i in range(0, len(packed), cut))
    return (metrics.PNG_SIGNATURE + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0,
                                                               interlace))
            + chunk(b"PLTE", b"\x00\x00\x00\xff\xff\xff")          # allowed (and skipped) in RGB too
            + chunk(b"tEXt", b"Comment\x00ancillary chunks are skipped") + idat + chunk(b"IEND", b""))


@pytest.mark.parametrize("channels", [3, 4])
def test_png_reader_undoes_every_filter(channels):
    rng = np.random.default_rng(channels)
    image = rng.integers(0, 256, size=(9, 11, channels), dtype=np.uint8)
    image[4:7] = image[4]                                   # flat runs, as renders have
    filters = [0, 1, 2, 3, 4, 4, 3, 2, 1]
    data = _png(11, 9, _filter_rows(image, filters), colour_type=2 if channels == 3 else 6, split=3)
    decoded = metrics.decode_png(data)
    assert np.array_equal(decoded[..., :channels], image)
    for only in (2, 4):                                     # the fast path for None/Up, and all-Paeth
        data = _png(11, 9, _filter_rows(image, [0] + [only] * 8), colour_type=2 if channels == 3 else 6)
        assert np.array_equal(metrics.decode_png(data)[..., :channels], image)


def test_png_reader_reads_cairo_pngs(reference, reference_image):
    import cairosvg
    data = cairosvg.svg2png(bytestring=reference.encode())  # libpng's adaptive filters
    assert np.array_equal(metrics.decode_png(data), reference_image)


def test_png_cross_checked_with_pillow():
    Image = pytest.importorskip("PIL.Image")
    import io
    rng = np.random.default_rng(5)
    image = rng.integers(0, 256, size=(23, 19, 4), dtype=np.uint8)
    assert np.array_equal(np.asarray(Image.open(io.BytesIO(metrics.encode_png(image)))), image)
    stream = io.BytesIO()
    Image.fromarray(image).save(stream, format="PNG", optimize=True)
    assert np.array_equal(metrics.decode_png(stream.getvalue()), image)


def _pillow_png(image, mode: str) -> bytes:
    """PNG bytes of ``image`` written by Pillow (which infers the mode from the array)."""
    import io
    from PIL import Image
    picture = Image.fromarray(image)
    assert picture.mode == mode
    stream = io.BytesIO()
    picture.save(stream, format="PNG")
    return stream.getvalue()


def test_png_reader_reads_what_other_tools_write():
    """Palette, grey, grey + alpha and 16-bit grey PNGs (which the earlier
    hand-written decoder refused) decode to their pixels."""
    rng = np.random.default_rng(11)
    rgb = rng.integers(0, 256, size=(7, 9, 3), dtype=np.uint8)
    grey = rng.integers(0, 256, size=(7, 9), dtype=np.uint8)
    opaque = np.full((7, 9, 1), 255, np.uint8)
    # palette: colours chosen from a small table
    from PIL import Image
    table = rng.integers(0, 256, size=(16, 3), dtype=np.uint8)
    picks = rng.integers(0, 16, size=(7, 9), dtype=np.uint8)
    palette = Image.fromarray(picks, "P")
    palette.putpalette(table.ravel().tolist())
    import io
    stream = io.BytesIO()
    palette.save(stream, format="PNG")
    assert np.array_equal(metrics.decode_png(stream.getvalue()), np.concatenate([table[picks], opaque], axis=-1))
    expected_grey = np.concatenate([np.repeat(grey[..., None], 3, axis=-1), opaque], axis=-1)
    assert np.array_equal(metrics.decode_png(_pillow_png(grey, "L")), expected_grey)
    deep = grey.astype(np.uint16) * 257                     # the same levels in 16 bits
    assert np.array_equal(metrics.decode_png(_pillow_png(deep, "I;16")), expected_grey)
    with_alpha = np.stack([grey, grey[::-1]], axis=-1)
    assert np.array_equal(metrics.decode_png(_pillow_png(with_alpha, "LA")),
                          np.stack([grey, grey, grey, grey[::-1]], axis=-1))
    assert np.array_equal(metrics.decode_png(_pillow_png(rgb, "RGB"))[..., :3], rgb)


@pytest.mark.parametrize("build, message", [
    (lambda: _png(2, 2, b"\x00" * 17), "corrupt PNG"),
    (lambda: _png(2, 2, b"\x05" + b"\x00" * 17), "corrupt PNG"),
    (lambda: _png(2, 2, b"\x00" * 18)[:-20], "corrupt PNG"),
    (lambda: _corrupt(_png(2, 2, b"\x00" * 18)), "corrupt PNG"),
    (lambda: b"GIF89a", "no PNG signature"),
])
def test_png_reader_refuses_what_is_not_a_png(build, message):
    with pytest.raises(ImageError, match=message):
        metrics.decode_png(build(), "x.png")


def _corrupt(data: bytes) -> bytes:
    data = bytearray(data)
    data[20] ^= 1                                   # inside IHDR's body
    return bytes(data)


# --------------------------------------------------------------------------
# The command line

SMALL = 96


@pytest.fixture
def pictures(tmp_path):
    """Two copies of a small sphere render, and the same moved 3 px right."""
    scene = small_scene(size=SMALL)
    fit = prepare(scene).view
    moved = scene.replace(camera=svgfacets.Camera(zoom=fit.zoom, origin=(fit.origin[0] + 3, fit.origin[1])))
    paths = {"a": tmp_path / "a.svg", "b": tmp_path / "b.svg", "shifted": tmp_path / "shifted.svg"}
    svgfacets.render(scene, paths["a"])
    svgfacets.render(scene, paths["b"])
    svgfacets.render(moved, paths["shifted"])
    return paths


def compare_cli(capsys, *args):
    status = cli.main(["compare", *map(str, args)])
    out, err = capsys.readouterr()
    return status, out, err


def test_cli_identical_pictures_exit_0(capsys, pictures):
    status, out, err = compare_cli(capsys, pictures["a"], pictures["b"], "--tolerance", "0")
    assert status == 0 and err == ""
    assert "| silhouette Hausdorff" in out and "0.00: ok" in out


def test_cli_tolerance_exceeded_exit_1(capsys, pictures):
    status, out, err = compare_cli(capsys, pictures["a"], pictures["shifted"], "--tolerance", "2.5")
    assert status == 1 and err == "" and "FAIL" in out and "3.00 px" in out
    assert compare_cli(capsys, pictures["a"], pictures["shifted"], "--tolerance", "50")[0] == 0
    assert compare_cli(capsys, pictures["a"], pictures["shifted"])[0] == 0     # no tolerance: no verdict


def test_cli_writes_the_diff_png(capsys, pictures, tmp_path):
    out = tmp_path / "diff.png"
    status, _, err = compare_cli(capsys, pictures["a"], pictures["shifted"], "--diff", out)
    assert status == 0, err
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    assert struct.unpack(">II", data[16:24]) == (SMALL, SMALL)
    image = metrics.read_png(out)
    assert image.shape == (SMALL, SMALL, 4) and ((image[..., 0] > 127) & (image[..., 1] == 0)).any()


def test_cli_compares_png_files(capsys, pictures, tmp_path):
    png = tmp_path / "a.png"
    png.write_bytes(encode(svgfacets.render(small_scene(size=SMALL)), ".png"))   # cairosvg's raster of the SVG
    status, out, _ = compare_cli(capsys, pictures["a"], png, "--tolerance", "0", "--background", "#140000")
    assert status == 0 and "0.00: ok" in out


def test_cli_one_line_errors_exit_2(capsys, pictures, tmp_path):
    (tmp_path / "scene.toml").write_text("[canvas]\nwidth = 10\n")
    (tmp_path / "p.png").write_bytes(_png(2, 2, b"\x00" * 17))
    small = tmp_path / "small.png"
    metrics.write_png(small, np.zeros((5, 5, 4), np.uint8))
    other = tmp_path / "other.png"
    metrics.write_png(other, np.zeros((6, 5, 4), np.uint8))
    a = pictures["a"]
    cases = [
        ((tmp_path / "missing.svg", a), "missing.svg: cannot be read"),
        ((a, tmp_path / "missing.svg"), "missing.svg: cannot be read"),
        ((a, tmp_path), "is a directory"),
        ((tmp_path / "scene.toml", a), "scene.toml: not an SVG or PNG file"),
        ((a, tmp_path / "p.png"), "p.png: corrupt PNG"),
        ((small, other), "different sizes"),
        ((a, a, "--tolerance", "-1"), "--tolerance: must be a number >= 0"),
        ((a, a, "--tolerance", "nan"), "--tolerance"),
        ((a, a, "--background", "nonsense"), "--background: must be a colour"),
        ((a, a, "--diff", tmp_path / "d.jpg"), "written as .png"),
        ((a, a, "--diff", tmp_path / "nowhere" / "d.png"), "does not exist"),
    ]
    for args, message in cases:
        status, out, err = compare_cli(capsys, *args)
        assert status == 2, (args, err)
        assert out == ""
        assert err.startswith("svgfacets: error: ") and err.count("\n") == 1, err
        assert message in err, (message, err)
    assert not (tmp_path / "d.jpg").exists()


def test_cli_json_gives_the_metrics_of_compare(capsys, pictures, tmp_path):
    diff = tmp_path / "d.png"
    status, out, err = compare_cli(capsys, pictures["a"], pictures["shifted"], "--json", "--tolerance", "2.5",
                                   "--diff", diff)
    assert status == 1 and err == "" and out.count("\n") == 1
    record = json.loads(out)
    expected = svgfacets.compare(pictures["a"], pictures["shifted"], tolerance=2.5).as_dict()
    assert {key: record[key] for key in expected} == expected
    assert record["silhouette_hausdorff_px"] == 3.0 and record["ok"] is False and record["rms"] > 0
    assert record["a"] == str(pictures["a"]) and record["diff"] == str(diff) and diff.exists()
    status, out, _ = compare_cli(capsys, pictures["a"], pictures["b"], "--json")
    assert status == 0 and json.loads(out)["ok"] is None and json.loads(out)["rms"] == 0


def test_cli_json_writes_strict_json_for_an_empty_picture(capsys, tmp_path):
    blank, drawn = tmp_path / "blank.svg", tmp_path / "drawn.svg"
    blank.write_text(flat_svg("#ffffff"))
    drawn.write_text(flat_svg("#000000"))
    status, out, _ = compare_cli(capsys, blank, drawn, "--json", "--background", "#ffffff")
    assert status == 0
    record = json.loads(out, parse_constant=lambda name: pytest.fail(f"not strict JSON: {name}"))
    assert record["silhouette_hausdorff_px"] is None and record["worst"] is None      # inf: one picture empty
    assert record["silhouette_pixels"] == 40 * 30


def test_cli_in_a_real_process(pictures):
    result = subprocess.run([sys.executable, "-m", "svgfacets", "compare", pictures["a"], pictures["shifted"],
                             "--tolerance", "1"], cwd=REPO, capture_output=True, timeout=60)
    assert result.returncode == 1 and result.stderr == b""
    assert b"silhouette Hausdorff" in result.stdout


def test_cli_help_names_every_option(capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["compare", "--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    assert text.startswith("usage: svgfacets compare")
    for option in ("--diff", "--tolerance", "--background", "--json", "--debug"):
        assert option in text
