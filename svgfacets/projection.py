"""The seed's parallel projection, generalised to any azimuth, and a perspective camera.

With ``alpha`` the eye's angle above the horizontal and ``azimuth`` the
direction (from +x towards +y) of the horizontal direction towards the eye,
the eye vector, screen right and screen up are::

    eye   = ( cos a cos z,  cos a sin z, sin a)
    right = (-sin z,        cos z,       0    )
    up    = (-sin a cos z, -sin a sin z, cos a)

For the seed's view (azimuth 225) these give exactly its formulas
``xe = xorig + A (x - y)`` and ``ye = yorig - B (x + y) - C z`` with
``A = zoom / sqrt 2``, ``B = zoom sin(alpha) / sqrt 2`` and
``C = zoom cos(alpha)``; and ``depth = -eye . p`` is the seed's
``dist = x + y - c z`` times ``cos(alpha) / sqrt 2`` (larger = farther).

Perspective
-----------
The eye is the point ``E = target + D eye`` (``D`` the distance). A point
``p`` at depth ``d = (p - target) . eye`` along the eye vector (measured
from the target), with right and up coordinates ``r`` and ``u`` (also
from the target), lands at::

    origin + zoom * D / (D - d) * (r, -u)

so the plane through the target keeps ``zoom`` px per unit. The pipeline
does not project centrally anywhere: :meth:`View.warp` maps the world
into a *view space* where the perspective view is the parallel one::

    warp(p) = target + w (p - target),   w = D / (D - d)

a projective map (``(x / h, y / h, z / h)`` with ``h = (D - d) / D``
affine in ``p``): planes stay planes, segments stay straight, every ray
from the eye becomes a line along ``eye``, the order along it is kept
(``d w`` grows with ``d``) and orientation too (the Jacobian's
determinant is ``w ** 4``). The plane through the target stays where it
is. :func:`svgfacets.frame.prepare` stores the facets in view space, and
every stage after it (culling by the view-space normal, which is "facing
the eye point"; pairs, the exact order and its depth planes, the
occlusion pre-pass, hidden polygons, silhouettes) works unchanged on a
parallel view of it. For a parallel camera view space is the world and
:meth:`View.warp` the identity (the same array back).

The contract for any stage that brings more world geometry in (the
ground, the cast shadow, lines): clip it at the near plane first, then
warp it, then project it with :meth:`View.project`:

* polygons ``(n, k, 3)``: ``view.in_view(polygons)`` gives the view-space
  parts in front of the near plane and which polygons keep one;
* segments: ``view.clip_segments(starts, ends)`` then ``view.warp``;
* a plane ``normal . p + offset = 0``: ``view.warp_plane(normal, offset)``
  (same sign on each side as in the world);
* whether the eye is above a horizontal plane: ``view.looks_down_on(z)``.

Lighting stays in the world: world normals, the parallel light, and for the
highlight the direction from each facet to the eye
(:meth:`View.eye_directions`). The cast shadow is cast in the world along
the light (:mod:`svgfacets.shadow`) and only then brought into view space.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .elements import mark_points
from .geometry import clip_halfspace, pad_corners
from .validate import SceneError

#: The near plane's distance from the eye, as a fraction of the camera's
#: distance: what lies nearer the eye's plane (or behind it) is clipped off.
NEAR = 0.01

#: Without a distance, the eye stands where the scene's bounding sphere
#: (about the target) fills a cone of this half-angle (degrees): about a
#: 40 degree field of view, a moderate lens.
HALF_ANGLE = 20.0


@dataclass(frozen=True)
class View:
    """A view: the camera resolved into unit vectors and the screen mapping (px).

    ``Camera`` (svgfacets.scene) is what a scene asks for; ``View`` is what
    the pipeline draws with (``frame.view``). :meth:`project` and
    :meth:`depth` are a parallel view of *view space*; a perspective view
    (``distance`` set) reaches view space through :meth:`warp` (module
    docstring). ``origin`` is where view space's origin lands; for a
    perspective view the camera's ``origin`` (where the target lands) is
    :meth:`target_screen`.
    """

    eye: np.ndarray      # (3,) unit vector towards the eye
    right: np.ndarray    # (3,)
    up: np.ndarray       # (3,)
    zoom: float          # px per scene unit (at the target's plane, in perspective)
    origin: tuple        # screen position (px) of view space's origin
    target: np.ndarray | None = None    # (3,) perspective: the point looked at
    distance: float | None = None       # perspective: from the target to the eye; None: parallel

    def project(self, points: np.ndarray) -> np.ndarray:
        """View space ``(..., 3)`` -> screen ``(..., 2)`` in px, y growing downwards."""
        flat = points.reshape(-1, 3)           # (one matrix product: a stack of them is slower)
        x = self.origin[0] + self.zoom * (flat @ self.right)
        y = self.origin[1] - self.zoom * (flat @ self.up)
        return np.stack([x, y], axis=-1).reshape(points.shape[:-1] + (2,))

    def depth(self, points: np.ndarray) -> np.ndarray:
        """Signed depth ``(...)`` of view-space points, larger = farther from the eye."""
        return -(points.reshape(-1, 3) @ self.eye).reshape(points.shape[:-1])

    # -- perspective -------------------------------------------------------

    @property
    def perspective(self) -> bool:
        return self.distance is not None

    @property
    def eye_point(self) -> np.ndarray | None:
        """``(3,)``: where the eye stands (``None`` for a parallel view)."""
        return None if self.distance is None else self.target + self.distance * self.eye

    @property
    def near(self) -> float:
        """The near plane's distance from the eye's plane (0 for a parallel view)."""
        return 0.0 if self.distance is None else NEAR * self.distance

    def along(self, points: np.ndarray) -> np.ndarray:
        """``(...)``: each world point's ``d = (p - target) . eye`` (towards the eye).

        Written out per component, so that equal points give bit-equal
        values wherever they sit in the array (shared corners stay shared).
        """
        q = points - self.target
        return q[..., 0] * self.eye[0] + q[..., 1] * self.eye[1] + q[..., 2] * self.eye[2]

    def ahead(self, points: np.ndarray) -> np.ndarray:
        """``(...)``: how far each world point lies in front of the near plane (>= 0 kept)."""
        return (self.distance - self.near) - self.along(points)

    def warp(self, points: np.ndarray) -> np.ndarray:
        """World ``(..., 3)`` -> view space ``(..., 3)``: ``target + D / (D - d) (p - target)``.

        The identity (the same array) for a parallel view. Only for points
        in front of the near plane (clip first: :meth:`in_view`,
        :meth:`clip_segments`).
        """
        if self.distance is None:
            return points
        scale = self.distance / (self.distance - self.along(points))
        return self.target + (points - self.target) * scale[..., None]

    def warp_plane(self, normal, offset: float) -> tuple[np.ndarray, float]:
        """The world plane ``normal . p + offset = 0`` in view space, as ``(normal, offset)``.

        A view-space point's value has the sign of its world point's (both
        in front of the eye): with ``c = normal . target + offset``, the
        plane is ``(n + c / D e) . (W - target) + c = 0``.
        """
        normal = np.asarray(normal, dtype=float)
        if self.distance is None:
            return normal, float(offset)
        c = float(normal @ self.target + offset)
        warped = normal + (c / self.distance) * self.eye
        return warped, c - float(warped @ self.target)

    def in_view(self, polygons: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World polygons ``(n, k, 3)`` -> their view-space parts in front of the
        near plane ``(m, K, 3)`` and which polygons keep a part ``(n,) bool``.

        Parallel: the polygons themselves, all kept. Perspective: polygons
        wholly in front keep their corners (padded to ``k + 1`` when some
        polygon is cut: it may gain a corner), the others are clipped
        (Sutherland-Hodgman, :func:`svgfacets.geometry.clip_halfspace`).
        """
        n = len(polygons)
        if self.distance is None:
            return polygons, np.ones(n, dtype=bool)
        values = self.ahead(polygons)
        low = values.min(axis=1, initial=np.inf)
        cut = (low < 0) & (values.max(axis=1, initial=-np.inf) > 0)
        kept = low >= 0
        if cut.any():
            width = polygons.shape[1] + 1
            pieces, count = clip_halfspace(polygons[cut], values[cut], width=width)
            whole = pad_corners(polygons, width)
            clipped = np.empty((n, width, 3))
            clipped[~cut] = whole[~cut]
            clipped[cut] = pieces
            kept = kept.copy()
            kept[np.flatnonzero(cut)[count >= 3]] = True
            polygons = clipped
        return self.warp(polygons[kept]), kept

    def clip_segments(self, starts: np.ndarray, ends: np.ndarray):
        """World segments ``(n, 3)`` to ``(n, 3)`` -> their parts in front of the
        near plane ``(starts, ends)`` (world, still to warp) and which keep a part ``(n,) bool``."""
        if self.distance is None:
            return starts, ends, np.ones(len(starts), dtype=bool)
        a, b = self.ahead(starts), self.ahead(ends)
        kept = (a > 0) | (b > 0)
        span = np.where(a != b, a - b, 1.0)
        t = np.clip(a / span, 0.0, 1.0)[:, None]
        cut = starts + t * (ends - starts)
        starts = np.where((a < 0)[:, None], cut, starts)
        ends = np.where((b < 0)[:, None], cut, ends)
        return starts[kept], ends[kept], kept

    def looks_down_on(self, z: float) -> bool:
        """Whether the eye sees the horizontal plane at height ``z`` from above
        (parallel: the eye vector points up; perspective: the eye point is above ``z``)."""
        if self.distance is None:
            return bool(self.eye[2] >= 0)
        return bool(self.eye_point[2] >= z)

    def facing(self, normals: np.ndarray, corners: np.ndarray) -> np.ndarray:
        """``(n,)``, with the sign of how each world facet faces the eye:
        ``N . eye`` (parallel), ``N . (E - centroid)`` (perspective)."""
        if self.distance is None:
            return normals @ self.eye
        towards = self.eye_point - corners.mean(axis=1)
        return np.einsum("ij,ij->i", normals, towards)

    def eye_directions(self, corners: np.ndarray) -> np.ndarray:
        """Unit vectors from each world facet ``(n, k, 3)`` to the eye, for the
        highlight: ``(3,)`` ``eye`` itself for a parallel view, ``(n, 3)`` in perspective."""
        if self.distance is None:
            return self.eye
        towards = self.eye_point - corners.mean(axis=1)
        length = np.linalg.norm(towards, axis=1, keepdims=True)
        return towards / np.where(length > 0, length, 1.0)

    def target_screen(self) -> tuple[float, float]:
        """Where the target lands (px): a perspective camera's ``origin``."""
        return tuple(float(v) for v in self.project(self.target))


def basis(alpha: float, azimuth: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit ``eye``, ``right`` and ``up`` vectors for angles in degrees."""
    a, z = np.deg2rad(alpha), np.deg2rad(azimuth)
    eye = np.array([np.cos(a) * np.cos(z), np.cos(a) * np.sin(z), np.sin(a)])
    right = np.array([-np.sin(z), np.cos(z), 0.0])
    up = np.array([-np.sin(a) * np.cos(z), -np.sin(a) * np.sin(z), np.cos(a)])
    return eye, right, up


def view(alpha: float, azimuth: float, zoom, origin, points: np.ndarray,
         width: float, height: float, margin: float) -> View:
    """Resolve a parallel camera; a missing ``zoom`` or ``origin`` is chosen to fit.

    Parameters
    ----------
    points : (m, 3) float
        Everything that must be seen (shape corners, ground corners).
    margin : float
        Free space (px) kept on every side when fitting.
    """
    eye, right, up = basis(alpha, azimuth)
    zoom, origin = _fit(points, right, up, zoom, origin, width, height, margin)
    return View(eye, right, up, float(zoom), (float(origin[0]), float(origin[1])))


def _fit(points, right, up, zoom, origin, width, height, margin):
    """``(zoom, origin)``, each as given or fitted so ``points`` fill the canvas less the margin."""
    if zoom is None or origin is None:
        across, down = (points @ right, -(points @ up)) if len(points) else (np.zeros(1), np.zeros(1))
        low = np.array([across.min(), down.min()])
        high = np.array([across.max(), down.max()])
        span = np.maximum(high - low, 1e-300)
        if zoom is None:
            room = np.maximum([width - 2 * margin, height - 2 * margin], 1.0)
            zoom = float(np.min(room / span))
            if not np.isfinite(zoom) or zoom <= 0:
                zoom = 1.0
        if origin is None:
            middle = (low + high) / 2
            origin = (width / 2 - zoom * middle[0], height / 2 - zoom * middle[1])
    return zoom, origin


def perspective_view(alpha: float, azimuth: float, zoom, origin, target, distance, points: np.ndarray,
                     width: float, height: float, margin: float, scale_exponent: int = 0) -> View:
    """Resolve a perspective camera.

    ``target`` defaults to the centre of the box around ``points``;
    ``distance`` to the one at which their bounding sphere about the target
    fills a cone of :data:`HALF_ANGLE` (``radius / sin``). ``zoom`` and
    ``origin`` (where the target lands) are fitted as for the parallel view,
    on the warped points. A fitted zoom needs every point in front of the
    near plane; with ``zoom`` given the eye may stand inside the scene (what
    lies behind the near plane is clipped) and the target lands at the
    canvas's centre unless ``origin`` is given. An error gives lengths times
    ``2 ** scale_exponent``: the scene's own (:func:`svgfacets.units.normalised`).
    """
    eye, right, up = basis(alpha, azimuth)
    points = points if len(points) else np.zeros((1, 3))
    if target is None:
        target = (points.min(axis=0) + points.max(axis=0)) / 2
    target = np.asarray(target, dtype=float)
    if distance is None:
        radius = float(np.sqrt(((points - target) ** 2).sum(axis=1)).max())
        distance = (radius if radius > 0 else 1.0) / np.sin(np.deg2rad(HALF_ANGLE))
    probe = View(eye, right, up, 1.0, (0.0, 0.0), target, float(distance))
    reach = float(probe.along(points).max())
    inside = reach > distance - probe.near
    if inside and zoom is None:
        least = reach / (1 - NEAR)            # the near plane stays NEAR * distance in front of the eye
        least, reach, distance = (math.ldexp(v, scale_exponent) for v in (least, reach, distance))
        raise SceneError("camera.distance", (
            f"must be more than {least * (1 + 1e-6):.6g} for the zoom to be fitted: the scene reaches "
            f"{reach:.6g} from the target towards the eye, and the near plane lies a hundredth of the "
            f"distance in front of the eye (got distance = {distance:g}); or give camera.zoom, and what "
            "lies behind the near plane is clipped"))
    offset = np.array([target @ right, -(target @ up)])        # the target's own screen offset
    fitted = None
    if zoom is None or (origin is None and not inside):
        zoom, fitted = _fit(probe.warp(points), right, up, zoom, None, width, height, margin)
    if origin is not None:
        place = np.asarray(origin, dtype=float) - zoom * offset
    elif inside:
        place = np.array([width / 2, height / 2]) - zoom * offset
    else:
        place = np.asarray(fitted, dtype=float)
    return View(eye, right, up, float(zoom), (float(place[0]), float(place[1])), target, float(distance))


def fit_view(scene, corners: np.ndarray, scale_exponent: int = 0) -> View:
    """The scene's camera, fitted to ``corners (n, k, 3)`` and the ground
    unless ``zoom``/``origin`` (and, in perspective, ``target``/``distance``) are given.
    ``scale_exponent``: that of a normalised scene, for the lengths an error gives."""
    points = [corners.reshape(-1, 3), mark_points(scene.marks, corners.reshape(-1, 3))]
    if scene.ground is not None:
        points.append(scene.ground.polygon())
    c, canvas = scene.camera, scene.canvas
    if c.projection == "perspective":
        return perspective_view(c.alpha, c.azimuth, c.zoom, c.origin, c.target, c.distance,
                                np.concatenate(points), canvas.width, canvas.height, canvas.margin, scale_exponent)
    return view(c.alpha, c.azimuth, c.zoom, c.origin, np.concatenate(points),
                canvas.width, canvas.height, canvas.margin)
