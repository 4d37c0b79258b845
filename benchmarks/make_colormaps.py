"""Write svgfacets/colormap_tables.py, the 256-entry colormaps (deterministic: rerunning gives the same bytes).

    PYTHONPATH=. python benchmarks/make_colormaps.py

Where each table comes from:

* ``viridis`` and ``magma``: the 256 float RGB triples published by their
  authors, Stéfan van der Walt and Nathaniel Smith, with the BIDS colormap
  repository (https://github.com/BIDS/colormap, ``option_d.py`` and
  ``option_a.py``, CC0). matplotlib carries the same lists (rounded to 6
  decimals) in ``matplotlib/_cm_listed.py``, which is where this script
  reads them (matplotlib, the ``bench`` extra, is needed only here);
  ``tests/test_colormaps.py`` checks rows of the BIDS files' own 8-decimal
  values against the tables written.
* ``cividis``: the 256 float triples of Nuñez, Anderton and Renslow,
  "Optimizing colormaps with consideration for color vision deficiency to
  enable accurate interpretation of scientific data", PLOS ONE 13(7):
  e0199239 (2018), as matplotlib carries them (``_cividis_data``).
* ``coolwarm``: computed here from its definition, Kenneth Moreland's
  "Diverging Color Maps for Scientific Visualization" (ISVC 2009): the
  interpolation in his Msh space (polar CIELAB, D65 white) between the
  cool (59, 76, 192) and warm (180, 4, 38) ends, through a white of
  M = 88, sampled at 256 evenly spaced points. (matplotlib's ``coolwarm``
  interpolates linearly between 33 samples of the same map, his
  CoolWarmFloat33.csv.)
* ``gray``: index i is rgb(i, i, i).

Each float channel c becomes round(255 c) (halves to even: none occur).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TARGET = ROOT / "svgfacets" / "colormap_tables.py"

#: sRGB (D65) to CIE XYZ, and the D65 white Moreland's paper uses.
XYZ = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
WHITE = np.array([0.9505, 1.0, 1.089])


def to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def to_srgb(c):
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.abs(c) ** (1 / 2.4) - 0.055)


def rgb_to_msh(rgb):
    xyz = XYZ @ to_linear(np.asarray(rgb, float) / 255.0) / WHITE
    f = np.where(xyz > 0.008856, np.cbrt(xyz), 7.787 * xyz + 16 / 116)
    lab = np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])
    m = np.linalg.norm(lab)
    return np.array([m, np.arccos(lab[0] / m), np.arctan2(lab[2], lab[1])])


def msh_to_rgb(msh):
    m, s, h = msh
    lab = np.array([m * np.cos(s), m * np.sin(s) * np.cos(h), m * np.sin(s) * np.sin(h)])
    fy = (lab[0] + 16) / 116
    f = np.array([fy + lab[1] / 500, fy, fy - lab[2] / 200])
    xyz = np.where(f > 0.206893, f ** 3, (f - 16 / 116) / 7.787) * WHITE
    return np.clip(to_srgb(np.linalg.solve(XYZ, xyz)), 0, 1)


def adjust_hue(msh, unsaturated_m):
    """Moreland's hue spin for the unsaturated end of an interpolation."""
    m, s, h = msh
    if m >= unsaturated_m - 0.1:
        return h
    spin = s * np.sqrt(unsaturated_m ** 2 - m ** 2) / (m * np.sin(s))
    return h + spin if h > -np.pi / 3 else h - spin


def diverging(cool, warm, x, middle=88.0):
    """Moreland's diverging map at ``x`` in [0, 1] (his InterpolateColor)."""
    a, b = rgb_to_msh(cool), rgb_to_msh(warm)
    if a[1] > 0.05 and b[1] > 0.05 and abs(((a[2] - b[2] + np.pi) % (2 * np.pi)) - np.pi) > np.pi / 3:
        mid = max(a[0], b[0], middle)
        if x < 0.5:
            b, x = np.array([mid, 0.0, 0.0]), 2 * x
        else:
            a, x = np.array([mid, 0.0, 0.0]), 2 * x - 1
    if a[1] < 0.05 <= b[1]:
        a = np.array([a[0], a[1], adjust_hue(b, a[0])])
    elif b[1] < 0.05 <= a[1]:
        b = np.array([b[0], b[1], adjust_hue(a, b[0])])
    return msh_to_rgb((1 - x) * a + x * b)


def tables() -> dict:
    from matplotlib import _cm_listed

    floats = {
        "viridis": np.asarray(_cm_listed._viridis_data),
        "magma": np.asarray(_cm_listed._magma_data),
        "cividis": np.asarray(_cm_listed._cividis_data),
        "coolwarm": np.array([diverging((59, 76, 192), (180, 4, 38), x) for x in np.linspace(0, 1, 256)]),
        "gray": np.repeat(np.linspace(0, 1, 256)[:, None], 3, axis=1),
    }
    out = {}
    for name, values in floats.items():
        assert values.shape == (256, 3), name
        out[name] = np.rint(values * 255).astype(np.uint8)
    return out


def module_text(found: dict) -> str:
    lines = ['"""The colormaps\' 256-entry tables, as hex RGB: written by benchmarks/make_colormaps.py',
             "(which says where each comes from); do not edit by hand.", '"""', "", "TABLES = {"]
    for name, table in found.items():
        text = table.tobytes().hex()
        lines.append(f'    "{name}": (')
        for start in range(0, len(text), 96):
            lines.append(f'        "{text[start:start + 96]}"')
        lines.append("    ),")
    lines.append("}")
    return "\n".join(lines) + "\n"


def main() -> None:
    TARGET.write_text(module_text(tables()), encoding="ascii")
    print(f"wrote {TARGET.relative_to(ROOT)}: {TARGET.stat().st_size:,} bytes")


if __name__ == "__main__":
    main()
