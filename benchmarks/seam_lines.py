"""Lines and outlines on parametric surfaces across welded seams (issue 22, item 6).

    python benchmarks/seam_lines.py          # ~15 s; imports the svgfacets on the path

For curves drawn exactly on a Moebius strip (parametrised from 0 and from
pi), a torus (wound outwards and inwards) and a sphere (both ways), their
seams in view, it prints the hidden fraction of the curve as
``svgfacets.sightlines.cut`` draws it (a line's default snap, 0.25 px) and
as a ray cast at the true surface finds it (the strip as a ruled surface
``C(u) + v D(u)``, the torus by its quartic along the ray, the sphere by
``P . e``), and the fraction of judged samples where they disagree (judged:
off the curve's own contour band ``|n . e| < 0.15`` and 1.5 px from a change
of the ray cast's answer). Then the Moebius strip's ``edges = "outline"`` and
``"creases"``: how many edges, and how many of them run along the welded seam.
Canvas 400 x 300, the default camera, gallery/31-moebius.toml's rotation.
"""
import numpy as np
import svgfacets as sf
from svgfacets import sightlines
from svgfacets.geometry import rotation


def moebius_S(u, v):
    return np.stack([(1 + v / 2 * np.cos(u / 2)) * np.cos(u), (1 + v / 2 * np.cos(u / 2)) * np.sin(u),
                     v / 2 * np.sin(u / 2)], -1)


def moebius_hidden(points, rot, eye, eps, half=0.8):
    """Analytic ray cast on the Moebius strip C(u) + v D(u), |v| <= half (a ruled surface):
    the ray P + s e meets ruling u where det[C(u) - P, D(u), e] = 0."""
    R = rotation(rot)
    u = np.linspace(0, 2 * np.pi, 20001)

    def parts(u):
        return moebius_S(u, 0 * u) @ R.T, (moebius_S(u, 0 * u + 1) - moebius_S(u, 0 * u)) @ R.T

    def f(u, P):
        C, D = parts(u)
        return np.einsum("...i,...i->...", np.cross(C - P, D), eye)

    hidden = np.zeros(len(points), bool)
    for i in range(0, len(points), 50):
        P = points[i:i + 50, None, :]
        val = f(u[None, :], P)
        k, j = np.nonzero(np.sign(val[:, 1:]) != np.sign(val[:, :-1]))
        lo, hi, Pk = u[j], u[j + 1], P[k, 0]
        flo = f(lo, Pk)
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            fm = f(mid, Pk)
            same = np.sign(fm) == np.sign(flo)
            lo, hi, flo = np.where(same, mid, lo), np.where(same, hi, mid), np.where(same, fm, flo)
        C, D = parts(0.5 * (lo + hi))
        M = np.stack([D, -np.broadcast_to(eye, D.shape)], -1)            # C + v D = P + s e
        v, s = np.einsum("nij,nj->ni", np.linalg.pinv(M), Pk - C).T
        hit = (np.abs(v) <= half) & (s > eps)
        np.logical_or.at(hidden, i + k[hit], True)
    return hidden


def torus_S(u, v):
    return np.stack([(1 + 0.4 * np.cos(v)) * np.cos(u), (1 + 0.4 * np.cos(v)) * np.sin(u), 0.4 * np.sin(v)], -1)


def torus_hidden(points, rot, eye, eps, big=1.0, small=0.4):
    """The torus's quartic along ``P + s e`` (local frame): a real root beyond ``eps``
    (the eigenvalues of its companion matrix)."""
    turn = rotation(rot)
    p, e = points @ turn, np.asarray(eye, float) @ turn
    b = p @ e
    c = np.einsum("ij,ij->i", p, p) + big ** 2 - small ** 2
    a3, a2 = 4 * b, 4 * b * b + 2 * c - 4 * big ** 2 * (e[0] ** 2 + e[1] ** 2)
    a1 = 4 * b * c - 8 * big ** 2 * (p[:, 0] * e[0] + p[:, 1] * e[1])
    a0 = c * c - 4 * big ** 2 * (p[:, 0] ** 2 + p[:, 1] ** 2)
    companion = np.zeros((len(p), 4, 4))
    companion[:, 0] = -np.stack([a3, a2, a1, a0], axis=1)
    companion[:, [1, 2, 3], [0, 1, 2]] = 1.0
    roots = np.linalg.eigvals(companion)
    return np.any((np.abs(roots.imag) < 1e-7) & (roots.real > eps), axis=1)


def sphere_S(u, v):
    return np.stack([np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)], -1)


def sphere_hidden(points, rot, eye, eps):
    return points @ eye < -eps          # the unit sphere about the origin: its far hemisphere


def run(name, shape, S, uv, oracle, size=(400, 300), snap=0.25, band=0.15):
    """Renderer vs oracle at the curve's points S(u, v) (world: rotated as the shape), judged
    away (1.5 px) from a change of the oracle's answer and off the curve's own silhouette
    band (|n . e| < band, where the tessellated outline may differ from the true one)."""
    scene = sf.Scene([shape], canvas=sf.Canvas(width=size[0], height=size[1]))
    frame = sf.prepare(scene)
    view = frame.view
    R = rotation(shape.rotate)
    u, v = uv
    pts = S(u, v) @ R.T
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    pieces = sightlines.cut(segs, snap, frame, smooth=True)
    order = np.lexsort((pieces.t0, pieces.segment))
    key = pieces.segment[order] + pieces.t0[order] / 2
    got_hidden = ~pieces.seen[order][np.searchsorted(key, np.arange(len(segs)), side="right") - 1]
    seglen = np.linalg.norm(view.project(segs[:, 1]) - view.project(segs[:, 0]), axis=1)
    start = segs[:, 0]                      # each segment's start: a point of the curve, on the surface
    exp_hidden = oracle(start, shape.rotate, view.eye, 0.05 / view.zoom)
    h = 1e-6
    du = (S(u + h, v) - S(u - h, v)) @ R.T
    dv = (S(u, v + h) - S(u, v - h)) @ R.T
    normal = np.cross(du, dv)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    facing = np.abs(normal[:-1] @ view.eye)
    scr = view.project(start)
    judged = facing > band
    for c in np.flatnonzero(exp_hidden[1:] != exp_hidden[:-1]):
        judged &= np.linalg.norm(scr - 0.5 * (scr[c] + scr[c + 1]), axis=1) > 1.5
    ren = (got_hidden * seglen).sum() / seglen.sum()
    ora = (exp_hidden * seglen).sum() / seglen.sum()
    wrong = judged & (got_hidden != exp_hidden)
    print(f"{name:46s} renderer hidden {ren:6.1%}  ray cast {ora:6.1%}  "
          f"disagree {(wrong * seglen).sum() / seglen.sum():6.1%}  ({wrong.sum()} of {judged.sum()} judged)")
    return ren, ora, wrong


MOEBIUS = dict(x="(1 + v/2*cos(u/2)) * cos(u)", y="(1 + v/2*cos(u/2)) * sin(u)", z="v/2*sin(u/2)")


def seam_edges(strip, mode):
    """(edges drawn, edges with both ends on the welded row u = start) of the strip's ``mode`` edges."""
    from dataclasses import replace
    from svgfacets.strokes import edge_strokes
    shape = replace(strip, edges=mode)
    frame = sf.prepare(sf.Scene([shape], canvas=sf.Canvas(width=400, height=300)))
    ends = edge_strokes(frame, 0, "#000000").points.reshape(-1, 2, 3)
    seam = moebius_S(np.full(7, shape.u[0]), np.linspace(-0.8, 0.8, 7)) @ rotation(shape.rotate).T
    on = np.linalg.norm(ends[:, :, None] - seam[None, None], axis=-1).min(axis=2) < 1e-9
    return len(ends), int(np.all(on, axis=1).sum())


if __name__ == "__main__":
    rot = (35, 0, -60)
    for u0 in (0.0, np.pi):
        strip = sf.parametric(**MOEBIUS, u=(u0, u0 + 2 * np.pi), v=(-0.8, 0.8), resolution=(72, 6), rotate=rot)
        t = np.linspace(0, 2 * np.pi, 1441)
        run(f"moebius u=[{u0:.2f}, +2pi]: centre v=0", strip, moebius_S, (t, 0 * t), moebius_hidden)
        t = np.linspace(0, 4 * np.pi, 2881)
        run(f"moebius u=[{u0:.2f}, +2pi]: v=0.4 twice round", strip, moebius_S,
            (t, np.where(t < 2 * np.pi, 0.4, -0.4)), moebius_hidden)
    for u0 in (0.0, np.pi):
        strip = sf.parametric(**MOEBIUS, u=(u0, u0 + 2 * np.pi), v=(-0.8, 0.8), resolution=(72, 6), rotate=rot)
        for mode in ("outline", "creases"):
            total, along = seam_edges(strip, mode)
            print(f"moebius u=[{u0:.2f}, +2pi]: edges = {mode!r:10s} {total} edges, {along} along the seam")
    s = np.linspace(0, 2 * np.pi, 1441)
    trot = (0, 0, 200)
    for wound, spec, resolution in (
            ("outward", dict(x="(1 + 0.4*cos(v))*cos(u)", y="(1 + 0.4*cos(v))*sin(u)", z="0.4*sin(v)"), (48, 24)),
            ("inward", dict(x="(1 + 0.4*cos(u))*cos(v)", y="(1 + 0.4*cos(u))*sin(v)", z="0.4*sin(u)"), (24, 48))):
        torus = sf.parametric(**spec, resolution=resolution, rotate=trot)
        for name, (a, b) in {"around the axis, inner equator": (s, np.pi + 0 * s),
                             "around the axis, tube angle 2.2": (s, 2.2 + 0 * s),
                             "around the tube at the seam": (0 * s, s), "(2,3) knot": (2 * s, 3 * s)}.items():
            run(f"torus {wound}: {name}", torus, torus_S, (a, b), torus_hidden)
    srot = (0, 0, 225)
    for wound, spec in (("outward", dict(x="cos(u)*cos(v)", y="sin(u)*cos(v)", z="sin(v)")),
                        ("inward", dict(x="cos(u)*cos(v)", y="-sin(u)*cos(v)", z="sin(v)"))):
        sph = sf.parametric(**spec, u=(0, "2*pi"), v=("-pi/2", "pi/2"), resolution=(36, 18), rotate=srot)
        for name, (lon, lat) in {"parallel 20": (s, np.radians(20) + 0 * s),
                                 "meridian at the seam": (0 * s, s - np.pi / 2),
                                 "parallel -60": (s, np.radians(-60) + 0 * s)}.items():
            run(f"sphere {wound}: {name}", sph, sphere_S, (lon, lat), sphere_hidden)
