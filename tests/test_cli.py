"""The ``svgfacets`` command line: outputs, options and one-line errors.

Successful renders and the process-level checks (exit status, ``--version``,
``--help``) run ``python -m svgfacets`` in a subprocess, so they do not depend
on the console script being on PATH. The matrix of bad scene files calls
``svgfacets.cli.main`` in-process (capturing stderr with capsys), which keeps
the file fast; one subprocess case checks that the same holds for a real
process.
"""

from __future__ import annotations

import re
import struct
import subprocess
import sys
import time
import tracemalloc
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import svgfacets
from svgfacets import cli

REPO = Path(__file__).resolve().parents[1]
SVG_NS = "{http://www.w3.org/2000/svg}"

#: A small scene: renders in a few milliseconds.
SMALL = """\
[canvas]
width = 120
height = 120

[[shape]]
kind = "sphere"
meridians = 12
parallels = 6
"""

SENTINEL = b"sentinel: an earlier render that must survive a failed one\n"


def run(*args, timeout=60):
    """``python -m svgfacets ARGS`` from the repository root."""
    return subprocess.run([sys.executable, "-m", "svgfacets", *map(str, args)],
                          cwd=REPO, capture_output=True, timeout=timeout)


@pytest.fixture
def small(tmp_path) -> Path:
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    return path


def svg_root(data: bytes) -> ET.Element:
    root = ET.fromstring(data)
    assert root.tag == f"{SVG_NS}svg"
    return root


def png_size(data: bytes) -> tuple[int, int]:
    """Width and height from the IHDR chunk (which must come first)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


# --------------------------------------------------------------------------
# Successful renders

def test_render_default_scene_to_svg_file(tmp_path):
    out = tmp_path / "seed.svg"
    result = run("render", "-o", out)
    assert result.returncode == 0, result.stderr
    assert result.stdout == b""
    assert result.stderr == b""
    data = out.read_bytes()
    assert data.startswith(b'<?xml version="1.0" encoding="utf-8"?>')
    root = svg_root(data)
    assert root.get("width") == "800"
    assert root.get("height") == "800"
    # precision 1: a viewBox of 10 units per px
    assert [float(v) for v in re.split(r"[ ,]+", root.get("viewBox"))] == [0, 0, 8000, 8000]
    assert root.find(f"{SVG_NS}title").text == "svgfacets: the seed's sphere, ground and cast shadow"
    # the seed's figure: 150 x 150 sphere, half of its facets culled, ground and shadow
    desc = root.find(f"{SVG_NS}desc").text
    assert desc.startswith("22800 facets")
    assert "11400 culled" in desc
    assert [c for c in root.iterfind(f"{SVG_NS}defs/{SVG_NS}clipPath") if re.fullmatch(r"sf[0-9a-f]{8}-ground", c.get("id"))]
    assert len(root.findall(f".//{SVG_NS}path")) > 100
    assert [p.name for p in tmp_path.iterdir()] == ["seed.svg"]   # no temporary left behind


def test_render_png_and_scale_doubles_pixel_size(tmp_path, small, capsys):
    one, two = tmp_path / "one.png", tmp_path / "two.png"
    assert cli.main(["render", str(small), "-o", str(one)]) == 0
    assert cli.main(["render", str(small), "-o", str(two), "--scale", "2"]) == 0
    assert capsys.readouterr().err == ""
    assert png_size(one.read_bytes()) == (120, 120)
    assert png_size(two.read_bytes()) == (240, 240)


def test_render_pdf(tmp_path, small, capsys):
    out = tmp_path / "small.pdf"
    assert cli.main(["render", str(small), "-o", str(out)]) == 0
    assert capsys.readouterr().err == ""
    data = out.read_bytes()
    assert data.startswith(b"%PDF-")
    assert b"%%EOF" in data[-64:]


def test_uppercase_extension_is_accepted(tmp_path, small):
    out = tmp_path / "small.SVG"
    assert cli.main(["render", str(small), "-o", str(out)]) == 0
    svg_root(out.read_bytes())


def test_render_without_output_writes_svg_to_stdout(tmp_path, small):
    # a real process, so that stdout really is the process's stdout; with -v
    # the stats line goes to stderr and stdout stays pure SVG
    result = run("render", small, "-v")
    assert result.returncode == 0, result.stderr
    root = svg_root(result.stdout)
    assert root.get("width") == "120" and root.get("height") == "120"
    err = result.stderr.decode().splitlines()
    assert len(err) == 1 and err[0].startswith("svgfacets: 96 facets")
    assert list(tmp_path.iterdir()) == [small]     # nothing written next to the scene


def test_stdout_matches_file_output(tmp_path, small, capsys):
    out = tmp_path / "small.svg"
    assert cli.main(["render", str(small), "-o", str(out)]) == 0
    assert capsys.readouterr().out == ""
    assert cli.main(["render", str(small), "-o", "-"]) == 0
    assert capsys.readouterr().out.encode("utf-8") == out.read_bytes()


def test_version():
    result = run("--version")
    assert result.returncode == 0
    assert result.stdout.decode().strip() == f"svgfacets {svgfacets.__version__}"
    assert re.fullmatch(r"\d+\.\d+\.\d+\S*", svgfacets.__version__)


def test_help_exits_zero():
    result = run("--help")
    assert result.returncode == 0
    text = result.stdout.decode()
    assert text.startswith("usage: svgfacets")
    assert "render" in text and "gallery" in text


@pytest.mark.parametrize("command, options", [
    ("render", ["--output", "--scale", "--verbose", "--debug", "--workers", "--format"]),
    ("gallery", ["--output", "--debug", "NAME"]),
    ("schema", ["--output", "--debug"]),
])
def test_subcommand_help_exits_zero(capsys, command, options):
    with pytest.raises(SystemExit) as info:
        cli.main([command, "--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    assert text.startswith(f"usage: svgfacets {command}")
    for option in options:
        assert option in text


def test_no_command_prints_help_and_fails(capsys):
    assert cli.main([]) == 2
    assert "usage: svgfacets" in capsys.readouterr().out


def test_verbose_prints_one_stats_line(tmp_path, small, capsys):
    out = tmp_path / "small.svg"
    assert cli.main(["render", str(small), "-o", str(out), "-v"]) == 0
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1
    match = re.fullmatch(
        r"svgfacets: (\d+) facets, (\d+) zero-area dropped, (\d+) culled, (\d+) hidden, (\d+) drawn in "
        r"(\d+) paths; order: (.+); ([\d,]+) bytes of SVG; \d+\.\d{3} s", lines[0])
    assert match, lines[0]
    facets, dropped, culled, hidden, drawn, paths = map(int, match.groups()[:6])
    assert facets == 12 * (6 + 2)                   # quads plus two polar fans
    assert dropped + culled + hidden + drawn == facets and hidden == 0     # one convex shape hides nothing
    assert 0 < drawn < facets and paths > 0
    assert match.group(7) == "cull (one closed convex shape)"
    assert int(match.group(8).replace(",", "")) == len(out.read_bytes())


# --------------------------------------------------------------------------
# Bad scene files: exit 2, one line naming the file and the key, no output

BAD_SCENES = {
    "malformed-toml": ("[camera\nalpha = 30\n", ["toml", "malformed TOML", "line 1"]),
    "unknown-table": ("[lights]\nambient = 30\n", ["lights", "unknown key", "did you mean 'light'"]),
    "unknown-camera-key": ("[camera]\nalpah = 30\n", ["camera.alpah", "did you mean 'alpha'"]),
    "unknown-shape-key": ("[[shape]]\nkind = 'sphere'\nradios = 1\n",
                          ["shape[0].radios", "did you mean 'radius'"]),
    "unknown-kind": ("[[shape]]\nkind = 'cube'\n", ["shape[0].kind", "'cube'", "'sphere'", "'torus'"]),
    "missing-kind": ("[[shape]]\nradius = 1\n", ["shape[0].kind", "missing"]),
    "string-radius": ("[[shape]]\nkind = 'sphere'\nradius = 'big'\n",
                      ["shape[0].radius", "must be a number", "'big'"]),
    "center-two-items": ("[[shape]]\nkind = 'sphere'\ncenter = [1, 2]\n",
                         ["shape[0].center", "3 numbers", "2 items"]),
    "negative-radius": ("[[shape]]\nkind = 'sphere'\nradius = -1\n", ["shape[0].radius", "> 0", "-1"]),
    "zero-meridians": ("[[shape]]\nkind = 'sphere'\nmeridians = 0\n", ["shape[0].meridians", ">= 3"]),
    "nan-radius": ("[[shape]]\nkind = 'sphere'\nradius = nan\n", ["shape[0].radius", "finite", "nan"]),
    "inf-zoom": ("[camera]\nzoom = inf\n", ["camera.zoom", "finite", "inf"]),
    "minus-inf-ambient": ("[light]\nambient = -inf\n", ["light.ambient", "finite", "-inf"]),
    "nan-in-vector": ("[[shape]]\nkind = 'torus'\ncenter = [0, nan, 0]\n", ["shape[0].center[1]", "finite"]),
    "zero-light-direction": ("[light]\ndirection = [0, 0, 0]\n", ["light.direction", "non-zero"]),
    "not-a-colour": ("[ground]\ncolor = 'grass'\n", ["ground.color", "colour", "'grass'"]),
    "bad-background": ("[canvas]\nbackground = '#12345'\n", ["canvas.background", "'#12345'"]),
    "bad-ramp-stop": ("[[shape]]\nkind = 'sphere'\nramp = ['#000', 'nocolour']\n",
                      ["shape[0].ramp[1]", "'nocolour'"]),
    "second-shape": ("[[shape]]\nkind = 'sphere'\n\n[[shape]]\nkind = 'torus'\nminor_radius = 0\n",
                     ["shape[1].minor_radius", "> 0"]),
    "sphere-budget": ("[[shape]]\nkind = 'sphere'\nmeridians = 10000000\nparallels = 10000000\n",
                      ["shape[0].meridians", "facet budget", "SVGFACETS_MAX_FACETS"]),
    "torus-budget": ("[[shape]]\nkind = 'torus'\nsteps = [10000000, 10000000]\n",
                     ["shape[0].steps", "facet budget"]),
}


def bad_render(tmp_path, capsys, argv):
    """Run ``main(argv)`` expecting failure; return the single stderr line."""
    status = cli.main(argv)
    captured = capsys.readouterr()
    assert status == 2
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert captured.err.endswith("\n")
    assert "Traceback" not in captured.err
    assert lines[0].startswith("svgfacets: error: ")
    return lines[0]


@pytest.mark.parametrize("name", list(BAD_SCENES))
def test_bad_scene_file(tmp_path, capsys, name):
    text, expected = BAD_SCENES[name]
    scene = tmp_path / f"{name}.toml"
    scene.write_text(text)
    out = tmp_path / "out.svg"

    # no output file is created ...
    line = bad_render(tmp_path, capsys, ["render", str(scene), "-o", str(out)])
    assert f"{scene}: " in line
    for piece in expected:
        assert piece in line
    assert not out.exists()

    # ... and an existing one is left byte-identical
    out.write_bytes(SENTINEL)
    assert bad_render(tmp_path, capsys, ["render", str(scene), "-o", str(out)]) == line
    assert out.read_bytes() == SENTINEL
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([scene.name, "out.svg"])


@pytest.mark.parametrize("suffix", [".svg", ".png", ".pdf"])
def test_bad_scene_keeps_existing_output_of_every_format(tmp_path, capsys, suffix):
    scene = tmp_path / "bad.toml"
    scene.write_text("[[shape]]\nkind = 'sphere'\nradius = -1\n")
    out = tmp_path / f"out{suffix}"
    out.write_bytes(SENTINEL)
    line = bad_render(tmp_path, capsys, ["render", str(scene), "-o", str(out), "--scale", "2"])
    assert f"{scene}: shape[0].radius:" in line
    assert out.read_bytes() == SENTINEL


def test_bad_scene_in_a_real_process(tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text("[[shape]]\nkind = 'sphere'\nradius = 'big'\n")
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)
    result = run("render", scene, "-o", out)
    assert result.returncode == 2
    assert result.stdout == b""
    lines = result.stderr.decode().splitlines()
    assert lines == [f"svgfacets: error: {scene}: shape[0].radius: must be a number, got 'big'"]
    assert out.read_bytes() == SENTINEL


def test_facet_budget_fails_fast_before_allocating(tmp_path, capsys):
    scene = tmp_path / "huge.toml"
    scene.write_text("[[shape]]\nkind = 'sphere'\nmeridians = 10000000\nparallels = 10000000\n")
    out = tmp_path / "huge.svg"
    tracemalloc.start()
    started = time.process_time()
    try:
        status = cli.main(["render", str(scene), "-o", str(out)])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    elapsed = time.process_time() - started
    assert status == 2
    assert "shape[0].meridians" in capsys.readouterr().err
    assert elapsed < 2.0
    assert peak < 20_000_000        # bytes: nothing near 10**14 facets was allocated
    assert not out.exists()


def test_debug_shows_traceback(tmp_path, capsys):
    scene = tmp_path / "bad.toml"
    scene.write_text("[camera]\nalpah = 30\n")
    status = cli.main(["render", str(scene), "-o", str(tmp_path / "out.svg"), "--debug"])
    err = capsys.readouterr().err
    assert status == 2
    assert "Traceback (most recent call last)" in err
    assert "SceneError" in err
    assert err.splitlines()[-1] == (f"svgfacets: error: {scene}: camera.alpah: unknown key; "
                                    "did you mean 'alpha'? (valid: alpha, azimuth, distance, origin, "
                                    "projection, target, zoom)")


def test_missing_scene_file(tmp_path, capsys):
    scene = tmp_path / "nowhere.toml"
    out = tmp_path / "out.svg"
    line = bad_render(tmp_path, capsys, ["render", str(scene), "-o", str(out)])
    assert line == f"svgfacets: error: {scene}: file: does not exist"
    assert not out.exists()
    out.write_bytes(SENTINEL)
    bad_render(tmp_path, capsys, ["render", str(scene), "-o", str(out)])
    assert out.read_bytes() == SENTINEL


def test_scene_path_is_a_directory(tmp_path, capsys):
    line = bad_render(tmp_path, capsys, ["render", str(tmp_path), "-o", str(tmp_path / "out.svg")])
    assert f"{tmp_path}: file: cannot be read" in line
    assert not (tmp_path / "out.svg").exists()


@pytest.mark.parametrize("suffix", [".jpg", ".svgz", ""])
def test_unknown_output_extension(tmp_path, small, capsys, suffix):
    out = tmp_path / f"out{suffix}"
    line = bad_render(tmp_path, capsys, ["render", str(small), "-o", str(out)])
    assert f"{out}: unknown output extension" in line
    assert (repr(suffix) if suffix else "(none)") in line
    assert not out.exists()
    out.write_bytes(SENTINEL)
    bad_render(tmp_path, capsys, ["render", str(small), "-o", str(out)])
    assert out.read_bytes() == SENTINEL


def test_output_in_missing_directory(tmp_path, small, capsys):
    out = tmp_path / "missing" / "out.svg"
    line = bad_render(tmp_path, capsys, ["render", str(small), "-o", str(out)])
    assert f"{out}: directory" in line and "does not exist" in line
    assert not out.parent.exists()


def test_output_checked_before_scene_is_read(tmp_path, capsys):
    # a bad output path is reported even though the scene file is missing too
    line = bad_render(tmp_path, capsys, ["render", str(tmp_path / "nowhere.toml"),
                                         "-o", str(tmp_path / "out.jpg")])
    assert "unknown output extension" in line


@pytest.mark.parametrize("scale", ["0", "-1", "nan"])
def test_bad_scale(tmp_path, small, capsys, scale):
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)
    line = bad_render(tmp_path, capsys, ["render", str(small), "-o", str(out), "--scale", scale])
    assert "--scale" in line
    assert out.read_bytes() == SENTINEL


# --------------------------------------------------------------------------
# Regressions: bugs found while writing these tests, now fixed

def test_infinite_scale_is_refused(tmp_path, small, capsys):
    out = tmp_path / "out.png"
    out.write_bytes(SENTINEL)
    line = bad_render(tmp_path, capsys, ["render", str(small), "-o", str(out), "--scale", "inf"])
    assert "--scale" in line
    assert out.read_bytes() == SENTINEL


def test_ramp_of_wrong_type(tmp_path, capsys):
    scene = tmp_path / "ramp.toml"
    scene.write_text("[[shape]]\nkind = 'sphere'\nramp = 5\n")
    out = tmp_path / "out.svg"
    out.write_bytes(SENTINEL)
    line = bad_render(tmp_path, capsys, ["render", str(scene), "-o", str(out)])
    assert f"{scene}: shape[0].ramp:" in line
    assert out.read_bytes() == SENTINEL


def test_output_path_is_a_directory(tmp_path, small, capsys):
    out = tmp_path / "out.svg"
    out.mkdir()
    line = bad_render(tmp_path, capsys, ["render", str(small), "-o", str(out)])
    assert str(out) in line
    assert out.is_dir() and list(out.iterdir()) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.svg", "small.toml"]


def test_gallery_refuses_an_unknown_figure_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "gallery"
    assert cli.main(["gallery", "-o", str(out), "03-seed-figure", "99-nothing"]) == 2
    error = capsys.readouterr().err.strip()
    assert "99-nothing" in error and "03-seed-figure" in error and len(error.splitlines()) == 1
    assert not out.exists()


def test_gallery_renders_svg_and_png(tmp_path, capsys):
    """Two figures, a still and the animation (every figure's SVG is checked
    against its scene by tests/test_gallery.py)."""
    out = tmp_path / "gallery"
    assert cli.main(["gallery", "-o", str(out), "03-seed-figure", "07-drop.toml"]) == 0
    svgs = sorted(out.glob("*.svg"))
    assert [p.stem for p in svgs] == ["03-seed-figure", "07-drop"]
    for path in svgs:
        svg_root(path.read_bytes())
        png_size(path.with_suffix(".png").read_bytes())
