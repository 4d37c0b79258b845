"""``.. svgfacets:: scene.toml`` (svgfacets.sphinxext) in a tiny Sphinx project.

Built in-process in tmp_path with the HTML builder (the SVG file, the same
bytes as ``svgfacets.render``, referenced from pages at two depths) and the
LaTeX builder (a PDF of it, included by the .tex); a bad scene is a warning
with its one-line error and the rest of the build goes on. Sphinx is in the
``docs`` and ``test`` extras.
"""

from __future__ import annotations

import io
import re
import shutil
from pathlib import Path

import pytest

import svgfacets

sphinx_application = pytest.importorskip(
    "sphinx.application", reason="Sphinx is not installed (pip install '.[test]' or '.[docs]')")

REPO = Path(__file__).resolve().parents[1]
SCENE = REPO / "gallery" / "08-pyramids-level-1.toml"

INDEX = """\
Figures
=======

.. svgfacets:: figures/pyramids.toml
   :alt: Four pyramids

.. svgfacets:: figures/bad.toml

.. toctree::

   sub/page
"""

PAGE = """\
A page in a folder
==================

.. svgfacets:: /figures/pyramids.toml
"""


@pytest.fixture
def project(tmp_path) -> Path:
    source = tmp_path / "source"
    (source / "figures").mkdir(parents=True)
    (source / "sub").mkdir()
    (source / "conf.py").write_text('project = "t"\nextensions = ["svgfacets.sphinxext"]\n')
    (source / "index.rst").write_text(INDEX)
    (source / "sub" / "page.rst").write_text(PAGE)
    shutil.copy(SCENE, source / "figures" / "pyramids.toml")
    (source / "figures" / "bad.toml").write_text("[[shape]]\nkind = 'sphere'\nradius = -1\n")
    return source


def build(source: Path, builder: str) -> tuple[Path, str]:
    out = source.parent / f"out-{builder}"
    warnings = io.StringIO()
    app = sphinx_application.Sphinx(str(source), str(source), str(out), str(source.parent / f"doctrees-{builder}"),
                                    builder, status=io.StringIO(), warning=warnings, freshenv=True)
    app.build()
    assert app.statuscode == 0
    return out, warnings.getvalue()


def test_html_builder_writes_the_svg(project):
    out, warnings = build(project, "html")
    expected = svgfacets.render(svgfacets.load_scene(project / "figures" / "pyramids.toml"))
    images = sorted((out / "_images").glob("svgfacets-*.svg"))
    assert len(images) == 1                                 # one scene, one file, used by both pages
    assert images[0].read_text() == expected
    name = images[0].name
    index = (out / "index.html").read_text()
    assert f'<img src="_images/{name}" alt="Four pyramids" class="svgfacets" />' in index
    page = (out / "sub" / "page.html").read_text()
    title = svgfacets.load_scene(SCENE).canvas.title
    assert re.search(rf'<img src="\.\./_images/{name}" alt="{re.escape(title)}" class="svgfacets" />', page)
    lines = [line for line in warnings.splitlines() if "svgfacets" in line]
    assert len(lines) == 1, warnings
    assert "index.rst:7: WARNING: " in lines[0]             # the line of the bad directive
    assert "svgfacets: figures/bad.toml: shape[0].radius: must be > 0, got -1" in lines[0]


def test_latex_builder_writes_a_pdf(project):
    out, _ = build(project, "latex")
    pdfs = sorted(out.glob("svgfacets-*.pdf"))
    assert len(pdfs) == 1
    data = pdfs[0].read_bytes()
    assert data.startswith(b"%PDF-") and b"%%EOF" in data[-64:]
    tex = next(out.glob("*.tex")).read_text()
    assert tex.count(f"\\sphinxincludegraphics[]{{{pdfs[0].name}}}") == 2


def test_a_page_reads_only_from_the_source_folder(project):
    """A contributed page cannot draw files from outside the documentation's source
    folder: neither a scene file outside it nor a scene inside that names a file
    outside (both warnings, nothing drawn); a scene in a subfolder may read a file
    elsewhere in the source folder."""
    outside = project.parent / "outside"
    outside.mkdir()
    (outside / "h.csv").write_text("0,1\n1,2\n")
    shutil.copy(SCENE, outside / "scene.toml")
    (project / "data").mkdir()
    (project / "data" / "h.csv").write_text("0,1\n1,2\n")
    (project / "figures" / "reach.toml").write_text('[[shape]]\nkind = "grid"\ndata = "../../outside/h.csv"\n')
    (project / "figures" / "sibling.toml").write_text('[[shape]]\nkind = "grid"\ndata = "../data/h.csv"\n')
    (project / "index.rst").write_text("Figures\n=======\n\n.. svgfacets:: ../outside/scene.toml\n\n"
                                       ".. svgfacets:: figures/reach.toml\n\n.. svgfacets:: figures/sibling.toml\n")
    out, warnings = build(project, "html")
    lines = [line for line in warnings.splitlines() if "WARNING: svgfacets:" in line]
    assert len(lines) == 2, warnings
    assert "index.rst:4: WARNING: svgfacets: ../outside/scene.toml: scene: " in lines[0]
    assert "is outside the documentation's source folder" in lines[0]
    assert "index.rst:6: WARNING: svgfacets: figures/reach.toml: shape[0].data: ../../outside/h.csv: is outside" \
        in lines[1]
    # the sibling's figure and sub/page.rst's pyramids, nothing of the refused two
    assert len(list((out / "_images").glob("svgfacets-*.svg"))) == 2
