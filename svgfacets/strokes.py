"""Lines, edges, points, labels and axes of a frame, cut at the facets in front and made SVG-ready.

``overlay(frame)`` gathers every stroke of the scene as world segments in
one array (the scene's lines and curves, the axes, the edges of shapes
that ask for them, and one segment of no length per point and label),
cuts them all at once (:func:`svgfacets.sightlines.cut`) and turns the
seen and hidden runs into path data, markers and text, drawn above the
facets. Hidden runs take their element's ``hidden`` style: left out
(``"omit"``), dashed, faint, or drawn like the rest (``"show"``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import colors
from .elements import AUTO, FAINT, Axes, Label, Line, Point, nice_ticks, tick_text
from .frame import snap
from .geometry import unit_normals
from .sightlines import cut, occluders, same_points
from .svg import grouped_path_data


@dataclass
class Mark:
    """One ``<path>`` over the facets: stroked (lines) or filled (arrow heads, markers)."""

    d: str
    color: str
    width: float | None = None        # px; None: filled, not stroked
    dash: tuple | None = None         # px
    opacity: float = 1.0


@dataclass
class Caption:
    """One ``<text>``: position in SVG units, size in px."""

    x: int
    y: int
    text: str
    size: float
    color: str
    font: str
    anchor: str
    opacity: float = 1.0


@dataclass
class Overlay:
    marks: list = field(default_factory=list)
    captions: list = field(default_factory=list)


@dataclass
class _Strokes:
    """Polylines of one style: ``points (P, 3)``, ``starts (L + 1,)``."""

    points: np.ndarray
    starts: np.ndarray
    color: str
    width: float
    dash: tuple | None
    hidden: str
    snap: float
    smooth: bool                # judged against the smooth surface (curves), or the facets (edges)
    arrow: str = "none"
    world: bool = True          # points in the world (else already in view space: the facets' edges)
    heads: tuple = (True, True)  # whether the first and last points may carry a head (not clipped off)


def overlay(frame) -> Overlay:
    """Everything drawn over the facets, or an empty overlay."""
    scene = frame.scene
    shapes_edges = [i for i, s in enumerate(scene.shapes) if getattr(s, "edges", "none") != "none"]
    if not scene.marks and not shapes_edges:
        return Overlay()
    ink = auto_color(scene.canvas.background)
    strokes, points, labels = [], [], []
    for mark in scene.marks:
        if isinstance(mark, Line):
            points_ = mark.polyline()
            strokes.append(_Strokes(points_, np.array([0, len(points_)]), _ink(mark.color, ink), mark.width,
                                    mark.dash, mark.hidden, mark.snap, True, mark.arrow))
        elif isinstance(mark, Point):
            points.append(mark)
        elif isinstance(mark, Label):
            labels.append(mark)
        elif isinstance(mark, Axes):
            more_strokes, more_labels = axes_marks(mark, frame, ink)
            strokes += more_strokes
            labels += more_labels
    for index in shapes_edges:
        strokes.append(edge_strokes(frame, index, ink))
    strokes = [s for s in strokes if len(s.points)]
    # One segment array for everything: the polylines' segments, then a
    # point-like segment per marker and label.
    segments, owner, snaps, smooth, links = _stroke_segments(strokes, frame.view)
    anchors = np.array([p.at for p in points] + [lab.at for lab in labels], dtype=float).reshape(-1, 3)
    before_eye = _in_front(frame.view, anchors)
    anchors = frame.view.warp(np.where(before_eye[:, None], anchors, frame.view.target if
                                       frame.view.distance is not None else 0.0))
    link = np.concatenate([links, np.zeros(len(anchors), dtype=bool)])
    segments = np.concatenate([segments, np.stack([anchors, anchors], axis=1)])
    owner = np.concatenate([owner, np.full(len(anchors), -1)])
    snaps = np.concatenate([snaps, np.full(len(anchors), 0.25)])
    smooth = np.concatenate([smooth, np.ones(len(anchors), dtype=bool)])
    found = occluders(frame, float(snaps.max()) if len(snaps) else None)
    pieces = cut(segments, snaps, frame, found, smooth=smooth)
    result = Overlay()
    screen = frame.view.project(segments)
    units = frame.units
    # Whether each anchor is seen: its segment has a single run.
    anchor_seen = np.zeros(len(anchors), dtype=bool)
    first_anchor = len(segments) - len(anchors)
    is_anchor = pieces.segment >= first_anchor
    anchor_seen[pieces.segment[is_anchor] - first_anchor] = pieces.seen[is_anchor]
    anchor_seen &= before_eye
    piece_owner = np.where(is_anchor, -1, owner[pieces.segment])
    data = _runs_by_stroke(strokes, pieces, piece_owner, screen, link, units)
    for number, s in enumerate(strokes):
        result.marks += _stroke_marks(s, data[2 * number], data[2 * number + 1], pieces, piece_owner, number,
                                      screen, units)
    at = frame.view.project(anchors)
    result.marks += _point_marks(points, anchor_seen[:len(points)],
                                 at[:len(points)], before_eye[:len(points)], frame, ink)
    for lab, seen, place, ok in zip(labels, anchor_seen[len(points):], at[len(points):], before_eye[len(points):]):
        if ok and (seen or lab.always):
            result.captions.append(_caption(lab, place, frame, ink))
    for p, seen, place, ok in zip(points, anchor_seen[:len(points)], at[:len(points)], before_eye[:len(points)]):
        if ok and p.label and (seen or p.hidden != "omit"):
            lab = Label(text=p.label, at=p.at, offset=(p.size / 2 + 3, -p.size / 2 - 2), color=p.color)
            result.captions.append(_caption(lab, place, frame, ink, 1.0 if seen or p.hidden == "show" else FAINT))
    return result


def _stroke_segments(strokes, view):
    """Every stroke's segments at once, in view space: ``(segments (S, 2, 3), owner,
    snap, smooth, link)``, ``link`` where a segment continues the one before it.

    A segment joins two points in a row of one polyline; a stroke in the
    world is cut to the perspective camera's near plane and warped (an arrow
    keeps no head at an end cut off); the facets' edges are in view space.
    """
    if not strokes:
        return np.zeros((0, 2, 3)), np.zeros(0, np.int64), np.zeros(0), np.zeros(0, bool), np.zeros(0, bool)
    counts = np.array([len(s.points) for s in strokes])
    base = np.cumsum(counts) - counts
    points = np.concatenate([s.points for s in strokes]).astype(float, copy=False)
    inner = np.ones(max(len(points) - 1, 0), dtype=bool)
    breaks = [base[1:] - 1] + [s.starts[1:-1] - 1 + b for s, b in zip(strokes, base)]
    inner[np.concatenate(breaks).astype(np.int64)] = False          # no segment between two polylines
    first = np.flatnonzero(inner)
    stroke = np.repeat(np.arange(len(strokes)), counts)[first]
    a, b = points[first], points[first + 1]
    world = np.array([s.world for s in strokes])[stroke]
    kept = np.ones(len(first), dtype=bool)
    if world.any() and view.distance is not None:   # in front of a perspective camera's near plane, into view space
        a_world, b_world, kept_world = view.clip_segments(a[world], b[world])
        kept[world] = kept_world
        a[world & kept], b[world & kept] = view.warp(a_world), view.warp(b_world)
        first, stroke, a, b = first[kept], stroke[kept], a[kept], b[kept]
    for s in strokes:
        if s.world and s.arrow != "none":       # an end behind the near plane is cut off: no head at the cut
            s.heads = tuple(bool(v) for v in _in_front(view, s.points[[0, -1]]))
    link = np.r_[False, first[1:] == first[:-1] + 1] if len(first) else np.zeros(0, dtype=bool)
    return (np.stack([a, b], axis=1), stroke, np.array([s.snap for s in strokes], dtype=float)[stroke],
            np.array([s.smooth for s in strokes], dtype=bool)[stroke], link)


def _in_front(view, points) -> np.ndarray:
    """Points a perspective camera sees in front of its near plane (all, for a parallel one)."""
    if view.distance is None:
        return np.ones(len(points), dtype=bool)
    return view.ahead(points) > 0


def auto_color(background: str) -> str:
    """White on a dark background, black on a light one (relative luminance 0.4 and up is light)."""
    r, g, b = (c / 255.0 for c in colors.parse_color(background, "background"))
    linear = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in (r, g, b)]
    light = 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2] > 0.18
    return "#000000" if light else "#ffffff"


def _ink(color: str, ink: str) -> str:
    return ink if color == AUTO else colors.css_color(color)


def _runs_by_stroke(strokes, pieces, piece_owner, screen, link, units) -> list:
    """Path data of every stroke's seen runs and of its hidden ones (empty where its style
    omits them): ``2 * len(strokes)`` strings, made in one pass."""
    seen = pieces.seen
    omit = np.array([s.hidden == "omit" for s in strokes] + [True], dtype=bool)   # (last: anchors)
    keep = (piece_owner >= 0) & (seen | ~omit[piece_owner])
    group = 2 * piece_owner + ~seen
    index = np.flatnonzero(keep)
    index = index[np.argsort(group[index], kind="stable")]          # each group in piece order
    return _runs_data(pieces.segment[index], pieces.t0[index], pieces.t1[index], screen, link, units,
                      group[index], 2 * len(strokes))


def _stroke_marks(s: _Strokes, seen_d: str, hidden_d: str, pieces, piece_owner, number, screen, units) -> list:
    """The seen runs of one style as one path, the hidden ones (in their style) as another; arrow heads."""
    marks = []
    for shown, d in ((True, seen_d), (False, hidden_d)):
        if not d or (not shown and s.hidden == "omit"):
            continue
        dash, opacity = s.dash, 1.0
        if not shown and s.hidden == "dashed":
            dash = (3.0 * s.width + 1.0, 2.0 * s.width + 1.0)
        elif not shown and s.hidden == "faint":
            opacity = FAINT
        marks.append(Mark(d, s.color, s.width, dash, opacity))
    if s.arrow != "none":
        index = np.flatnonzero(piece_owner == number)
        if len(index):
            marks += _arrow_heads(s, pieces.segment[index], pieces.t0[index], pieces.t1[index],
                                  pieces.seen[index], screen, units)
    return marks


def _runs_data(seg, t0, t1, screen, link, units, group, count) -> list:
    """Path data of runs, one string per ``group`` (sorted, ``count`` groups): a run
    continuing the last one of its group (the next segment of its polyline,
    ``link``, from t = 0) joins its subpath."""
    if len(seg) == 0:
        return [""] * count
    a, b = screen[seg, 0], screen[seg, 1]
    start = a + t0[:, None] * (b - a)
    end = a + t1[:, None] * (b - a)
    joins = np.r_[False, (seg[1:] == seg[:-1] + 1) & link[seg[1:]] & (t0[1:] == 0.0) & (t1[:-1] == 1.0)
                  & (group[1:] == group[:-1])]
    # Points: each run's start where it does not join, and every run's end.
    new = ~joins
    count_ = new.astype(np.int64) + 1
    offsets = np.cumsum(count_) - count_
    points = np.empty((int(count_.sum()), 2))
    points[offsets[new]] = start[new]
    points[offsets + count_ - 1] = end
    loop_starts = np.r_[offsets[new], len(points)]
    grid = snap(points, units)
    return grouped_path_data(grid, loop_starts, group[new], count, closed=False)


def _arrow_heads(s: _Strokes, seg, t0, t1, seen, screen, units) -> list:
    """Filled heads at the polyline's last point (and first, for ``both``), if that end is seen."""
    ends = []
    segments_of = np.unique(seg)
    last, first = segments_of.max(), segments_of.min()
    end_seen = bool(seen[(seg == last)][-1]) if np.any(seg == last) else False
    start_seen = bool(seen[(seg == first)][0]) if np.any(seg == first) else False
    if s.heads[1]:
        ends.append((screen[last, 1], screen[last, 1] - screen[last, 0], end_seen))
    if s.arrow == "both" and s.heads[0]:
        ends.append((screen[first, 0], screen[first, 0] - screen[first, 1], start_seen))
    marks = []
    size = 4.0 * s.width + 4.0
    for tip, direction, visible in ends:
        length = float(np.hypot(*direction))
        if length == 0 or (not visible and s.hidden == "omit"):
            continue
        along = direction / length
        across = np.array([-along[1], along[0]])
        corners = np.array([tip, tip - size * along + 0.35 * size * across, tip - size * along - 0.35 * size * across])
        grid = snap(corners, units)
        d = grouped_path_data(grid, np.array([0, 3]), np.zeros(1, np.int64), 1)[0]
        marks.append(Mark(d, s.color, None, None, 1.0 if visible or s.hidden == "show" else FAINT))
    return marks


def _point_marks(points, seen, centre, before_eye, frame, ink) -> list:
    """Markers of the points seen (and the hidden ones, faint, unless their style omits them)."""
    if not points:
        return []
    units = frame.units
    marks = []
    keys = {}
    for i, p in enumerate(points):
        shown = bool(seen[i])
        if not before_eye[i] or (not shown and p.hidden == "omit"):
            continue
        opacity = 1.0 if shown or p.hidden == "show" else FAINT
        keys.setdefault((p.marker, _ink(p.color, ink), opacity, p.size), []).append(i)
    for (marker, color, opacity, size), members in keys.items():
        c = snap(centre[members], units)
        r = max(int(round(size / 2 * units)), 1)
        if marker == "circle":
            template, values = "M%d %da%d %d 0 1 0 %d 0a%d %d 0 1 0 %d 0z", [
                c[:, 0] - r, c[:, 1], *(np.full(len(c), v) for v in (r, r, 2 * r, r, r, -2 * r))]
        elif marker == "square":
            template, values = "M%d %dh%dv%dh%dz", [c[:, 0] - r, c[:, 1] - r,
                                                    *(np.full(len(c), v) for v in (2 * r, 2 * r, -2 * r))]
        else:
            template, values = "M%d %dl%d %dM%d %dl%d %d", [
                c[:, 0] - r, c[:, 1] - r, np.full(len(c), 2 * r), np.full(len(c), 2 * r),
                c[:, 0] - r, c[:, 1] + r, np.full(len(c), 2 * r), np.full(len(c), -2 * r)]
        table = np.stack(values, axis=1)
        d = (template * len(c)) % tuple(table.ravel().tolist())
        d = d.replace(" -", "-")
        width = max(size / 4, 1.0) if marker == "cross" else None
        marks.append(Mark(d, color, width, None, opacity))
    return marks


def _caption(lab: Label, place, frame, ink, opacity: float = 1.0) -> Caption:
    x, y = snap(np.asarray(place, dtype=float) + lab.offset, frame.units).tolist()
    return Caption(x, y, lab.text, lab.size, _ink(lab.color, ink), lab.font, lab.anchor, opacity)


def edge_strokes(frame, index: int, ink: str) -> _Strokes:
    """A shape's edges as two-point polylines: its outline, its creases, or all its facet edges.

    Edges are welded by their ends' exact coordinates. ``outline``: edges of
    one facet (an open surface's border) and edges between a facet turned
    towards the eye and one turned away (the silhouette, and an open
    surface's folds). ``creases``: borders and edges whose facets' normals
    differ by more than the shape's ``crease`` angle. They are judged
    against the facets they lie on (not a smoothed surface).

    A two-sided surface has no outside: its facets' windings need not agree
    across an edge (a Moebius strip's cannot, at its welded seam, where both
    facets run the edge the same way). There the second facet's normal is
    turned to agree with the first's before they are compared, so that only
    a real fold or crease counts, never a change of winding.
    """
    shape = frame.scene.shapes[index]
    facets = frame.facets
    corners = facets.corners[facets.shape == index]
    normals, _ = unit_normals(corners)              # as wound, not turned towards the eye
    n, k = corners.shape[:2]
    start = corners.reshape(-1, 3)
    end = np.roll(corners, -1, axis=1).reshape(-1, 3)
    proper = np.any(start != end, axis=1)
    vertex = same_points(start)
    following = np.roll(vertex.reshape(n, k), -1, axis=1).reshape(-1)
    low, high = np.minimum(vertex, following)[proper], np.maximum(vertex, following)[proper]
    facet = np.repeat(np.arange(n), k)[proper]
    forward = vertex[proper] == low                 # the facet runs the edge from its low end
    a, b = start[proper], end[proper]
    key = low * (int(high.max()) + 1 if len(high) else 1) + high
    order = np.argsort(key, kind="stable")
    key, facet, a, b, forward = key[order], facet[order], a[order], b[order], forward[order]
    first = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    count = np.diff(np.r_[first, len(key)])
    second = np.minimum(first + 1, len(facet) - 1)
    other = facet[second]
    one, two = facet[first], np.where(count >= 2, other, -1)
    mode = shape.edges
    if mode == "all":
        keep = np.ones(len(first), dtype=bool)
    else:
        border = count == 1
        paired = two >= 0
        n1, n2 = normals[one], normals[np.where(paired, two, one)]
        if not shape.closed:                        # windings that disagree across the edge: turned to agree
            n2 = np.where((paired & (forward[first] == forward[second]))[:, None], -n2, n2)
        if mode == "creases":
            keep = border | (paired & (np.einsum("ij,ij->i", n1, n2) < np.cos(np.radians(shape.crease))))
        else:
            eye = frame.view.eye
            keep = border | (paired & ((n1 @ eye > 0) != (n2 @ eye > 0)))
    a, b = a[first][keep], b[first][keep]
    points = np.stack([a, b], axis=1).reshape(-1, 3)
    return _Strokes(points, np.arange(0, len(points) + 1, 2), _ink(shape.edges_color, ink),
                    shape.edges_width, None, shape.edges_hidden, 0.25, False, world=False)


def axes_marks(axes: Axes, frame, ink: str):
    """The axes as strokes and labels: three arrows, or a box with ticks, values and titles."""
    color = _ink(axes.color, ink)
    corners = frame.world.corners.reshape(-1, 3)
    style = dict(color=color, width=axes.width, dash=axes.dash, hidden=axes.hidden, snap=axes.snap)
    text = dict(size=axes.size, color=color, font=axes.font)
    if axes.style == "arrows":
        origin = np.asarray(axes.origin, dtype=float)
        length = axes.reach(corners)
        strokes, labels = [], []
        for i, name in enumerate(axes.labels):
            tip = origin.copy()
            tip[i] += length
            strokes.append(_line_strokes(np.stack([origin, tip]), style, color, "end"))
            beyond = origin.copy()
            beyond[i] += length * 1.08
            labels.append(Label(text=name, at=tuple(beyond), anchor="middle", offset=(0, axes.size / 3), **text))
        return strokes, labels
    return _box(axes.span(corners), axes, frame, style, text, color)


def _line_strokes(points, style, color, arrow="none") -> _Strokes:
    return _Strokes(np.asarray(points, dtype=float), np.array([0, len(points)]), color, style["width"],
                    style["dash"], style["hidden"], style["snap"], True, arrow)


#: DejaVu Sans' advance widths (em) of what tick values and titles are made of;
#: other characters count as :data:`WIDE`. Only for spacing the axes' text.
ADVANCE = {**dict.fromkeys("0123456789", 0.636), "\u2212": 0.838, "-": 0.361, ".": 0.318, " ": 0.318,
           "x": 0.592, "y": 0.592, "z": 0.525}
WIDE = 0.7
#: Cap height of digits (em): a text box's height.
CAP = 0.73


def text_box(text: str, size: float) -> np.ndarray:
    """``(width, height)`` px of a line of text, estimated from DejaVu Sans' advances."""
    return np.array([size * sum(ADVANCE.get(c, WIDE) for c in text), CAP * size])


def _screen(view, points) -> np.ndarray:
    """World points to screen px (through the warp when every point is in front of the eye)."""
    return view.project(view.warp(points) if np.all(_in_front(view, points)) else points)


def _box(span, axes: Axes, frame, style, text, color):
    """A box's 12 edges; ticks, values and a title on one edge per axis, nearest the viewer.

    The text is placed in px, off each edge on the side its outward
    direction points to on screen: tick values ``gap`` beyond the ticks'
    ends, the title beyond the values. Then no two texts overlap: values
    along one axis are thinned to every second (third, ...) where
    neighbours would touch, a value overlapping another axis's (at the
    corner two axes share) is left out, and a title overlapping anything
    or reaching off the canvas moves further out, or along its edge.
    """
    view = frame.view
    corner = np.array([[span[0, i], span[1, j], span[2, k]] for k in (0, 1) for j in (0, 1) for i in (0, 1)])
    pairs = [(c, c | bit) for c in range(8) for bit in (1, 2, 4) if not c & bit]
    points = np.concatenate([corner[[a, b]] for a, b in pairs])
    strokes = [_Strokes(points, np.arange(0, len(points) + 1, 2), color, style["width"], style["dash"],
                        style["hidden"], style["snap"], True)]
    centre = span.mean(axis=1)
    diagonal = float(np.linalg.norm(span[:, 1] - span[:, 0]))
    bottom = 0 if view.eye[2] >= 0 else 1
    size = text["size"]
    gap = 0.3 * size
    tick_points, placed_axes = [], []
    for axis in range(3):
        others = [i for i in range(3) if i != axis]
        if axis < 2:
            # Of the two bottom edges along this axis, the nearer one.
            choices = [(bottom, side) for side in (0, 1)]
            edges = []
            for z_side, side in choices:
                at = np.empty(3)
                at[2] = span[2, z_side]
                at[others[0]] = span[others[0], side]
                edges.append(at)
        else:
            edges = [np.array([span[0, i], span[1, j], 0.0]) for i in (0, 1) for j in (0, 1)]
        mids = []
        for at in edges:
            mid = at.copy()
            mid[axis] = centre[axis]
            mids.append(mid)
        mids = np.array(mids)
        seen_at = view.warp(mids) if np.all(_in_front(view, mids)) else mids
        if axis < 2:
            pick = int(np.argmin(view.depth(seen_at)))
        else:
            pick = int(np.argmin(view.project(seen_at)[:, 0]))
        base = mids[pick]
        outward = base - centre
        outward[axis] = 0.0
        if axis == 2:
            outward[2] = 0.0
        length = np.linalg.norm(outward)
        outward = outward / length if length > 0 else np.eye(3)[others[0]]
        # Round numbers of the scene's own: the frame's are those times 2 ** -k (svgfacets.units).
        values = (np.asarray(axes.ticks[axis], dtype=float) if isinstance(axes.ticks, tuple)
                  else np.ldexp(nice_ticks(*frame.in_scene_units(span[axis]), axes.ticks), -frame.scale_exponent))
        values = values[(values >= span[axis, 0] - 1e-9 * diagonal) & (values <= span[axis, 1] + 1e-9 * diagonal)]
        on_edge = np.repeat(base[None], len(values), axis=0)
        on_edge[:, axis] = values
        ends = on_edge + 0.025 * diagonal * outward
        tick_points += [np.stack([a, b]) for a, b in zip(on_edge, ends)]
        middle_end = base + 0.025 * diagonal * outward
        away = _away(view, base, axis, outward, span, diagonal)
        shown = tick_text(frame.in_scene_units(values))
        boxes = np.array([text_box(t, size) for t in shown]).reshape(-1, 2)
        reach = np.abs(away) @ boxes.T if len(boxes) else np.zeros(0)       # each box's extent along `away`
        ends_px = _screen(view, ends).reshape(-1, 2)
        centres = ends_px + (gap + reach / 2)[:, None] * away
        keep = _thinned(centres, boxes, values, gap / 2)
        title_box = text_box(axes.labels[axis], 1.15 * size)
        lift = gap + (reach.max() if len(reach) else 0.0) + gap + (np.abs(away) @ title_box) / 2
        # Anchors (what hides a text) where the text stood in 3D before it was placed in px.
        placed_axes.append(dict(anchors=on_edge + 0.07 * diagonal * outward, shown=shown, centres=centres,
                                boxes=boxes, keep=keep, away=away, title_anchor=base + 0.16 * diagonal * outward,
                                title_px=_screen(view, middle_end[None])[0] + lift * away,
                                title_box=title_box))
    # Across the axes: a value overlapping one already placed is left out.
    taken = []
    for placed in placed_axes:
        for i in np.flatnonzero(placed["keep"]):
            box = _rect(placed["centres"][i], placed["boxes"][i], gap / 2)
            if any(_overlap(box, other) for other in taken):
                placed["keep"][i] = False
        taken += [_rect(placed["centres"][i], placed["boxes"][i], gap / 2) for i in np.flatnonzero(placed["keep"])]
    labels = []
    for axis, placed in enumerate(placed_axes):
        for i in np.flatnonzero(placed["keep"]):
            labels.append(_placed_label(placed["shown"][i], placed["anchors"][i], placed["centres"][i],
                                        placed["boxes"][i], view, text))
    canvas = frame.scene.canvas
    for axis, placed in enumerate(placed_axes):
        where = _clear_place(placed["title_px"], placed["title_box"], placed["away"], taken, gap / 2, size,
                             (canvas.width, canvas.height))
        taken.append(_rect(where, placed["title_box"], gap / 2))
        labels.append(_placed_label(axes.labels[axis], placed["title_anchor"], where, placed["title_box"], view,
                                    {**text, "size": text["size"] * 1.15}))
    if tick_points:
        ticks = np.concatenate(tick_points)
        strokes.append(_Strokes(ticks, np.arange(0, len(ticks) + 1, 2), color, style["width"], None,
                                style["hidden"], style["snap"], True))
    return strokes, labels


def _away(view, base, axis, outward, span, diagonal) -> np.ndarray:
    """The unit screen direction text moves off an edge: across the edge's
    image, on the side ``outward`` points to (along ``outward``'s image
    where the edge is seen end on)."""
    ends = np.repeat(base[None], 2, axis=0)
    ends[:, axis] = span[axis]
    a, b = _screen(view, ends)
    off = _screen(view, (base + 0.025 * diagonal * outward)[None])[0] - _screen(view, base[None])[0]
    along = b - a
    if np.hypot(*along) > 1.0:
        across = np.array([-along[1], along[0]]) / np.hypot(*along)
        side = across @ off
        if abs(side) > 1e-9:
            return across * np.sign(side)
    length = np.hypot(*off)
    return off / length if length > 0 else np.array([0.0, 1.0])


def _clear_place(start, box, away, taken, pad, size, canvas) -> np.ndarray:
    """Where a title's box, centred at ``start`` or moved out along ``away``
    (and, failing that, along its edge too), kept on the canvas, overlaps no
    box in ``taken``; ``start`` kept on the canvas where nothing is clear."""
    across = np.array([-away[1], away[0]])
    low = box / 2 + pad
    high = np.maximum(low, np.asarray(canvas, dtype=float) - low)
    for slide in (0, 1, -1, 2, -2, 3, -3, 4, -4):
        for out in range(40):                    # out in steps of a fifth of the size
            where = np.clip(start + 0.2 * size * out * away + 0.5 * size * slide * across, low, high)
            if not any(_overlap(_rect(where, box, pad), other) for other in taken):
                return where
    return np.clip(start, low, high)


def _thinned(centres, boxes, values, pad) -> np.ndarray:
    """Which values to write: all, or every k-th (keeping 0) for the least k at which neighbours do not touch."""
    count = len(values)
    for k in range(1, max(count, 1) + 1):
        zero = np.flatnonzero(np.abs(values) < 1e-12)
        phase = int(zero[0]) % k if len(zero) else 0
        keep = (np.arange(count) % k) == phase
        index = np.flatnonzero(keep)
        rects = [_rect(centres[i], boxes[i], pad) for i in index]
        if not any(_overlap(p, q) for p, q in zip(rects[:-1], rects[1:])):
            return keep
    return np.zeros(count, dtype=bool)


def _rect(centre, box, pad: float):
    """``(x0, y0, x1, y1)``: a text box about its centre, ``pad`` px wider on each side."""
    return (centre[0] - box[0] / 2 - pad, centre[1] - box[1] / 2 - pad,
            centre[0] + box[0] / 2 + pad, centre[1] + box[1] / 2 + pad)


def _overlap(p, q) -> bool:
    return p[0] < q[2] and q[0] < p[2] and p[1] < q[3] and q[1] < p[3]


def _placed_label(shown, anchor, centre, box, view, text) -> Label:
    """A middle-anchored label at ``anchor`` (3D), its box centred at ``centre`` (px)."""
    offset = centre - _screen(view, np.asarray(anchor, dtype=float)[None])[0]
    baseline = (float(offset[0]), float(offset[1] + box[1] / 2))
    return Label(text=shown, at=tuple(anchor), anchor="middle", offset=baseline, **text)
