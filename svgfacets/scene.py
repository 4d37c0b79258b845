"""Scene description: frozen dataclasses, and ``load_scene`` for TOML files.

Scene files are plain data read with the standard library's ``tomllib``;
nothing in them is ever executed.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, fields, replace
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

import numpy as np

from . import colors, datafile, meshfile, reads
from .elements import ELEMENTS, Axes, Label, Line, Point
from .geometry import rotation
from .shapes import KINDS, Mesh, Shape, Sphere, make
from .colors import Color
from .validate import (LENGTH, MAX_COORDINATE, PER_LENGTH, Bounds, BudgetError, Meaning, SceneError, Vec2, Vec3,
                       boolean, check_budget, checked, choice, environment_budget, number, text, unknown_keys,
                       vector)

SEED_GROUND = ((2.0, 3.0), (-2.0, 3.0), (-2.0, -2.0), (2.0, -2.0))

#: Drawing orders: "auto" (culling alone for one closed convex shape, else
#: the exact order), "exact" (proven for every overlapping pair, splitting
#: facets in cycles), "painter" (the seed's sort on mean depth), "given" (the
#: facets' own order, e.g. the pyramids' recursion).
ORDERS = ("auto", "exact", "painter", "given")

#: Camera projections: "parallel" (the seed's) and "perspective" (an eye at a finite distance).
PROJECTIONS = ("parallel", "perspective")

#: What a facet whose index ``ambient + diffuse * cos`` falls below the
#: background index becomes (:class:`Light`, :func:`svgfacets.lighting.clamped`).
UNLIT = ("auto", "background", "ambient")


def _set(obj, name, value):
    object.__setattr__(obj, name, value)


@dataclass(frozen=True)
class Canvas:
    """The picture: size in px, background, title and description, precision.

    ``precision`` is the number of decimals of a pixel kept in coordinates
    (0 to 3): coordinates are written as integers in a viewBox scaled by
    ``10 ** precision``. Left out (``None``), it is 1, or, when shapes give
    a ``tolerance``, the fewest decimals whose rounding stays within a
    fifth of the smallest (:func:`svgfacets.render.resolve_tolerances`).
    ``margin`` is the free border (px) kept when the camera fits the scene.
    """

    width: Annotated[int, Bounds(1, 100_000)] = 800
    height: Annotated[int, Bounds(1, 100_000)] = 800
    background: Color = "#140000"     # seed: co[20], the ramp's background index
    title: str = "svgfacets"
    description: str = ""
    precision: Annotated[int, Bounds(0, 3)] | None = None
    margin: Annotated[float, Bounds(0)] = 24.0

    def __post_init__(self):
        _set(self, "width", checked(self, "width"))
        _set(self, "height", checked(self, "height"))
        colors.parse_color(self.background, "background")
        _set(self, "title", text(self.title, "title"))
        _set(self, "description", text(self.description, "description"))
        if self.precision is not None:
            _set(self, "precision", checked(self, "precision"))
        _set(self, "margin", checked(self, "margin"))


@dataclass(frozen=True)
class Camera:
    """The seed's parallel projection, or a perspective one.

    ``alpha``: degrees of the eye above the horizontal (seed: 45).
    ``azimuth``: degrees, from +x towards +y, of the horizontal direction
    towards the eye (seed: 225, the eye on the side of negative x and y).
    ``zoom`` (px per unit) and ``origin`` ([x, y] px of the scene origin):
    chosen to fit the canvas when absent; given, they are the seed's.

    ``projection = "perspective"`` puts the eye at ``target + distance *
    eye``: a point at depth ``d`` along the eye vector (from the target)
    lands at ``origin + zoom * distance / (distance - d) * (right, -up)``
    (its coordinates from the target), so ``zoom`` holds on the plane
    through the target, and ``origin`` is where the target lands.
    ``target`` defaults to the centre of the box around the scene, and
    ``distance`` to where the scene's bounding sphere fills about 40
    degrees of view (:func:`svgfacets.projection.perspective_view`).
    A parallel camera reads neither (a scene switches ``projection`` alone).
    """

    alpha: Annotated[float, Bounds(-90, 90)] = 45.0
    azimuth: Annotated[float, Bounds(-360, 720)] = 225.0
    zoom: Annotated[float, Bounds(0, low_open=True), PER_LENGTH] | None = None
    origin: Vec2 | None = None
    projection: Literal[PROJECTIONS] = "parallel"
    distance: Annotated[float, Bounds(0, low_open=True), Meaning(
        "perspective only: from the target to the eye, in scene units"), LENGTH] | None = None
    target: Annotated[Vec3, Meaning("perspective only: the point looked at"), LENGTH] | None = None

    def __post_init__(self):
        _set(self, "alpha", checked(self, "alpha"))
        _set(self, "azimuth", checked(self, "azimuth"))
        if self.zoom is not None:
            _set(self, "zoom", checked(self, "zoom"))
        if self.origin is not None:
            _set(self, "origin", checked(self, "origin"))
        choice(self.projection, "projection", PROJECTIONS)
        for name in ("distance", "target"):          # kept under "parallel" too: switching back and forth
            if getattr(self, name) is not None:
                _set(self, name, checked(self, name))


@dataclass(frozen=True)
class Light:
    """Parallel light and the seed's shading constants.

    ``direction`` points towards the source (normalised here). A facet whose
    index ``ambient + diffuse * cos`` falls below ``background_index`` takes
    the ramp's colour at that index, which for the red ramp is the seed's
    background ``co[20]`` (``unlit = "background"``, the seed's rule), or
    has its cosine clamped at 0 (``unlit = "ambient"``, the seed's torus).
    ``unlit = "auto"`` (the default) is ``"background"`` for the seed's
    analytic shapes and ``"ambient"`` for meshes, so that no visible part
    of a mesh takes the background colour
    (:func:`svgfacets.lighting.clamped`).
    """

    direction: Vec3 = (0.0, -1.0, 1.0)
    ambient: Annotated[float, Bounds(0, 255)] = 25.0
    diffuse: Annotated[float, Bounds(0, 255)] = 180.0
    specular_threshold: Annotated[float, Bounds(-1, 1, high_open=True)] = 0.92     # < 1: the highlight needs a cone
    specular_gain: Annotated[float, Bounds(0, 255)] = 55.0
    background_index: Annotated[int, Bounds(0, 255)] = 20
    unlit: Literal[UNLIT] = "auto"

    def __post_init__(self):
        direction = checked(self, "direction")
        biggest = max(abs(v) for v in direction)
        if biggest == 0:
            raise SceneError("direction", f"must be a non-zero vector towards the light, got {list(direction)}")
        scaled = [v / biggest for v in direction]      # no overflow for huge components
        length = math.hypot(*scaled)
        _set(self, "direction", tuple(v / length for v in scaled))
        for name in ("ambient", "diffuse", "specular_threshold"):
            _set(self, name, checked(self, name))
        _set(self, "specular_gain", checked(self, "specular_gain"))
        _set(self, "background_index", checked(self, "background_index"))
        _set(self, "unlit", choice(self.unlit, "unlit", UNLIT))


@dataclass(frozen=True)
class Ground:
    """A horizontal polygon at height ``z`` that receives the cast shadow."""

    z: Annotated[float, LENGTH] = -1.0
    corners: Annotated[tuple[Vec2, ...], LENGTH] = SEED_GROUND
    color: Color = "#00a000"
    shadow_color: Color = "#004000"
    shadow: bool = True

    def __post_init__(self):
        _set(self, "z", checked(self, "z"))
        if (isinstance(self.corners, (str, bytes, dict)) or not hasattr(self.corners, "__len__")
                or len(self.corners) < 3):
            raise SceneError("corners", "must be a list of at least 3 [x, y] points")
        _set(self, "corners", tuple(vector(c, f"corners[{i}]", 2, magnitude=MAX_COORDINATE)
                                    for i, c in enumerate(self.corners)))
        colors.parse_color(self.color, "color")
        colors.parse_color(self.shadow_color, "shadow_color")
        boolean(self.shadow, "shadow")

    def polygon(self) -> np.ndarray:
        """``(k, 3)`` corners in 3D."""
        xy = np.asarray(self.corners, dtype=float)
        return np.column_stack([xy, np.full(len(xy), self.z)])


@dataclass(frozen=True)
class Animation:
    """``frames`` pictures over ``duration`` seconds, looping or not.

    ``vary`` maps a parameter name to ``[first, last]``: frame ``k`` of
    ``n`` gives it ``first + (last - first) * k / (n - 1)``. Every shape
    whose ``params`` has that name (surfaces, surfaces of revolution) takes
    the value.
    """

    frames: Annotated[int, Bounds(1, 10_000)] = 24
    duration: Annotated[float, Bounds(0, low_open=True)] = 2.0
    loop: bool = True
    vary: dict[str, Vec2] = field(default_factory=dict)

    def __post_init__(self):
        _set(self, "frames", checked(self, "frames"))
        _set(self, "duration", checked(self, "duration"))
        boolean(self.loop, "loop")
        if not isinstance(self.vary, dict):
            raise SceneError("vary", "must be a table of name = [first, last]")
        vary = {}
        for name, span in self.vary.items():
            if isinstance(span, (str, bytes)) or not hasattr(span, "__len__") or len(span) != 2:
                raise SceneError(f"vary.{name}", f"must be [first, last], got {span!r}")
            vary[name] = (number(span[0], f"vary.{name}[0]"), number(span[1], f"vary.{name}[1]"))
        _set(self, "vary", vary)

    def values(self) -> list[dict]:
        """The parameter values of each frame."""
        steps = np.linspace(0.0, 1.0, self.frames) if self.frames > 1 else np.zeros(1)
        return [{name: first + (last - first) * float(t) for name, (first, last) in self.vary.items()}
                for t in steps]


#: Where a colour bar stands, beside the canvas.
POSITIONS = ("right", "left", "top", "bottom")


@dataclass(frozen=True)
class Colorbar:
    """A colour bar beside the figure: the colormap of a shape coloured by value, ticked on its range.

    ``shape`` is that shape's index (by default the first with ``color_by``).
    The bar stands on the ``position`` side of the canvas, which the SVG
    grows by the bar's room; the figure itself keeps its place and size.
    ``size = [thickness, length]`` in px (by default 16 by 70 % of the
    canvas's side along the bar). ``ticks``: about how many ticks, at round
    values, or the values themselves (those outside the range are left
    out). ``label`` is written beside the bar (along it, turned, when the
    bar stands upright). ``color`` paints the outline, ticks and text (by
    default black on a light background, white on a dark one).
    """

    shape: Annotated[int, Bounds(0)] | None = None
    position: Literal[POSITIONS] = "right"
    size: Annotated[Vec2, Bounds(1, 100_000)] | None = None
    ticks: Annotated[int, Bounds(0, 50)] | tuple[float, ...] = 5
    label: str = ""
    font_size: Annotated[float, Bounds(1, 200)] = 12.0
    color: Color | None = None

    def __post_init__(self):
        if self.shape is not None:
            _set(self, "shape", checked(self, "shape"))
        _set(self, "position", choice(self.position, "position", POSITIONS))
        if self.size is not None:
            _set(self, "size", checked(self, "size"))
        if isinstance(self.ticks, (list, tuple)):
            _set(self, "ticks", tuple(number(v, f"ticks[{i}]", magnitude=MAX_COORDINATE)     # x, y or z values too
                                      for i, v in enumerate(self.ticks)))
        else:
            _set(self, "ticks", number(self.ticks, "ticks", integer=True, low=0, high=50))
        _set(self, "label", text(self.label, "label"))
        _set(self, "font_size", checked(self, "font_size"))
        if self.color is not None:
            colors.parse_color(self.color, "color")


@dataclass(frozen=True)
class Scene:
    """Shapes, canvas, camera, light and an optional ground.

    ``pair_budget``: the most candidate pairs of overlapping facets the exact
    order examines before it falls back to the painter's (with a
    :class:`svgfacets.ordering.PairBudgetWarning`); ``None`` takes the
    environment variable ``SVGFACETS_MAX_PAIRS``, else 32,000,000
    (:func:`svgfacets.pairs.pair_budget`).

    >>> import svgfacets
    >>> scene = svgfacets.Scene([svgfacets.sphere(meridians=24, parallels=12)])
    >>> svgfacets.render(scene).startswith("<?xml")
    True
    """

    shapes: tuple[Shape, ...] = ()
    canvas: Canvas = field(default_factory=Canvas)
    camera: Camera = field(default_factory=Camera)
    light: Light = field(default_factory=Light)
    ground: Ground | None = None
    order: Literal[ORDERS] = "auto"
    animation: Animation | None = None
    pair_budget: Annotated[int, Bounds(1)] | None = None
    marks: tuple[Line | Point | Label | Axes, ...] = ()
    colorbar: Colorbar | None = None

    def __post_init__(self):
        given = tuple(self.shapes) if not isinstance(self.shapes, (Shape, *MARKS)) else (self.shapes,)
        marks = tuple(self.marks) if not isinstance(self.marks, MARKS) else (self.marks,)
        for i, mark in enumerate(marks):
            if not isinstance(mark, MARKS):
                raise SceneError(f"marks[{i}]", f"must be a line, point, label or Axes, got {type(mark).__name__}")
        for i, shape in enumerate(given):
            if not isinstance(shape, (Shape, *MARKS)):
                raise SceneError(f"shape[{i}]", f"must be a shape (sphere, torus) or a line, point, label or Axes, "
                                                f"got {type(shape).__name__}")
        # Lines, points, labels and axes may come with the shapes: they are kept apart, in order.
        shapes = tuple(s for s in given if isinstance(s, Shape))
        _set(self, "marks", marks + tuple(s for s in given if isinstance(s, MARKS)))
        for i, shape in enumerate(shapes):
            try:
                shape.check_values()
            except SceneError as error:
                raise error.within(f"shape[{i}]") from None
        _set(self, "shapes", shapes)
        check_budget("shapes", sum(shape.facet_count() for shape in shapes))
        for name, cls in (("canvas", Canvas), ("camera", Camera), ("light", Light)):
            if not isinstance(getattr(self, name), cls):
                raise SceneError(name, f"must be a {cls.__name__}")
        if self.ground is not None and not isinstance(self.ground, Ground):
            raise SceneError("ground", "must be a Ground or None")
        choice(self.order, "order", ORDERS)
        if self.pair_budget is not None:
            _set(self, "pair_budget", checked(self, "pair_budget"))
        else:
            environment_budget("SVGFACETS_MAX_PAIRS", low=1)       # a bad value fails here, before any work
        if self.animation is not None and not isinstance(self.animation, Animation):
            raise SceneError("animation", "must be an Animation or None")
        if self.colorbar is not None:
            self._check_colorbar()

    def _check_colorbar(self):
        if not isinstance(self.colorbar, Colorbar):
            raise SceneError("colorbar", "must be a Colorbar or None")
        valued = [i for i, s in enumerate(self.shapes) if s.color_by is not None]
        index = self.colorbar.shape
        if index is None:
            if not valued:
                raise SceneError("colorbar", "needs a shape coloured by value (give one color_by)")
        elif index not in valued:
            which = (f"shape[{index}] has no color_by" if index < len(self.shapes)
                     else f"there are {len(self.shapes)} shapes")
            allowed = ", ".join(map(str, valued)) or "none"
            raise SceneError("colorbar.shape", f"must be the index of a shape coloured by value ({allowed}): "
                                               f"{which}")

    @property
    def colorbar_shape(self) -> int | None:
        """The index of the shape the colour bar shows, or ``None`` without a bar."""
        if self.colorbar is None:
            return None
        if self.colorbar.shape is not None:
            return self.colorbar.shape
        return next(i for i, s in enumerate(self.shapes) if s.color_by is not None)

    def replace(self, **changes) -> "Scene":
        return replace(self, **changes)

    # Notebook hooks: the scene shows itself as its figure (svgfacets.figures),
    # imported here because the renderer imports this module.

    def _repr_svg_(self) -> str:
        from .figures import Figure
        return Figure(self)._repr_svg_()

    def _repr_png_(self):
        from .figures import Figure
        return Figure(self)._repr_png_()

    def _repr_mimebundle_(self, include=None, exclude=None):
        from .figures import Figure
        return Figure(self)._repr_mimebundle_(include=include, exclude=exclude)


#: What a scene draws over its shapes (:mod:`svgfacets.elements`).
MARKS = (Line, Point, Label, Axes)


def seed_scene() -> Scene:
    """The seed's full figure: a 150 x 150 sphere above a green ground, with its shadow."""
    return Scene(
        shapes=(Sphere(),),
        ground=Ground(),
        canvas=Canvas(title="svgfacets: the seed's sphere, ground and cast shadow"),
    )


def gallery_scenes() -> list[Path]:
    """The gallery's TOML scenes, in order: installed with the package
    (``svgfacets.gallery``), or a checkout's ``gallery/`` folder."""
    try:
        folder = resources.files("svgfacets.gallery")
        scenes = sorted((Path(str(p)) for p in folder.iterdir() if p.name.endswith(".toml")),
                        key=lambda p: p.name)
    except (ModuleNotFoundError, FileNotFoundError, NotADirectoryError):
        scenes = []
    if not scenes:                      # a checkout on sys.path without an install
        scenes = sorted((Path(__file__).parent.parent / "gallery").glob("*.toml"))
    return scenes


def mesh_scene(path):
    """A scene for one mesh file: the mesh (``closed = "auto"``), the camera
    fitting it, the default light, and a ground just under it.

    OBJ and glTF put +y up: those meshes are turned (90 degrees about x) so
    that their up is the scene's +z. The ground lies 2% of the model's size
    under its lowest point and reaches a tenth of the size beyond its
    footprint.
    """
    name = str(path)
    vertices, faces = meshfile.load_mesh(name)
    rotate = (90.0, 0.0, 0.0) if Path(name).suffix.lower() in meshfile.Y_UP else (0.0, 0.0, 0.0)
    try:
        shape = Mesh(vertices=vertices, faces=faces, closed="auto", rotate=rotate)
    except SceneError as error:
        raise SceneError("file", f"{error.key}: {error.message}", name) from None
    placed = vertices @ rotation(rotate).T
    low, high = placed.min(axis=0), placed.max(axis=0)
    size = float(np.ptp(placed, axis=0).max()) or 1.0
    (x0, y0), (x1, y1) = low[:2] - size / 10, high[:2] + size / 10
    ground = Ground(z=float(low[2] - 0.02 * size), corners=((x1, y1), (x0, y1), (x0, y0), (x1, y0)))
    return Scene(shapes=(shape,), ground=ground,
                 canvas=Canvas(title=f"svgfacets: {Path(name).name}"))


TABLES = {"canvas": Canvas, "camera": Camera, "light": Light, "ground": Ground, "colorbar": Colorbar}

#: The top-level keys of a scene file: the tables, the ``[[shape]]`` entries,
#: the ``[[line]]``, ``[[point]]`` and ``[[label]]`` entries and the ``[axes]``
#: table, and the :class:`Scene` fields ``order``, ``animation`` and ``pair_budget``.
FILE_KEYS = (*TABLES, "shape", *ELEMENTS, "axes", "order", "animation", "pair_budget")

#: Keys a ``[[shape]]`` entry of a kind may hold beyond its shape's fields,
#: read by the loader itself (:func:`scene_from_dict`).
LOADER_KEYS = {"mesh": {"file": Annotated[str, Meaning(
    "instead of vertices and faces: a .obj .stl .ply .off or .glb file, relative to the scene file's folder")]},
               "grid": {"data": Annotated[str, Meaning(
    "instead of z: a .npy or .csv file of the heights (rows x columns), relative to the scene file's folder")]}}


def load_scene(path, allow_read=()) -> Scene:
    """Read a TOML scene file; any problem raises one :class:`SceneError` line.

    The files the scene names (``file``, ``data``, ``values``) are read only
    from the scene file's folder and below, symlinks resolved, and from the
    folders in ``allow_read`` (:mod:`svgfacets.reads`).
    """
    name = str(path)
    try:
        with open(path, "rb") as handle:
            data = tomllib.load(handle)
    except FileNotFoundError:
        raise SceneError("file", "does not exist", name) from None
    except OSError as error:
        raise SceneError("file", f"cannot be read ({error.strerror})", name) from None
    except tomllib.TOMLDecodeError as error:
        raise SceneError("toml", f"malformed TOML: {error}", name) from None
    except UnicodeDecodeError:
        raise SceneError("toml", "malformed TOML: not UTF-8 text", name) from None
    return scene_from_dict(data, name, allow_read)


def _mesh_from_file(params: dict, scene_file: str | None, where: str, roots) -> dict:
    """A mesh entry's ``file`` (relative to the scene file's folder, within ``roots``) read into
    vertices and faces."""
    params = dict(params)
    name = params.pop("file")
    if not isinstance(name, str) or not name:
        raise SceneError(f"{where}.file", f"must be the name of a mesh file, got {name!r}")
    for key in ("vertices", "faces"):
        if key in params:
            raise SceneError(f"{where}.{key}", "cannot be given with file (the file holds the mesh)")
    path = reads.confined(name, f"{where}.file", scene_file, roots)
    try:
        params["vertices"], params["faces"] = meshfile.load_mesh(path, shown=name)
    except SceneError as error:
        raise SceneError(f"{where}.file", f"{name}: {error.message}") from None
    params.setdefault("closed", "auto")
    return params


def _entry(table, cls, where: str):
    """One ``[[line]]``, ``[[point]]`` or ``[[label]]`` entry, or the ``[axes]`` table."""
    if not isinstance(table, dict):
        raise SceneError(where, "must be a table")
    unknown_keys(table, [f.name for f in fields(cls)], where)
    try:
        return cls(**table)
    except SceneError as error:
        raise error.within(where) from None


def _grid_from_file(params: dict, scene_file: str | None, where: str, roots) -> tuple[dict, str]:
    """A grid entry's ``data`` (relative to the scene file's folder, within ``roots``) read into ``z``;
    and the name as written."""
    params = dict(params)
    name = params.pop("data")
    if not isinstance(name, str) or not name:
        raise SceneError(f"{where}.data", f"must be the name of a .npy or .csv file, got {name!r}")
    if "z" in params:
        raise SceneError(f"{where}.z", "cannot be given with data (the file holds z)")
    path = reads.confined(name, f"{where}.data", scene_file, roots)
    params["z"] = datafile.read_grid(path, f"{where}.data", shown=name)
    return params, name


def scene_from_dict(data: dict, file: str | None = None, allow_read=()) -> Scene:
    """Build a scene from parsed TOML data (tables and ``[[shape]]`` entries).

    A ``kind = "mesh"`` entry may name a ``file`` (.obj .stl .ply .off .glb)
    instead of ``vertices`` and ``faces``: relative to the folder of ``file``
    (the scene file), or to the working directory without one; its
    ``closed`` is ``"auto"`` unless given. A ``kind = "grid"`` entry may name
    a ``data`` file (.npy or .csv, relative in the same way) instead of ``z``;
    a problem with its values is reported at ``data``. A ``values`` string
    names a file in the same way. Every file named is read only from the
    folder of ``file`` (or the working directory) and below, and from the
    folders in ``allow_read`` (:func:`svgfacets.reads.confined`).
    """
    roots = reads.allowed_roots(file, allow_read)
    try:
        unknown_keys(data, FILE_KEYS, "")
        parts = {}
        for name, cls in TABLES.items():
            if name not in data:
                continue
            table = data[name]
            if not isinstance(table, dict):
                raise SceneError(name, "must be a table")
            unknown_keys(table, [f.name for f in fields(cls)], name)
            try:
                parts[name] = cls(**table)
            except SceneError as error:
                raise error.within(name) from None
        entries = data.get("shape", [])
        if not isinstance(entries, list):
            raise SceneError("shape", "must be an array of tables, written [[shape]]")
        shapes = []
        for i, entry in enumerate(entries):
            where = f"shape[{i}]"
            if not isinstance(entry, dict):
                raise SceneError(where, "must be a table")
            params = dict(entry)
            kind = params.pop("kind", None)
            if kind is None:
                raise SceneError(f"{where}.kind", f"is missing (one of {', '.join(map(repr, KINDS))})")
            choice(kind, f"{where}.kind", tuple(KINDS))
            source = None
            if kind == "mesh" and "file" in params:
                params = _mesh_from_file(params, file, where, roots)
            elif kind == "grid" and "data" in params:
                params, source = _grid_from_file(params, file, where, roots)
            if isinstance(params.get("values"), str):      # a file of values, relative to the scene file
                name = params["values"]
                path = reads.confined(name, f"{where}.values", file, roots)
                params["values"] = reads.Named(path, name)   # read by the shape, named as written
            try:
                shapes.append(make(kind, params))
            except SceneError as error:
                if source is not None and (error.key == "z" or error.key.startswith("z[")):
                    raise SceneError(f"{where}.data", f"{source}: {error.key} {error.message}") from None
                raise error.within(where) from None
        marks = []
        if "axes" in data:
            marks.append(_entry(data["axes"], Axes, "axes"))
        for name, cls in ELEMENTS.items():
            entries = data.get(name, [])
            if not isinstance(entries, list):
                raise SceneError(name, f"must be an array of tables, written [[{name}]]")
            marks += [_entry(entry, cls, f"{name}[{i}]") for i, entry in enumerate(entries)]
        parts["marks"] = tuple(marks)
        for key in ("order", "pair_budget"):
            if key in data:
                parts[key] = data[key]
        if "animation" in data:
            table = data["animation"]
            if not isinstance(table, dict):
                raise SceneError("animation", "must be a table")
            unknown_keys(table, [f.name for f in fields(Animation)], "animation")
            try:
                parts["animation"] = Animation(**table)
            except SceneError as error:
                raise error.within("animation") from None
        try:
            return Scene(shapes=tuple(shapes), **parts)
        except SceneError as error:
            if error.key == "shapes":           # the scene-wide budget: the file's key is [[shape]]
                raise SceneError("shape", error.message) from None
            raise
    except BudgetError as error:            # an environment variable, not a key of the file
        raise BudgetError(error.message, file or error.file, key=error.key) from None
    except SceneError as error:
        raise SceneError(error.key, error.message, file or error.file) from None
