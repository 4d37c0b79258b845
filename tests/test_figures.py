"""Figures in notebooks and in matplotlib's place: ``svgfacets.figure``.

The notebook hooks are checked through IPython's own display formatter
where IPython is installed, ``savefig`` against what matplotlib documents
(format from the extension or the argument, file objects, ``dpi``), and
pytest-mpl's real ``@pytest.mark.mpl_image_compare`` is run on a figure in
an inner pytest session (pytester): baseline generated, the same figure
passing, a different figure failing with the RMS that our metric gives.
Pictures are compared by their pixels, never by PNG bytes.
"""

from __future__ import annotations

import io
import re

import numpy as np
import pytest

import svgfacets
from svgfacets import figures
from svgfacets.measure import metrics
from svgfacets.writer import OutputError

pytest_plugins = ["pytester"]

SIZE = 72


def small_scene(ramp="red", size=SIZE):
    return svgfacets.Scene([svgfacets.sphere(meridians=16, parallels=8, ramp=ramp)], ground=svgfacets.Ground(),
                           canvas=svgfacets.Canvas(width=size, height=size))


@pytest.fixture(scope="module")
def scene():
    return small_scene()


@pytest.fixture(scope="module")
def svg_text(scene):
    return svgfacets.render(scene)


@pytest.fixture(scope="module")
def pixels(svg_text):
    return svgfacets.rasterize(svg_text)


def same_pixels(png: bytes, expected: np.ndarray) -> bool:
    image = metrics.decode_png(png)
    return image.shape == expected.shape and metrics.compare(expected, image).differing_pixels == 0


# --------------------------------------------------------------------------
# Notebook hooks

def test_scene_shows_itself_as_svg_and_png(scene, svg_text, pixels):
    assert scene._repr_svg_() == svg_text
    assert same_pixels(scene._repr_png_(), pixels)
    bundle = scene._repr_mimebundle_()
    assert set(bundle) == {"image/svg+xml", "image/png"}
    assert bundle["image/svg+xml"] == svg_text and same_pixels(bundle["image/png"], pixels)


def test_mimebundle_honours_include_and_exclude(scene, monkeypatch):
    calls = []
    real = figures.paint.encode                   # a scene's PNG is painted from its picture
    monkeypatch.setattr(figures.paint, "encode", lambda *args: calls.append(args[1]) or real(*args))
    assert set(scene._repr_mimebundle_(exclude={"image/png"})) == {"image/svg+xml"}
    assert set(scene._repr_mimebundle_(include={"image/svg+xml", "text/html"})) == {"image/svg+xml"}
    assert calls == [], "the PNG is rasterised only when it is asked for"
    assert set(scene._repr_mimebundle_(include={"image/png"})) == {"image/png"} and calls == [".png"]
    assert scene._repr_mimebundle_(include={"image/png"}, exclude={"image/png"}) == {}


def test_ipython_displays_both_formats(scene, svg_text, pixels):
    formatters = pytest.importorskip("IPython.core.formatters")
    data, _ = formatters.DisplayFormatter().format(scene)
    assert {"text/plain", "image/svg+xml", "image/png"} <= set(data)
    assert data["image/svg+xml"] == svg_text and same_pixels(data["image/png"], pixels)
    data, _ = formatters.DisplayFormatter().format(svgfacets.figure(scene), exclude={"image/svg+xml"})
    assert "image/svg+xml" not in data and same_pixels(data["image/png"], pixels)


def test_a_sharper_png_is_shown_at_the_figures_size(scene):
    png, metadata = svgfacets.figure(scene, dpi=192)._repr_png_()
    assert metadata == {"width": SIZE, "height": SIZE}
    assert metrics.decode_png(png).shape == (2 * SIZE, 2 * SIZE, 4)
    data, meta = svgfacets.figure(scene, dpi=192)._repr_mimebundle_()
    assert meta == {"image/png": {"width": SIZE, "height": SIZE}} and set(data) == {"image/svg+xml", "image/png"}


def test_a_figure_of_svg_text_renders_nothing(svg_text, monkeypatch):
    monkeypatch.setattr(figures, "picture", lambda scene: pytest.fail("rendered"))
    fig = svgfacets.figure(svg_text)
    assert fig.svg == svg_text and fig.size == (SIZE, SIZE) and fig.scene is None
    assert svgfacets.figure(svg_text.encode()).svg == svg_text
    for bad in (42, "not svg", None):
        with pytest.raises(TypeError, match="expected a Scene or SVG text"):
            svgfacets.figure(bad)


def test_a_scene_is_rendered_once(scene, monkeypatch):
    calls = []
    real = figures.picture
    monkeypatch.setattr(figures, "picture", lambda s: calls.append(s) or real(s))
    fig = svgfacets.figure(scene)
    fig._repr_mimebundle_()
    fig.savefig(io.BytesIO(), format="pdf")
    assert len(calls) == 1


# --------------------------------------------------------------------------
# savefig, as matplotlib's

def test_savefig_takes_the_format_from_the_extension(scene, svg_text, pixels, tmp_path):
    fig = svgfacets.figure(scene)
    for name in ("f.svg", "f.PNG", "f.pdf"):
        fig.savefig(tmp_path / name, bbox_inches="tight", pad_inches=0.1, metadata={"Software": None})
    assert (tmp_path / "f.svg").read_text() == svg_text
    assert same_pixels((tmp_path / "f.PNG").read_bytes(), pixels)
    assert (tmp_path / "f.pdf").read_bytes().startswith(b"%PDF-")
    fig.savefig(str(tmp_path / "g.dat"), format="svg")          # the name verbatim, as matplotlib
    assert (tmp_path / "g.dat").read_text() == svg_text
    fig.savefig(tmp_path / "h")                                 # no extension, no format: PNG, .png added
    assert same_pixels((tmp_path / "h.png").read_bytes(), pixels) and not (tmp_path / "h").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.PNG", "f.pdf", "f.svg", "g.dat", "h.png"]


def test_savefig_to_file_objects(scene, svg_text, pixels):
    fig = svgfacets.figure(scene)
    binary = io.BytesIO()
    fig.savefig(binary)                                         # PNG, matplotlib's default
    assert same_pixels(binary.getvalue(), pixels)
    text = io.StringIO()
    fig.savefig(text, format="svg")
    assert text.getvalue() == svg_text
    binary = io.BytesIO()
    fig.savefig(binary, format="svg")
    assert binary.getvalue() == svg_text.encode()
    with pytest.raises(ValueError, match="png needs a binary file object"):
        fig.savefig(io.StringIO(), format="png")


def test_savefig_dpi_scales_the_png_only(scene, svg_text):
    fig = svgfacets.figure(scene)
    stream = io.BytesIO()
    fig.savefig(stream, dpi=48)
    assert metrics.decode_png(stream.getvalue()).shape == (SIZE // 2, SIZE // 2, 4)
    stream = io.StringIO()
    fig.savefig(stream, format="svg", dpi=300)
    assert stream.getvalue() == svg_text


@pytest.mark.parametrize("call, error, message", [
    (dict(fname="f.jpg"), ValueError, "format 'jpg' is not supported (supported formats: png, pdf, svg)"),
    (dict(fname="f.svg", format="eps"), ValueError, "format 'eps' is not supported"),
    (dict(fname="f.svg", dpi=0), ValueError, "dpi: must be a number > 0"),
    (dict(fname="f.svg", dpi="high"), ValueError, "dpi: must be a number > 0"),
    (dict(fname="f.svg", transparent=True), ValueError, "transparent=True is not supported"),
    (dict(fname="f.svg", colour="red"), TypeError, "unexpected keyword 'colour' (accepted: transparent, dpi"),
    (dict(fname="nowhere/f.svg"), OutputError, "directory"),
    (dict(fname=".", format="svg"), OutputError, "is a directory"),
    (dict(fname=3.5), TypeError, "fname must be a path or a file object"),
])
def test_savefig_refuses_bad_arguments_and_writes_nothing(scene, tmp_path, monkeypatch, call, error, message):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(error) as info:
        svgfacets.figure(scene).savefig(**call)
    assert message in str(info.value) and "\n" not in str(info.value)
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------
# pytest-mpl's marker, unchanged

INNER_MPL = """
import pathlib

import pytest

import svgfacets

RAMP = (pathlib.Path(__file__).parent / "ramp.txt").read_text().strip()


@pytest.mark.mpl_image_compare(tolerance=2)
def test_sphere():
    scene = svgfacets.Scene([svgfacets.sphere(meridians=16, parallels=8, ramp=RAMP)], ground=svgfacets.Ground(),
                            canvas=svgfacets.Canvas(width=72, height=72))
    return svgfacets.figure(scene)
"""


def test_pytest_mpl_compares_svgfacets_figures(pytester, pixels):
    pytest.importorskip("pytest_mpl")
    # Imported out here, matplotlib stays imported across the inner sessions
    # (pytester drops the modules an inner session imports).
    pytest.importorskip("matplotlib.pyplot")
    pytest.importorskip("matplotlib.testing.compare")
    pytester.makepyfile(test_mpl=INNER_MPL)
    ramp = pytester.path / "ramp.txt"
    ramp.write_text("red")
    generated = pytester.runpytest("--mpl", "--mpl-generate-path=baseline",
                                   "--mpl-generate-hash-library=hashes.json")
    generated.assert_outcomes(skipped=1)
    baseline = pytester.path / "baseline" / "test_sphere.png"
    assert same_pixels(baseline.read_bytes(), pixels)           # the scene of the `pixels` fixture
    assert (pytester.path / "hashes.json").exists()

    pytester.runpytest("--mpl", "--mpl-baseline-path=baseline").assert_outcomes(passed=1)
    pytester.runpytest("--mpl", "--mpl-hash-library=hashes.json").assert_outcomes(passed=1)

    ramp.write_text("blue")
    failed = pytester.runpytest("--mpl", "--mpl-baseline-path=baseline", "--mpl-results-path=results")
    failed.assert_outcomes(failed=1)
    found = re.search(r"RMS Value: ([0-9.]+)", failed.stdout.str())
    assert found, failed.stdout.str()
    result = next((pytester.path / "results").rglob("result.png"))
    ours = metrics.compare(metrics.read_png(baseline), metrics.read_png(result)).rms
    assert ours > 2 and float(found.group(1)) == pytest.approx(ours, abs=1e-3)
    pytester.runpytest("--mpl", "--mpl-hash-library=hashes.json").assert_outcomes(failed=1)
