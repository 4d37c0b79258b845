"""PNG and PDF painted from the picture (svgfacets.paint) against cairosvg's
raster of the same SVG, the renderer of every other check.

Pixel by pixel on gallery figures that between them use every part of a
picture: facets with their underlay, the ground and its clipped shadow,
wireframes, dashed and solid lines, markers (arcs), text and axes, a colour
bar, translucent groups. The two renderers share cairo but not the way to
it, so they may differ where antialiasing meets an edge; no pixel may
differ by more than :data:`MOST_LEVELS`, and at most :data:`AT_EDGES` of
the pixels by more than :data:`FEW_LEVELS` (measured: at most 0.27 % and 36
levels, on 23-globe, over the 39 still figures). The PDF keeps every path a
vector: no image in it, and poppler shows it as it shows cairosvg's PDF of the SVG.
"""

from __future__ import annotations

import io
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import svgfacets as sf
from svgfacets import paint, svg
from svgfacets.render import XML_HEADER, picture
from svgfacets.writer import encode

REPO = Path(__file__).resolve().parents[1]
FIGURES = ["03-seed-figure", "04-torus-wireframe", "13-lampshade-lid", "23-globe", "26-hidden-line",
           "27-tori-axes", "42-translucent-sphere", "44-data-plot", "50-tori-chain-perspective"]
FEW_LEVELS, MOST_LEVELS, AT_EDGES = 8, 64, 0.005


def pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA")).astype(np.int16)


@pytest.fixture(scope="module", params=FIGURES)
def drawn(request):
    scene = sf.load_scene(REPO / "gallery" / f"{request.param}.toml")
    pic = picture(scene)
    return request.param, pic, XML_HEADER + svg.to_svg(pic)


def test_the_painted_png_is_cairosvgs_raster_of_the_svg(drawn):
    name, pic, text = drawn
    reference, painted = pixels(encode(text, ".png")), pixels(paint.encode(pic, ".png"))
    assert reference.shape == painted.shape
    levels = np.abs(reference - painted).max(axis=2)
    assert levels.max() <= MOST_LEVELS, (name, int(levels.max()))
    assert (levels > FEW_LEVELS).mean() <= AT_EDGES, (name, int((levels > FEW_LEVELS).sum()))
    ink = (np.abs(reference[..., :3] - reference[0, 0, :3]).max(axis=2) > FEW_LEVELS).sum()
    assert ink > 0.01 * levels.size                  # the figure drew something to compare


def test_a_scaled_png_is_cairosvgs_at_that_scale():
    scene = sf.load_scene(REPO / "gallery" / "26-hidden-line.toml")
    pic = picture(scene)
    text = XML_HEADER + svg.to_svg(pic)
    reference, painted = pixels(encode(text, ".png", 2.5)), pixels(paint.encode(pic, ".png", 2.5))
    assert reference.shape == painted.shape == (800, 1050, 4)
    levels = np.abs(reference - painted).max(axis=2)
    assert levels.max() <= MOST_LEVELS and (levels > FEW_LEVELS).mean() <= AT_EDGES


def test_render_writes_the_painted_png_and_pdf(tmp_path):
    scene = sf.load_scene(REPO / "gallery" / "44-data-plot.toml")
    text = sf.render(scene, tmp_path / "a.png")
    sf.render(scene, tmp_path / "a.pdf")
    pic = picture(scene)
    assert (tmp_path / "a.png").read_bytes() == paint.encode(pic, ".png")        # deterministic, the painter's
    pdf = (tmp_path / "a.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-") and b"/Image" not in pdf                     # vectors, no raster inside
    assert b"/CreationDate" not in pdf                          # no clock in it: the same scene, the same bytes
    assert text == XML_HEADER + svg.to_svg(pic)


@pytest.mark.skipif(shutil.which("pdftoppm") is None, reason="poppler's pdftoppm is not installed")
@pytest.mark.parametrize("name", ["03-seed-figure", "44-data-plot"])         # the second: text, a colour bar
def test_the_painted_pdf_shows_what_cairosvgs_pdf_of_the_svg_shows(tmp_path, name):
    """Both PDFs through the same viewer (poppler's pdftoppm at 72 dpi: 1 px = 0.75 pt = 0.75
    pixel): they differ where antialiasing meets an edge, no more (measured on the data plot:
    0.03 % of the pixels beyond 32 levels; poppler against cairosvg's PNG differs on 1.5 % for
    both PDFs alike, its text and edges its own)."""
    scene = sf.load_scene(REPO / "gallery" / f"{name}.toml")
    pic = picture(scene)
    shown = {}
    for who, pdf in (("painted", paint.encode(pic, ".pdf")), ("cairosvg", encode(XML_HEADER + svg.to_svg(pic), ".pdf"))):
        (tmp_path / f"{who}.pdf").write_bytes(pdf)
        subprocess.run(["pdftoppm", "-png", "-r", "72", "-singlefile", str(tmp_path / f"{who}.pdf"),
                        str(tmp_path / who)], check=True, timeout=120)
        shown[who] = pixels((tmp_path / f"{who}.png").read_bytes())
    assert shown["painted"].shape == shown["cairosvg"].shape
    levels = np.abs(shown["painted"][..., :3] - shown["cairosvg"][..., :3]).max(axis=2)
    assert levels.max() <= MOST_LEVELS and (levels > 32).mean() < 0.001, float((levels > 32).mean())
    ink = (np.abs(shown["painted"][..., :3] - shown["painted"][0, 0, :3]).max(axis=2) > FEW_LEVELS).mean()
    assert ink > 0.05                                        # the viewer showed a picture


def test_path_data_of_every_command_is_painted_as_cairosvg_paints_it():
    """The token-by-token path (lines, markers, arrow heads, axes) and the polygon fast path
    agree with cairosvg on hand-made data: absolute and relative M L H V, arcs both ways, z."""
    d = ("M100 100L300 120l50 50h-80v60H120V200zM400 100a60 60 0 1 0 120 0a60 60 0 1 0 -120 0z"
         "M600 300a80 40 30 0 1 100 60l-20 40z")
    polygons = "M100 500l200 0 0 200-200 0zM400 500l150 80-150 80zM600 450l100 -50 50 150-120 40z"     # > 64 characters
    text = (f'<svg xmlns="http://www.w3.org/2000/svg" width="80" height="80" viewBox="0,0,800,800">'
            f'<rect width="800" height="800" fill="#ffffff"/><path d="{d}" fill="#336699"/>'
            f'<path d="{polygons}" fill="#993366"/></svg>')
    pic = svg.Picture(width=80, height=80, units=10, background="#ffffff", title="", description="")
    pic.groups = [([svg.Layer(d, "#336699"), svg.Layer(polygons, "#993366")], "")]
    assert re.fullmatch(paint._POLYGONS, polygons) and not re.fullmatch(paint._POLYGONS, d)
    levels = np.abs(pixels(encode(text, ".png")) - pixels(paint.encode(pic, ".png"))).max(axis=2)
    assert levels.max() <= MOST_LEVELS and (levels > FEW_LEVELS).mean() <= AT_EDGES, int((levels > FEW_LEVELS).sum())


def test_the_polygon_fast_path_makes_the_path_token_by_token_makes():
    import cairocffi
    pic = picture(sf.load_scene(REPO / "gallery" / "31-moebius.toml"))
    d = max((layer.d for layers, _ in pic.groups for layer in layers), key=len)
    assert paint._POLYGONS.fullmatch(d) and paint._prepare([d])[0] is not None
    paths = []
    for make in (paint._path, paint._tokens):
        context = cairocffi.Context(cairocffi.ImageSurface(cairocffi.FORMAT_ARGB32, 4, 4))
        make(context, d)
        paths.append(context.copy_path())
    assert len(paths[0]) == len(paths[1]) > 50 and paths[0] == paths[1]
