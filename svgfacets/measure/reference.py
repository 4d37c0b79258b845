"""The exact picture of a scene, by casting one ray per pixel at the TRUE shapes.

The SVG renderer draws planar facets; this module ignores the facets and
intersects each pixel's viewing ray with the shapes themselves (a sphere, a
torus, a height field ``z = f(x, y)`` or ``z = f(r)``), shades the hit point
with the smooth normal there by the seed's rules (:func:`svgfacets.lighting.shade`,
so the same background index, unlit mode and specular patch), and puts the
ground and its cast shadow behind, where a ray meets the ground polygon
first. It is the "ideal image" the facet render approximates, for tests and
accuracy measurements. numpy only.

The camera is the render's own: :func:`svgfacets.render.resolve_view` fitted
to the tessellated facets (and the ground), after
:func:`svgfacets.render.resolve_tolerances` as the render does, so both
pictures share zoom and origin. The shapes themselves are traced exactly,
whatever their step counts. Pixel ``(i, j)`` (column, row) of a reference at ``scale`` looks along
``-eye`` through the screen point ``((i + 0.5) / scale, (j + 0.5) / scale)``
(px of the canvas); its ray is ``p(t) = o - t * eye`` with ``o`` on the
screen plane through the world origin, so ``t`` is the renderer's depth
``-eye . p`` (larger = farther).

Intersections (``size`` = the largest ``shape.extent()`` of the scene,
``TOLERANCE`` = 1e-9):

* sphere: the ray-sphere quadratic in closed form (rounding only);
* torus: the ray is taken into the torus frame (inverse rotation) and
  marched from the torus's bounding sphere with steps ``max(d, h)``, where
  ``d`` is the exact distance to the torus surface (a step of ``d`` can
  never cross it) and ``h = min(r / 4, sqrt(8 r eps))`` with ``eps`` = 0.01 px
  in scene units; the first sign change of the distance is refined by
  bisection to ``TOLERANCE * size``. A step of length ``h`` can only skip a
  chord shorter than ``h``, and such a chord lies less than
  ``h^2 / (8 r) <= eps`` inside the tube (the solid torus is a union of
  balls of radius ``r``), so a pixel is misclassified only within 0.01 px of
  the silhouette. The normal is the gradient of
  ``f(p) = (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2)``, taken in the form
  ``p - R (x, y, 0) / sqrt(x^2 + y^2)``, which is ``grad f / (8 R rho)`` on
  the surface;
* surface ``z = f(x, y)`` over its rectangle and revolution ``z = f(r)`` over
  its disc: the ray is clipped to the domain's prism between bounds of
  ``f`` (sampled on a 401 x 401 grid, or 8001 radii, widened by the sampled
  slope), then marched with steps ``max(|g| / K, h)``, ``g = z - f(x, y)``,
  ``K = |d_z| + L |d_xy|`` with ``L`` 1.5 times the largest sampled gradient
  length of ``f`` (a step ``|g| / K`` cannot cross the surface while ``L``
  bounds the slope), ``h`` = 0.25 px (and at most 1/100 of the domain); the
  first sign change of ``g`` is refined by bisection to
  ``TOLERANCE * size``. Only a chord shorter than ``h`` through a fold can
  be skipped; the bounds and ``L`` are estimates from samples, so detail
  finer than the sampling grid is not guaranteed. The normal is ``(-f_x, -f_y, 1)`` by
  central differences (step ``1e-6 * size``, one-sided at the domain's
  edge), turned towards the eye like the renderer turns open surfaces.

Shapes are placed as :func:`svgfacets.geometry.place` places their facets
(``world = rotation @ local + center``). Other kinds, and the wireframe
style, raise ``NotImplementedError``.

Ground: the plane ``z = ground.z`` inside the ground polygon (nonzero rule,
as SVG fills it), seen where it is nearer than every shape. A ground point
is in shadow when the ray from it towards the light hits a shape (the same
intersection routines, from ``TOLERANCE * size`` beyond the point); no
shadow when ``ground.shadow`` is false, when the eye is below the ground
(the renderer drops the shadow then: it lies on the side not seen) or when
the light is within :data:`svgfacets.shadow.HORIZON` of the horizon.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import shapes
from ..colors import parse_color
from ..expression import as_function
from ..frame import prepare
from ..geometry import rotation
from ..lighting import clamped, shade
from ..projection import View
from ..shadow import HORIZON
from ..units import normalised

#: Bisection stops when the bracket is below this fraction of the scene size.
TOLERANCE = 1e-9

#: Rays traced together (bounds the memory of the intermediate arrays).
CHUNK = 100_000


@dataclass(frozen=True)
class Reference:
    """The exact picture of a scene, per pixel (rows, columns).

    Attributes
    ----------
    rgb : (h, w, 3) uint8
        Background, shape ramp colour, ground or shadow colour at the pixel
        centre; with ``samples > 1`` the mean of the ``samples**2`` sub-pixel
        samples' colours instead (rounded).
    index : (h, w) int64
        Ramp index of the shape seen, -1 where no shape is seen.
    shape : (h, w) int64
        Number of the shape seen (into ``scene.shapes``), -1 where none.
    ground : (h, w) bool
        The ground (lit or shadowed) is seen.
    shadow : (h, w) bool
        The ground is seen and is in shadow.
    depth : (h, w) float64
        Depth ``-eye . p`` of the point seen (scene units), inf where nothing.
    coverage : (h, w, 4) float64
        Fraction of the pixel's samples seeing the background (0), a shape
        (1), the lit ground (2), the shadow (3); with ``samples = 1`` the one
        sample is the centre, so this is one-hot.
    view : View
        The camera (the render's fitted view).
    scale : float
        Pixels per canvas px.
    """

    rgb: np.ndarray
    index: np.ndarray
    shape: np.ndarray
    ground: np.ndarray
    shadow: np.ndarray
    depth: np.ndarray
    coverage: np.ndarray
    view: View
    scale: float

    @property
    def classes(self) -> np.ndarray:
        """``(h, w) int``: 0 background, 1 shape, 2 lit ground, 3 shadow (pixel centres)."""
        out = np.zeros(self.index.shape, dtype=np.int64)
        out[self.ground] = 2
        out[self.shadow] = 3
        out[self.shape >= 0] = 1
        return out


def reference(scene, scale: float = 1, samples: int = 1, chunk: int = CHUNK) -> Reference:
    """Ray-cast the exact picture of ``scene`` under the render's fitted camera.

    Parameters
    ----------
    scene : Scene
    scale : float, default 1
        Pixels per canvas px: the picture is ``round(width * scale)`` by
        ``round(height * scale)``, pixel centres at ``(i + 0.5) / scale``.
    samples : int, default 1
        With ``n > 1``, ``n x n`` more rays per pixel at ``(i + (k + 0.5) / n)
        / scale`` make ``rgb`` the box-filtered (anti-aliased) colour and
        ``coverage`` the class fractions; ``index``, ``shape``, ``ground``,
        ``shadow`` and ``depth`` stay those of the pixel centre.
    chunk : int
        Rays traced at once.

    Raises
    ------
    NotImplementedError
        For a shape kind other than sphere, torus, surface and revolution, a
        wireframe shape, a shape coloured by value or translucent, a
        scene with a colour bar (the picture is the canvas alone), or a
        perspective camera.
    """
    if scene.camera.projection != "parallel":
        raise NotImplementedError("reference: the analytic reference traces the parallel camera only")
    samples = int(samples)
    if samples < 1:
        raise ValueError(f"samples must be >= 1, got {samples}")
    if getattr(scene, "colorbar", None) is not None:
        raise NotImplementedError("reference: a scene with a colour bar is not supported (the picture is the canvas)")
    if not (scale > 0 and math.isfinite(scale)):
        raise ValueError(f"scale must be a positive number, got {scale}")
    # Traced at the scale the renderer draws at (svgfacets.units: a scene
    # far from 1 in scale is brought near it by a power of two), with the
    # render's own camera: fitted to the facets it would draw (shapes with a
    # ``tolerance`` first get their step counts, as render() does).
    scene, _ = normalised(scene)
    view = prepare(scene).view
    width = int(round(scene.canvas.width * scale))
    height = int(round(scene.canvas.height * scale))
    size = max([s.extent() for s in scene.shapes], default=1.0)
    tracers = [_tracer(shape, size, view.zoom * scale * samples) for shape in scene.shapes]
    tracer = _Scene(scene, view, tracers, size)

    cols, rows = np.meshgrid(np.arange(width, dtype=float), np.arange(height, dtype=float))
    cols, rows = cols.ravel(), rows.ravel()
    n = width * height
    index = np.empty(n, np.int64)
    shape = np.empty(n, np.int64)
    ground = np.empty(n, bool)
    shadow = np.empty(n, bool)
    depth = np.empty(n)
    rgb = np.empty((n, 3))
    for start in range(0, n, chunk):
        part = slice(start, start + chunk)
        got = tracer.trace((cols[part] + 0.5) / scale, (rows[part] + 0.5) / scale)
        index[part], shape[part], ground[part], shadow[part], depth[part], rgb[part] = got
    classes = _classes(shape, ground, shadow)
    if samples == 1:
        coverage = np.eye(4)[classes]
    else:
        coverage = np.zeros((n, 4))
        rgb = np.zeros((n, 3))
        offsets = (np.arange(samples) + 0.5) / samples
        step = max(1, chunk // samples ** 2)
        for start in range(0, n, step):
            part = slice(start, start + step)
            u = ((cols[part, None, None] + offsets[None, None, :]) / scale)
            v = ((rows[part, None, None] + offsets[None, :, None]) / scale)
            u, v = np.broadcast_arrays(u, v)
            _, s_shape, s_ground, s_shadow, _, s_rgb = tracer.trace(u.ravel(), v.ravel())
            k = len(u)
            rgb[part] = s_rgb.reshape(k, -1, 3).mean(axis=1)
            coverage[part] = np.eye(4)[_classes(s_shape, s_ground, s_shadow)].reshape(k, -1, 4).mean(axis=1)
    shape2 = (height, width)
    return Reference(
        rgb=np.clip(np.rint(rgb), 0, 255).astype(np.uint8).reshape(height, width, 3),
        index=index.reshape(shape2), shape=shape.reshape(shape2), ground=ground.reshape(shape2),
        shadow=shadow.reshape(shape2), depth=depth.reshape(shape2),
        coverage=coverage.reshape(height, width, 4), view=view, scale=float(scale))


def _classes(shape, ground, shadow):
    classes = np.where(ground, np.where(shadow, 3, 2), 0)
    return np.where(shape >= 0, 1, classes)


# --------------------------------------------------------------------------
# The scene: nearest shape, ground, shadow, colour.

class _Scene:
    def __init__(self, scene, view: View, tracers, size):
        self.scene, self.view, self.tracers, self.size = scene, view, tracers, size
        self.eye = np.asarray(view.eye, float)
        self.light = np.asarray(scene.light.direction, float)
        self.palettes = [s.palette(scene.light).astype(float) for s in scene.shapes]
        self.background = np.array(parse_color(scene.canvas.background), float)
        g = scene.ground
        if g is not None:
            self.ground_rgb = np.array(parse_color(g.color), float)
            self.shadow_rgb = np.array(parse_color(g.shadow_color), float)
            self.casts = g.shadow and self.eye[2] >= 0 and self.light[2] > HORIZON and bool(tracers)

    def origins(self, u, v):
        """Points of the screen plane through the world origin under screen px (u, v)."""
        view = self.view
        a = (u - view.origin[0]) / view.zoom
        b = -(v - view.origin[1]) / view.zoom
        return a[:, None] * np.asarray(view.right) + b[:, None] * np.asarray(view.up)

    def trace(self, u, v):
        n = len(u)
        o = self.origins(u, v)
        direction = -self.eye
        best = np.full(n, np.inf)
        owner = np.full(n, -1, np.int64)
        for k, tracer in enumerate(self.tracers):
            t = tracer.hit(o, direction, -np.inf)
            nearer = t < best
            best[nearer], owner[nearer] = t[nearer], k
        ground = np.zeros(n, bool)
        shadow = np.zeros(n, bool)
        g = self.scene.ground
        if g is not None and abs(self.eye[2]) > 1e-12:
            t = (o[:, 2] - g.z) / self.eye[2]
            point = o + t[:, None] * direction
            ground = (t < best) & _inside_polygon(point[:, :2], np.asarray(g.corners, float))
            if self.casts and ground.any():
                which = np.flatnonzero(ground)
                start = point[which]
                start[:, 2] = g.z
                blocked = np.zeros(len(which), bool)
                for tracer in self.tracers:
                    todo = ~blocked
                    if todo.any():
                        blocked[todo] = np.isfinite(tracer.hit(start[todo], self.light, TOLERANCE * self.size))
                shadow[which] = blocked
            best = np.where(ground, t, best)
            owner[ground] = -1
        index = np.full(n, -1, np.int64)
        rgb = np.broadcast_to(self.background, (n, 3)).copy()
        rgb[ground] = self.ground_rgb if g is not None else 0
        rgb[shadow] = self.shadow_rgb if g is not None else 0
        for k, tracer in enumerate(self.tracers):
            mine = np.flatnonzero(owner == k)
            if len(mine) == 0:
                continue
            point = o[mine] + best[mine, None] * direction
            normal = tracer.normal(point)
            if tracer.two_sided:
                normal = np.where((normal @ self.eye < 0)[:, None], -normal, normal)
            index[mine] = shade(normal, self.scene.light, self.eye, clamped(self.scene.light, self.scene.shapes[k]))
            rgb[mine] = self.palettes[k][index[mine]]
        depth = np.where(owner >= 0, best, np.where(ground, best, np.inf))
        return index, owner, ground, shadow, depth, rgb


def _inside_polygon(points, corners):
    """Nonzero winding rule (as SVG fills the ground path) for (m, 2) points."""
    x, y = points[:, 0:1], points[:, 1:2]
    x0, y0 = corners[:, 0], corners[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    side = (x1 - x0) * (y - y0) - (x - x0) * (y1 - y0)       # > 0: point left of the edge
    up = (y0 <= y) & (y1 > y) & (side > 0)
    down = (y1 <= y) & (y0 > y) & (side < 0)
    return (up.sum(axis=1) - down.sum(axis=1)) != 0


# --------------------------------------------------------------------------
# Shapes.

def _tracer(shape, size, pixels_per_unit):
    if shape.style != "shaded":
        raise NotImplementedError(f"reference: the {shape.style} style of a {shape.kind} is not supported")
    if shape.color_by is not None or shape.opacity < 1:
        raise NotImplementedError(f"reference: a {shape.kind} coloured by value or translucent is not supported "
                                  "(its ramp's shading only)")
    kinds = {shapes.Sphere: _Sphere, shapes.Torus: _Torus, shapes.Surface: _Surface,
             shapes.Revolution: _Revolution}
    cls = kinds.get(type(shape))
    if cls is None:
        raise NotImplementedError(f"reference: shape kind {shape.kind!r} is not supported "
                                  "(sphere, torus, surface, revolution)")
    return cls(shape, size, pixels_per_unit)


class _Placed:
    """A shape built around the origin, then rotated and moved (``place``)."""

    two_sided = False

    def __init__(self, shape, size, pixels_per_unit):
        self.center = np.asarray(shape.center, float)
        self.turn = rotation(shape.rotate)
        self.tol = TOLERANCE * size
        self.pixel = 1.0 / pixels_per_unit       # one pixel, in scene units

    def local(self, points, direction):
        """World points and direction -> the shape's frame (inverse rotation)."""
        return (points - self.center) @ self.turn, direction @ self.turn

    def world_normal(self, normal):
        return normal @ self.turn.T


def _sphere_interval(o, d, center, radius):
    """Entry and exit parameters of lines ``o + s d`` (d unit) through a ball; NaN if they miss."""
    rel = o - center
    b = rel @ d
    c = np.einsum("ij,ij->i", rel, rel) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.where(disc >= 0, disc, np.nan))
    return -b - root, -b + root


class _Sphere(_Placed):
    def __init__(self, shape, size, pixels_per_unit):
        super().__init__(shape, size, pixels_per_unit)
        self.radius = float(shape.radius)

    def hit(self, o, d, s_min):
        near, far = _sphere_interval(o, d, self.center, self.radius)
        s = np.where(near >= s_min, near, np.where(far >= s_min, far, np.inf))
        return np.where(np.isnan(s), np.inf, s)

    def normal(self, points):
        n = points - self.center
        return n / np.linalg.norm(n, axis=1, keepdims=True)


class _Marcher(_Placed):
    """First root along a ray of a function that is positive outside the shape.

    Subclasses give ``interval(o, d) -> (s0, s1)`` (the local ray's part that
    can meet the shape), ``value(p) -> (n,)`` and ``safe(value, d) -> (n,)``,
    a step that cannot cross the surface.
    """

    step = 1.0

    def hit(self, o, d, s_min):
        o, d = self.local(o, d)
        s0, s1 = self.interval(o, d)
        s0 = np.maximum(s0, s_min)
        out = np.full(len(o), np.inf)
        alive = np.flatnonzero(s0 <= s1)          # NaN (a miss) compares False
        if len(alive) == 0:
            return out
        s, end, origin = s0[alive], s1[alive], o[alive]
        g = self.value(origin + s[:, None] * d)
        sign = np.sign(g)
        found_lo, found_hi, found_at = [], [], []
        on = sign == 0                            # starting on the surface
        out[alive[on]] = s[on]
        keep = ~on
        alive, s, end, origin, g, sign = alive[keep], s[keep], end[keep], origin[keep], g[keep], sign[keep]
        while len(alive):
            nxt = np.minimum(s + np.maximum(self.safe(g, d), self.step), end)
            gn = self.value(origin + nxt[:, None] * d)
            crossed = (np.sign(gn) != sign) & ~np.isnan(gn)     # NaN (outside f's domain): no crossing
            if crossed.any():
                found_lo.append(s[crossed])
                found_hi.append(nxt[crossed])
                found_at.append(alive[crossed])
            going = ~crossed & (nxt < end)
            alive, s, end, origin = alive[going], nxt[going], end[going], origin[going]
            g = np.where(np.isnan(gn[going]), 0.0, gn[going])  # NaN: the minimum step
            sign = sign[going]
        if not found_at:
            return out
        lo, hi, at = np.concatenate(found_lo), np.concatenate(found_hi), np.concatenate(found_at)
        start = o[at]
        sign = np.sign(self.value(start + lo[:, None] * d))
        for _ in range(max(0, int(np.ceil(np.log2(max(float(np.max(hi - lo)), self.tol) / self.tol))))):
            mid = 0.5 * (lo + hi)
            same = np.sign(self.value(start + mid[:, None] * d)) == sign
            lo = np.where(same, mid, lo)
            hi = np.where(same, hi, mid)
        out[at] = 0.5 * (lo + hi)
        return out


class _Torus(_Marcher):
    def __init__(self, shape, size, pixels_per_unit):
        super().__init__(shape, size, pixels_per_unit)
        self.R, self.r = float(shape.major_radius), float(shape.minor_radius)
        eps = 0.01 * self.pixel                   # deepest skipped chord: 0.01 px
        self.step = min(self.r / 4, math.sqrt(8 * self.r * eps))
        self.bound = (self.R + self.r) * (1 + 1e-9)

    def interval(self, o, d):
        return _sphere_interval(o, d, np.zeros(3), self.bound)

    def value(self, p):
        """Signed distance to the torus surface (negative inside the tube)."""
        rho = np.hypot(p[:, 0], p[:, 1])
        return np.hypot(rho - self.R, p[:, 2]) - self.r

    def safe(self, g, d):
        return np.abs(g)

    def normal(self, points):
        p = (points - self.center) @ self.turn
        rho = np.maximum(np.hypot(p[:, 0], p[:, 1]), 1e-300)
        n = p.copy()
        n[:, 0] -= self.R * p[:, 0] / rho
        n[:, 1] -= self.R * p[:, 1] / rho
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return self.world_normal(n)


class _HeightField(_Marcher):
    """``z = F(x, y)`` over a convex domain, in the shape's frame; two-sided."""

    two_sided = True

    def setup(self, low, high, slope, span):
        """z bounds ``[low, high]`` and slope bound from samples ``span`` apart."""
        self.slope = 1.5 * slope + 1e-12
        margin = self.slope * span + 1e-9 * max(1.0, abs(low), abs(high))
        self.z_low, self.z_high = low - margin, high + margin
        self.step = min(0.25 * self.pixel, self.extent / 100)
        self.h = 1e-6 * self.extent

    def value(self, p):
        with np.errstate(all="ignore"):
            return p[:, 2] - self.height(p[:, 0], p[:, 1])

    def safe(self, g, d):
        rate = abs(d[2]) + self.slope * math.hypot(d[0], d[1])
        return np.abs(g) / rate

    def z_interval(self, o, d, s0, s1):
        return _slab(o[:, 2], d[2], self.z_low, self.z_high, s0, s1)

    def normal(self, points):
        p = (points - self.center) @ self.turn
        fx, fy = self.gradient(p[:, 0], p[:, 1])
        n = np.stack([-fx, -fy, np.ones_like(fx)], axis=1)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return self.world_normal(n)


def _slab(start, rate, low, high, s0, s1):
    """Narrow ``[s0, s1]`` to where ``start + s * rate`` lies in ``[low, high]``."""
    if rate == 0:
        inside = (start >= low) & (start <= high)
        return np.where(inside, s0, np.nan), np.where(inside, s1, np.nan)
    a, b = (low - start) / rate, (high - start) / rate
    return np.maximum(s0, np.minimum(a, b)), np.minimum(s1, np.maximum(a, b))


class _Surface(_HeightField):
    def __init__(self, shape, size, pixels_per_unit):
        super().__init__(shape, size, pixels_per_unit)
        self.f = as_function(shape.z, ("x", "y"), shape.params, "z")
        self.x, self.y = tuple(map(float, shape.x)), tuple(map(float, shape.y))
        self.extent = max(self.x[1] - self.x[0], self.y[1] - self.y[0])
        n = 401
        gx, gy = np.meshgrid(np.linspace(*self.x, n), np.linspace(*self.y, n), indexing="ij")
        z = self.height(gx, gy)
        if not np.all(np.isfinite(z)):
            raise ValueError("reference: the surface's z is not finite over its rectangle")
        dx, dy = (self.x[1] - self.x[0]) / (n - 1), (self.y[1] - self.y[0]) / (n - 1)
        gx = np.diff(z, axis=0)[:, :-1] / dx
        gy = np.diff(z, axis=1)[:-1, :] / dy
        slope = np.hypot(gx, gy).max()              # the gradient's length, not per axis
        self.setup(float(z.min()), float(z.max()), float(slope), math.hypot(dx, dy))

    def height(self, x, y):
        return self.f(x=x, y=y)

    def interval(self, o, d):
        n = len(o)
        s0, s1 = np.full(n, -np.inf), np.full(n, np.inf)
        s0, s1 = _slab(o[:, 0], d[0], *self.x, s0, s1)
        s0, s1 = _slab(o[:, 1], d[1], *self.y, s0, s1)
        return self.z_interval(o, d, s0, s1)

    def gradient(self, x, y):
        h = self.h
        xa, xb = np.maximum(x - h, self.x[0]), np.minimum(x + h, self.x[1])
        ya, yb = np.maximum(y - h, self.y[0]), np.minimum(y + h, self.y[1])
        fx = (self.height(xb, y) - self.height(xa, y)) / (xb - xa)
        fy = (self.height(x, yb) - self.height(x, ya)) / (yb - ya)
        return fx, fy


class _Revolution(_HeightField):
    def __init__(self, shape, size, pixels_per_unit):
        super().__init__(shape, size, pixels_per_unit)
        self.f = as_function(shape.z, ("r",), shape.params, "z")
        self.radius = float(shape.radius)
        self.extent = 2 * self.radius
        n = 8001
        r = np.linspace(0.0, self.radius, n)
        z = self.f(r=r)
        if not np.all(np.isfinite(z)):
            raise ValueError("reference: the revolution's z is not finite over its disc")
        dr = self.radius / (n - 1)
        self.setup(float(z.min()), float(z.max()), float(np.abs(np.diff(z)).max() / dr), dr)

    def height(self, x, y):
        return self.f(r=np.hypot(x, y))

    def interval(self, o, d):
        flat = math.hypot(d[0], d[1])
        if flat < 1e-12:                          # along the axis
            inside = np.hypot(o[:, 0], o[:, 1]) <= self.radius
            s0, s1 = np.where(inside, -np.inf, np.nan), np.where(inside, np.inf, np.nan)
        else:
            # |o_xy + s d_xy| <= radius
            a = flat * flat
            b = o[:, 0] * d[0] + o[:, 1] * d[1]
            c = o[:, 0] ** 2 + o[:, 1] ** 2 - self.radius ** 2
            disc = b * b - a * c
            root = np.sqrt(np.where(disc >= 0, disc, np.nan))
            s0, s1 = (-b - root) / a, (-b + root) / a
        return self.z_interval(o, d, s0, s1)

    def gradient(self, x, y):
        h = self.h
        rho = np.hypot(x, y)
        ra, rb = np.maximum(rho - h, 0.0), np.minimum(rho + h, self.radius)
        slope = (self.f(r=rb) - self.f(r=ra)) / (rb - ra)
        safe = np.where(rho > 0, rho, 1.0)
        return np.where(rho > 0, slope * x / safe, 0.0), np.where(rho > 0, slope * y / safe, 0.0)
