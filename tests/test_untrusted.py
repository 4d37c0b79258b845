"""Scenes from strangers (issue 22): what a scene may read, what an error may
say, what an output may replace, what a header may ask for, and meanings
that must not change silently.

Each case is checked through the command in-process (``cli.main``: exit
status, one stderr line, files before and after) or, where a signal, a
process's standard output or another user is involved, in a child process.
"""

from __future__ import annotations

import io
import os
import shutil
import stat
import struct
import subprocess
import sys
import tracemalloc
import xml.etree.ElementTree as ET
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest

import svgfacets as sf
from svgfacets import cli
from svgfacets.scene import load_scene
from svgfacets.writer import OutputError, write_atomic

REPO = Path(__file__).resolve().parents[1]
OFF_TETRA = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
CANVAS = "[canvas]\nwidth = 80\nheight = 80\n"
SMALL = CANVAS + "[[shape]]\nkind = 'sphere'\nmeridians = 8\nparallels = 4\n"
SECRET = "hunter2-SECRET-token"


def run_cli(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = cli.main([str(a) for a in argv])
    return status, out.getvalue(), err.getvalue()


def one_line_error(status, out, err, *pieces):
    assert status == 2, err
    assert out == "" and "Traceback" not in err
    assert err.count("\n") == 1 and err.startswith("svgfacets: error: "), err
    for piece in pieces:
        assert piece in err, (piece, err)
    return err


def tree(folder: Path) -> dict:
    """Every file under ``folder`` with its bytes and mode."""
    return {str(p.relative_to(folder)): (p.read_bytes(), stat.S_IMODE(p.lstat().st_mode))
            for p in sorted(folder.rglob("*")) if p.is_file() and not p.is_symlink()}


# --------------------------------------------------------------------------
# 1. Confinement: a scene reads files from its own folder and below

@pytest.fixture
def layout(tmp_path):
    """``scenes/`` (the scene's folder, with ``models/`` below it) and ``elsewhere/``
    beside it, each with a mesh, a heights file and a values file."""
    scenes, elsewhere = tmp_path / "scenes", tmp_path / "elsewhere"
    (scenes / "models").mkdir(parents=True)
    elsewhere.mkdir()
    for folder in (scenes / "models", elsewhere):
        (folder / "m.off").write_text(OFF_TETRA)
        np.save(folder / "h.npy", np.arange(12.0).reshape(3, 4))
        (folder / "v.csv").write_text("1,2,3,4\n")
    return scenes, elsewhere


def mesh_scene_text(name: str) -> str:
    return CANVAS + f'[[shape]]\nkind = "mesh"\nfile = "{name}"\n'


def grid_scene_text(name: str) -> str:
    return CANVAS + f'[[shape]]\nkind = "grid"\ndata = "{name}"\n'


def values_scene_text(name: str) -> str:
    return CANVAS + f'[[shape]]\nkind = "mesh"\nfile = "models/m.off"\ncolor_by = "values"\nvalues = "{name}"\n'


CASES = [(mesh_scene_text, "m.off", "shape[0].file"), (grid_scene_text, "h.npy", "shape[0].data"),
         (values_scene_text, "v.csv", "shape[0].values")]


@pytest.mark.parametrize("make, file, key", CASES, ids=["file", "data", "values"])
def test_files_in_the_scene_folder_and_below_are_read(layout, make, file, key):
    scenes, _ = layout
    inside = "models/m.off" if make is values_scene_text else f"models/{file}"
    (scenes / "s.toml").write_text(make(inside if make is not values_scene_text else "models/v.csv"))
    status, _, err = run_cli("render", scenes / "s.toml", "-o", scenes / "s.svg")
    assert status == 0, err
    ET.fromstring((scenes / "s.svg").read_bytes())


@pytest.mark.parametrize("make, file, key", CASES, ids=["file", "data", "values"])
@pytest.mark.parametrize("how", ["absolute", "dotdot", "symlink", "missing"])
def test_files_outside_the_scene_folder_are_refused_before_they_are_opened(layout, make, file, key, how):
    scenes, elsewhere = layout
    if how == "absolute":
        name = str(elsewhere / file)
    elif how == "dotdot":
        name = f"../elsewhere/{file}"
    elif how == "symlink":                      # a link inside the folder to a file outside
        (scenes / f"link{Path(file).suffix}").symlink_to(elsewhere / file)
        name = f"link{Path(file).suffix}"
    else:                                       # outside and missing: the same refusal, no probing
        name = f"../elsewhere/none{Path(file).suffix}"
    (scenes / "s.toml").write_text(make(name))
    before = tree(scenes.parent)
    err = one_line_error(*run_cli("render", scenes / "s.toml", "-o", scenes / "s.svg"),
                         f"{key}: {name}: is outside the scene file's folder", "--allow-read")
    assert "does not exist" not in err
    assert tree(scenes.parent) == before
    with pytest.raises(sf.SceneError) as info:
        load_scene(scenes / "s.toml")
    assert info.value.key == key


def test_a_refused_file_is_never_opened(layout):
    """A FIFO outside: opening it would block the test; the refusal comes first."""
    scenes, elsewhere = layout
    os.mkfifo(elsewhere / "pipe.csv")
    (scenes / "s.toml").write_text(grid_scene_text("../elsewhere/pipe.csv"))
    one_line_error(*run_cli("render", scenes / "s.toml", "-o", scenes / "s.svg"), "is outside")


def test_a_fifo_inside_the_folder_is_not_read(layout):
    scenes, _ = layout
    os.mkfifo(scenes / "pipe.csv")
    os.mkfifo(scenes / "pipe.off")
    (scenes / "s.toml").write_text(grid_scene_text("pipe.csv"))
    one_line_error(*run_cli("render", scenes / "s.toml", "-o", scenes / "s.svg"), "not a regular file")
    (scenes / "s.toml").write_text(mesh_scene_text("pipe.off"))
    one_line_error(*run_cli("render", scenes / "s.toml", "-o", scenes / "s.svg"), "not a file")


@pytest.mark.parametrize("make, file, key", CASES, ids=["file", "data", "values"])
def test_allow_read_widens_the_rule(layout, make, file, key):
    scenes, elsewhere = layout
    (scenes / "s.toml").write_text(make(f"../elsewhere/{file}"))
    status, _, err = run_cli("render", scenes / "s.toml", "-o", scenes / "s.svg", "--allow-read", elsewhere)
    assert status == 0, err
    assert load_scene(scenes / "s.toml", allow_read=[elsewhere]).shapes
    # a batch carries the folders to its workers
    (scenes / "t.toml").write_text(SMALL)
    status, _, err = run_cli("render", scenes / "s.toml", scenes / "t.toml", "-o", f"{scenes / 'out'}/",
                             "--workers", "2", "--allow-read", elsewhere)
    assert status == 0, err
    assert sorted(p.name for p in (scenes / "out").iterdir()) == ["s.svg", "t.svg"]
    status, _, err = run_cli("render", scenes / "s.toml", scenes / "t.toml", "-o", f"{scenes / 'out2'}/",
                             "--workers", "2")
    assert status == 2 and "is outside" in err


def test_a_scene_dictionary_reads_from_the_working_directory(layout, monkeypatch):
    scenes, elsewhere = layout
    monkeypatch.chdir(scenes)
    data = {"shape": [{"kind": "grid", "data": "models/h.npy"}]}
    assert sf.scene.scene_from_dict(data).shapes
    with pytest.raises(sf.SceneError, match="outside the working directory"):
        sf.scene.scene_from_dict({"shape": [{"kind": "grid", "data": str(elsewhere / "h.npy")}]})


def test_python_callers_are_not_confined(layout):
    """The Python API is the caller's own code: arrays and paths it passes are read."""
    _, elsewhere = layout
    assert sf.grid(data=elsewhere / "h.npy").z[2][3] == 11.0
    assert len(sf.mesh(str(elsewhere / "m.off")).vertices) == 4


# --------------------------------------------------------------------------
# 2. Errors never echo the file's contents

@pytest.mark.parametrize("name, content", [
    ("h.csv", f"1,2\n3,{SECRET}\n"),
    ("h2.csv", f"{SECRET}:x:0:0:root:/root:/bin/bash\n"),
    ("h.npy", b"\x93NUMPY\x01\x00\x30\x00{'descr': '" + SECRET.encode() + b"', 'fortran_order': }\n"),
    ("h2.npy", b"\x93NUMPY\x01\x00\x30\x00" + SECRET.encode() * 3),
    ("m.off", f"OFF\n3 1 0\n0 0 0\n{SECRET} 1 0\n0 1 0\n3 0 1 2\n"),
    ("m2.off", f"{SECRET}\n3 1 0\n"),
    ("m3.off", f"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 {SECRET}\n"),
    ("m.obj", f"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 {SECRET}\n"),
    ("m.ply", f"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
              f"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n{SECRET} 0 0\n"),
    ("m.stl", f"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex {SECRET} 0 0\n"),
], ids=lambda v: v if isinstance(v, str) and len(v) < 8 else "")
def test_errors_name_the_file_never_its_contents(tmp_path, name, content):
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    scene = tmp_path / "s.toml"
    scene.write_text(mesh_scene_text(name) if path.suffix in (".off", ".obj", ".ply", ".stl") else grid_scene_text(name))
    err = one_line_error(*run_cli("render", scene, "-o", tmp_path / "s.svg"), name)
    assert SECRET not in err and "hunter" not in err
    assert not (tmp_path / "s.svg").exists()


def test_a_bad_cell_is_named_by_row_and_column(tmp_path):
    (tmp_path / "h.csv").write_text("# heights\n1,2,3\n4,5,6\n7,8,oops\n")
    (tmp_path / "s.toml").write_text(grid_scene_text("h.csv"))
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", tmp_path / "s.svg"),
                   "h.csv: a bad cell at row 3, column 3: expected a number (or nan)")


# --------------------------------------------------------------------------
# 3. Outputs: read-only files refused, permissions kept, failures leave nothing half done

def test_a_read_only_output_is_refused_and_left_as_it_is(tmp_path):
    out = tmp_path / "out.svg"
    out.write_bytes(b"old")
    out.chmod(0o444)
    (tmp_path / "s.toml").write_text(SMALL)
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", out), "out.svg: is read-only (mode 0444)")
    assert out.read_bytes() == b"old" and stat.S_IMODE(out.stat().st_mode) == 0o444
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.svg", "s.toml"]
    with pytest.raises(OutputError, match="read-only"):
        sf.render(load_scene(tmp_path / "s.toml"), out)


def test_a_replaced_output_keeps_its_mode_and_group(tmp_path):
    out = tmp_path / "out.svg"
    out.write_bytes(b"old")
    out.chmod(0o640)
    group = os.getegid()
    if os.geteuid() == 0:                       # root may give it another group, as another user's file has
        group = 4321
        os.chown(out, -1, group)
    (tmp_path / "s.toml").write_text(SMALL)
    assert run_cli("render", tmp_path / "s.toml", "-o", out)[0] == 0
    info = out.stat()
    assert stat.S_IMODE(info.st_mode) == 0o640 and info.st_gid == group
    ET.fromstring(out.read_bytes())


def test_a_new_output_gets_the_usual_mode(tmp_path):
    mask = os.umask(0o027)
    try:
        write_atomic(tmp_path / "new.svg", b"<svg/>")
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "new.svg").stat().st_mode) == 0o640


def test_an_output_through_a_symlink_keeps_the_link(tmp_path):
    real = tmp_path / "real.svg"
    real.write_bytes(b"old")
    (tmp_path / "link.svg").symlink_to(real)
    (tmp_path / "s.toml").write_text(SMALL)
    assert run_cli("render", tmp_path / "s.toml", "-o", tmp_path / "link.svg")[0] == 0
    assert (tmp_path / "link.svg").is_symlink()
    ET.fromstring(real.read_bytes())


def test_a_device_is_never_replaced(tmp_path):
    (tmp_path / "full.svg").symlink_to("/dev/full")
    (tmp_path / "s.toml").write_text(SMALL)
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", tmp_path / "full.svg"), "is not a regular file")
    assert os.readlink(tmp_path / "full.svg") == "/dev/full"
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


def test_standard_output_on_a_full_device_is_one_line(tmp_path):
    (tmp_path / "s.toml").write_text(SMALL)
    with open("/dev/full", "wb") as full:
        result = subprocess.run([sys.executable, "-m", "svgfacets", "render", str(tmp_path / "s.toml")],
                                cwd=REPO, stdout=full, stderr=subprocess.PIPE, timeout=120)
    assert result.returncode == 2
    assert result.stderr.decode() == ("svgfacets: error: standard output: cannot be written "
                                      "(No space left on device)\n")


@pytest.fixture
def full_disk(tmp_path):
    """A 32 KiB tmpfs, where root may mount one; else the test is skipped."""
    mount = tmp_path / "disk"
    mount.mkdir()
    if not mounted(mount):
        pytest.skip("a small file system cannot be mounted here (needs root and mount)")
    yield mount
    subprocess.run(["umount", str(mount)], check=True)


def test_a_full_disk_leaves_the_old_file_whole_and_no_part_file(tmp_path, full_disk):
    old = full_disk / "out.svg"
    old.write_bytes(b"old")
    (tmp_path / "s.toml").write_text("[canvas]\nwidth = 300\nheight = 300\n[[shape]]\nkind = 'sphere'\n"
                                     "meridians = 120\nparallels = 60\n")
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", old),
                   "out.svg: cannot be written (No space left on device); nothing was changed")
    assert sorted(p.name for p in full_disk.iterdir()) == ["out.svg"] and old.read_bytes() == b"old"
    # the same for a batch into the full disk, and for an animation's frames
    status, _, err = run_cli("render", tmp_path / "s.toml", "-o", f"{full_disk}/", "--workers", "1")
    assert status == 2 and "No space left on device" in err and "Traceback" not in err
    assert sorted(p.name for p in full_disk.iterdir()) == ["out.svg"]


def mounted(folder: Path, *options: str) -> bool:
    """Mount a small tmpfs on ``folder`` (root only); whether it worked."""
    return os.geteuid() == 0 and shutil.which("mount") is not None and subprocess.run(
        ["mount", "-t", "tmpfs", "-o", ",".join(("size=32k", *options)), "tmpfs", str(folder)],
        capture_output=True).returncode == 0


@pytest.fixture
def read_only_folder(tmp_path):
    """A folder nobody can write into: a read-only file system where the tests run as
    root (root writes into any folder of a writable one), else a folder of mode 0555."""
    folder = tmp_path / "ro"
    folder.mkdir()
    if os.geteuid() != 0:
        folder.chmod(0o555)
        yield folder
        folder.chmod(0o755)
    elif mounted(folder, "ro"):
        yield folder
        subprocess.run(["umount", str(folder)], check=True)
    else:
        pytest.skip("a read-only file system cannot be mounted here")


@pytest.mark.parametrize("command", ["gallery", "frames", "batch", "render"])
def test_read_only_folders_are_one_line(tmp_path, read_only_folder, command):
    ro = read_only_folder
    scene = tmp_path / "anim.toml"
    scene.write_text(SMALL + "[animation]\nframes = 2\nvary = { radius = [0.5, 1] }\n")
    argv = {"gallery": ["gallery", "03-seed-figure", "-o", ro / "g"],
            "frames": ["animate", scene, "--frames", ro / "f"],
            "batch": ["render", scene, tmp_path / "s.toml", "-o", f"{ro}/"],
            "render": ["render", scene, "-o", ro / "x.svg"]}[command]
    (tmp_path / "s.toml").write_text(SMALL)
    one_line_error(*run_cli(*argv), "is not writable")
    assert list(ro.iterdir()) == []


# --------------------------------------------------------------------------
# 4. Sizes from headers are checked before memory is taken

def npy_header(path: Path, shape, descr="<f8", data=b""):
    with open(path, "wb") as handle:
        np.lib.format.write_array_header_1_0(handle, {"descr": descr, "fortran_order": False, "shape": shape})
        handle.write(data)


@pytest.mark.parametrize("name, write, piece", [
    ("h.npy", lambda p: npy_header(p, (100000, 100000)), "its header announces 10,000,000,000 numbers"),
    ("t.npy", lambda p: npy_header(p, (40, 40), data=b"\0" * 100), "truncated: its header announces 12,800 bytes"),
    ("o.npy", lambda p: npy_header(p, (2, 2), descr="|O"), "holds Python objects"),
    ("m.ply", lambda p: p.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                     "property float z\nelement face 900000000\nproperty list uchar int "
                                     "vertex_indices\nend_header\n0 0 0\n"), "announces 900,000,000 faces"),
    ("m.off", lambda p: p.write_text("OFF\n3 900000000 0\n0 0 0\n"), "announces 900,000,000 faces"),
    ("v.off", lambda p: p.write_text("OFF 900000000 1 0\n"), "announces 900,000,000 vertices"),
    ("m.stl", lambda p: p.write_bytes(b"\0" * 80 + struct.pack("<I", 4_000_000_000) + b"\0" * 50),
     "announces 4,000,000,000 faces"),
], ids=lambda v: v if isinstance(v, str) and len(v) < 8 else "")
def test_header_sizes_are_checked_against_the_budget_first(tmp_path, name, write, piece):
    write(tmp_path / name)
    scene = tmp_path / "s.toml"
    scene.write_text(grid_scene_text(name) if name.endswith(".npy") else mesh_scene_text(name))
    tracemalloc.start()
    try:
        err = one_line_error(*run_cli("render", scene, "-o", tmp_path / "s.svg"), piece)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 50_000_000, peak                   # nothing of the announced size was taken
    if "budget" in err:
        assert "SVGFACETS_MAX_FACETS" in err


def test_a_png_larger_than_cairo_makes_is_refused_before_drawing(tmp_path):
    (tmp_path / "s.toml").write_text(SMALL.replace("width = 80", "width = 40000"))
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", tmp_path / "s.png"),
                   "40,000 px a side; cairo makes PNGs of at most 32,767 px a side")
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", tmp_path / "t.png", "--scale", "1"),
                   "at most 32,767")
    (tmp_path / "wide.toml").write_text(SMALL.replace("width = 80", "width = 2000"))
    one_line_error(*run_cli("render", tmp_path / "wide.toml", "-o", tmp_path / "s.png", "--scale", "20"),
                   "a PNG of 2000 x 80 px at --scale 20 is 40,000 px a side")
    status, _, err = run_cli("render", tmp_path / "s.toml", "-o", f"{tmp_path / 'out'}/", "--format", "png",
                             "--workers", "1")
    assert status == 2 and "at most 32,767 px a side" in err and "Traceback" not in err
    assert list((tmp_path / "out").iterdir()) == []


# --------------------------------------------------------------------------
# 5. No silent change of meaning

def test_an_obj_face_with_index_0_is_an_error(tmp_path):
    pytest.importorskip("trimesh")
    (tmp_path / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n\nf 0/1/1 2/1/1 4/1/1\n")
    (tmp_path / "s.toml").write_text(mesh_scene_text("m.obj"))
    one_line_error(*run_cli("render", tmp_path / "s.toml", "-o", tmp_path / "s.svg"),
                   "m.obj: line 7: a face names vertex 0; OBJ counts vertices from 1")
    one_line_error(*run_cli("render", tmp_path / "m.obj", "-o", tmp_path / "s.svg"), "line 7: a face names vertex 0")


def test_obj_negative_indices_count_from_the_end(tmp_path):
    pytest.importorskip("trimesh")
    (tmp_path / "a.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    (tmp_path / "b.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf -4 -2 -3\nf -4 -3 -1\nf -4 -1 -2\n"
                                    "f -3 -2 -1\n")
    a, b = (sf.mesh(str(tmp_path / n)) for n in ("a.obj", "b.obj"))
    assert np.array_equal(np.asarray(a.faces), np.asarray(b.faces))


def test_masked_heights_are_holes_like_nan():
    x = np.linspace(-2, 2, 24)
    xs, ys = np.meshgrid(x, x)
    z = np.sin(xs) * np.cos(ys)
    hidden = xs ** 2 + ys ** 2 < 1
    canvas = sf.Canvas(width=120, height=120)
    masked = sf.render(sf.Scene([sf.grid(z=np.ma.masked_where(hidden, z), x=x, y=x)], canvas=canvas))
    holes = sf.render(sf.Scene([sf.grid(z=np.where(hidden, np.nan, z), x=x, y=x)], canvas=canvas))
    whole = sf.render(sf.Scene([sf.grid(z=z, x=x, y=x)], canvas=canvas))
    assert masked == holes and masked != whole
    # 2D x and y masked: holes too; values masked where the surface has holes
    mx = np.ma.masked_where(hidden, xs)
    assert sf.render(sf.Scene([sf.grid(z=z, x=mx, y=ys)], canvas=canvas)) == \
        sf.render(sf.Scene([sf.grid(z=z, x=np.where(hidden, np.nan, xs), y=ys)], canvas=canvas))
    by_value = sf.grid(z=np.where(hidden, np.nan, z), x=x, y=x, color_by="values",
                       values=np.ma.masked_where(hidden, z))
    assert np.isnan(by_value._values[hidden]).all()
    with pytest.raises(sf.SceneError, match=r"values: is nan \(or masked\) where the surface is drawn"):
        sf.Scene([sf.grid(z=z, x=x, y=x, color_by="values", values=np.ma.masked_where(hidden, z))])


@pytest.mark.parametrize("build", [
    lambda m: sf.mesh(m, [[0, 1, 2]]),
    lambda m: sf.line(points=m),
    lambda m: sf.grid(z=np.zeros((3, 3)), x=np.ma.masked_array([0.0, 1, 2], [0, 1, 0])),
], ids=["mesh", "line", "axis"])
def test_masked_coordinates_where_a_hole_means_nothing_are_refused(build):
    points = np.ma.masked_array(np.eye(3), [[1, 0, 0], [0, 0, 0], [0, 0, 0]])
    with pytest.raises(sf.SceneError, match="has masked values"):
        build(points)



def test_a_mask_with_nothing_masked_is_plain_data():
    points = np.ma.masked_array(np.eye(3))
    assert sf.render(sf.Scene([sf.mesh(points, [[0, 1, 2]])])) == sf.render(sf.Scene([sf.mesh(np.eye(3), [[0, 1, 2]])]))
    assert np.array_equal(sf.line(points=points)._curve, np.eye(3))
