"""``svgfacets bench``: one tiny run through the command line, and its report's content.

The run uses :data:`TINY` (two small levels, one timing round, 120 px sweep
canvases, the gallery at a quarter of its size, a coarser seed sphere and dot
grid) in place of the command's defaults, so the whole file takes a few
seconds; the tables, their rows and the geometric claims are those of a full
run.
"""

from __future__ import annotations

import re
import sys

import pytest

from svgfacets import cli
from svgfacets.measure import bench
from svgfacets.scene import gallery_scenes

#: The seed's figures and one of each later kind (lines, a parametric surface, perspective):
#: the whole gallery would take most of the file's time (its scenes are rendered by test_gallery).
GALLERY = tuple(p.stem for p in gallery_scenes() if p.stem < "23") + ("26-hidden-line", "31-moebius",
                                                                        "50-tori-chain-perspective")
TINY = bench.Config(levels=(8, 16), runs=1, size=120, shrink=0.25, fine=4, big_tori=False,
                    seed_steps=40, dot_step=0.03, tolerances=(2.0, 0.5), gallery=GALLERY)

TITLES = ("1a. Sphere figure", "1b. Torus", "2. Gallery scenes", "3. The seed's dot-grid shadow",
          "4. Painter against exact order", "5. Coordinate precision", "6. Tolerance mode")

DASH = bench.DASH


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """``svgfacets bench -o DIR --levels 16 8 --runs 1`` with the tiny base configuration:
    (exit status, DIR, stderr lines)."""
    folder = tmp_path_factory.mktemp("bench") / "out"
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(bench, "BASE", TINY)
        lines = []
        patch.setattr(bench, "stderr_progress", lines.append)
        status = cli.main(["bench", "-o", str(folder), "--levels", "16", "8", "--runs", "1"])
    return status, folder, lines


@pytest.fixture(scope="module")
def report(tiny_run) -> str:
    return (tiny_run[1] / bench.MARKDOWN).read_text()


def sections(markdown: str) -> dict[str, str]:
    """``## title`` -> its body."""
    parts = re.split(r"^## (.+)$", markdown, flags=re.M)
    return {parts[i].strip(): parts[i + 1] for i in range(1, len(parts), 2)}


def section(markdown: str, prefix: str) -> str:
    found = [body for title, body in sections(markdown).items() if title.startswith(prefix)]
    assert len(found) == 1, f"no single section {prefix!r}"
    return found[0]


def rows(body: str) -> list[dict[str, str]]:
    """The first Markdown table of ``body`` as dicts keyed by header."""
    lines = [line for line in body.splitlines() if line.startswith("|")]
    headers = [c.strip() for c in lines[0].strip("|").split("|")]
    assert set(lines[1].replace("|", "").replace(":", "")) <= {"-"}
    return [dict(zip(headers, (c.strip() for c in line.strip("|").split("|")), strict=True)) for line in lines[2:]]


def number(cell: str) -> float | None:
    """A table cell as a number: '1,234', '0.52', 'inf'; None for the dash."""
    if cell == DASH:
        return None
    return float(cell.replace(",", ""))


def test_the_run_writes_the_report_and_says_what_it_does(tiny_run):
    status, folder, lines = tiny_run
    assert status == 0
    assert (folder / bench.MARKDOWN).stat().st_size > 1000
    assert not list(folder.glob(".*.part"))                    # the atomic writer left nothing behind
    # One progress line per table, in order, plus one per measured row.
    announced = [line for line in lines if re.match(r"\[\d/7\] ", line)]
    assert len(announced) == len(TITLES)
    assert all(line.split("] ", 1)[1].startswith(title) for line, title in zip(announced, TITLES))
    assert len(lines) > 40


def test_the_plot_is_a_png_when_matplotlib_imports(tiny_run):
    pytest.importorskip("matplotlib")
    data = (tiny_run[1] / bench.PLOT).read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000


def test_every_table_is_there_and_every_number_parses(report):
    assert report.startswith("# Speed against error")
    assert "Python " in report and "numpy " in report              # the machine line
    for title in TITLES:
        table = rows(section(report, title))
        assert table, title
        for row in table:
            for header, cell in row.items():
                if header in ("steps", "scene", "shapes", "canvas", "order", "against", "shadow",
                              "elements", "grid", "precision", "shape", "counts chosen", "within tolerance"):
                    continue
                number(cell)                                      # raises on anything else


def test_the_gallery_table_has_every_scene_and_errors_where_a_reference_exists(report):
    table = {row["scene"].split(" ")[0]: row for row in rows(section(report, "2. Gallery scenes"))}
    assert sorted(table) == sorted(GALLERY) and len(GALLERY) == 25
    # A full run measures every gallery scene.
    assert [p.stem for p in bench.gallery_paths(bench.BASE)] == [p.stem for p in gallery_scenes()]
    for name, row in table.items():
        assert number(row["median ms"]) > 0 and number(row["bytes"]) > 500
        assert number(row["facets in"]) > 0 and number(row["polygons drawn"]) > 0
        assert 0 <= number(row["hidden"]) < number(row["facets in"])
    # the ground hides the sunk sphere's buried half: left out of the file
    assert number(table["17-sunk-sphere"]["hidden"]) > 0
    # Spheres, tori, surfaces: measured; boxes, meshes, pyramids, lampshades, wireframes: a dash.
    for name in ("02-sphere-shaded", "03-seed-figure", "05-torus-shaded", "06-ripple-surface", "07-drop"):
        assert number(table[name]["silhouette px (sym. diff.)"]) is not None, name
        assert 0 <= number(table[name]["shading mean"]) < 10, name
    for name in ("01-sphere-wireframe", "08-pyramids-level-1", "12-lampshade", "15-woven-bars", "16-crossing-quads"):
        assert number(table[name]["silhouette px (sym. diff.)"]) is None, name
    assert table["07-drop"]["scene"].endswith("(frame 1)")
    assert 0.9 < number(table["03-seed-figure"]["shadow IoU"]) <= 1
    assert number(table["02-sphere-shaded"]["shadow IoU"]) is None        # no ground


@pytest.mark.parametrize("title", ["1a. Sphere figure", "1b. Torus"])
def test_the_error_falls_as_the_tessellation_rises(report, title):
    coarse, fine = rows(section(report, title))
    assert coarse["steps"].startswith("8 x") and fine["steps"].startswith("16 x")
    assert number(fine["facets in"]) > 2 * number(coarse["facets in"])
    assert number(fine["bytes"]) > number(coarse["bytes"])
    assert number(fine["silhouette px (sym. diff.)"]) < number(coarse["silhouette px (sym. diff.)"])
    assert number(fine["Hausdorff px (at 4x)"]) < number(coarse["Hausdorff px (at 4x)"])
    assert number(fine["shading mean"]) < number(coarse["shading mean"])


def test_painter_is_wrong_where_the_exact_order_is_not(report):
    table = rows(section(report, "4. Painter against exact order"))
    wrong = {(row["scene"], row["order"]): number(row["wrong pixels"]) for row in table}
    for scene in ("15-woven-bars", "16-crossing-quads", "17-sunk-sphere", "19-long-and-small"):
        assert wrong[scene, "painter"] > 0, scene
        assert wrong[scene, "exact"] == 0, scene
    assert all(value == 0 for (_, order), value in wrong.items() if order == "exact")


def test_the_polygon_shadow_beats_the_dot_grid(report):
    dots, polygon = rows(section(report, "3. The seed's dot-grid shadow"))
    assert dots["shadow"].startswith("dot grid") and polygon["shadow"].startswith("polygon")
    assert number(polygon["IoU"]) > number(dots["IoU"])
    assert number(polygon["shadow bytes"]) < number(dots["shadow bytes"]) / 10


def test_precision_buys_bytes(report):
    table = rows(section(report, "5. Coordinate precision"))
    sizes = [number(row["bytes"]) for row in table]
    assert [row["precision"] for row in table] == ["0", "1", "2", "3"]
    assert sizes == sorted(sizes) and sizes[0] < sizes[-1]


def test_without_matplotlib_the_report_is_written_and_the_plot_skipped(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    assert bench.plot([], [], 8, 400) is None
    # The command's handling, on a canned report (the measuring is tested above).
    monkeypatch.setattr(bench, "run", lambda cfg: bench.Report("# Speed against error\n", None, 1.0))
    assert cli.main(["bench", "-o", str(tmp_path), "--quick"]) == 0
    assert (tmp_path / bench.MARKDOWN).read_text() == "# Speed against error\n"
    assert not (tmp_path / bench.PLOT).exists()
    err = capsys.readouterr().err
    assert [line for line in err.splitlines() if "plot skipped" in line] == [
        "svgfacets bench: matplotlib is not installed: plot skipped (pip install '.[bench]')"]


@pytest.mark.parametrize("args, message", [
    (["--levels", "2"], "--levels: must be whole numbers from 4 to 1024, got 2"),
    (["--levels", "8", "x"], "--levels: must be whole numbers from 4 to 1024, got 'x'"),
    (["--levels", "4096"], "--levels: must be whole numbers from 4 to 1024, got 4096"),
    (["--runs", "0"], "--runs: must be a whole number from 1 to 101, got 0"),
    (["--runs", "1.5"], "--runs: must be a whole number from 1 to 101, got '1.5'"),
])
def test_bad_arguments_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, args, message):
    folder = tmp_path / "out"
    assert cli.main(["bench", "-o", str(folder), *args]) == 2
    assert capsys.readouterr().err == f"svgfacets: error: {message}\n"
    assert not folder.exists() and list(tmp_path.iterdir()) == []


def test_an_output_that_is_a_file_is_refused_and_kept(tmp_path, capsys):
    target = tmp_path / "taken"
    target.write_bytes(b"keep me")
    assert cli.main(["bench", "-o", str(target), "--quick"]) == 2
    assert capsys.readouterr().err == f"svgfacets: error: {target}: exists and is not a directory\n"
    assert target.read_bytes() == b"keep me"


def test_quick_and_levels_make_the_configuration():
    assert bench.config(quick=True).levels == bench.QUICK_LEVELS
    assert bench.config(quick=True).runs == 3 and not bench.config(quick=True).big_tori
    assert bench.config().levels[-1] == 512 and bench.config().runs == 5
    assert bench.config(levels=["64", "8", "8"], runs="2").levels == (8, 64)


def test_the_tolerance_mode_meets_its_tolerance_and_pays_for_a_tighter_one(report):
    table = rows(section(report, "6. Tolerance mode"))
    assert [row["shape"] for row in table] == ["sphere figure"] * 2 + ["torus"] * 2
    for row in table:
        assert row["within tolerance"] == "yes", row
        assert number(row["Hausdorff px (at 4x)"]) <= number(row["tolerance px"]) + 0.25
    for loose, tight in (table[:2], table[2:]):
        assert number(tight["polygons drawn"]) > number(loose["polygons drawn"])
        assert number(tight["bytes"]) > number(loose["bytes"])
