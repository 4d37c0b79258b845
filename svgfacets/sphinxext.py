"""Sphinx: ``.. svgfacets:: scene.toml`` draws a scene file into a document.

In ``conf.py``: ``extensions = ["svgfacets.sphinxext"]`` (Sphinx is in the
``docs`` extra: ``pip install 'svgfacets[docs]'``). Then::

    .. svgfacets:: figures/torus.toml
       :alt: A torus and its shadow

The path is relative to the document, or to the source folder when it starts
with ``/`` (as for Sphinx's ``image`` directive). The scene file, and every
file it names, must lie in the documentation's source folder (symlinks
resolved): a contributed page cannot draw files from elsewhere. The scene is read and
rendered when the document is read, so a bad scene is a Sphinx warning
naming the document's line and the scene's one-line error, and the document
is read again when the scene file changes. HTML builders get the SVG, as
``<img>`` (an ``<img>`` keeps each figure's ids and styles to itself), LaTeX
gets a PDF of it (through cairosvg); both are written atomically into the
build's image folder under a name derived from the SVG's bytes, so an
unchanged scene gives the same file. Text, man and Texinfo builders show the
alt text.
"""

from __future__ import annotations

import hashlib
import os
import posixpath
from pathlib import Path
from xml.sax.saxutils import quoteattr

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

from . import __version__, reads
from .render import render
from .scene import load_scene
from .validate import SceneError
from .writer import encode, write_atomic


class svgfacets_figure(nodes.General, nodes.Inline, nodes.Element):
    """A rendered scene: ``svg`` (the SVG text), ``alt``, ``classes``."""


class SvgfacetsDirective(SphinxDirective):
    """``.. svgfacets:: scene.toml`` with ``:alt:`` and ``:class:``."""

    required_arguments = 1
    has_content = False
    option_spec = {"alt": directives.unchanged, "class": directives.class_option}

    def run(self) -> list[nodes.Node]:
        relative, absolute = self.env.relfn2path(self.arguments[0], self.env.docname)
        self.env.note_dependency(relative)
        source = Path(self.env.srcdir)
        try:
            # a contributed page may name any scene: it and its files are read from the source folder only
            reads.confined(absolute, "scene", None, (Path(os.path.realpath(source)),),
                           place="the documentation's source folder")
            scene = load_scene(absolute, allow_read=[source])
            svg = render(scene)
        except SceneError as error:
            return [self.state.document.reporter.warning(
                f"svgfacets: {self.arguments[0]}: {error.key}: {error.message}", line=self.lineno)]
        node = svgfacets_figure(svg=svg, alt=self.options.get("alt", scene.canvas.title),
                                classes=["svgfacets", *self.options.get("class", [])])
        self.set_source_info(node)
        return [node]


def _write(translator, node, suffix: str) -> str:
    """Write the figure as ``suffix`` into the build's image folder (once); its URI for the document."""
    svg = node["svg"]
    name = f"svgfacets-{hashlib.sha256(svg.encode()).hexdigest()[:16]}{suffix}"
    target = Path(translator.builder.outdir) / translator.builder.imagedir / name
    if not target.is_file():
        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(target, encode(svg, suffix))
    return posixpath.join(translator.builder.imgpath, name)


def visit_html(self, node) -> None:
    uri = _write(self, node, ".svg")
    classes = " ".join(node["classes"])
    self.body.append(f'<img src={quoteattr(uri)} alt={quoteattr(node["alt"])} class={quoteattr(classes)} />')
    raise nodes.SkipNode


def visit_latex(self, node) -> None:
    uri = _write(self, node, ".pdf")
    self.body.append("\n\\sphinxincludegraphics[]{%s}\n" % uri)
    raise nodes.SkipNode


def visit_text(self, node) -> None:
    self.add_text(f"[figure: {node['alt']}]")
    raise nodes.SkipNode


def visit_man(self, node) -> None:
    self.body.append(f"[figure: {node['alt']}]")
    raise nodes.SkipNode


def setup(app) -> dict:
    app.add_node(svgfacets_figure, html=(visit_html, None), latex=(visit_latex, None),
                 text=(visit_text, None), man=(visit_man, None), texinfo=(visit_man, None))
    app.add_directive("svgfacets", SvgfacetsDirective)
    return {"version": __version__, "parallel_read_safe": True, "parallel_write_safe": True}
