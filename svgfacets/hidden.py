"""Each polygon cut to what the polygons drawn after it leave visible.

In a painter's picture a polygon that is painted over later changes nothing
but the file's size there, and, through antialiasing, shows through the
conflation seams of its coverers' edges. :func:`visible_parts` cuts every
polygon to what is seen, in whole arrays:

1. candidate pairs are the overlapping ones (:func:`svgfacets.pairs.overlap_pairs`);
   the later polygon of a pair is an *occluder* of the earlier one;
2. each polygon has its occluders subtracted in turn, those holding most
   of its corners first: ``F - G`` for convex ``G`` is the union of ``F``'s
   parts beyond each edge of ``G`` (convex pieces, clipped in one batch for
   all polygons per round);
3. what is left is its visible pieces; a polygon whose pieces all vanish
   is hidden (:func:`covered` asks just that).

The answer errs only towards drawing: a polygon is reported hidden only
when what is left of it has an area below :data:`SPECK` px^2 (rounding of
the clipped corners); polygons with too many occluders or pieces are drawn
whole, in order. :func:`seen_parts` applies it to a batch of the pipeline.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .compiled import KERNEL_PAIRS, KERNEL_PAIRS_LOADED, kernels  # noqa: F401  (hidden.kernels, as before)
from .geometry import following, inward_halfplanes, pack_front, pad_corners, signed_area2, split_halfspace, trim_repeats
from .pairs import overlap_pairs

#: Area (px^2) below which what is left of a polygon counts as nothing.
SPECK = 1e-6
#: A candidate split into more pieces than this is kept.
MAX_PIECES = 64
#: When clipping to what is seen (:func:`visible_parts`), a polygon with
#: more occluders than this is drawn whole.
MAX_OCCLUDERS_CLIPPED = 64
#: The states :func:`visible_parts` gives.
WHOLE, CLIPPED, HIDDEN = 0, 1, 2


@dataclass(frozen=True)
class Seen:
    """What is drawn of a batch once every polygon is cut to its visible part.

    Attributes
    ----------
    free : (n,) bool
        Free facets (which overlap no other facet) drawn whole.
    free_pieces : (p, K, 2) int, free_owner : (p,) int
        The visible pieces of the free facets the cover hides in part, and
        their facets.
    state : (m,) int8
        Per ordered polygon: ``WHOLE``, ``CLIPPED`` or ``HIDDEN``.
    pieces : (q, K, 2) int, owner : (q,) int
        The visible pieces of the clipped ordered polygons (SVG units), and
        the index of each one's polygon, ascending.
    hidden : int
        Polygons left out entirely.
    apart : bool
        Every polygon drawn meets no other: the order no longer matters
        (colour bands may merge the whole batch).
    """

    free: np.ndarray
    free_pieces: np.ndarray
    free_owner: np.ndarray
    state: np.ndarray
    pieces: np.ndarray
    owner: np.ndarray
    hidden: int
    apart: bool = False

    def drawn_in_order(self, ordered, parents):
        """What is drawn of each ordered polygon, in order: itself, or its visible
        pieces (one path per run of a colour, so a polygon's pieces show no seam).

        Returns ``(polygons, slots, parents)``: a list of ``(p, K, 2)`` arrays,
        the drawing slot of each of their polygons, and the facet of each slot.
        """
        shown = self.state != HIDDEN
        whole = np.flatnonzero(self.state == WHOLE)
        slot = np.cumsum(shown) - 1
        return [ordered[whole], self.pieces], [slot[whole], slot[self.owner]], parents[shown]


def seen_parts(batch, screen, ordered, wire, cover, units) -> Seen:
    """Cut the polygons of a batch to what the later ones leave visible.

    Parameters
    ----------
    batch : svgfacets.ordering.Batch
    screen, ordered : (n, k, 2), (m, K, 2) int
        The batch's facets and its ordered polygons in SVG units.
    wire : (n,) bool
        Wireframe facets: they stay whole (their strokes reach beyond them).
    cover : (1, k, 2) int or None
        A polygon drawn after the batch (the ground, for the batch beyond it).
    units : int
        SVG units per px.

    The batch is drawn as its free facets (which overlap no other), then
    the ordered polygons, then ``cover``: each is cut to the part that
    those drawn after it leave visible (:func:`visible_parts`), or left
    out when nothing is (``hidden``).
    """
    free, parents, pairs = batch.free, batch.parents, batch.pairs
    empty = np.zeros((0, screen.shape[1], 2), np.int64)
    whole = Seen(free, empty, np.zeros(0, np.int64), np.full(len(ordered), WHOLE, np.int8), empty,
                 np.zeros(0, np.int64), 0)
    if cover is None and (len(ordered) < 2 or pairs is None):
        return whole                    # nothing drawn later, or too many pairs to look at
    none = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    inner = none if pairs is None else _fragment_pairs(pairs, parents, len(screen))
    lists, candidates = [ordered], [~wire[parents]]
    if cover is not None:
        lists, candidates = [screen[free], *lists, cover], [~wire[free], *candidates, np.zeros(len(cover), bool)]
    width = max(p.shape[1] for p in lists)
    polygons = np.concatenate([pad_corners(p, width) for p in lists])
    candidates = np.concatenate(candidates)
    before = len(lists[0]) if cover is not None else 0
    if cover is not None:
        # Free facets overlap no other facet; every polygon may lie under the cover.
        end = len(polygons) - len(cover)
        inner = (np.concatenate([inner[0] + before, np.repeat(np.arange(end), len(cover))]),
                 np.concatenate([inner[1] + before, np.tile(np.arange(end, len(polygons)), end)]))
    state, pieces, owner, apart = visible_parts(polygons, candidates, unit=units, pairs=inner)
    pieces = np.rint(pieces).astype(np.int64)
    mine = (owner >= before) & (owner < before + len(ordered))
    free_ones = np.flatnonzero(free)
    if cover is not None:
        free = free.copy()
        free[free_ones[state[:before] != WHOLE]] = False
    return Seen(free, pieces[owner < before], free_ones[owner[owner < before]], state[before:before + len(ordered)],
                pieces[mine], owner[mine] - before, int((state == HIDDEN).sum()),
                bool(pairs is not None and apart.all()))


def _fragment_pairs(pairs, parents, n):
    """Pairs of facets -> pairs of the ordered polygons (fragments) they became, ``a < b``."""
    a, b = pairs
    order = np.argsort(parents, kind="stable")
    counts = np.bincount(parents, minlength=n)
    start = np.cumsum(counts) - counts
    combos = counts[a] * counts[b]
    row = np.repeat(np.arange(len(a)), combos)
    local = np.arange(int(combos.sum())) - np.repeat(np.cumsum(combos) - combos, combos)
    first = order[start[a][row] + local // counts[b][row]]
    second = order[start[b][row] + local % counts[b][row]]
    return np.minimum(first, second), np.maximum(first, second)


def covered(polygons: np.ndarray, candidates: np.ndarray, unit: float = 1.0, pairs=None) -> np.ndarray:
    """Which polygons the later ones cover entirely, ``(m,) bool``.

    Parameters
    ----------
    polygons : (m, k, 2) float or int
        Screen polygons in drawing order (first drawn first); short ones
        repeat their last corner.
    candidates : (m,) bool
        The polygons that may be reported (others only occlude).
    unit : float
        SVG coordinate units per px, for :data:`SPECK`.
    pairs : (a, b) index arrays, a < b, optional
        Pairs that may overlap, when the caller knows them (by default
        :func:`svgfacets.pairs.overlap_pairs`); more are harmless.
    """
    state = visible_parts(polygons, candidates, unit=unit, pairs=pairs)[0]
    return state == HIDDEN


def visible_parts(polygons: np.ndarray, candidates: np.ndarray, unit: float = 1.0, pairs=None):
    """What the later polygons leave of each candidate: whole, clipped to pieces, or hidden.

    Parameters are those of :func:`covered`. Every convex candidate with
    convex occluders gets all of them subtracted (at most
    :data:`MAX_OCCLUDERS_CLIPPED`), so that what is drawn of it is only what
    is seen: the visible parts of a picture then tile it, and no polygon
    lies under the antialiased edge of one in front (the seams of issue 11).

    Returns
    -------
    state : (m,) int8
        ``WHOLE`` (no occluder, not a candidate, or over the limits: drawn as
        it is, in order), ``CLIPPED`` or ``HIDDEN``.
    pieces : (p, K, 2) float
        The visible pieces of the clipped polygons (convex).
    owner : (p,) int
        The polygon of each piece, ascending.
    apart : (m,) bool
        Polygons whose drawn part (whole, pieces or nothing) meets no later
        polygon: where every polygon is apart, the drawing order no longer
        matters.
    """
    polygons = trim_repeats(np.asarray(polygons, dtype=np.float64))
    m = len(polygons)
    state = np.full(m, WHOLE, dtype=np.int8)
    pairs = overlap_pairs(polygons) if m >= 2 and pairs is None else pairs
    if pairs is None:
        return state, polygons[:0], np.zeros(0, np.int64), np.zeros(m, bool)   # too many pairs: all whole
    back, front = pairs
    apart = np.bincount(back, minlength=m) == 0
    nothing = (state, polygons[:0], np.zeros(0, np.int64), apart)
    if m < 2 or not candidates.any():
        return nothing
    convex = _convex(polygons)
    # A polygon of no area (rounded to a line or a point on the grid) draws
    # nothing: hidden, and in no one's way.
    flat = candidates & (signed_area2(polygons) == 0)
    state[flat] = HIDDEN
    apart |= flat
    # A folded candidate (a sliver that rounding folded) is tested by its
    # convex hull, which holds it: hidden if the hull is, else drawn whole.
    folded = candidates & ~convex & ~flat
    if folded.any():
        polygons = polygons.copy()
        polygons[folded] = _hulls(polygons[folded])
    usable = candidates[back] & (convex[back] | folded[back]) & convex[front]
    usable |= flat[front] & candidates[back] & (convex[back] | folded[back])   # nothing to cut, nothing in the way
    unusable = folded.copy()                    # never cut: its hull's pieces are not its own
    unusable[back[~usable]] = True              # occluded by a polygon it is not cut by
    keep = usable & ~flat[front] & ~flat[back]
    back, front = back[keep], front[keep]
    if len(back) == 0:
        return state, polygons[:0], np.zeros(0, np.int64), apart | ~unusable & (state != WHOLE)
    compiled = kernels(len(back))
    if compiled is None:
        held = _inside(polygons[back], polygons[front]).sum(axis=1)
    else:
        # one layout and dtype each, so that numba compiles (and caches) one version
        polygons = np.ascontiguousarray(polygons)
        held = compiled.held(polygons, back.astype(np.int64), front.astype(np.int64))
    tested, first, number, front = _occluder_lists(back, front, held, MAX_OCCLUDERS_CLIPPED, m)
    if compiled is None:
        visible, pieces, owner = _subtract_all(polygons, tested, first, number, front, SPECK * unit * unit, m)
    else:
        visible, pieces, owner = compiled.subtract_all(polygons, *(a.astype(np.int64) for a in (tested, first, number, front)),
                                                       float(SPECK * unit * unit), MAX_PIECES)
    if len(owner):
        own = ~folded[owner]
        by_owner = np.argsort(owner[own], kind="stable")
        pieces, owner = pieces[own][by_owner], owner[own][by_owner]
    else:
        pieces, owner = polygons[:0], np.zeros(0, np.int64)
    clipped = np.zeros(m, dtype=bool)
    clipped[owner] = True
    state[tested[~visible[tested]]] = HIDDEN
    state[clipped] = CLIPPED
    apart |= (state != WHOLE) & ~unusable
    return state, pieces, owner, apart


def _occluder_lists(back, front, held, limit, m):
    """Each tested polygon's occluders, as runs of ``front``: ``(tested, first, number, front)``.

    Per polygon, the occluders holding most of its corners first: they
    cover the most, so hidden polygons run out of pieces in few rounds and
    pieces stay few. Polygons with more than ``limit`` occluders are not tested.
    """
    order = np.lexsort((front, -held, back))
    back, front = back[order], front[order]
    tested, counts = np.unique(back, return_counts=True)
    few = counts <= limit
    tested, counts = tested[few], counts[few]
    front = front[np.isin(back, tested)]
    first = np.zeros(m, np.int64)
    number = np.zeros(m, np.int64)
    first[tested] = np.cumsum(counts) - counts
    number[tested] = counts
    return tested, first, number, front


def _convex(polygons: np.ndarray) -> np.ndarray:
    """Polygons that are convex, simple and of nonzero area, ``(m,) bool``.

    Turns are taken between consecutive edges of nonzero length (repeated
    corners are skipped); convex means they all turn one way, once around.
    """
    edges = following(polygons) - polygons
    nonzero = np.any(edges != 0, axis=-1)
    k = edges.shape[1]
    step = np.broadcast_to((np.arange(k) + 1) % k, nonzero.shape).copy()
    for _ in range(k):          # k corners at most: step over zero edges
        step = np.where(np.take_along_axis(nonzero, step, axis=1), step, (step + 1) % k)
    after = np.take_along_axis(edges, step[..., None], axis=1)
    cross = np.where(nonzero, edges[..., 0] * after[..., 1] - edges[..., 1] * after[..., 0], 0.0)
    dot = (edges * after).sum(axis=-1)
    total = np.where(nonzero, np.arctan2(cross, dot), 0.0).sum(axis=1)
    one_way = ~(np.any(cross > 0, axis=1) & np.any(cross < 0, axis=1))
    return one_way & (np.abs(np.abs(total) - 2 * np.pi) < 1e-6) & (signed_area2(polygons) != 0)


def _hulls(polygons: np.ndarray) -> np.ndarray:
    """The convex hull of each polygon's corners, same shape (gift wrapping, counter-clockwise
    in a y-up frame; short hulls repeat their last corner)."""
    m, k, _ = polygons.shape
    rows = np.arange(m)
    start = np.lexsort((polygons[..., 1], polygons[..., 0]), axis=-1)[:, 0]     # leftmost, then lowest
    hull = np.empty_like(polygons)
    current = start
    done = np.zeros(m, dtype=bool)
    for step in range(k):       # at most k hull corners
        point = polygons[rows, current]
        hull[:, step] = np.where(done[:, None], hull[:, step - 1], point)
        # the next corner: every other corner lies left of (or on) point -> next
        relative = polygons - point[:, None]
        candidate = np.where(np.all(relative == 0, axis=-1), -1, np.arange(k)[None, :])
        best = np.argmax(candidate >= 0, axis=1)
        for j in range(k):
            a = relative[rows, best]
            b = relative[:, j]
            cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
            farther = (cross == 0) & ((b * b).sum(-1) > (a * a).sum(-1))
            better = (candidate[:, j] >= 0) & ((cross < 0) | farther)
            best = np.where(better, j, best)
        done |= best == start
        current = best
    return hull


def _inside(points: np.ndarray, occluders: np.ndarray) -> np.ndarray:
    """``(q, p) bool``: each row's points lie in its convex occluder (closed, to rounding)."""
    normal, offset, proper = inward_halfplanes(occluders)
    values = np.einsum("qed,qcd->qec", normal, points) + offset[..., None]
    length = np.linalg.norm(normal, axis=-1)[..., None]
    return np.all((values >= -1e-9 * length) | ~proper[..., None], axis=1)


def _subtract_all(polygons, tested, first, number, front, speck, m):
    """Subtract each tested polygon's occluders in turn.

    Returns ``(visible (m,) bool, pieces (p, K, 2), owner (p,))``: what is
    left of every polygon that keeps something, round by round (the order
    :func:`svgfacets.hidden_kernels.subtract_all` is held to). Polygons cut
    into more than :data:`MAX_PIECES` count as visible and give no pieces.
    """
    visible = np.zeros(m, dtype=bool)
    found = []
    pieces, owner = polygons[tested], tested.copy()
    step = 0
    while len(owner):
        done = number[owner] <= step
        visible[owner[done]] = True             # pieces survive every occluder
        if done.any():
            found.append((pieces[done], owner[done]))
        pieces, owner = pieces[~done], owner[~done]
        if len(owner) == 0:
            break
        occluders = _compact(polygons[front[first[owner] + step]])
        pieces, owner = _subtract(pieces, owner, occluders, speck)
        many = np.bincount(owner, minlength=m) > MAX_PIECES
        if many.any():
            visible |= many
            keep = ~many[owner]
            pieces, owner = pieces[keep], owner[keep]
        step += 1
    if not found:
        return visible, polygons[:0], np.zeros(0, np.int64)
    width = max(p.shape[1] for p, _ in found)
    return visible, np.concatenate([pad_corners(p, width) for p, _ in found]), np.concatenate([o for _, o in found])


def _subtract(pieces, owner, occluders, speck):
    """``piece - occluder`` for each row, as convex pieces (at most one per occluder edge).

    Beyond edge ``e`` and within the edges before it is one piece; within
    every edge is the part the occluder covers, dropped. Both sides of an
    edge are clipped in one call.
    """
    normal, offset, proper = inward_halfplanes(occluders)
    values = np.einsum("qed,qcd->qec", normal, pieces) + offset[..., None]     # (q, edges, corners)
    rounding = 1e-9 * np.linalg.norm(normal, axis=-1)[..., None]
    # A piece wholly beyond one edge is untouched; wholly within all, gone.
    apart = np.any(np.all(values <= rounding, axis=2) & proper, axis=1)
    within = np.all(np.all(values >= -rounding, axis=2) | ~proper, axis=1)
    cut = ~apart & ~within
    untouched, kept_owner = pieces[apart], owner[apart]
    pieces, owner, normal, offset, proper = pieces[cut], owner[cut], normal[cut], offset[cut], proper[cut]
    q = len(pieces)
    remaining = pieces
    out_pieces, out_owner = [untouched], [kept_owner]
    for e in range(occluders.shape[1] if q else 0):
        values = (remaining * normal[:, None, e]).sum(-1) + offset[:, e, None]
        remaining, _, beyond, _ = split_halfspace(remaining, values, width=2 * remaining.shape[1])
        remaining = _compact(remaining)
        keep = proper[:, e] & (np.abs(0.5 * signed_area2(beyond)) > speck)
        out_pieces.append(_compact(beyond[keep]))
        out_owner.append(owner[keep])
    width = max(p.shape[1] for p in out_pieces)
    pieces = np.concatenate([pad_corners(p, width) for p in out_pieces])
    return pieces, np.concatenate(out_owner)


def _compact(polygons: np.ndarray) -> np.ndarray:
    """Drop corners equal to the one before them, and the columns then unused."""
    if len(polygons) == 0:
        return polygons[:, :3]
    keep = np.ones(polygons.shape[:2], dtype=bool)
    keep[:, 1:] = np.any(polygons[:, 1:] != polygons[:, :-1], axis=-1)
    count = keep.sum(axis=1)
    width = max(3, int(count.max()))
    return pack_front(polygons, keep, count, polygons.shape[1])[:, :width]
