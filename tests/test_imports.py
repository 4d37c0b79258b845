"""The package's import graph: no cycles, and imports only down the layers.

Read from the source (ast), not from what happens to be imported: every
``import`` and ``from ... import`` of a svgfacets module, at module level or
inside a function. The layers, lowest first::

    base         pure arrays, checks and file reading, no scene knowledge
    description  what a scene is (shapes, scene tables)
    pipeline     the stages that draw a scene
    around       animation, and the measuring package (never imported by the renderer)
    cli          the command

A module may import its own layer or lower ones. Function-level imports of
svgfacets modules are allowed only where a cycle or a heavy optional part
must wait: the CLI's per-command imports (so that ``svgfacets --version``
loads no numpy: tests/test_startup.py) and the notebook hooks of
``Scene`` (``_repr_svg_``, ``_repr_png_``, ``_repr_mimebundle_``), which
hand the scene to :class:`svgfacets.figures.Figure`: ``figures`` imports
the renderer, which imports ``scene``; and the compiled kernels
(``hidden_kernels``, ``visibility_kernels``, ``pairs_kernels``, numba), which
``compiled.kernels`` loads only for a stage big enough to pay for them.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "svgfacets"

LAYERS = {
    "base": {"validate", "geometry", "outline", "colors", "expression", "meshtools", "meshfile", "grids", "heightfield",
             "datafile", "teapot_data", "colormaps", "colormap_tables", "values", "reads"},
    "description": {"elements", "shapes", "scene", "schema"},
    "pipeline": {"units", "facets", "projection", "lighting", "tolerance", "frame", "pairs", "compiled", "pairs_kernels", "occlusion", "ordering",
                 "visibility", "visibility_kernels", "hidden", "hidden_kernels", "shadow", "layers", "svg", "sightlines",
                 "strokes", "writer", "render", "paint",
                 "figures", "coloring", "colorbar", "translucency"},
    "around": {"animation", "measure", "testing", "batch", "sphinxext"},
    "cli": {"cli", "__main__"},
}
RANK = {name: rank for rank, layer in enumerate(LAYERS.values()) for name in layer}
#: (module, imported) pairs allowed inside functions.
LATE = {("scene", "figures"), ("compiled", "hidden_kernels"), ("compiled", "visibility_kernels"),
        ("compiled", "pairs_kernels")} | \
    {("cli", module) for layer in LAYERS.values() for module in layer}


def modules() -> dict[str, Path]:
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts:
            found[".".join(parts)] = path
    return found


def imports(name: str, path: Path):
    """``(imported module, at module level?)`` for every svgfacets import in the file."""
    tree = ast.parse(path.read_text())
    package = name.split(".")[:-1] if path.name != "__init__.py" else name.split(".")
    top_level = {id(node) for node in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
                names = [target] if node.module else [".".join(base + [a.name]) for a in node.names]
            elif (node.module or "").startswith("svgfacets"):
                names = [node.module.removeprefix("svgfacets").lstrip(".")]
            else:
                continue
            for target in names:
                yield target, id(node) in top_level
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("svgfacets."):
                    yield alias.name.removeprefix("svgfacets."), id(node) in top_level


def layer_of(module: str) -> str:
    return module.split(".")[0]


def graph():
    found = modules()
    edges = {}
    for name, path in found.items():
        targets = set()
        for target, _ in imports(name, path):
            while target and target not in found:
                target = target.rpartition(".")[0]       # `from .measure import metrics` -> measure.metrics
            if target and target != name:
                targets.add(target)
        edges[name] = targets
    return edges


def test_every_module_has_a_layer():
    missing = sorted({layer_of(m) for m in modules()} - set(RANK) - {""})
    assert not missing, f"modules with no layer in tests/test_imports.py: {missing}"


def test_imports_go_down_the_layers():
    wrong = []
    for name, path in modules().items():
        if name == "":                     # the package facade re-exports every layer
            continue
        for target, _ in imports(name, path):
            if target and layer_of(target) in RANK and RANK[layer_of(target)] > RANK[layer_of(name)]:
                if (layer_of(name), layer_of(target)) not in LATE:
                    wrong.append(f"{name} -> {target}")
    assert not wrong, "imports against the direction base <- description <- pipeline <- around <- cli: " + ", ".join(wrong)


def test_function_level_imports_only_where_they_must_wait():
    late = []
    for name, path in modules().items():
        for target, top in imports(name, path):
            if not top and target and (layer_of(name), layer_of(target)) not in LATE:
                late.append(f"{name} -> {target}")
    assert not late, "imports inside functions: " + ", ".join(late)


def test_no_import_cycles():
    edges = graph()
    for name in edges:
        edges[name] -= {t for t in edges[name] if (layer_of(name), layer_of(t)) in LATE}
        edges[name].discard("")
    state, stack, cycles = {}, [], []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for child in sorted(edges.get(node, ())):
            if state.get(child) == "open":
                cycles.append(stack[stack.index(child):] + [child])
            elif child not in state:
                visit(child)
        stack.pop()
        state[node] = "done"

    for node in sorted(edges):
        if node not in state:
            visit(node)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


@pytest.mark.parametrize("source", ["tests", "benchmarks"])
def test_tests_and_benchmarks_use_no_private_pipeline_names(source):
    """``from svgfacets.x import _name`` is an internal that outside code must not lean on."""
    private = []
    for path in sorted((PACKAGE.parent / source).glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("svgfacets"):
                private += [f"{path.name}: {node.module}.{a.name}" for a in node.names if a.name.startswith("_")]
    assert not private, private


def test_every_package_is_installed():
    """pyproject.toml lists its packages by name: a new subpackage left out of
    the list imports from a checkout but is missing from an install."""
    import tomllib
    listed = set(tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(("svgfacets",) + p.parent.relative_to(PACKAGE).parts) for p in PACKAGE.rglob("__init__.py")}
    assert found <= listed, f"packages missing from pyproject.toml: {sorted(found - listed)}"
