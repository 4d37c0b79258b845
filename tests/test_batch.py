"""``svgfacets render a.toml b.toml ... -o DIR/``: many scenes in parallel.

The parallel runs are real processes (``python -m svgfacets``), whose stderr
is a pipe (a log) or a pseudo-terminal; every batch output is compared
byte for byte with the same scene rendered alone by ``-o file.svg``.
"""

from __future__ import annotations

import io
import os
import pty
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from svgfacets import batch, cli
from helpers import TORUS_THROUGH_SPHERE_TOML

REPO = Path(__file__).resolve().parents[1]
GALLERY = REPO / "gallery"

SMALL = """\
[canvas]
width = 120
height = 120

[[shape]]
kind = "{kind}"
ramp = "{ramp}"
"""

#: A torus through a sphere, coarse, with a pair budget it exceeds: the
#: exact order falls back to the painter's with a warning.
OVER_BUDGET = "pair_budget = 10\n" + TORUS_THROUGH_SPHERE_TOML


def run(*args, stderr=subprocess.PIPE, timeout=120):
    return subprocess.run([sys.executable, "-m", "svgfacets", *map(str, args)], cwd=REPO,
                          stdout=subprocess.PIPE, stderr=stderr, timeout=timeout)


def alone(scene: Path, tmp_path: Path, suffix=".svg") -> bytes:
    """The bytes of ``scene`` rendered by itself with ``-o file``."""
    out = tmp_path / f"alone-{scene.stem}{suffix}"
    assert cli.main(["render", str(scene), "-o", str(out)]) == 0
    return out.read_bytes()


@pytest.fixture
def scenes(tmp_path) -> list[Path]:
    """Three small good scenes, two gallery scenes (one reads a mesh file beside it), the mesh
    file itself, one bad scene."""
    folder = tmp_path / "scenes"
    folder.mkdir()
    made = []
    for kind, ramp in (("sphere", "red"), ("torus", "gold"), ("box", "blue")):
        path = folder / f"{kind}.toml"
        path.write_text(SMALL.format(kind=kind, ramp=ramp))
        made.append(path)
    bad = folder / "bad.toml"
    bad.write_text(SMALL.format(kind="sphere", ramp="red") + "radius = -1\n")
    made.insert(1, bad)
    for name in ("16-crossing-quads", "22-mesh-lit-everywhere"):
        shutil.copy(GALLERY / f"{name}.toml", folder)
        made.append(folder / f"{name}.toml")
    shutil.copy(GALLERY / "22-torus-knot.off", folder)
    made.append(folder / "22-torus-knot.off")           # a mesh file on its default scene, as `render` takes it
    return made


def test_a_batch_writes_every_good_scene_as_alone_and_reports_the_bad_one(tmp_path, scenes, capsys):
    out = tmp_path / "out"
    result = run("render", *scenes, "-o", f"{out}/", "--workers", "2")
    assert result.returncode == 2
    assert result.stdout == b""
    err = result.stderr.decode()
    assert "\r" not in err and "Traceback" not in err
    lines = err.splitlines()
    bad = scenes[1]
    assert lines[0] == f"svgfacets: error: {bad}: shape[0].radius: must be > 0, got -1"
    assert lines[1].startswith(f"svgfacets: 6 of 7 scenes written to {out}/; 1 failed in ")
    assert lines[1].endswith(" s (2 processes)")
    assert len(lines) == 2
    good = [s for s in scenes if s != bad]
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{s.stem}.svg" for s in good)   # no .part left
    for scene in good:
        assert (out / f"{scene.stem}.svg").read_bytes() == alone(scene, tmp_path), scene.name
    capsys.readouterr()


def test_one_worker_runs_in_process_with_the_same_bytes(tmp_path, scenes, capsys):
    out = tmp_path / "out"
    good = [s for s in scenes if s.stem != "bad"][:3]
    assert cli.main(["render", *map(str, good), "-o", str(out) + "/", "--workers", "1"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("svgfacets: 3 of 3 scenes written") and "(1 process)" in err[0]
    for scene in good:
        assert (out / f"{scene.stem}.svg").read_bytes() == alone(scene, tmp_path)


def test_one_scene_into_a_folder_and_the_format_option(tmp_path, scenes, capsys):
    out = tmp_path / "new" / "deeper"              # created, parents too
    box = next(s for s in scenes if s.stem == "box")
    assert cli.main(["render", str(box), "-o", f"{out}/", "--format", "png"]) == 0
    assert capsys.readouterr().err.startswith("svgfacets: 1 of 1 scene written")
    assert [p.name for p in out.iterdir()] == ["box.png"]
    assert (out / "box.png").read_bytes() == alone(box, tmp_path, ".png")


def test_warnings_name_their_scene(tmp_path, capsys):
    scene = tmp_path / "budget.toml"
    scene.write_text(OVER_BUDGET)
    assert cli.main(["render", str(scene), "-o", f"{tmp_path}/out/"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2
    assert err[0].startswith(f"svgfacets: warning: {scene}: ") and "pair_budget" in err[0]
    assert (tmp_path / "out" / "budget.svg").read_bytes() == alone(scene, tmp_path)


def test_a_terminal_gets_a_progress_bar(tmp_path, scenes):
    good = [s for s in scenes if s.stem != "bad"][:3]
    parent, child = pty.openpty()
    try:
        result = run("render", *good, "-o", f"{tmp_path}/out/", stderr=child)
        os.close(child)
        child = None
        seen = b""
        while True:
            try:
                chunk = os.read(parent, 4096)
            except OSError:                      # EIO once the child's end is closed and drained
                break
            if not chunk:
                break
            seen += chunk
    finally:
        os.close(parent)
        if child is not None:
            os.close(child)
    assert result.returncode == 0
    text = seen.decode()
    assert "\r[" in text and "] 3/3 scenes" in text
    assert text.rstrip().splitlines()[-1].startswith("svgfacets: 3 of 3 scenes written")


def test_the_progress_bar_only_on_a_terminal():
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    assert batch.progress_bar(io.StringIO()) is None
    stream = Terminal()
    draw = batch.progress_bar(stream)
    draw(1, 4)
    draw(4, 4)
    assert stream.getvalue() == ("\r[#######.......................] 1/4 scenes"
                                 "\r[##############################] 4/4 scenes\n")


@pytest.mark.parametrize("args, piece", [
    (["{a}", "{b}", "-o", "{tmp}/x.svg"], "several scenes are written to a folder: give -o DIR/"),
    (["{a}", "{b}"], "several scenes are written to a folder"),
    (["-o", "{tmp}/dir/"], "a folder output needs the scene files"),
    (["{a}", "-o", "{tmp}/x.svg", "--format", "png"], "--format: only for a batch"),
    (["{a}", "-o", "{tmp}/x.svg", "--workers", "2"], "--workers: only for a batch"),
    (["{a}", "{b}", "-o", "{tmp}/dir/", "--workers", "0"], "--workers: must be >= 1, got 0"),
    (["{a}", "{a2}", "-o", "{tmp}/dir/"], "would be written there"),
    (["{a}", "{b}", "-o", "{tmp}/file/"], "exists and is not a directory"),
])
def test_refused_before_any_work(tmp_path, capsys, args, piece):
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    (tmp_path / "other").mkdir()
    a2 = tmp_path / "other" / "a.toml"
    for path in (a, b, a2):
        path.write_text(SMALL.format(kind="sphere", ramp="red"))
    (tmp_path / "file").write_text("not a folder")
    before = sorted(p.name for p in tmp_path.rglob("*"))
    names = {"a": a, "b": b, "a2": a2, "tmp": tmp_path}
    argv = ["render", *(arg.format(**names) for arg in args)]
    assert cli.main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith("svgfacets: error: ") and piece in captured.err, captured.err
    assert sorted(p.name for p in tmp_path.rglob("*")) == before


def test_an_animation_writes_no_carriage_returns_into_a_log(tmp_path):
    scene = tmp_path / "wave.toml"
    scene.write_text("[canvas]\nwidth = 80\nheight = 60\n\n[[shape]]\nkind = 'surface'\n"
                     "z = 'a * x'\nresolution = [4, 4]\nparams = { a = 0 }\n\n"
                     "[animation]\nframes = 2\nvary = { a = [0, 1] }\n")
    result = run("animate", scene, "-o", tmp_path / "wave.svg", "--workers", "1")
    assert result.returncode == 0, result.stderr
    assert result.stderr == b""
    assert (tmp_path / "wave.svg").read_bytes().count(b"<animate") == 2


def test_an_interrupted_batch_stops_at_once_and_says_what_was_not_written(tmp_path):
    """SIGINT once the first file exists (not after a fixed wait): a small scene
    is written first while a large one (seconds of work) runs beside it. The
    batch stops at once: the large running scene is stopped, not finished, and
    the others are not started; exit status 130; no temporary file is left, the
    old output of a stopped scene is whole, and the message names every scene
    not written."""
    small = "[canvas]\nwidth = 60\nheight = 60\n[[shape]]\nkind = 'sphere'\nmeridians = 8\nparallels = 4\n"
    large = ("[canvas]\nwidth = 400\nheight = 400\n[[shape]]\nkind = 'sphere'\n"
             "meridians = 900\nparallels = 900\n")
    scenes = []
    for i in range(6):
        path = tmp_path / f"s{i}.toml"
        path.write_text(small if i == 0 else large)
        scenes.append(path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "s1.svg").write_bytes(b"<svg>an earlier render</svg>")
    process = subprocess.Popen([sys.executable, "-m", "svgfacets", "render", *map(str, scenes), "-o", f"{out}/",
                                "--workers", "2"], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not (out / "s0.svg").exists():
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.01)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130
    assert sorted(p.name for p in out.iterdir()) == ["s0.svg", "s1.svg"]        # no .part left
    assert (out / "s1.svg").read_bytes() == b"<svg>an earlier render</svg>"   # s1 was stopped, not finished
    ET.fromstring((out / "s0.svg").read_bytes())
    missing = ", ".join(str(path) for path in scenes[1:])
    assert err.decode() == f"svgfacets: interrupted: 1 of 6 scenes written to {out}/; not written: {missing}\n"
