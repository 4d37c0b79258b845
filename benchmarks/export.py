"""PNG and PDF export: svgfacets' painter, cairosvg of the SVG, and matplotlib's ``savefig``, in one run.

Run from the repository root::

    pip install '.[bench]'                         # matplotlib
    PYTHONPATH=. python benchmarks/export.py       # about a minute on 2 cores
    PYTHONPATH=. python benchmarks/export.py --runs 9 --size 80

The figure is issue 23's: a lit 80 x 80 data grid coloured by its values
(``Z = sin(X) cos(Y)``, viridis, a colour bar) at 800 x 600 px. For each
round (after one warm-up), in turn: svgfacets' render to SVG text; the
render written as PNG and as PDF (``render(scene, "x.png")``: the picture
painted with cairo, :mod:`svgfacets.paint`); the same SVG text converted by
cairosvg (what ``render`` did before the painter); matplotlib's
``plot_surface`` of the same cells, coloured by the same values, with a
colour bar, ``savefig`` as PNG (100 dpi) and PDF. Medians of the rounds,
and the file sizes.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

import svgfacets
from svgfacets.writer import encode


def data(size: int):
    x = np.linspace(-3.0, 3.0, size)
    X, Y = np.meshgrid(x, x)
    return x, X, Y, np.sin(X) * np.cos(Y)


def svgfacets_scene(x, Z):
    return svgfacets.Scene([svgfacets.grid(z=Z, x=x, y=x, color_by="values", values=Z, colormap="viridis",
                                           lit=True)],
                           canvas=svgfacets.Canvas(width=800, height=600), colorbar=svgfacets.Colorbar())


def matplotlib_save(X, Y, Z, path):
    from matplotlib import cm
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 6), dpi=100)
    ax = fig.add_subplot(projection="3d")
    colours = cm.viridis(Normalize()(Z))
    surface = ax.plot_surface(X, Y, Z, rcount=Z.shape[0], ccount=Z.shape[1], facecolors=colours, shade=True,
                              linewidth=0, antialiased=True)
    fig.colorbar(cm.ScalarMappable(Normalize(Z.min(), Z.max()), cm.viridis), ax=ax)
    del surface
    fig.savefig(path)


def timed(job) -> float:
    started = time.perf_counter()
    job()
    return time.perf_counter() - started


def main() -> None:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--runs", type=int, default=7)
    options.add_argument("--size", type=int, default=80)
    args = options.parse_args()
    x, X, Y, Z = data(args.size)
    scene = svgfacets_scene(x, Z)
    folder = Path(tempfile.mkdtemp())
    text = svgfacets.render(scene)
    jobs = {
        "svgfacets: render (SVG text)": lambda: svgfacets.render(scene),
        "svgfacets: render to PNG (painted)": lambda: svgfacets.render(scene, folder / "a.png"),
        "svgfacets: render to PDF (painted)": lambda: svgfacets.render(scene, folder / "a.pdf"),
        "cairosvg: the SVG to PNG": lambda: encode(text, ".png"),
        "cairosvg: the SVG to PDF": lambda: encode(text, ".pdf"),
        "matplotlib: plot_surface + savefig PNG": lambda: matplotlib_save(X, Y, Z, folder / "m.png"),
        "matplotlib: plot_surface + savefig PDF": lambda: matplotlib_save(X, Y, Z, folder / "m.pdf"),
    }
    times = {name: [] for name in jobs}
    for round_ in range(args.runs + 1):
        for name, job in jobs.items():
            seconds = timed(job)
            if round_:
                times[name].append(seconds)
    median = {name: statistics.median(values) for name, values in times.items()}
    render = median["svgfacets: render (SVG text)"]
    print(f"{args.size} x {args.size} grid coloured by value, lit, colour bar, 800 x 600; {args.runs} rounds, medians\n")
    print("| job | median | / render |")
    print("|---|---|---|")
    for name, value in median.items():
        print(f"| {name} | {value:.3f} s | {value / render:.2f}x |")
    sizes = {"SVG": len(text.encode()), "svgfacets PDF": (folder / "a.pdf").stat().st_size,
             "cairosvg PDF": len(encode(text, ".pdf")), "matplotlib PDF": (folder / "m.pdf").stat().st_size,
             "svgfacets PNG": (folder / "a.png").stat().st_size, "matplotlib PNG": (folder / "m.png").stat().st_size}
    print("\n" + ", ".join(f"{name} {size:,} bytes" for name, size in sizes.items()))
    for kind in ("PNG", "PDF"):
        ours = median[f"svgfacets: render to {kind} (painted)"]
        theirs = median[f"matplotlib: plot_surface + savefig {kind}"]
        print(f"{kind}: svgfacets {ours:.3f} s (writing {ours - render:.3f} s), cairosvg path "
              f"{render + median[f'cairosvg: the SVG to {kind}']:.3f} s, matplotlib {theirs:.3f} s: "
              f"matplotlib / svgfacets {theirs / ours:.2f}x")


if __name__ == "__main__":
    main()
