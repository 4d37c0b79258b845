"""Bad input from strangers, thrown at the command: a count by kind of what came out.

    PYTHONPATH=. python benchmarks/untrusted.py        # a few seconds

Each case is a scene folder made in a temporary directory and one
``svgfacets render`` call (in this process, ``cli.main``), with an old output
file beside it. A case passes when the command gives one ``svgfacets:
error:`` line and exit status 2 with the old output unchanged, or exit
status 0 and a well-formed SVG, and, for the cases that must be refused
(files outside the folder, read-only outputs, sizes over a budget, OBJ index
0), when it was refused; no case's error may hold the secret planted in its
files. Prints one line per kind and the total.
"""

from __future__ import annotations

import io
import os
import struct
import sys
import tempfile
import xml.etree.ElementTree as ET
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np

from svgfacets import cli

SECRET = "s3cr3t-passw0rd"
CANVAS = "[canvas]\nwidth = 60\nheight = 60\n"
SPHERE = CANVAS + "[[shape]]\nkind = 'sphere'\nmeridians = 8\nparallels = 4\n"
OFF = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"


def mesh(name):
    return CANVAS + f'[[shape]]\nkind = "mesh"\nfile = "{name}"\n'


def grid(name):
    return CANVAS + f'[[shape]]\nkind = "grid"\ndata = "{name}"\n'


def values(name):
    return CANVAS + f'[[shape]]\nkind = "mesh"\nfile = "m.off"\ncolor_by = "values"\nvalues = "{name}"\n'


def npy_header(shape, descr="<f8", data=b""):
    out = io.BytesIO()
    np.lib.format.write_array_header_1_0(out, {"descr": descr, "fortran_order": False, "shape": shape})
    return out.getvalue() + data


def cases():
    """``(kind, scene text, {file: content}, must_refuse, extra argv)``."""
    outside = "../outside"
    for make, name in ((mesh, "m.off"), (grid, "h.csv"), (values, "v.csv")):
        key = make.__name__
        for how, path in (("absolute", "/etc/passwd"), ("dotdot", f"{outside}/{name}"),
                          ("symlink", f"link{Path(name).suffix}"), ("missing outside", f"{outside}/none.csv"),
                          ("device link", f"dev{Path(name).suffix}"), ("deep dotdot", f"sub/../../outside/{name}")):
            yield f"confinement ({key})", make(path), {}, True, ()
    for content in (f"1,2\n3,{SECRET}\n", f"{SECRET}:x:0:0\n", f"1,{SECRET},3\n4,5,6\n", "1,2\n\x00\x01\n"):
        yield "no echo (csv)", grid("bad.csv"), {"bad.csv": content}, False, ()
    for content in (b"\x93NUMPY\x01\x00\x30\x00{'descr': '" + SECRET.encode() + b"'}      \n",
                    b"\x93NUMPY\x01\x00\x20\x00" + SECRET.encode() * 2, SECRET.encode(), npy_header((3, 3), "|O")):
        yield "no echo (npy)", grid("bad.npy"), {"bad.npy": content}, False, ()
    for name, content in (("bad.off", f"OFF\n3 1 0\n0 0 0\n{SECRET} 0 0\n0 1 0\n3 0 1 2\n"),
                          ("bad2.off", f"{SECRET}\n"), ("bad.obj", f"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 {SECRET}\n"),
                          ("bad.ply", f"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n{SECRET}\n"),
                          ("bad.stl", f"solid {SECRET}\nfacet normal 0 0 1\nouter loop\nvertex {SECRET} 0 0\n")):
        yield "no echo (mesh)", mesh(name), {name: content}, False, ()
    for name, content in (("h.npy", npy_header((100000, 100000))), ("t.npy", npy_header((50, 50), data=b"\0" * 10)),
                          ("m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nelement face 900000000\nproperty list uchar int vi\n"
                                    "end_header\n"),
                          ("m2.off", "OFF\n900000000 1 0\n"),
                          ("m.stl", b"\0" * 80 + struct.pack("<I", 4_000_000_000))):
        yield "sizes", (grid if name.endswith(".npy") else mesh)(name), {name: content}, True, ()
    yield "sizes", SPHERE.replace("width = 60", "width = 40000"), {}, True, ("png",)
    yield "sizes", SPHERE.replace("width = 60", "width = 3000"), {}, True, ("png", "--scale", "12")
    yield "meaning", mesh("zero.obj"), {"zero.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"}, True, ()
    yield "meaning", mesh("zero2.obj"), {"zero2.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 0/1\n"}, True, ()
    for formula in ("__import__('os').system('true')", "().__class__.__bases__", "open('/etc/passwd')",
                    "x.__dict__", "lambda: 1", "[c for c in ()]", "x if 1 else y", "eval('1')", "9**9**9",
                    "1e999 * x"):
        yield "formulas", CANVAS + f"[[shape]]\nkind = 'surface'\nz = \"{formula}\"\nresolution = [4, 4]\n", {}, \
            False, ()
    for colour in ("url(javascript:alert(1))", "expression(alert(1))", "#12345", "red; fill: blue", "</path>"):
        yield "colours", CANVAS + f"[[shape]]\nkind = 'sphere'\nramp = \"{colour}\"\n", {}, False, ()
    for text in ("<script>alert(1)</script>", "]]>", "\"' onload='x'", "<![CDATA[ x ]]>", "\x01"):
        yield "text", SPHERE + f"[[label]]\ntext = {text!r}\nat = [0, 0, 0]\n".replace("'", '"', 0), {}, False, ()
    for broken in ("[canvas\nwidth = 1", "a = ", "[[shape]]\nkind = 1\n", "\xff\xfe", "[canvas]\nwidth = 1e400\n"):
        yield "TOML", broken, {}, False, ()
    for key, value in (("radius", "nan"), ("radius", "inf"), ("radius", "-1"), ("radius", "1e300"),
                       ("meridians", "10000000"), ("meridians", "0"), ("center", "[1, 2]"), ("center", "'x'"),
                       ("rotate", "[1e20, 0, 0]"), ("radius", "1e-300"), ("meridians", "true"), ("radius", "[]")):
        yield "numbers", CANVAS + f"[[shape]]\nkind = 'sphere'\n{key} = {value}\n", {}, False, ()
    for target in ("read-only", "device", "folder", "no folder", "extension"):
        yield "outputs", SPHERE, {}, True, (f"output:{target}",)


def run(kind, text, files, must_refuse, extra) -> tuple[bool, str]:
    with tempfile.TemporaryDirectory() as base:
        base = Path(base)
        folder = base / "scenes"
        (folder / "sub").mkdir(parents=True)
        (base / "outside").mkdir()
        for name in ("m.off", "h.csv", "v.csv"):
            (base / "outside" / name).write_text(f"{SECRET}\n")
        (folder / "m.off").write_text(OFF)
        (folder / "v.csv").write_text("1,2,3,4\n")
        for suffix in (".off", ".csv"):
            (folder / f"link{suffix}").symlink_to(base / "outside" / f"{'m' if suffix == '.off' else 'h'}{suffix}")
            (folder / f"dev{suffix}").symlink_to("/dev/zero")
        for name, content in files.items():
            (folder / name).write_bytes(content if isinstance(content, bytes) else content.encode("utf-8", "replace"))
        scene = folder / "s.toml"
        scene.write_bytes(text.encode("utf-8", "surrogateescape") if "\xff" not in text else b"\xff\xfe")
        suffix = ".png" if "png" in extra else ".svg"
        out = folder / f"out{suffix}"
        out.write_bytes(b"old")
        argv = ["render", str(scene), "-o", str(out), *[a for a in extra if a != "png"]]
        for option in [a for a in extra if a.startswith("output:")]:
            argv.remove(option)
            target = option.split(":")[1]
            if target == "read-only":
                out.chmod(0o444)
            elif target == "device":
                out.unlink()
                out.symlink_to("/dev/full")
            elif target == "folder":
                argv[-1] = str(folder)
            elif target == "no folder":
                argv[-1] = str(folder / "none" / "x.svg")
            else:
                argv[-1] = str(folder / "x.svg.exe")
        err, std = io.StringIO(), io.StringIO()
        with redirect_stderr(err), redirect_stdout(std):
            try:
                status = cli.main(argv)
            except BaseException as error:                    # a crash: the one outcome never allowed
                return False, f"crashed: {type(error).__name__}"
        message = err.getvalue()
        if SECRET in message or "passw0rd" in message:
            return False, f"echoed the secret: {message.strip()}"
        if status == 2:
            unchanged = out.is_symlink() or not out.exists() or out.read_bytes() == b"old"
            ok = message.count("\n") == 1 and message.startswith("svgfacets: error: ") and unchanged
            return ok, message.strip()
        if status == 0 and not must_refuse:
            try:
                if suffix == ".svg":
                    ET.fromstring(out.read_bytes())
                return True, "rendered"
            except ET.ParseError:
                return False, "an SVG that is not well-formed"
        return False, f"exit {status}: {message.strip()}"


def main() -> int:
    tally: dict[str, list] = {}
    failures = []
    for kind, text, files, must_refuse, extra in cases():
        ok, outcome = run(kind, text, files, must_refuse, extra)
        tally.setdefault(kind, []).append((ok, outcome))
        if not ok:
            failures.append((kind, outcome))
    total = sum(len(v) for v in tally.values())
    print("| kind | cases | refused in one line | rendered | failed |")
    print("|---|---|---|---|---|")
    for kind, outcomes in tally.items():
        rendered = sum(ok and outcome == "rendered" for ok, outcome in outcomes)
        refused = sum(ok and outcome != "rendered" for ok, outcome in outcomes)
        print(f"| {kind} | {len(outcomes)} | {refused} | {rendered} | {len(outcomes) - rendered - refused} |")
    print(f"\n{total} cases, {len(failures)} failed")
    for kind, outcome in failures:
        print(f"FAILED {kind}: {outcome}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
