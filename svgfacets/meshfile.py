"""Meshes read from files (.obj .stl .ply .off .glb) through trimesh, and a
default scene for one (``svgfacets render model.obj``).

trimesh is an optional dependency (``pip install 'svgfacets[mesh]'``),
imported only when a file is read.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .validate import SceneError

#: The file formats read, by extension.
MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb")
#: Formats whose convention puts +y up (the scene's up is +z): turned upright.
Y_UP = (".obj", ".glb")


def is_mesh_file(path) -> bool:
    return Path(str(path)).suffix.lower() in MESH_SUFFIXES


def load_mesh(path) -> tuple[np.ndarray, np.ndarray]:
    """``(vertices (n, 3) float64, faces)`` of a mesh file.

    ``faces`` is an ``(m, k) int64`` array, or a list of index lists when
    the faces' lengths differ. Any problem (unknown extension, missing,
    empty or broken file, trimesh not installed) raises one
    :class:`SceneError` line with the key ``file`` and the file's name.
    OFF files are read here and keep their quads and polygons; the other
    formats go through trimesh, which gives triangles (it triangulates
    quads and polygons as it reads them).
    """
    name = str(path)
    suffix = Path(name).suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise SceneError("file", f"must be a mesh file ({', '.join(MESH_SUFFIXES)}), "
                                 f"got the extension {suffix or '(none)'!r}", name)
    if not Path(name).exists():
        raise SceneError("file", "does not exist", name)
    if not Path(name).is_file():
        raise SceneError("file", "is not a file", name)
    if suffix == ".off":
        return _read_off(name)
    try:
        import trimesh
    except ImportError:
        raise SceneError("file", f"reading {suffix} files needs trimesh: pip install 'svgfacets[mesh]'",
                         name) from None
    try:
        loaded = trimesh.load(name, force="mesh", process=False)
        vertices = np.asarray(getattr(loaded, "vertices", ()), dtype=np.float64).reshape(-1, 3)
        faces = np.asarray(getattr(loaded, "faces", ()), dtype=np.int64)
    except OSError as error:
        raise SceneError("file", f"cannot be read ({error.strerror or error})", name) from None
    except Exception as error:          # a parser's failure on a broken file: any exception type
        detail = str(error).strip().splitlines()[0][:120] if str(error).strip() else type(error).__name__
        raise SceneError("file", f"is not a readable {suffix} mesh ({detail})", name) from None
    if faces.ndim != 2 or len(faces) == 0 or len(vertices) < 3:
        raise SceneError("file", f"holds no faces (is it an empty or broken {suffix} file?)", name)
    if not np.all(np.isfinite(vertices)):
        raise SceneError("file", "has vertices that are not finite numbers", name)
    return vertices, faces


def _read_off(name: str):
    """An OFF file (``OFF``/``COFF``/``NOFF``/``CNOFF``, 3D), faces kept as they are.

    Text: one line per vertex and per face, so the lines are split in Python;
    the numbers then go through numpy.
    """
    try:
        with open(name, encoding="utf-8", errors="replace") as handle:
            lines = [line.split("#", 1)[0].split() for line in handle]
    except OSError as error:
        raise SceneError("file", f"cannot be read ({error.strerror or error})", name) from None
    lines = [line for line in lines if line]
    try:
        head = lines[0]
        if head[0] not in ("OFF", "COFF", "NOFF", "CNOFF"):
            raise ValueError(f"the first word is {head[0][:20]!r}, not OFF")
        counts, start = (head[1:], 1) if len(head) > 1 else (lines[1], 2)
        vertex_count, face_count = int(counts[0]), int(counts[1])
        rows = lines[start:start + vertex_count]
        vertices = np.array([row[:3] for row in rows], dtype=np.float64).reshape(-1, 3)
        face_rows = lines[start + vertex_count:start + vertex_count + face_count]
        if len(vertices) != vertex_count or len(face_rows) != face_count:
            raise ValueError(f"{vertex_count} vertices and {face_count} faces announced, fewer found")
        faces = [[int(i) for i in row[1:1 + int(row[0])]] for row in face_rows]
        if any(len(face) != int(row[0]) for face, row in zip(faces, face_rows)):
            raise ValueError("a face lists fewer indices than it announces")
    except (ValueError, IndexError) as error:
        raise SceneError("file", f"is not a readable .off mesh ({str(error)[:120] or 'truncated'})", name) from None
    if not faces or len(vertices) < 3:
        raise SceneError("file", "holds no faces (is it an empty or broken .off file?)", name)
    if not np.all(np.isfinite(vertices)):
        raise SceneError("file", "has vertices that are not finite numbers", name)
    if len({len(face) for face in faces}) == 1:
        return vertices, np.asarray(faces, dtype=np.int64)
    return vertices, faces
