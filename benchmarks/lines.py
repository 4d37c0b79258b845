"""Lines over facets: the globe of issue 12 against the sphere alone, and against matplotlib.

The globe is the seed's 150 x 150 sphere with 36 meridians and 17 parallels
of 400 samples each (about 21,000 segments). Reports, in one run, the
median render times of the sphere alone and of the globe and the median of
their ratios, the two rendered in turn;
and, when matplotlib is installed, the wrong line pixels of svgfacets' and
of matplotlib's globe (``plot_surface`` plus one ``plot`` per curve)
against the same oracle: every curve sampled every 0.2 px and tested
against every facet (:func:`svgfacets.measure.oracle.seen_by_brute_force`
on a 48 x 24 sphere, which both tools draw).

    python benchmarks/lines.py [--runs 9] [--size 800]
"""

from __future__ import annotations

import argparse
import io
import statistics
import time

import numpy as np

import svgfacets
from svgfacets.measure.oracle import seen_by_brute_force
from svgfacets.measure.raster import rasterize

LINE = (0, 0, 255)


def curves(samples: int = 400):
    found = []
    for lon in np.arange(0, 360, 10):
        a = np.radians(lon)
        t = np.linspace(-np.pi / 2, np.pi / 2, samples)
        found.append(np.column_stack([np.cos(t) * np.cos(a), np.cos(t) * np.sin(a), np.sin(t)]))
    for lat in np.arange(-80, 90, 10):
        b = np.radians(lat)
        t = np.linspace(0, 2 * np.pi, samples)
        found.append(np.column_stack([np.cos(b) * np.cos(t), np.cos(b) * np.sin(t), np.full(samples, np.sin(b))]))
    return found


def scene(size: int, lines: bool, sphere=None, color="#0000ff", width=1.5):
    sphere = sphere or svgfacets.sphere()
    marks = [svgfacets.line(c, color=color, width=width) for c in curves()] if lines else []
    return svgfacets.Scene([sphere, *marks], canvas=svgfacets.Canvas(width=size, height=size, background="#ffffff"))


def interleaved(first, second, runs):
    """Median times of ``first()`` and ``second()`` run in turn ``runs`` times
    (after one warm-up each), and the median of each round's ratio: the two
    see the same load, which on a shared machine drifts between rounds."""
    first(), second()
    times = [], []
    for _ in range(runs):
        for function, found in zip((first, second), times):
            start = time.perf_counter()
            function()
            found.append(time.perf_counter() - start)
    ratios = [b / a for a, b in zip(*times)]
    return statistics.median(times[0]), statistics.median(times[1]), statistics.median(ratios)


def line_mask(image):
    """Pixels of the line colour (blue dominant)."""
    rgb = image[..., :3].astype(int)
    return (rgb[..., 2] > 150) & (rgb[..., 0] < 120) & (rgb[..., 1] < 120)


def oracle_masks(frame, size, place=None):
    """Pixels a seen line must cover and pixels no line may cover.

    Must: within 0.5 px of a sample the oracle surely sees, and farther than
    2.5 px from every sample it takes for hidden. Never: within 0.5 px of a
    surely hidden sample, and farther than 2.5 px from every sample it takes
    for seen. A sample the oracle is unsure of (a facet within 0.5 px in
    depth or in screen: a curve on the surface, the rim) is judged by
    neither mask but keeps the pixels around it from being judged against
    its best guess; the sure samples alone would leave a drawn seen line
    next to unsure samples counted as a line where none may be.
    """
    seen_px, hidden_px, maybe_seen_px, maybe_hidden_px = [], [], [], []
    for c in curves():
        length = np.linalg.norm(np.diff(frame.view.project(c), axis=0), axis=1).sum()
        t = np.linspace(0, 1, max(int(length / 0.2), 2))
        index = np.interp(t, np.linspace(0, 1, len(c)), np.arange(len(c)))
        points = c[np.floor(index).astype(int).clip(0, len(c) - 2)]
        nxt = c[np.floor(index).astype(int).clip(0, len(c) - 2) + 1]
        frac = (index - np.floor(index))[:, None]
        points = points + frac * (nxt - points)
        seen, unsure = seen_by_brute_force(frame, points, 0.5 / frame.view.zoom)
        screen = frame.view.project(points) if place is None else place(points)
        seen_px.append(screen[seen & ~unsure])
        hidden_px.append(screen[~seen & ~unsure])
        maybe_seen_px.append(screen[seen])
        maybe_hidden_px.append(screen[~seen])
    yy, xx = np.mgrid[0:size, 0:size] + 0.5
    def near(points, radius):
        mask = np.zeros((size, size), bool)
        if len(points) == 0:
            return mask
        for dx in range(-3, 4):
            for dy in range(-3, 4):
                px = np.floor(points[:, 0]).astype(int) + dx
                py = np.floor(points[:, 1]).astype(int) + dy
                ok = (px >= 0) & (px < size) & (py >= 0) & (py < size)
                d = np.hypot(px[ok] + 0.5 - points[ok, 0], py[ok] + 0.5 - points[ok, 1])
                close = d <= radius
                mask[py[ok][close], px[ok][close]] = True
        return mask
    seen, hidden = np.concatenate(seen_px), np.concatenate(hidden_px)
    maybe_seen, maybe_hidden = np.concatenate(maybe_seen_px), np.concatenate(maybe_hidden_px)
    must = near(seen, 0.5) & ~near(maybe_hidden, 2.5)
    never = near(hidden, 0.5) & ~near(maybe_seen, 2.5)
    return must, never


def matplotlib_globe(size, sphere_steps):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    frame_scene = scene(size, False, svgfacets.sphere(meridians=sphere_steps[0], parallels=sphere_steps[1]))
    frame = svgfacets.prepare(frame_scene)
    fig = plt.figure(figsize=(size / 100, size / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1], projection="3d")
    u = np.linspace(0, 2 * np.pi, sphere_steps[0] + 1)
    v = np.linspace(-np.pi / 2, np.pi / 2, sphere_steps[1] + 1)
    uu, vv = np.meshgrid(u, v)
    ax.plot_surface(np.cos(vv) * np.cos(uu), np.cos(vv) * np.sin(uu), np.sin(vv), color="#cc3333",
                    shade=True, rstride=1, cstride=1, linewidth=0, antialiased=False)
    for c in curves():
        ax.plot(c[:, 0], c[:, 1], c[:, 2], color="#0000ff", linewidth=1.5)
    ax.set_proj_type("ortho")
    ax.view_init(elev=45, azim=225)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()
    fig.canvas.draw()
    from mpl_toolkits.mplot3d import proj3d

    def place(points):
        x, y, _ = proj3d.proj_transform(points[:, 0], points[:, 1], points[:, 2], ax.get_proj())
        pixels = ax.transData.transform(np.column_stack([x, y]))
        return np.column_stack([pixels[:, 0], size - pixels[:, 1]])
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg")
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=100)
    plt.close(fig)
    from PIL import Image
    return buffer.getvalue(), np.asarray(Image.open(png).convert("RGB")), frame, place


def wrong_pixels(image, must, never):
    lines = line_mask(image)
    return int((must & ~lines).sum() + (never & lines).sum()), int(must.sum() + never.sum())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--size", type=int, default=800)
    args = parser.parse_args()
    alone, globe = scene(args.size, False), scene(args.size, True)
    segments = sum(len(c) - 1 for c in curves())
    t_alone, t_globe, ratio = interleaved(lambda: svgfacets.render(alone), lambda: svgfacets.render(globe), args.runs)
    print(f"sphere alone: {t_alone:.3f} s; globe ({segments} segments): {t_globe:.3f} s; "
          f"ratio {ratio:.2f} (median of {args.runs} interleaved rounds)")
    # Wrong line pixels on a sphere both tools can draw alike: 48 x 24 facets.
    steps = (48, 24)
    coarse = scene(args.size, True, svgfacets.sphere(meridians=steps[0], parallels=steps[1]))
    frame = svgfacets.prepare(coarse)
    must, never = oracle_masks(frame, args.size)
    text = svgfacets.render(coarse)
    wrong, checked = wrong_pixels(rasterize(text), must, never)
    print(f"svgfacets: {wrong} wrong line pixels of {checked} judged; {len(text):,} bytes")
    try:
        start = time.perf_counter()
        mpl_text, mpl_image, mpl_frame, place = matplotlib_globe(args.size, steps)
        t_mpl = time.perf_counter() - start
    except ImportError:
        print("matplotlib: not installed")
        return
    must, never = oracle_masks(mpl_frame, args.size, place)     # the same visibility, at matplotlib's pixels
    wrong, checked = wrong_pixels(mpl_image, must, never)
    print(f"matplotlib: {wrong} wrong line pixels of {checked} judged; {len(mpl_text):,} bytes; {t_mpl:.2f} s "
          "(judged at matplotlib's own projection of the same samples)")


if __name__ == "__main__":
    main()
