"""A 200 x 200 data surface drawn by svgfacets and by matplotlib's ``plot_surface``, in one run.

Run from the repository root::

    pip install '.[bench]'                   # matplotlib (optional)
    PYTHONPATH=. python benchmarks/data_surface.py            # ~1 minute on 2 cores
    PYTHONPATH=. python benchmarks/data_surface.py --runs 5 --size 200

Both draw the same data: ``Z = sin(X) cos(Y) exp(-(X^2 + Y^2) / 8)`` on
``X, Y = numpy.meshgrid(x, y)``, ``x`` and ``y`` 200 values from -3 to 3,
so 199 x 199 cells, as an 800 x 600 px SVG. svgfacets renders
``grid(z=Z, x=x, y=y)`` (``svgfacets.surface`` with an array ``z``: two-sided,
the exact order). matplotlib draws ``plot_surface(X, Y, Z, rcount=200,
ccount=200)`` (every cell: the defaults would draw only 50 x 50) with its
own shading (``shade=True``, a solid colour), axes off, an orthographic
view from the same side (elevation 45, azimuth -135), 8 x 6 in at 100 dpi,
and ``savefig(format="svg")``.

Times are the medians of ``--runs`` interleaved rounds after one warm-up
round (``svgfacets.measure.timing``); each round renders with both once.
Prints the two medians, their ratio and the bytes of each SVG.
"""

from __future__ import annotations

import argparse
import io
import statistics

import numpy as np

import svgfacets
from svgfacets.measure.bench import machine
from svgfacets.measure.timing import samples


def data(size: int):
    x = np.linspace(-3.0, 3.0, size)
    y = np.linspace(-3.0, 3.0, size)
    X, Y = np.meshgrid(x, y)
    return x, y, X, Y, np.sin(X) * np.cos(Y) * np.exp(-(X ** 2 + Y ** 2) / 8)


def svgfacets_job(x, y, Z):
    scene = svgfacets.Scene([svgfacets.surface(z=Z, x=x, y=y, ramp="blue")],
                            canvas=svgfacets.Canvas(width=800, height=600))
    return lambda: svgfacets.render(scene)


def matplotlib_job(X, Y, Z):
    from matplotlib.figure import Figure

    def run():
        fig = Figure(figsize=(8, 6), dpi=100)
        ax = fig.add_axes((0, 0, 1, 1), projection="3d")
        ax.plot_surface(X, Y, Z, rcount=Z.shape[0], ccount=Z.shape[1], color="tab:blue", shade=True,
                        linewidth=0, antialiased=True)
        ax.set_proj_type("ortho")
        ax.view_init(elev=45, azim=-135)
        ax.set_axis_off()
        buffer = io.StringIO()
        fig.savefig(buffer, format="svg")
        return buffer.getvalue()
    return run


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="timed rounds (default 5)")
    parser.add_argument("--size", type=int, default=200, help="values along x and along y (default 200)")
    args = parser.parse_args(argv)
    x, y, X, Y, Z = data(args.size)
    jobs = {"svgfacets": svgfacets_job(x, y, Z)}
    try:
        import matplotlib
        jobs["matplotlib"] = matplotlib_job(X, Y, Z)
        version = matplotlib.__version__
    except ImportError:
        version = None
    sizes = {name: len(job().encode("utf-8")) for name, job in jobs.items()}
    times = {name: statistics.median(values) for name, values in samples(jobs, args.runs, warm_up=False).items()}
    cells = (args.size - 1) ** 2
    print(f"# A {args.size} x {args.size} data surface ({cells:,} cells), 800 x 600 px SVG")
    print(f"\n{machine()}; median of {args.runs} interleaved rounds after a warm-up\n")
    print("| renderer | median time | SVG bytes |")
    print("|---|---|---|")
    print(f"| svgfacets {svgfacets.__version__} | {times['svgfacets']:,.0f} ms | {sizes['svgfacets']:,} |")
    if version is None:
        print("\nmatplotlib is not installed (pip install '.[bench]'): no comparison")
        return
    print(f"| matplotlib {version} plot_surface | {times['matplotlib']:,.0f} ms | {sizes['matplotlib']:,} |")
    print(f"\nmatplotlib / svgfacets: {times['matplotlib'] / times['svgfacets']:.2f}x the time, "
          f"{sizes['matplotlib'] / sizes['svgfacets']:.2f}x the bytes")


if __name__ == "__main__":
    main()
