"""Write the gallery's generated mesh and data files (deterministic: rerunning gives the same bytes).

    PYTHONPATH=. python benchmarks/make_gallery_meshes.py

* ``gallery/22-torus-knot.off``: a (2, 3) torus knot tube, 120 x 10
  vertices, 2,400 triangles, closed and non-convex (the tube passes in
  front of itself), for 22-mesh-lit-everywhere.toml. Built by the tube of
  svgfacets/measure/meshes.py (a rotation-minimising frame along the curve).
* ``gallery/30-heights.csv``: 31 rows (y from -1.5 to 1.5) of 41 heights
  (x from -2 to 2) of a hill, a hollow and ripples, with ``nan`` where a
  disc of the data is missing, for 30-data-surface.toml.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
from svgfacets.measure import meshes


def torus_knot(p=2, q=3, along=120, around=10, radius=0.45):
    t = 2 * np.pi * np.arange(along) / along
    r = 2.0 + np.cos(q * t)
    curve = np.stack([r * np.cos(p * t), r * np.sin(p * t), -np.sin(q * t)], axis=1)
    return meshes.tube(curve, radius, around)


def write_off(path: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    lines = ["OFF", f"{len(vertices)} {len(faces)} 0"]
    lines += [" ".join(f"{v:.4f}" for v in vertex) for vertex in vertices]
    lines += [f"{len(face)} " + " ".join(str(int(i)) for i in face) for face in faces]
    path.write_text("\n".join(lines) + "\n", encoding="ascii")


def heights(rows=31, columns=41):
    """``(rows, columns)``: z[i][j] at x[j] in [-2, 2], y[i] in [-1.5, 1.5] (numpy.meshgrid's default)."""
    x, y = np.meshgrid(np.linspace(-2, 2, columns), np.linspace(-1.5, 1.5, rows))
    z = (0.8 * np.exp(-((x - 0.6) ** 2 + (y - 0.3) ** 2) / 0.3) - 0.5 * np.exp(-((x + 0.9) ** 2 + (y + 0.5) ** 2) / 0.4)
         + 0.08 * np.sin(4 * x) * np.cos(3 * y))
    z[(x + 0.7) ** 2 + (y - 0.6) ** 2 < 0.35 ** 2] = np.nan
    return z


def write_csv(path: Path, z: np.ndarray) -> None:
    lines = ["# z[i][j] at x = -2 + 0.1 j, y = -1.5 + 0.1 i; nan: no data"]
    lines += [",".join("nan" if np.isnan(v) else f"{v:.4f}" for v in row) for row in z]
    path.write_text("\n".join(lines) + "\n", encoding="ascii")


def main() -> None:
    target = ROOT / "gallery" / "22-torus-knot.off"
    write_off(target, *torus_knot())
    print(f"wrote {target.relative_to(ROOT)}: {target.stat().st_size:,} bytes")
    target = ROOT / "gallery" / "30-heights.csv"
    write_csv(target, heights())
    print(f"wrote {target.relative_to(ROOT)}: {target.stat().st_size:,} bytes")


if __name__ == "__main__":
    main()
