"""Meshes from files and mesh objects (issue 11): formats, face input, n-gons,
``closed = "auto"``, winding repair, scene files and the command line.

Every mesh is generated here (trimesh.creation or numpy) and written to
tmp_path; answers come from trimesh (areas, volumes), from analytic areas or
from a second render of the unmodified mesh.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

import svgfacets
from svgfacets import cli
from svgfacets.meshfile import MESH_SUFFIXES, load_mesh
from svgfacets.scene import mesh_scene

trimesh = pytest.importorskip("trimesh")

BACKGROUND = np.array([20.0, 0.0, 0.0])      # the canvas's default #140000


def areas(corners):
    """Total area of (n, 4, 3) facets (a triangle repeats its last corner)."""
    return 0.5 * np.linalg.norm(np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1]), axis=1).sum()


def signed_volume(corners):
    """Divergence theorem over the facets, each cut into two triangles (0, 1, 2) and (0, 2, 3)."""
    a, b, c, d = (corners[:, i] for i in range(4))
    return (np.einsum("ij,ij->i", a, np.cross(b, c)) + np.einsum("ij,ij->i", a, np.cross(c, d))).sum() / 6


def small(shape, **camera):
    return svgfacets.Scene([shape], canvas=svgfacets.Canvas(width=120, height=120),
                           camera=svgfacets.Camera(**camera))


def covered(svg):
    """Pixels (fractional at the edges) that differ from the background."""
    rgb = svgfacets.rasterize(svg)[..., :3].astype(float)
    distance = np.linalg.norm(rgb - BACKGROUND, axis=-1)
    colours, counts = np.unique(rgb[distance > 1].reshape(-1, 3), axis=0, return_counts=True)
    fill = colours[np.argmax(counts)]
    return float(np.clip(distance / np.linalg.norm(fill - BACKGROUND), 0, 1).sum()), distance > 1


@pytest.fixture(scope="module")
def sphere():
    return trimesh.creation.icosphere(subdivisions=2)


@pytest.mark.parametrize("suffix", MESH_SUFFIXES)
def test_every_format_reads_back_the_same_closed_surface(sphere, suffix, tmp_path):
    path = tmp_path / f"ball{suffix}"
    sphere.export(path)
    vertices, faces = load_mesh(path)
    assert vertices.dtype == np.float64 and vertices.shape[1] == 3
    shape = svgfacets.mesh(path)                  # a file: closed = "auto"
    assert shape.closed is True and shape.flipped_faces == 0
    assert len(shape.faces) == len(sphere.faces)
    assert len(shape.vertices) == len(sphere.vertices)      # STL's per-triangle corners merged
    assert np.isclose(areas(shape.corners()), sphere.area, rtol=1e-6)
    assert np.isclose(signed_volume(shape.corners()), sphere.volume, rtol=1e-6)
    assert "<path" in svgfacets.render(small(shape))


def test_off_files_keep_their_quads_and_polygons(tmp_path):
    # A unit cube of six quads, and a square pyramid: one quad and four triangles.
    cube = trimesh.creation.box()
    corners = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]])
    text = ("OFF\n# a pyramid\n5 5 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in corners)
            + "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n")
    (tmp_path / "pyramid.off").write_text(text)
    vertices, faces = load_mesh(tmp_path / "pyramid.off")
    assert [len(f) for f in faces] == [4, 3, 3, 3, 3]
    shape = svgfacets.mesh(tmp_path / "pyramid.off")
    assert shape.closed and shape.facet_count() == 5 and shape.split_faces == 0
    assert np.isclose(signed_volume(shape.corners()), 1 / 3)
    quads = "".join(f"4 {a} {b} {c} {d}\n" for a, b, c, d in
                    [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])
    (tmp_path / "cube.off").write_text("OFF\n8 6 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in cube.vertices) + quads)
    box = svgfacets.mesh(tmp_path / "cube.off")
    assert box.facet_count() == 6 and box.closed and np.isclose(abs(signed_volume(box.corners())), cube.volume)
    assert np.isclose(signed_volume(box.corners()), 1.0)       # re-wound outwards if the listing was not


def test_mesh_objects_trimesh_and_meshio_like(sphere):
    from types import SimpleNamespace
    reference = svgfacets.mesh(sphere.vertices, sphere.faces)
    assert np.array_equal(svgfacets.mesh(sphere).corners(), reference.corners())
    block = SimpleNamespace(type="triangle", data=sphere.faces)
    lines = SimpleNamespace(type="line", data=np.array([[0, 1]]))
    as_blocks = SimpleNamespace(points=sphere.vertices, cells=[lines, block])
    as_dict = SimpleNamespace(points=sphere.vertices, cells={"triangle": sphere.faces})
    for obj in (as_blocks, as_dict):
        assert np.array_equal(svgfacets.mesh(obj).corners(), reference.corners())
    with pytest.raises(svgfacets.SceneError) as error:
        svgfacets.mesh(SimpleNamespace(points=sphere.vertices, cells=[lines]))
    assert error.value.key == "faces"


def test_numpy_integer_faces_of_every_kind(sphere):
    reference = svgfacets.mesh(sphere.vertices, sphere.faces.tolist()).corners()
    rows = list(np.asarray(sphere.faces, np.int64))           # a list of numpy rows
    assert np.array_equal(svgfacets.mesh(sphere.vertices, rows).corners(), reference)
    for dtype in (np.int32, np.uint32, np.int16, np.uint64):
        assert np.array_equal(svgfacets.mesh(sphere.vertices, sphere.faces.astype(dtype)).corners(), reference)
    with pytest.raises(svgfacets.SceneError, match=r"must be <= 161, got 162") as error:
        svgfacets.mesh(sphere.vertices, [np.array([0, 1, 162])])
    assert error.value.key == "faces[0][2]"
    with pytest.raises(svgfacets.SceneError) as error:
        svgfacets.mesh(sphere.vertices, [[0, 1, 2], [0, True, 2]])
    assert error.value.key == "faces[1][1]"


L_SHAPE = np.array([[2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0], [0, 0, 0]], float) - [1, 1, 0]


@pytest.mark.parametrize("start", range(6))
def test_non_convex_hexagon_is_split_and_covers_its_area(start):
    face = np.roll(np.arange(6), -start)
    shape = svgfacets.mesh(L_SHAPE, [face], closed=False)
    assert shape.split_faces == 1 and shape.facet_count() == 4
    assert np.isclose(areas(shape.corners()), 3.0)            # 2 x 2 less 1 x 1
    # Seen from above at 30 px per unit. The renderer's edge stroke widens
    # every outline a little: a 2 x 2 square, of the same perimeter and edge
    # directions, measures how much.
    view = dict(alpha=90, zoom=30.0, origin=(60, 60))
    square = svgfacets.mesh([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], [[0, 1, 2, 3]], closed=False)
    widening = covered(svgfacets.render(small(square, **view)))[0] - 4.0 * 30.0 ** 2
    area, _ = covered(svgfacets.render(small(shape, **view)))
    assert 0 <= widening < 0.25 * 8 * 30
    assert abs(area - widening - 3.0 * 30.0 ** 2) <= 4


def test_convex_ngons_stay_and_prisms_close():
    # A hexagonal prism (two convex hexagons, six quads) and an L prism (two
    # non-convex hexagons): closed, and their areas and volumes are the analytic ones.
    angle = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    ring = np.column_stack([np.cos(angle), np.sin(angle)])
    for outline, area, convex in ((ring, 3 * np.sqrt(3) / 2, True), (L_SHAPE[:, :2], 3.0, False)):
        k = len(outline)
        vertices = np.vstack([np.column_stack([outline, np.zeros(k)]), np.column_stack([outline, np.ones(k)])])
        sides = [[i, (i + 1) % k, k + (i + 1) % k, k + i] for i in range(k)]
        faces = [list(range(k))[::-1], list(range(k, 2 * k))] + sides
        shape = svgfacets.mesh(vertices, faces, closed="auto")
        assert shape.closed and shape.flipped_faces == 0
        assert shape.split_faces == (0 if convex else 2)
        assert shape.convex == convex
        perimeter = np.linalg.norm(outline - np.roll(outline, -1, axis=0), axis=1).sum()
        assert np.isclose(areas(shape.corners()), 2 * area + perimeter)
        assert np.isclose(signed_volume(shape.corners()), area)


def test_non_planar_quad_is_split():
    shape = svgfacets.mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0]], [[0, 1, 2, 3]], closed=False)
    assert shape.split_faces == 1 and shape.facet_count() == 2
    planar = svgfacets.mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 3]], closed=False)
    assert planar.split_faces == 0 and planar.facet_count() == 1


def test_closed_auto_open_and_duplicated_vertices(sphere):
    assert svgfacets.mesh(sphere.vertices, sphere.faces, closed="auto").closed is True
    assert svgfacets.mesh(sphere.vertices, sphere.faces[1:], closed="auto").closed is False
    # every triangle with its own three corners (as STL stores them), a hair apart
    soup = sphere.vertices[sphere.faces].reshape(-1, 3)
    soup = soup + np.random.default_rng(1).uniform(-1e-11, 1e-11, soup.shape)
    shape = svgfacets.mesh(soup, np.arange(len(soup)).reshape(-1, 3), closed="auto")
    assert shape.closed is True and len(shape.vertices) == len(sphere.vertices)
    with pytest.raises(svgfacets.SceneError) as error:
        svgfacets.mesh(sphere.vertices, sphere.faces, closed="yes")
    assert error.value.key == "closed"


def grid_surface(n, m, twist):
    """A torus (or, with ``twist``, a Klein bottle) of n x m quads: (n, j) is (0, j) or (0, -j)."""
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    u, v = 2 * np.pi * i / n, 2 * np.pi * j / m
    if twist:       # the figure-8 immersion: consistent with (u + 2 pi, v) = (u, -v)
        radius = 3 + np.cos(u / 2) * np.sin(v) - np.sin(u / 2) * np.sin(2 * v)
        points = np.stack([radius * np.cos(u), radius * np.sin(u),
                           np.sin(u / 2) * np.sin(v) + np.cos(u / 2) * np.sin(2 * v)], axis=-1)
    else:
        points = np.stack([(3 + np.cos(v)) * np.cos(u), (3 + np.cos(v)) * np.sin(u), np.sin(v)], axis=-1)

    def index(a, b):
        wrapped = a == n
        b = np.where(wrapped & twist, -b, b) % m
        return np.where(wrapped, 0, a) * m + b

    faces = np.stack([index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)], axis=-1)
    return points.reshape(-1, 3), faces.reshape(-1, 4)


def test_non_orientable_surface_is_two_sided():
    vertices, faces = grid_surface(24, 12, twist=False)
    assert svgfacets.mesh(vertices, faces, closed="auto").closed is True
    vertices, faces = grid_surface(24, 12, twist=True)
    klein = svgfacets.mesh(vertices, faces, closed="auto")
    assert klein.closed is False and klein.flipped_faces == 0


def test_flipped_faces_are_rewound_and_render_without_holes():
    body = trimesh.creation.torus(major_radius=1.0, minor_radius=0.4, major_sections=24, minor_sections=12)
    faces = np.asarray(body.faces).copy()
    flipped = np.random.default_rng(7).random(len(faces)) < 0.3
    faces[flipped] = faces[flipped][:, ::-1]
    good = svgfacets.mesh(body.vertices, body.faces)
    fixed = svgfacets.mesh(body.vertices, faces, closed="auto")
    assert fixed.closed is True and fixed.flipped_faces == flipped.sum()
    assert np.isclose(signed_volume(fixed.corners()), body.volume)
    inside_out = svgfacets.mesh(body.vertices, body.faces[:, ::-1], closed="auto")
    assert inside_out.flipped_faces == len(faces) and np.isclose(signed_volume(inside_out.corners()), body.volume)
    reference, reference_mask = covered(svgfacets.render(small(good)))
    repaired, repaired_mask = covered(svgfacets.render(small(fixed)))
    assert abs(repaired - reference) <= 2 and (repaired_mask != reference_mask).sum() <= 2
    # taken as wound (closed = true), the same faces do leave holes: the check can fail
    broken = svgfacets.rasterize(svgfacets.render(small(svgfacets.mesh(body.vertices, faces))))
    picture = svgfacets.rasterize(svgfacets.render(small(good)))
    assert (np.abs(broken.astype(int) - picture).max(axis=-1) > 8).sum() > 50


def test_bad_files_name_the_file_and_the_key(tmp_path, monkeypatch):
    (tmp_path / "empty.stl").write_bytes(b"")
    (tmp_path / "junk.ply").write_text("this is not a ply file\n")
    (tmp_path / "lines.obj").write_text("v 0 0 0\nv 1 0 0\n")
    (tmp_path / "part.xyz").write_text("0 0 0\n")
    (tmp_path / "short.off").write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2\n")
    for name in ("empty.stl", "junk.ply", "lines.obj", "part.xyz", "missing.off", "short.off"):
        with pytest.raises(svgfacets.SceneError) as error:
            load_mesh(tmp_path / name)
        assert error.value.key == "file" and error.value.file.endswith(name)
        assert "\n" not in str(error.value)
    monkeypatch.setitem(sys.modules, "trimesh", None)          # as if not installed
    with pytest.raises(svgfacets.SceneError, match=r"reading \.stl files needs trimesh: pip install 'svgfacets\[mesh\]'"):
        load_mesh(tmp_path / "empty.stl")


def test_scene_file_names_a_mesh_relative_to_its_folder(sphere, tmp_path, monkeypatch):
    folder = tmp_path / "scenes"
    folder.mkdir()
    sphere.export(folder / "part.stl")
    (folder / "good.toml").write_text('[[shape]]\nkind = "mesh"\nfile = "part.stl"\nramp = "blue"\n')
    (folder / "bad.toml").write_text('[[shape]]\nkind = "mesh"\nfile = "nothere.stl"\n')
    monkeypatch.chdir(tmp_path)                               # not the scene's folder
    scene = svgfacets.load_scene(folder / "good.toml")
    assert scene.shapes[0].closed is True and np.isclose(areas(scene.shapes[0].corners()), sphere.area)
    with pytest.raises(svgfacets.SceneError) as error:
        svgfacets.load_scene(folder / "bad.toml")
    assert error.value.key == "shape[0].file" and "nothere.stl" in str(error.value)


def test_command_line_renders_a_mesh_file(sphere, tmp_path, capsys):
    model = tmp_path / "ball.obj"
    sphere.export(model)
    out = tmp_path / "ball.svg"
    assert cli.main(["render", str(model), "-o", str(out), "-v"]) == 0
    err = capsys.readouterr().err
    assert "mesh: 320 faces" in err and "closed" in err
    assert out.read_text().count("<path") >= 2                  # the ground and the ball
    scene = mesh_scene(model)
    top = np.asarray(scene.shapes[0].corners())[..., 2]
    size = np.ptp(sphere.vertices, axis=0).max()
    assert np.isclose(scene.ground.z, top.min() - 0.02 * size)
    (tmp_path / "broken.stl").write_text("solid nothing\nendsolid\n")
    bad = tmp_path / "bad.svg"
    assert cli.main(["render", str(tmp_path / "broken.stl"), "-o", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "broken.stl: file:" in err
    assert not bad.exists()
