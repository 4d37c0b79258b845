"""Start-up (issue 23): what ``import svgfacets`` and ``svgfacets --version`` load.

The names of the package are loaded on first use (PEP 562), svgwrite and
tinycss2 on the first picture and colour, the CLI's commands import their
pipeline when they run. Checked in fresh interpreters by the modules they
hold afterwards; the time this saves is measured in
``benchmarks/startup.py``, not here.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
HEAVY = ("cairosvg", "cairocffi", "PIL", "tinycss2", "trimesh", "numba", "matplotlib", "svgwrite", "pyparsing")


def loaded_after(code: str) -> set[str]:
    probe = code + "\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))\n"
    result = subprocess.run([sys.executable, "-c", probe], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return set(json.loads(result.stdout.splitlines()[-1]))


def top_level(modules: set[str]) -> set[str]:
    return {name.split(".")[0] for name in modules}


def test_import_svgfacets_loads_none_of_the_heavy_modules():
    loaded = top_level(loaded_after("import svgfacets"))
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert "numpy" not in loaded


def test_version_loads_no_numpy():
    code = ("import contextlib, io\nfrom svgfacets.cli import main\nout = io.StringIO()\n"
            "with contextlib.redirect_stdout(out):\n    try:\n        main(['--version'])\n"
            "    except SystemExit as stop:\n        assert stop.code == 0\nassert out.getvalue() == 'svgfacets 0.1.0\\n'\n")
    loaded = top_level(loaded_after(code))
    assert not loaded & {"numpy", *HEAVY}, sorted(loaded & {"numpy", *HEAVY})


def test_a_name_loads_its_modules_on_first_use_and_render_stays_the_function():
    code = ("import svgfacets, sys, types\nassert 'svgfacets.shapes' not in sys.modules\n"
            "s = svgfacets.sphere(meridians=6, parallels=4)\nassert 'svgfacets.shapes' in sys.modules\n"
            "import svgfacets.render\nassert callable(svgfacets.render)\n"
            "from svgfacets import render, Scene\nassert render is svgfacets.render\n"
            "assert isinstance(sys.modules['svgfacets.render'], types.ModuleType)\n"
            "assert render(Scene([s])).startswith('<?xml')\n"
            "assert set(svgfacets.__all__) <= set(dir(svgfacets))\n")
    loaded = top_level(loaded_after(code))
    assert {"numpy", "svgwrite", "tinycss2"} <= loaded           # a picture was made: now they are needed
    assert not loaded & {"cairosvg", "trimesh", "matplotlib", "numba"}
