"""Seam pixels on the canvas's border: the rule of svgfacets/measure/seams.py looks past it.

The gallery's pillar corridor (51) showed 10 seam pixels at 32 levels, all
in its last pixel column: there the near pillar's dark side meets its lit
front less than a pixel from the canvas's edge, so the antialiased border
pixel honestly mixes the two colours while the crisp raster shows the dark
one only beyond the canvas, which the 3 x 3 neighbourhood did not see (it
repeated the border pixel). The rule now draws the crisp raster with a
margin around the canvas; a real seam on the border is still found.
"""

import numpy as np

import svgfacets
from svgfacets.measure.oracle import wrong_pixels_against_zbuffer
from svgfacets.measure.seams import seam_counts, seam_pixels

SIZE = 40
HEAD = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{SIZE}" height="{SIZE}">'
        f'<rect width="{SIZE}" height="{SIZE}" fill="#000000"/>')


def test_an_edge_in_the_last_column_is_no_seam():
    """White up to x = 39.7, dark grey from there to past the canvas: pixel column 39 is
    7/10 white and 3/10 grey, an honest mix of the colours at and beyond the border."""
    text = HEAD + ('<path d="M0 0H39.7V40H0z" fill="#ffffff"/>'
                   '<path d="M39.7 0H46V40H39.7z" fill="#202020"/></svg>')
    count, mask = seam_pixels(text)
    assert count == 0, np.argwhere(mask)[:5].tolist()
    # The same picture turned a quarter: the bottom row.
    text = HEAD + ('<path d="M0 0H40V39.7H0z" fill="#ffffff"/>'
                   '<path d="M0 39.7H40V46H0z" fill="#202020"/></svg>')
    assert seam_counts(text) == {32: 0, 8: 0}
    assert seam_counts(text, 2) == {32: 0, 8: 0}


def test_a_seam_on_the_border_is_still_found():
    """Two white paths abutting along x = 39.5, over black: the black shows through their
    shared edge in the last column (the conflation artefact), and nowhere else."""
    text = HEAD + ('<path d="M0 0H39.5V40H0z" fill="#ffffff"/>'
                   '<path d="M39.5 0H46V40H39.5z" fill="#ffffff"/></svg>')
    count, mask = seam_pixels(text)
    assert count == SIZE
    assert np.all(mask[:, SIZE - 1]) and not mask[:, :SIZE - 1].any()


def corridor(width=200, height=150):
    """Gallery 51 at half size: two rows of pillars, the eye between them, the nearest
    pillars clipped at the near plane and reaching past the canvas's right edge."""
    shapes = [{"kind": "box", "center": [side * 1.2, y, 0.6], "size": [0.4, 0.4, 1.2],
               "ramp": "blue" if side < 0 else "gold"}
              for y in range(-4, 16, 2) for side in (-1, 1)]
    return svgfacets.scene.scene_from_dict({
        "canvas": {"width": width, "height": height},
        "camera": {"projection": "perspective", "alpha": 8, "azimuth": 268, "target": [0, 6, 0.8],
                   "distance": 10, "zoom": 55 * width / 200},
        "light": {"direction": [1, -2, 3]},
        "ground": {"z": 0, "corners": [[-3, -6], [3, -6], [3, 16], [-3, 16]]},
        "shape": shapes})


def test_perspective_corridor_has_no_seam_pixels_at_2x():
    """Before the margin: 11 pixels at 32 levels, all on the right border (the near gold
    pillar's dark side within a pixel of the edge)."""
    scene = corridor()
    text = svgfacets.render(scene)
    assert wrong_pixels_against_zbuffer(scene)[0] == 0
    assert seam_counts(text, 2) == {32: 0, 8: 0}


def test_the_grown_crisp_picture_holds_the_crisp_raster_itself():
    """The rule draws the crisp picture once, grown by a margin, and takes its inside as the crisp
    raster: it must equal the crisp picture drawn alone, pixel for pixel, at 1x and 2x."""
    from svgfacets.measure.seams import crisp, crisp_with_border, over_white
    for scene in (svgfacets.Scene([svgfacets.torus(steps=(16, 8))], canvas=svgfacets.Canvas(width=90, height=70)),
                  svgfacets.Scene([svgfacets.sphere(meridians=12, parallels=6)], ground=svgfacets.Ground(),
                                  canvas=svgfacets.Canvas(width=80, height=80))):
        text = svgfacets.render(scene)
        for scale in (1, 2):
            alone = over_white(crisp(text), scale)
            sharp, padded = crisp_with_border(text, scale, alone.shape[:2])
            assert np.array_equal(sharp, alone) and np.array_equal(padded[1:-1, 1:-1], alone)
