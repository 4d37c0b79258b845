"""The seed's parallel projection, generalised to any azimuth.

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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .elements import mark_points


@dataclass(frozen=True)
class View:
    """A view: the camera resolved into unit vectors and the screen mapping (px).

    ``Camera`` (svgfacets.scene) is what a scene asks for; ``View`` is what
    the pipeline draws with (``frame.view``).
    """

    eye: np.ndarray      # (3,) unit vector towards the eye
    right: np.ndarray    # (3,)
    up: np.ndarray       # (3,)
    zoom: float          # px per scene unit
    origin: tuple        # screen position (px) of the scene origin

    def project(self, points: np.ndarray) -> np.ndarray:
        """World ``(..., 3)`` -> screen ``(..., 2)`` in px, y growing downwards."""
        x = self.origin[0] + self.zoom * (points @ self.right)
        y = self.origin[1] - self.zoom * (points @ self.up)
        return np.stack([x, y], axis=-1)

    def depth(self, points: np.ndarray) -> np.ndarray:
        """Signed depth ``(...)``, larger = farther from the eye (scene units)."""
        return -(points @ self.eye)


def basis(alpha: float, azimuth: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit ``eye``, ``right`` and ``up`` vectors for angles in degrees."""
    a, z = np.deg2rad(alpha), np.deg2rad(azimuth)
    eye = np.array([np.cos(a) * np.cos(z), np.cos(a) * np.sin(z), np.sin(a)])
    right = np.array([-np.sin(z), np.cos(z), 0.0])
    up = np.array([-np.sin(a) * np.cos(z), -np.sin(a) * np.sin(z), np.cos(a)])
    return eye, right, up


def view(alpha: float, azimuth: float, zoom, origin, points: np.ndarray,
         width: float, height: float, margin: float) -> View:
    """Resolve a camera; a missing ``zoom`` or ``origin`` is chosen to fit.

    Parameters
    ----------
    points : (m, 3) float
        Everything that must be seen (shape corners, ground corners).
    margin : float
        Free space (px) kept on every side when fitting.
    """
    eye, right, up = basis(alpha, azimuth)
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
    return View(eye, right, up, float(zoom), (float(origin[0]), float(origin[1])))


def fit_view(scene, corners: np.ndarray) -> View:
    """The scene's camera, fitted to ``corners (n, k, 3)`` and the ground
    unless ``zoom``/``origin`` are given."""
    points = [corners.reshape(-1, 3), mark_points(scene.marks, corners.reshape(-1, 3))]
    if scene.ground is not None:
        points.append(scene.ground.polygon())
    c, canvas = scene.camera, scene.canvas
    return view(c.alpha, c.azimuth, c.zoom, c.origin, np.concatenate(points),
                canvas.width, canvas.height, canvas.margin)
