"""Translucent shapes against an independent oracle: z-buffers of the opaque facets and of each
translucent shape's, composited at its opacity (svgfacets.measure.oracle.blended_zbuffer)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

import svgfacets as sf
from svgfacets.measure.oracle import blended_zbuffer, wrong_pixels_blended
from svgfacets.measure.seams import seam_counts

GALLERY = Path(__file__).resolve().parent.parent / "gallery"


def torus_and_sphere(opacity=0.5, canvas=(160, 128), flat=False, **more):
    """The sphere through the torus's hole: in front of its far side, behind its near side.

    ``flat``: each in one colour (one-colour ramps), so that the oracle can check whole
    regions, not only the inside of each facet.
    """
    red, blue = (["#c03020", "#c03020"], ["#2050ff", "#2050ff"]) if flat else ("red", "blue")
    return sf.Scene([sf.torus(steps=(24, 12), ramp=red),
                     sf.sphere(radius=0.55, meridians=24, parallels=12, ramp=blue, center=(0, 0, 0.3),
                               opacity=opacity)], canvas=sf.Canvas(width=canvas[0], height=canvas[1]), **more)


def test_a_translucent_sphere_through_a_torus_matches_the_oracle():
    scene = torus_and_sphere(flat=True)
    expected, checked = blended_zbuffer(scene)
    raster = sf.rasterize(sf.render(scene))[..., :3].astype(float)
    assert checked.sum() > 15000
    assert np.sum(checked & np.any(np.abs(raster - expected) > 3, axis=-1)) == 0    # wrong_pixels_blended's rule
    # The check saw blending: pixels where the sphere's front surface shows over the torus
    # or the background (the torus's near side hides its lower part).
    alone, _ = blended_zbuffer(scene.replace(shapes=scene.shapes[:1]))
    blended = checked & np.any(np.abs(expected - alone) > 8, axis=-1)
    assert blended.sum() > 800
    # ... and it tells a wrong picture: the sphere drawn opaque is far off there.
    opaque = sf.rasterize(sf.render(torus_and_sphere(opacity=1, flat=True)))[..., :3]
    assert np.sum(blended & np.any(np.abs(opaque - expected) > 8, axis=-1)) > 800


def test_a_big_facet_behind_many_small_ones_matches_the_oracle():
    """A translucent box whose top is overlapped by more facets than the hidden-polygon cut takes
    (svgfacets.hidden.MAX_OCCLUDERS_CLIPPED): drawn whole in its group, with the sphere's facets
    in front of it drawn there too, at their own colour."""
    scene = sf.Scene([sf.box(size=(3, 3, 0.5), center=(1, 1, -0.9), opacity=0.6, ramp="gold"),
                      sf.sphere(radius=0.6, meridians=32, parallels=16)], canvas=sf.Canvas(width=120, height=120))
    wrong, checked = wrong_pixels_blended(scene)
    assert wrong == 0 and checked > 6000
    text = sf.render(scene)
    group = text[text.index('<g opacity="0.6">'):]
    assert text.count('<g opacity="0.6">') == 1 and "translucent-0" in group


def test_two_translucent_shapes_apart_in_depth():
    scene = sf.Scene([sf.torus(steps=(24, 12)),
                      sf.sphere(radius=0.45, meridians=24, parallels=12, ramp="blue", opacity=0.5, center=(0, 0, 0.3)),
                      sf.sphere(radius=0.3, meridians=24, parallels=12, ramp="green", opacity=0.7,
                                center=(-1.2, -1.2, 0.6))], canvas=sf.Canvas(width=160, height=128))
    wrong, checked = wrong_pixels_blended(scene)
    assert wrong == 0 and checked > 12000
    text = sf.render(scene)
    # Farthest first: the blue sphere at the centre, then the green one nearer the eye.
    assert text.index('<g opacity="0.5">') < text.index('<g opacity="0.7">')


def test_what_a_translucent_shape_covers_stays_in_the_file():
    """The opaque part of the picture is the picture without the translucent shape, path for path."""
    scene = torus_and_sphere()
    with_sphere, without = sf.render(scene), sf.render(scene.replace(shapes=scene.shapes[:1]))

    def facet_paths(text):
        block = re.search(r'<g id="sf[0-9a-f]{8}-facets">(.*?)</g>', text).group(1)
        return block

    assert facet_paths(with_sphere) == facet_paths(without)
    assert "translucent-0" in with_sphere and 'opacity="0.5"' in with_sphere
    assert seam_counts(with_sphere) == {32: 0, 8: 0}


def test_opacity_1_is_todays_picture_and_0_draws_nothing():
    scene = sf.load_scene(GALLERY / "18-torus-and-sphere.toml")
    same = scene.replace(shapes=tuple(s.__class__(**{**_fields(s), "opacity": 1.0}) for s in scene.shapes))
    assert sf.render(same) == (GALLERY / "18-torus-and-sphere.svg").read_text(encoding="utf-8")
    hidden = torus_and_sphere(opacity=0.0)
    assert "translucent" not in sf.render(hidden)
    assert np.array_equal(sf.rasterize(sf.render(hidden)),
                          sf.rasterize(sf.render(hidden.replace(shapes=hidden.shapes[:1]))))


def test_a_translucent_shape_casts_no_shadow():
    ground = sf.Ground(z=-0.6, corners=((2, 2), (-2, 2), (-2, -2), (2, -2)))
    scene = torus_and_sphere(ground=ground)
    shadow = re.compile(r'<path clip-path="url\(#sf[0-9a-f]{8}-ground\)" d="([^"]*)"')
    alone = sf.render(scene.replace(shapes=scene.shapes[:1]))
    assert shadow.search(sf.render(scene)).group(1) == shadow.search(alone).group(1)


def _fields(shape):
    from dataclasses import fields
    return {f.name: getattr(shape, f.name) for f in fields(shape)}


def test_a_translucent_sphere_in_perspective_matches_the_oracle():
    scene = torus_and_sphere(flat=True, camera=sf.Camera(projection="perspective", distance=6))
    wrong, checked = wrong_pixels_blended(scene)
    assert wrong == 0 and checked > 15000


def test_lines_show_through_a_translucent_shape():
    """A line through a translucent sphere's centre, across the view, shows tinted by the
    sphere in front of it (a * sphere + (1 - a) * line); a line in front of the sphere keeps its
    own colour; and a line behind an opaque box stays hidden (as among opaque shapes)."""
    from helpers import eye_basis
    camera = sf.Camera()
    eye, right, up = eye_basis(camera.alpha, camera.azimuth)
    behind = sf.line([-2 * right, 2 * right], color="#ff0000", width=5)
    front = sf.line([1.5 * eye - 2 * right + 0.5 * up, 1.5 * eye + 2 * right + 0.5 * up], color="#00c000", width=5)
    box = sf.box(size=(0.6, 0.6, 0.6), center=tuple(-2.0 * eye + 1.2 * right), ramp=["#000000", "#000000"])
    blue = ["#2050ff", "#2050ff"]
    scene = sf.Scene([sf.sphere(radius=1, meridians=32, parallels=16, ramp=blue, opacity=0.5), box,
                      behind, front, sf.line([-3 * eye + 1.2 * right - 2 * up, -3 * eye + 1.2 * right + 2 * up],
                                             color="#ff00ff", width=5)],
                     canvas=sf.Canvas(width=200, height=200, background="#ffffff"))
    frame = sf.prepare(scene)
    image = sf.rasterize(sf.render(scene))[..., :3].astype(float)

    def at(point):
        x, y = frame.view.project(np.asarray(point, float)[None])[0]
        return image[int(y), int(x)]

    sphere, red, green = np.array([0x20, 0x50, 0xff]), np.array([255, 0, 0]), np.array([0, 0xc0, 0])
    assert np.abs(at(0.3 * right) - (0.5 * sphere + 0.5 * red)).max() <= 3      # tinted, inside the disc
    assert np.abs(at(1.6 * right) - red).max() <= 3                               # outside the disc
    assert np.abs(at(1.5 * eye + 0.3 * right + 0.5 * up) - green).max() <= 3    # in front of the sphere
    # The opaque box is nearer than the magenta line: it hides it there (beside the red line).
    assert np.abs(at(1.2 * right + 0.2 * up)).max() <= 3
    assert np.abs(at(1.2 * right + 1.5 * up) - np.array([255, 0, 255])).max() <= 3
