"""The committed gallery is what the code renders, byte for byte.

Rendering is deterministic (same scene, same bytes), so any change to the
pipeline's output shows here: a refactoring must leave every SVG identical,
and a change meant to alter the pictures must regenerate the gallery
(``svgfacets gallery -o gallery``) in the same commit.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import svgfacets
from svgfacets.animation import animate
from svgfacets.scene import gallery_scenes

GALLERY = Path(__file__).resolve().parent.parent / "gallery"


@pytest.mark.parametrize("scene_path", gallery_scenes(), ids=lambda p: p.stem)
def test_gallery_svg_is_what_the_scene_renders(scene_path):
    scene = svgfacets.load_scene(scene_path)
    text = animate(scene, workers=1) if scene.animation is not None else svgfacets.render(scene)
    committed = (GALLERY / f"{scene_path.stem}.svg").read_text(encoding="utf-8")
    assert text == committed, (f"gallery/{scene_path.stem}.svg is stale or the output changed: "
                               "regenerate it with `svgfacets gallery -o gallery`")


def test_the_gallery_lists_every_scene_file():
    assert [p.name for p in gallery_scenes()] == sorted(p.name for p in GALLERY.glob("*.toml"))
