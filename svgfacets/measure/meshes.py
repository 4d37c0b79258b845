"""Hard meshes, generated in code: non-convex, open, crowded, interpenetrating.

Each ``*_scene()`` returns a :class:`svgfacets.Scene` on a small canvas
(180 px by default) built with :func:`svgfacets.mesh` from triangles, well
under 5k triangles, deterministic (seeded noise). ``SCENES`` names them all;
``triangles(scene)`` counts a scene's triangles. Shared by
tests/test_seams_meshes.py and benchmarks/real_models.py.
"""

from __future__ import annotations

import numpy as np

import svgfacets

SIZE = 180


# --------------------------------------------------------------------------- building blocks

def grid_faces(rows: int, columns: int, wrap_columns: bool = True, wrap_rows: bool = False) -> np.ndarray:
    """Triangles of a ``rows`` x ``columns`` vertex grid (vertex ``r * columns + c``),
    two per cell, counter-clockwise when rows run along +u and columns along +v."""
    r_stop = rows if wrap_rows else rows - 1
    c_stop = columns if wrap_columns else columns - 1
    r, c = np.meshgrid(np.arange(r_stop), np.arange(c_stop), indexing="ij")
    r, c = r.ravel(), c.ravel()
    r1, c1 = (r + 1) % rows, (c + 1) % columns
    a, b, d, e = r * columns + c, r1 * columns + c, r1 * columns + c1, r * columns + c1
    return np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, e], 1)])


def tube(curve: np.ndarray, radius: float, around: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed tube of ``around`` sides along a closed ``curve`` (n, 3): vertices, triangles.

    The frame is the curve's normal plane, its reference turned along by
    projection (rotation-minimising, closed up by spreading the mismatch).
    """
    n = len(curve)
    tangent = np.roll(curve, -1, axis=0) - np.roll(curve, 1, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normals = np.zeros_like(curve)
    start = np.cross(tangent[0], [0.0, 0.0, 1.0])
    if np.linalg.norm(start) < 1e-6:
        start = np.cross(tangent[0], [1.0, 0.0, 0.0])
    normals[0] = start / np.linalg.norm(start)
    for i in range(1, n):
        v = normals[i - 1] - (normals[i - 1] @ tangent[i]) * tangent[i]
        normals[i] = v / np.linalg.norm(v)
    # The frame comes back turned by some angle: spread the turn along the curve.
    last = normals[-1] - (normals[-1] @ tangent[0]) * tangent[0]
    last /= np.linalg.norm(last)
    twist = np.arctan2(np.cross(last, normals[0]) @ tangent[0], last @ normals[0])
    binormals = np.cross(tangent, normals)
    turn = twist * np.arange(n) / n
    normals, binormals = (np.cos(turn)[:, None] * normals + np.sin(turn)[:, None] * binormals,
                          -np.sin(turn)[:, None] * normals + np.cos(turn)[:, None] * binormals)
    angle = 2 * np.pi * np.arange(around) / around
    ring = np.cos(angle)[None, :, None] * normals[:, None] + np.sin(angle)[None, :, None] * binormals[:, None]
    vertices = (curve[:, None] + radius * ring).reshape(-1, 3)
    faces = grid_faces(n, around, wrap_columns=True, wrap_rows=True)
    return vertices, outward(vertices, faces, curve.repeat(around, axis=0))


def outward(vertices, faces, inner_points) -> np.ndarray:
    """Faces turned counter-clockwise seen from outside: normal away from ``inner_points`` (per vertex)."""
    corners = vertices[faces]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    away = corners.mean(axis=1) - inner_points[faces].mean(axis=1)
    flip = (normal * away).sum(axis=1) < 0
    faces = faces.copy()
    faces[flip] = faces[flip][:, ::-1]
    return faces


def subdivided_box(half, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed box ``[-half, half]`` with each face cut into ``steps`` x ``steps`` cells."""
    half = np.asarray(half, dtype=float)
    t = np.linspace(-1.0, 1.0, steps + 1)
    u, v = np.meshgrid(t, t, indexing="ij")
    vertices, faces = [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            points = np.zeros((steps + 1, steps + 1, 3))
            others = [a for a in range(3) if a != axis]
            points[..., axis] = sign
            points[..., others[0]] = u
            points[..., others[1]] = v
            base = sum(len(p) for p in vertices)
            vertices.append(points.reshape(-1, 3) * half)
            faces.append(grid_faces(steps + 1, steps + 1, wrap_columns=False) + base)
    vertices, faces = np.concatenate(vertices), np.concatenate(faces)
    return vertices, outward(vertices, faces, np.zeros_like(vertices))


def torus_vertices(major: float, minor: float, steps=(48, 16)) -> tuple[np.ndarray, np.ndarray]:
    """A closed torus about the z axis, as triangles."""
    theta = 2 * np.pi * np.arange(steps[0]) / steps[0]
    circle = np.stack([major * np.cos(theta), major * np.sin(theta), np.zeros_like(theta)], axis=1)
    return tube(circle, minor, steps[1])


def rotated(vertices, degrees_x=0.0, degrees_y=0.0, degrees_z=0.0, shift=(0.0, 0.0, 0.0)) -> np.ndarray:
    x, y, z = np.radians([degrees_x, degrees_y, degrees_z])
    rx = np.array([[1, 0, 0], [0, np.cos(x), -np.sin(x)], [0, np.sin(x), np.cos(x)]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rz = np.array([[np.cos(z), -np.sin(z), 0], [np.sin(z), np.cos(z), 0], [0, 0, 1]])
    return vertices @ (rz @ ry @ rx).T + np.asarray(shift)


def _scene(shapes, size=SIZE, **scene) -> svgfacets.Scene:
    return svgfacets.Scene(shapes, canvas=svgfacets.Canvas(width=size, height=size, margin=8), **scene)


# --------------------------------------------------------------------------- the hard meshes

def torus_knot_scene(size=SIZE, p=2, q=3, along=160, around=10) -> svgfacets.Scene:
    """A (2, 3) torus knot tube: closed, non-convex, the tube passing in front of itself."""
    t = 2 * np.pi * np.arange(along) / along
    r = 2.0 + np.cos(q * t)
    curve = np.stack([r * np.cos(p * t), r * np.sin(p * t), -np.sin(q * t)], axis=1)
    vertices, faces = tube(curve, 0.45, around)
    return _scene([svgfacets.mesh(vertices, faces, closed=True, ramp="gold")], size)


def open_noisy_sphere_scene(size=SIZE, meridians=64, parallels=32, seed=11) -> svgfacets.Scene:
    """A sphere displaced by seeded smooth noise, its bottom cap cut off: open, two-sided.

    Seen from above, the inside shows through the hole only at grazing
    angles; the bumps fold the surface over itself near the silhouette.
    """
    rng = np.random.default_rng(seed)
    lat = np.linspace(-0.55 * np.pi / 2, np.pi / 2, parallels)[:-1]     # no pole row at the top
    lon = 2 * np.pi * np.arange(meridians) / meridians
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    direction = np.stack([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)], axis=-1)
    waves = [(rng.normal(size=3) * 3.0, rng.uniform(0, 2 * np.pi)) for _ in range(12)]

    def displaced(d):
        bumps = sum(np.sin(d @ k + phase) for k, phase in waves) / len(waves)
        return d * (1.0 + 0.6 * bumps)[..., None]

    vertices = displaced(direction).reshape(-1, 3)
    faces = grid_faces(len(lat), meridians, wrap_columns=True)
    top = len(vertices)
    vertices = np.concatenate([vertices, displaced(np.array([[0.0, 0.0, 1.0]]))])
    last = (len(lat) - 1) * meridians
    cap = np.stack([last + np.arange(meridians), last + (np.arange(meridians) + 1) % meridians,
                    np.full(meridians, top)], axis=1)
    faces = np.concatenate([faces, cap])
    faces = outward(vertices, faces, np.zeros_like(vertices))
    return _scene([svgfacets.mesh(vertices, faces, closed=False, ramp="blue")], size)


def wavy_cylinder_scene(size=SIZE, around=120, along=20, alpha=6.0) -> svgfacets.Scene:
    """A finely tessellated open cylinder with a wavy wall, seen nearly edge-on
    (eye ``alpha`` degrees above the horizon): its top rim and its sides
    crowd many thin facets into a few pixels."""
    theta = 2 * np.pi * np.arange(around) / around
    z = np.linspace(-1.0, 1.0, along)
    zz, tt = np.meshgrid(z, theta, indexing="ij")
    radius = 1.0 + 0.12 * np.sin(9 * tt) * np.cos(2.5 * zz)
    vertices = np.stack([radius * np.cos(tt), radius * np.sin(tt), zz], axis=-1).reshape(-1, 3)
    faces = grid_faces(along, around, wrap_columns=True)
    axis = np.stack([np.zeros_like(zz), np.zeros_like(zz), zz], axis=-1).reshape(-1, 3)
    faces = outward(vertices, faces, axis)
    return _scene([svgfacets.mesh(vertices, faces, closed=False, ramp="green")], size,
                  camera=svgfacets.Camera(alpha=alpha))


def crossing_boxes_scene(size=SIZE, steps=6) -> svgfacets.Scene:
    """Two closed boxes passing through each other (faces cut into a grid)."""
    a_vertices, a_faces = subdivided_box((1.2, 0.5, 0.5), steps)
    b_vertices, b_faces = subdivided_box((0.45, 0.45, 1.1), steps)
    b_vertices = rotated(b_vertices, 25.0, 0.0, 35.0, shift=(0.2, 0.0, 0.1))
    return _scene([svgfacets.mesh(a_vertices, a_faces, closed=True, ramp="red"),
                   svgfacets.mesh(b_vertices, b_faces, closed=True, ramp="gray")], size)


def crossing_tori_scene(size=SIZE) -> svgfacets.Scene:
    """Two closed tori about one centre, one turned 70 degrees: they cut through each other."""
    a_vertices, a_faces = torus_vertices(1.0, 0.3, (48, 16))
    b_vertices, b_faces = torus_vertices(1.0, 0.3, (48, 16))
    b_vertices = rotated(b_vertices, 70.0, 0.0, 20.0, shift=(0.3, 0.0, 0.0))
    return _scene([svgfacets.mesh(a_vertices, a_faces, closed=True, ramp="red"),
                   svgfacets.mesh(b_vertices, b_faces, closed=True, ramp="blue")], size)


SCENES = {
    "torus_knot": torus_knot_scene,
    "open_noisy_sphere": open_noisy_sphere_scene,
    "wavy_cylinder": wavy_cylinder_scene,
    "crossing_boxes": crossing_boxes_scene,
    "crossing_tori": crossing_tori_scene,
}


def triangles(scene: svgfacets.Scene) -> int:
    return sum(len(shape.faces) for shape in scene.shapes)
