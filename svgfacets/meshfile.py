"""Meshes read from files (.obj .stl .ply .off .glb) through trimesh, and a
default scene for one (``svgfacets render model.obj``).

trimesh is an optional dependency (``pip install 'svgfacets[mesh]'``),
imported only when a file is read.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from .validate import SceneError, facet_budget

#: The file formats read, by extension.
MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb")
#: Formats whose convention puts +y up (the scene's up is +z): turned upright.
Y_UP = (".obj", ".glb")


def is_mesh_file(path) -> bool:
    return Path(str(path)).suffix.lower() in MESH_SUFFIXES


def load_mesh(path, shown: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(vertices (n, 3) float64, faces)`` of a mesh file.

    ``faces`` is an ``(m, k) int64`` array, or a list of index lists when
    the faces' lengths differ. Any problem (unknown extension, missing,
    empty or broken file, trimesh not installed) raises one
    :class:`SceneError` line with the key ``file`` and the file's name
    (``shown``, default the path); it never quotes the file's contents.
    Before anything is parsed, the counts a header announces (PLY's
    elements, OFF's counts, binary STL's triangles) and the file's bytes
    are checked against the facet budget; an OBJ face with index 0 (OBJ
    counts from 1) is refused. OFF files are read here and keep their quads
    and polygons; the other formats go through trimesh, which gives
    triangles (it triangulates quads and polygons as it reads them).
    """
    name = shown or str(path)
    path = Path(path)
    suffix = Path(name).suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise SceneError("file", f"must be a mesh file ({', '.join(MESH_SUFFIXES)}), "
                                 f"got the extension {suffix or '(none)'!r}", name)
    if not path.exists():
        raise SceneError("file", "does not exist", name)
    if not path.is_file():
        raise SceneError("file", "is not a file (only regular files are read)", name)
    text = _check_sizes(path, suffix, name)
    if suffix == ".off":
        return _read_off(path, name)
    try:
        import trimesh
    except ImportError:
        raise SceneError("file", f"reading {suffix} files needs trimesh: pip install 'svgfacets[mesh]'",
                         name) from None
    try:
        # an OBJ was read whole for its checks: parsed from those bytes, not read a second time
        source = io.BytesIO(text) if text is not None else str(path)
        loaded = trimesh.load(source, file_type=suffix[1:], force="mesh", process=False)
        vertices = np.asarray(getattr(loaded, "vertices", ()), dtype=np.float64).reshape(-1, 3)
        faces = np.asarray(getattr(loaded, "faces", ()), dtype=np.int64)
    except OSError as error:
        raise SceneError("file", f"cannot be read ({error.strerror or 'a read error'})", name) from None
    except IndexError:
        raise SceneError("file", f"is not a readable {suffix} mesh (a face names a vertex it does not have)",
                         name) from None
    except Exception as error:          # a parser's failure on a broken file: its text may quote the file
        raise SceneError("file", f"is not a readable {suffix} mesh (the reader stopped with "
                                 f"{type(error).__name__})", name) from None
    if faces.ndim != 2 or len(faces) == 0 or len(vertices) < 3:
        raise SceneError("file", f"holds no faces (is it an empty or broken {suffix} file?)", name)
    if not np.all(np.isfinite(vertices)):
        raise SceneError("file", "has vertices that are not finite numbers", name)
    return vertices, faces


#: The bytes of a mesh file read per facet of the budget (an OBJ line per
#: vertex and per face is under 100; normals and texture coordinates add as much).
BYTES_PER_FACET = 256
BUDGET_HINT = "(the facet budget; raise it with the environment variable SVGFACETS_MAX_FACETS)"
#: An OBJ face whose vertex (before any /texture/normal) is index 0, which OBJ does not have.
_OBJ_ZERO = re.compile(rb"^[ \t]*f[ \t][^\n]*?(?<=[ \t])[-+]?0+(?=[/ \t\r\n]|$)", re.MULTILINE)
#: A PLY header's element counts.
_PLY_ELEMENT = re.compile(rb"^element[ \t]+(vertex|face)[ \t]+(\d+)", re.MULTILINE)


def _check_sizes(path: Path, suffix: str, name: str) -> bytes | None:
    """Refuse a file by its size and the counts its header announces, before it is parsed;
    an OBJ's bytes (read whole for its index check), else ``None``."""
    budget = facet_budget()
    size = path.stat().st_size
    if size > BYTES_PER_FACET * budget:
        raise SceneError("file", f"has {size:,} bytes, over the {BYTES_PER_FACET * budget:,} read for "
                                 f"the budget of {budget:,} facets {BUDGET_HINT}", name)
    announced = {}
    try:
        with open(path, "rb") as handle:
            head = handle.read(65536)
            if suffix == ".obj":
                head += handle.read()
    except OSError as error:
        raise SceneError("file", f"cannot be read ({error.strerror or 'a read error'})", name) from None
    if suffix == ".ply":
        announced = {kind.decode(): int(count) for kind, count in _PLY_ELEMENT.findall(head.split(b"end_header")[0])}
    elif suffix == ".stl" and len(head) >= 84 and not head.lstrip().startswith(b"solid"):
        announced = {"face": int.from_bytes(head[80:84], "little")}
    elif suffix == ".off":
        words = b" ".join(line.split(b"#")[0] for line in head.splitlines()[:3]).split()
        if len(words) >= 3 and words[1].isdigit() and words[2].isdigit():
            announced = {"vertex": int(words[1]), "face": int(words[2])}
    elif suffix == ".obj":
        zero = _OBJ_ZERO.search(head)
        if zero:
            line = head.count(b"\n", 0, zero.start()) + 1
            raise SceneError("file", f"line {line}: a face names vertex 0; OBJ counts vertices from 1 "
                                     "(and from -1 backwards)", name)
    limits = {"face": ("faces", budget), "vertex": ("vertices", 3 * budget)}
    for kind, (noun, limit) in limits.items():
        if announced.get(kind, 0) > limit:
            raise SceneError("file", f"its header announces {announced[kind]:,} {noun}, over the "
                                     f"{limit:,} allowed by the budget of {budget:,} facets {BUDGET_HINT}", name)
    return head if suffix == ".obj" else None


def _read_off(path: Path, name: str):
    """An OFF file (``OFF``/``COFF``/``NOFF``/``CNOFF``, 3D), faces kept as they are.

    Text: one line per vertex and per face, so the lines are split in Python;
    the numbers then go through numpy. Errors name what was expected, never
    the text found.
    """
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            lines = [line.split("#", 1)[0].split() for line in handle]
    except OSError as error:
        raise SceneError("file", f"cannot be read ({error.strerror or 'a read error'})", name) from None
    lines = [line for line in lines if line]
    try:
        if not lines or lines[0][0] not in ("OFF", "COFF", "NOFF", "CNOFF"):
            raise ValueError("the first word is not OFF")
        head = lines[0]
        counts, start = (head[1:], 1) if len(head) > 1 else (lines[1], 2)
        try:
            vertex_count, face_count = int(counts[0]), int(counts[1])
        except (ValueError, IndexError):
            raise ValueError("no vertex and face counts after OFF") from None
        rows = lines[start:start + vertex_count]
        try:
            vertices = np.array([row[:3] for row in rows], dtype=np.float64).reshape(-1, 3)
        except ValueError:
            raise ValueError("a vertex line that is not three numbers") from None
        face_rows = lines[start + vertex_count:start + vertex_count + face_count]
        if len(vertices) != vertex_count or len(face_rows) != face_count:
            raise ValueError(f"{vertex_count} vertices and {face_count} faces announced, fewer found")
        try:
            faces = [[int(i) for i in row[1:1 + int(row[0])]] for row in face_rows]
        except ValueError:
            raise ValueError("a face line that is not whole numbers") from None
        if any(len(face) != int(row[0]) for face, row in zip(faces, face_rows)):
            raise ValueError("a face lists fewer indices than it announces")
    except (ValueError, IndexError) as error:
        reason = str(error) if isinstance(error, ValueError) else "truncated"
        raise SceneError("file", f"is not a readable .off mesh ({reason})", name) from None
    if not faces or len(vertices) < 3:
        raise SceneError("file", "holds no faces (is it an empty or broken .off file?)", name)
    if not np.all(np.isfinite(vertices)):
        raise SceneError("file", "has vertices that are not finite numbers", name)
    if len({len(face) for face in faces}) == 1:
        return vertices, np.asarray(faces, dtype=np.int64)
    return vertices, faces
