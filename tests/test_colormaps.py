"""The colormaps' tables against their published definitions, the quantisation, and the lit shades."""

from __future__ import annotations

import numpy as np
import pytest

from svgfacets import colormaps
from svgfacets.validate import SceneError


def test_the_named_colormaps_are_256_entry_tables():
    assert colormaps.COLORMAPS == ("viridis", "magma", "cividis", "coolwarm", "gray")
    for name in colormaps.COLORMAPS:
        table = colormaps.colormap(name)
        assert table.shape == (256, 3) and table.dtype == np.uint8


#: Rows of the published float tables, copied from the BIDS colormap
#: repository (option_d.py is viridis, option_a.py magma; 8 decimals, where
#: matplotlib keeps 6), each channel to round(255 c).
BIDS_ROWS = {
    "viridis": {0: (0.26700401, 0.00487433, 0.32941519), 1: (0.26851048, 0.00960483, 0.33542652),
                254: (0.98386829, 0.90486726, 0.13689671), 255: (0.99324789, 0.90615657, 0.1439362)},
    "magma": {0: (1.46159096e-03, 4.66127766e-04, 1.38655200e-02), 1: (2.25764007e-03, 1.29495431e-03, 1.83311461e-02),
              2: (3.27943222e-03, 2.30452991e-03, 2.37083291e-02)},
}


@pytest.mark.parametrize("name", sorted(BIDS_ROWS))
def test_rows_match_the_published_tables(name):
    table = colormaps.colormap(name)
    for row, values in BIDS_ROWS[name].items():
        assert table[row].tolist() == np.rint(np.array(values) * 255).astype(int).tolist(), (name, row)


def test_gray_is_linear():
    assert colormaps.colormap("gray").tolist() == [[i, i, i] for i in range(256)]


def test_the_tables_equal_matplotlibs_where_it_is_installed():
    """viridis, magma and cividis are matplotlib's lists to the level; coolwarm, computed from
    Moreland's Msh definition, differs from matplotlib's by at most 4 levels, because matplotlib
    interpolates linearly between 33 samples of it (his CoolWarmFloat33.csv), where the curve bends."""
    matplotlib = pytest.importorskip("matplotlib", reason="matplotlib (the bench extra) checks the tables")
    for name in colormaps.COLORMAPS:
        theirs = np.rint(matplotlib.colormaps[name](np.arange(256))[:, :3] * 255).astype(int)
        ours = colormaps.colormap(name).astype(int)
        limit = 4 if name == "coolwarm" else 0
        assert np.abs(ours - theirs).max() <= limit, name
    # Moreland's own samples (as matplotlib keeps them) lie on our coolwarm, within a level and a half
    # (ours is sampled at i / 255, his at k / 32: compared by interpolating ours).
    from matplotlib import _cm
    data = _cm._coolwarm_data
    at = np.array([p[0] for p in data["red"]])
    his = np.stack([[p[1] for p in data[c]] for c in ("red", "green", "blue")], axis=1) * 255
    ours = colormaps.colormap("coolwarm").astype(float)
    mine = np.stack([np.interp(at, np.linspace(0, 1, 256), ours[:, c]) for c in range(3)], axis=1)
    assert np.abs(mine - his).max() <= 1.5


def test_custom_stops_are_read_as_a_ramp_is():
    table = colormaps.colormap([[0, "#000000"], [255, "#ff0000"]])
    assert table[0].tolist() == [0, 0, 0] and table[255].tolist() == [255, 0, 0]
    assert table[128].tolist() == [128, 0, 0]
    assert colormaps.colormap(["blue", "white", "red"])[0].tolist() == [0, 0, 255]


def test_an_unknown_colormap_lists_the_allowed_ones():
    with pytest.raises(SceneError) as info:
        colormaps.colormap("jet")
    message = str(info.value)
    assert info.value.key == "colormap" and "\n" not in message
    for name in colormaps.COLORMAPS:
        assert repr(name) in message


def test_levels_are_the_nearest_entry_clamped():
    low, high = -2.0, 3.0
    values = np.array([-5.0, -2.0, 0.5, 3.0, 9.0, low + 254.5 / 255 * 5, low + 254.4 / 255 * 5])
    assert colormaps.levels(values, low, high).tolist() == [0, 0, 128, 255, 255, 255, 254]


def test_a_constant_field_takes_the_middle_colour():
    for value in (0.0, 3.0, -7.5, 1e-9):
        low, high = colormaps.value_range(value, value)
        assert low < value < high
        assert colormaps.levels(np.array([value]), low, high).tolist() == [128]
    assert colormaps.value_range(1.0, 2.0) == (1.0, 2.0)


@pytest.mark.parametrize("name", colormaps.COLORMAPS)
def test_lit_colours_are_monotone_and_the_unlit_colour_at_index_205(name):
    table = colormaps.colormap(name)
    rows = colormaps.lit_rows(table).astype(int)             # (256 colours, 256 lighting indices, 3)
    assert np.all(np.diff(rows, axis=1) >= 0)                 # every channel, in the lighting index
    assert np.array_equal(rows[:, colormaps.FULL_INDEX], table)
    assert np.all(rows[:, 0] == 0) and np.all(rows[:, 255] == 255)    # black, and white at the full highlight
    assert np.all(rows[:, 204] <= table) and np.all(rows[:, 206] >= table)


def test_lit_colours_are_matplotlibs_lightsource_blend():
    """The same as ``LightSource().blend_hsv`` (its defaults) at intensity (1 + i) / 2."""
    matplotlib = pytest.importorskip("matplotlib.colors", reason="matplotlib (the bench extra) is the reference")
    index = np.arange(256)
    i = np.where(index <= 205, (index - 205) / 205, (index - 205) / 50)
    assert np.allclose(colormaps.intensity(index), i)
    for name in ("viridis", "coolwarm", "gray"):
        table = colormaps.colormap(name)
        rgb = np.broadcast_to(table[:, None, :] / 255.0, (256, 256, 3)).copy()
        light = np.broadcast_to(((i + 1) / 2)[None, :, None], (256, 256, 1)).copy()
        theirs = np.rint(matplotlib.LightSource().blend_hsv(rgb, light) * 255)
        assert np.abs(colormaps.lit_rows(table) - theirs).max() <= 1, name
