"""Write the gallery's data files of values (deterministic: rerunning gives the same bytes).

    PYTHONPATH=. python benchmarks/make_gallery_values.py

* ``gallery/43-field.csv``: ``sin(1.5 x) cos(1.5 y)`` at the 31 x 31 vertices
  of the surface of 43-values-from-a-file.toml (x and y from -2 to 2 in 30
  cells), one row per y and one column per x, as numpy's meshgrid lays them
  out, 4 decimals.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def field(cells: int = 30) -> np.ndarray:
    x, y = np.meshgrid(np.linspace(-2, 2, cells + 1), np.linspace(-2, 2, cells + 1))
    return np.sin(1.5 * x) * np.cos(1.5 * y)


def main() -> None:
    target = ROOT / "gallery" / "43-field.csv"
    rows = [",".join(f"{v:.4f}" for v in row) for row in field()]
    target.write_text("# sin(1.5 x) cos(1.5 y): a row per y, a column per x (benchmarks/make_gallery_values.py)\n"
                      + "\n".join(rows) + "\n", encoding="ascii")
    print(f"wrote {target.relative_to(ROOT)}: {target.stat().st_size:,} bytes")


if __name__ == "__main__":
    main()
