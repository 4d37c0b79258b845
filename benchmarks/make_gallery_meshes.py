"""Write the gallery's generated mesh files (deterministic: rerunning gives the same bytes).

    PYTHONPATH=. python benchmarks/make_gallery_meshes.py

* ``gallery/22-torus-knot.off``: a (2, 3) torus knot tube, 120 x 10
  vertices, 2,400 triangles, closed and non-convex (the tube passes in
  front of itself), for 22-mesh-lit-everywhere.toml. Built by the tube of
  svgfacets/measure/meshes.py (a rotation-minimising frame along the curve).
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


def main() -> None:
    target = ROOT / "gallery" / "22-torus-knot.off"
    write_off(target, *torus_knot())
    print(f"wrote {target.relative_to(ROOT)}: {target.stat().st_size:,} bytes")


if __name__ == "__main__":
    main()
