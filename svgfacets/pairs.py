"""Pairs of facets whose projections overlap: the candidates every exact stage works from.

Candidates are the pairs whose bounding boxes share a cell of a uniform
grid of *cells* (about twice a typical facet's size; not to be confused
with the SVG's integer coordinate units or a shape's tessellation), or,
where boxes differ too much in size for cells, a sweep over x intervals;
each candidate is settled by the separating-axis test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .compiled import kernels
from .geometry import following, trim_repeats
from .validate import environment_budget

#: Candidate pairs examined at most by :func:`overlap_pairs`; beyond that it
#: gives up (the exact order then falls back to the painter's). The default
#: of :func:`pair_budget`: the environment variable ``SVGFACETS_MAX_PAIRS``
#: and the scene key ``pair_budget`` replace it.
PAIR_BUDGET = 32_000_000


@dataclass
class Tally:
    """A pair budget (``limit``), and, when a count went over it, the fewest
    candidates that would have done (``needed``)."""

    limit: int
    needed: int | None = None

    def over(self, count: int) -> bool:
        """Whether ``count`` candidates exceed the budget; if so, noted as needed."""
        if count <= self.limit:
            return False
        self.needed = count if self.needed is None else min(self.needed, count)
        return True


def pair_budget(scene_value: int | None = None) -> int:
    """The pair budget in force: the scene's ``pair_budget`` if given, else
    ``SVGFACETS_MAX_PAIRS``, else :data:`PAIR_BUDGET`."""
    if scene_value is not None:
        return scene_value
    value = environment_budget("SVGFACETS_MAX_PAIRS", low=1)
    return PAIR_BUDGET if value is None else value


#: Candidates (and cell records) that count as one pair of the subtraction
#: when :func:`svgfacets.compiled.kernels` decides whether pair finding runs
#: compiled: what the kernel saves on one (about 0.28 us on the 69k scan:
#: 0.57 s to 0.09 s for 1.7M) is about a fiftieth of what the subtraction's
#: saves on one of its pairs (13.7 us), so the same thresholds stand for the
#: same saving.
CANDIDATES_PER_PAIR = 50

#: Candidate pairs made at a time in a grid of cells.
CELL_CHUNK = 4_000_000
#: Candidate pairs tested at a time (the separating-axis test needs about
#: 300 bytes a pair).
CHUNK = 250_000


def overlap_pairs(screen: np.ndarray, slack: float = 0.5, tally: Tally | None = None):
    """Pairs of facets whose projections overlap, ``(a, b)`` index arrays.

    Parameters
    ----------
    screen : (n, k, 2) float or int
        Projected facets (convex, or taken by their convex hull).
    slack : float
        Overlaps thinner than this (screen units) are contacts, not overlaps:
        neighbours sharing an edge never count.
    tally : Tally, optional
        The budget to count candidates against (default: :func:`pair_budget`);
        when it is exceeded, it notes how many would do.

    Candidates are the pairs whose bounding boxes overlap, found through a
    uniform grid of cells about twice a typical facet's size (each facet
    listed in every cell its box meets; a pair counted in the first cell the
    two boxes share), or, where the boxes differ too much in size for the
    grid, a sweep over x intervals. Each is settled by the separating-axis
    test on both facets' edge normals: exact for convex facets, conservative
    otherwise. Returns ``(a, b)`` with ``a < b``, sorted, or ``None`` when
    more than the budget's candidates would be examined.
    """
    n = len(screen)
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    if n < 2:
        return empty
    points = trim_repeats(screen.astype(np.float64))
    low, high = points.min(axis=1), points.max(axis=1)          # (n, 2) boxes
    tally = Tally(pair_budget()) if tally is None else tally
    choice = _cell_choice(low, high, slack, tally)
    candidates = None
    if choice is not None:
        compiled = kernels(choice[1] // CANDIDATES_PER_PAIR, "pairs_kernels")
        if compiled is not None:                # candidates made and settled cell by cell (pairs_kernels.py)
            found = _compiled_cells(compiled, points, low, high, slack, choice[0], tally)
            if found is not None:
                return _in_order(*found)
        candidates = _cell_pairs(low, high, slack, choice[0], tally)
    if candidates is None:
        candidates = sweep_candidates(low, high, slack, tally)
    if candidates is None:
        return None
    axes = _axes(points)
    compiled = kernels(len(candidates[0]) // CANDIDATES_PER_PAIR, "pairs_kernels")
    if compiled is not None:                    # the same pairs, one candidate at a time (pairs_kernels.py)
        return _in_order(*compiled.settle(*_contiguous(points, low, high, axes), candidates[0].astype(np.int64),
                                          candidates[1].astype(np.int64), float(slack)))
    kept_a, kept_b = [], []
    for start in range(0, len(candidates[0]), CHUNK):          # bounded memory for the tests
        a, b = candidates[0][start:start + CHUNK], candidates[1][start:start + CHUNK]
        near = np.all((low[a] < high[b] - slack) & (low[b] < high[a] - slack), axis=1)
        a, b = a[near], b[near]
        together = ~_apart(axes, points, a, b, slack) & ~_apart(axes, points, b, a, slack)
        kept_a.append(a[together])
        kept_b.append(b[together])
    if not kept_a:
        return empty
    return _in_order(np.concatenate(kept_a).astype(np.int64), np.concatenate(kept_b).astype(np.int64))


def _in_order(a, b):
    """Pairs as ``(first, second)``, ``first < second``, sorted."""
    first, second = np.minimum(a, b), np.maximum(a, b)
    order = np.lexsort((second, first))
    return first[order], second[order]


def _contiguous(points, low, high, axes):
    """The arrays the compiled test reads, one layout and dtype each (one compiled version)."""
    return tuple(np.ascontiguousarray(v) for v in (points, low, high, *axes))


def _cell_grid(low, high, slack, cell):
    """Each box's first and last cell ``(first, last)``, ``(n, 2)`` int64, as
    :func:`_cell_pairs` finds them, or ``None`` for a grid too large to help."""
    first, last = np.floor(low / cell), np.floor((high - slack) / cell)
    if not (np.all(np.isfinite(first)) and np.all(np.isfinite(last))) or np.abs(np.r_[first.ravel(), last.ravel()]).max() > 2 ** 40:
        return None                             # a grid that large is no help
    first = first.astype(np.int64)
    return first, np.maximum(last.astype(np.int64), first)


def _compiled_cells(compiled, points, low, high, slack, cell, tally: Tally):
    """:func:`_cell_pairs` and the test of its candidates in ``compiled`` (pairs_kernels):
    the pairs, or ``None`` where the numpy code must go on (a grid of more
    cells than it is worth a table of, or one over the budget: there
    :func:`_cell_pairs` gives the same ``None`` and notes)."""
    grid = _cell_grid(low, high, slack, cell)
    if grid is None:
        return None
    first, last = grid
    across = last - first + 1
    records = int((across[:, 0] * across[:, 1]).sum())
    columns = int(last[:, 0].max() - first[:, 0].min()) + 1
    cells = (int(last[:, 1].max() - first[:, 1].min()) + 1) * columns
    if records > tally.limit or cells > 4 * records + 1_000_000:     # (two int64 a cell, one a record)
        return None
    sizes = compiled.cell_sizes(first, last, columns, cells)
    total = int((sizes * (sizes - 1) // 2).sum())
    if tally.over(max(total, records)):
        return None
    return compiled.cell_settle(first, last, columns, sizes, *_contiguous(points, low, high, _axes(points)),
                                float(slack))


def cell_candidates(low, high, slack, tally: Tally):
    """Pairs of boxes sharing a grid cell, each pair once; ``None`` if no grid stays in the budget.

    Cells of twice, once or half the median box size: the one whose
    candidates (pairs, plus the cell records that list them) are fewest,
    counted before any pair is made. Fewer are not always smaller cells: a
    box then lists itself in more cells.
    """
    choice = _cell_choice(low, high, slack, tally)
    return None if choice is None else _cell_pairs(low, high, slack, choice[0], tally)


def _cell_choice(low, high, slack, tally: Tally):
    """The side of :func:`cell_candidates`' cells and their cost (candidates and cell
    records), or ``None`` if no grid stays in the budget."""
    extent = max(float(np.median(np.maximum(high - low, 0).max(axis=1))), slack, 1e-300)
    costs = {size: _cell_pairs(low, high, slack, size * extent, tally, count=True) for size in (2.0, 1.0, 0.5)}
    within = [size for size, cost in costs.items() if cost is not None]
    if not within:
        return None
    best = min(within, key=costs.get)
    return best * extent, costs[best]


def _cell_pairs(low, high, slack, cell, tally: Tally, count=False):
    """Pairs of boxes sharing a cell of side ``cell``, each once; ``None`` over the budget.

    With ``count``, only how many candidates and cell records that makes.
    """
    n = len(low)
    grid = _cell_grid(low, high, slack, cell)
    if grid is None:
        return None
    first, last = grid
    across = last - first + 1                                    # (n, 2) cells per axis
    per_facet = across[:, 0] * across[:, 1]
    records = int(per_facet.sum())
    if records > tally.limit:
        return None                             # (the sweep then counts its own candidates)
    owner = np.repeat(np.arange(n), per_facet)
    local = np.arange(records) - np.repeat(np.cumsum(per_facet) - per_facet, per_facet)
    cx = first[owner, 0] + local % across[owner, 0]
    cy = first[owner, 1] + local // across[owner, 0]
    # one integer key per cell, in sorted order
    cx -= cx.min()
    cy -= cy.min()
    key = cy * (int(cx.max()) + 1) + cx
    if count and int(key.max()) < 16 * records + 1_000_000:
        # Only the count: pairs per cell from the cells' sizes, no sort.
        sizes = np.bincount(key)
        total = int((sizes * (sizes - 1) // 2).sum())
        return None if tally.over(max(total, records)) else total + records
    order = np.argsort(key, kind="stable")
    key, owner, cx, cy = key[order], owner[order], cx[order], cy[order]
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    size = np.diff(np.r_[starts, records])
    end = np.repeat(starts + size, size)                        # each record's group end
    later = end - np.arange(records) - 1                        # records after it in its cell
    total = int(later.sum())
    if tally.over(max(total, records)):
        return None
    if count:
        return total + records
    # Made a few million at a time (each candidate costs about 100 bytes of
    # work arrays while it is made), and kept as int32 pairs.
    low_x, low_y = first[:, 0].min(), first[:, 1].min()
    owner = owner.astype(np.int32)
    reach = np.cumsum(later)
    cuts = np.searchsorted(reach, np.arange(CELL_CHUNK, total, CELL_CHUNK), side="left")
    kept_a, kept_b = [], []
    for r0, r1 in zip(np.r_[0, cuts], np.r_[cuts, records]):
        lat = later[r0:r1]
        i = np.repeat(np.arange(r0, r1), lat)
        j = i + 1 + (np.arange(len(i)) - np.repeat(np.cumsum(lat) - lat, lat))
        a, b = owner[i], owner[j]
        # a pair meets in several cells: keep the first one its boxes share
        once = ((cx[i] == np.maximum(first[a, 0], first[b, 0]) - low_x)
                & (cy[i] == np.maximum(first[a, 1], first[b, 1]) - low_y))
        kept_a.append(a[once])
        kept_b.append(b[once])
    return np.concatenate(kept_a), np.concatenate(kept_b)


def sweep_candidates(low, high, slack, tally: Tally):
    """Pairs of boxes overlapping in x (a sweep), ``None`` over the budget."""
    n = len(low)
    order = np.argsort(low[:, 0], kind="stable")
    sorted_low = low[order, 0]
    # For each facet (in x order), the later facets whose x interval starts
    # before this one's ends.
    reach = np.searchsorted(sorted_low, high[order, 0] - slack, side="left")
    counts = np.maximum(reach - np.arange(n) - 1, 0)
    total = int(counts.sum())
    if tally.over(total):
        return None
    first = np.repeat(np.arange(n), counts)
    second = first + 1 + (np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts))
    return order[first], order[second]


def _axes(points: np.ndarray):
    """Each polygon's unit edge normals and its own extent along them, once per polygon:
    ``(normals (n, k, 2), low (n, k), high (n, k), usable (n, k))``."""
    edges = following(points) - points
    normals = np.stack([-edges[..., 1], edges[..., 0]], axis=-1)
    length = np.linalg.norm(normals, axis=-1)
    usable = length > 0
    normals = normals / np.where(usable, length, 1.0)[..., None]
    own = np.einsum("nkd,njd->nkj", normals, points)
    return normals, own.min(axis=2), own.max(axis=2), usable


def _apart(axes, points, a, b, slack) -> np.ndarray:
    """Pairs ``(a[i], b[i])`` split by an edge normal of ``a[i]``: (m,) bool (as :func:`separated`)."""
    normals, low, high, usable = axes
    n, p = normals[a], points[b]
    other = n[:, :, None, 0] * p[:, None, :, 0] + n[:, :, None, 1] * p[:, None, :, 1]     # (m, edges, corners)
    apart = (high[a] <= other.min(axis=2) + slack) | (other.max(axis=2) <= low[a] + slack)
    return np.any(apart & usable[a], axis=1)


def separated(first: np.ndarray, second: np.ndarray, slack: float) -> np.ndarray:
    """Pairs split by an edge normal of ``first``: (m,) bool."""
    edges = np.roll(first, -1, axis=1) - first                   # (m, k, 2)
    normals = np.stack([-edges[..., 1], edges[..., 0]], axis=-1)
    length = np.linalg.norm(normals, axis=-1)
    usable = length > 0
    normals = normals / np.where(usable, length, 1.0)[..., None]
    own = np.einsum("mkd,mjd->mkj", normals, first)               # (m, edges, corners)
    other = np.einsum("mkd,mjd->mkj", normals, second)
    apart = (own.max(axis=2) <= other.min(axis=2) + slack) | (other.max(axis=2) <= own.min(axis=2) + slack)
    return np.any(apart & usable, axis=1)


#: Box records (box, cell) made at a time by :func:`box_pairs`.
RECORD_CHUNK = 2_000_000

#: Candidate pairs tested at a time by :func:`box_pairs` (their work arrays stay in cache).
CANDIDATE_CHUNK = 1 << 16

#: Candidates from which :func:`box_pairs` tests them in 16-bit steps first.
LANES_FROM = 20_000


def box_pairs(low_a: np.ndarray, high_a: np.ndarray, low_b: np.ndarray, high_b: np.ndarray, exact: bool = True):
    """Pairs ``(i, j)`` of a box of the first set and one of the second that overlap (touching counts).

    Boxes are ``(d, n)`` rows of lows and highs (one contiguous row per
    coordinate), ``d >= 2``; a point is a box of no size. Both sets list
    themselves in a grid of cells over the first two coordinates, the size of
    the second set's median box; a pair is kept in the first cell the two
    boxes share, so each comes once, and only if the boxes overlap in every
    coordinate. Returns index arrays, ``i`` in ascending order (``j`` in the
    order of the cells, the same every time).

    Worked on rows (numpy is many times slower along an ``(n, 2)`` array's
    short axis than on a contiguous row). Where candidates are many
    (:data:`LANES_FROM`), each is first tested on the two boxes cut to their
    cell, in 16-bit fractions of it rounded outwards, all four packed in 8
    bytes (:func:`_lanes`: one gather per candidate, one comparison): boxes
    that overlap meet in the first cell they share, where their overlap
    begins. The few left are tested exactly, unless ``exact`` is False: pairs
    whose boxes miss each other by less than a step may then come too (for a
    caller that tests them exactly anyway), and only the first two
    coordinates are tested.
    """
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    if low_a.shape[1] == 0 or low_b.shape[1] == 0:
        return empty
    dims = len(low_a)
    la, ha, lb, hb = ([np.ascontiguousarray(row, dtype=float) for row in v] for v in (low_a, high_a, low_b, high_b))
    sides = np.maximum(np.maximum(hb[0] - lb[0], 0), np.maximum(hb[1] - lb[1], 0))
    origin = [np.minimum(la[axis].min(), lb[axis].min()) for axis in range(2)]
    span = float(max(max(np.maximum(ha[axis].max(), hb[axis].max()) - origin[axis] for axis in range(2)), 1e-300))
    middle = (len(sides) - 1) // 2                     # (a median, by one partition)
    cell = max(float(np.partition(sides, middle)[middle]), span / 4096, 1e-300)
    # (cells by truncation: every coordinate lies at or beyond the origin)
    first_a, last_a = ([((v[axis] - origin[axis]) / cell).astype(np.int64) for axis in range(2)] for v in (la, ha))
    first_b, last_b = ([((v[axis] - origin[axis]) / cell).astype(np.int64) for axis in range(2)] for v in (lb, hb))
    rows = int(max(last_a[1].max(), last_b[1].max())) + 1
    # Per record of the second set: whether its cell is the box's first in x
    # (1) and in y (2); records, and the boxes' bounds, in key order:
    # candidates then read runs of them, not scattered rows.
    owner_b, cx_b, cy_b, corner_b = _records(first_b, last_b)
    key_b = cx_b * rows + cy_b
    cells = int(max(last_a[0].max(), last_b[0].max()) + 1) * rows
    # (a radix sort for small grids; each cell's run of records found by
    # one lookup in a table of cells where that table is not much larger)
    order = np.argsort(key_b.astype(np.uint16) if cells <= 2 ** 16 else key_b, kind="stable")
    key_b, owner_b, corner_b, cx_b, cy_b = (np.take(v, order) for v in (key_b, owner_b, corner_b, cx_b, cy_b))
    table = None
    if cells <= 4 * len(key_b) + 1_000_000:
        sizes = np.bincount(key_b, minlength=cells)
        table = (np.cumsum(sizes) - sizes, sizes)
    lanes_b = None
    found_a, found_b = [], []
    per_box = (last_a[0] - first_a[0] + 1) * (last_a[1] - first_a[1] + 1)
    reach = np.cumsum(per_box)
    cuts = np.searchsorted(reach, np.arange(RECORD_CHUNK, int(reach[-1]), RECORD_CHUNK))
    bounds = [0, *cuts.tolist(), len(la[0])]
    for start, stop in zip(bounds[:-1], bounds[1:]):
        if stop <= start:
            continue
        owner, cx, cy, corner = _records([f[start:stop] for f in first_a], [f[start:stop] for f in last_a])
        owner += start
        key = cx * rows + cy
        if table is None:
            begin = np.searchsorted(key_b, key, "left")
            count = np.searchsorted(key_b, key, "right") - begin
        else:
            begin, count = table[0][key], table[1][key]
        # A record's cell is the pair's first shared one where, in each
        # coordinate, it is the first cell of one of the two boxes. (A
        # record's own values are repeated over its run, not gathered; the
        # few candidates kept are found once, not masked array by array;
        # worked a cache-sized run of records at a time.)
        total = np.cumsum(count)
        # (the 16-bit test only where candidates are many: for a few it costs more than it saves)
        lanes = int(total[-1]) >= LANES_FROM
        if lanes:
            if lanes_b is None:
                lanes_b = _lanes([np.take(v, owner_b) for v in hb[:2]], [np.take(v, owner_b) for v in lb[:2]],
                                 cx_b, cy_b, origin, cell, low_first=False)
            lanes_a = _lanes([np.take(v, owner) for v in la[:2]], [np.take(v, owner) for v in ha[:2]], cx, cy,
                             origin, cell, low_first=True)
        steps = np.searchsorted(total, np.arange(CANDIDATE_CHUNK, int(total[-1]), CANDIDATE_CHUNK), "right")
        bounds_r = [0, *steps.tolist(), len(key)]
        for first, last in zip(bounds_r[:-1], bounds_r[1:]):
            if last <= first:
                continue
            run = count[first:last]
            at = np.arange(int(run.sum())) - np.repeat(np.cumsum(run) - run - begin[first:last], run)
            keep = (np.repeat(corner[first:last], run) | np.take(corner_b, at)) == 3
            if lanes:
                keep &= _below(np.repeat(lanes_a[first:last], run), np.take(lanes_b, at))
            hit = np.flatnonzero(keep)
            i, j = np.take(np.repeat(owner[first:last], run), hit), np.take(owner_b, np.take(at, hit))
            if exact or not lanes:
                meet = np.ones(len(i), dtype=bool)
                for axis in range(dims):
                    meet &= (la[axis][i] <= hb[axis][j]) & (lb[axis][j] <= ha[axis][i])
                i, j = _pick_both(meet, i, j)
            found_a.append(i)
            found_b.append(j)
    return (np.concatenate(found_a), np.concatenate(found_b)) if found_a else empty


def _pick_both(mask, i, j):
    index = np.flatnonzero(mask)
    return np.take(i, index), np.take(j, index)


#: Steps of a cell in the 16-bit candidate test of :func:`box_pairs`.
_STEPS = 32000


def _lanes(first, second, cx, cy, origin, cell, low_first) -> np.ndarray:
    """``(n,) uint64``: each record's box cut to its cell (``cx, cy``), in steps
    of ``cell / _STEPS`` from the cell's corner (rounded outwards by half a
    step: the test errs only towards meeting), as four int16: ``first`` x and
    y, then ``-second`` x and y. The first set's records carry their lows
    first, the second's their highs, so that two boxes' parts overlap where
    every lane of one is at most the other's (:func:`_below`)."""
    lanes = np.empty((len(cx), 4), dtype=np.int16)
    for axis, at in enumerate((cx, cy)):
        for lane, (values, sign) in enumerate(((first[axis], -1.0), (second[axis], 1.0))):
            if not low_first:
                sign = -sign
            steps = ((values - origin[axis]) / cell - at) * _STEPS + 0.5 * sign
            steps = np.floor(steps) if sign < 0 else np.ceil(steps)
            lanes[:, axis + 2 * lane] = np.clip(steps, 0, _STEPS) * (1 if lane == 0 else -1)
    return lanes.view(np.uint64).ravel()


def _below(a, b) -> np.ndarray:
    """``(m,) bool``: whether every int16 lane of ``a`` is at most ``b``'s (:func:`_lanes`)."""
    return (a.view(np.int16) <= b.view(np.int16)).view(np.uint32) == 0x01010101


def meets_any(low_a: np.ndarray, high_a: np.ndarray, low_b: np.ndarray, high_b: np.ndarray) -> np.ndarray:
    """``(n,) bool``: which boxes of the first set meet some box of the second (or
    lie within one cell of one: the answer may err towards meeting, never away).

    Boxes are ``(2, n)`` rows of lows and highs. The second set's boxes are counted
    into a grid of cells half the first set's mean box (at most 512 x 512
    cells; a difference array and two cumulative sums), and each box of the
    first set reads the cells it spans in one look-up of the grid's
    summed-area table: no pairs are made.
    """
    meets = np.zeros(low_a.shape[1], dtype=bool)
    if low_a.shape[1] == 0 or low_b.shape[1] == 0:
        return meets
    la, ha, lb, hb = ([np.ascontiguousarray(row, dtype=float) for row in v] for v in (low_a, high_a, low_b, high_b))
    origin = [np.minimum(la[axis].min(), lb[axis].min()) for axis in range(2)]
    span = [max(float(np.maximum(ha[axis].max(), hb[axis].max()) - origin[axis]), 0.0) for axis in range(2)]
    typical = float(np.maximum(ha[0] - la[0], ha[1] - la[1]).mean())
    cell = max(typical / 2.0, max(span) / 511.0, 1e-300)
    shape = [int(np.floor(span[axis] / cell)) + 2 for axis in range(2)]

    def grid(columns):              # (by truncation: every coordinate lies at or beyond the origin)
        return [np.clip(((columns[axis] - origin[axis]) / cell).astype(np.int64), 0, shape[axis] - 2)
                for axis in range(2)]

    (fx, fy), (lx, ly) = grid(lb), grid(hb)
    count = np.zeros(shape[0] * shape[1], dtype=np.int64)
    for x, y, weight in ((fx, fy, 1), (lx + 1, fy, -1), (fx, ly + 1, -1), (lx + 1, ly + 1, 1)):
        count += weight * np.bincount(x * shape[1] + y, minlength=len(count))
    covered = (count.reshape(shape).cumsum(axis=0).cumsum(axis=1) > 0).astype(np.int32)
    table = np.zeros((shape[0] + 1, shape[1] + 1), dtype=np.int32)
    table[1:, 1:] = covered.cumsum(axis=0).cumsum(axis=1)
    (fx, fy), (lx, ly) = grid(la), grid(ha)
    flat, width = table.ravel(), shape[1] + 1
    fx, lx = fx * width, (lx + 1) * width
    ly = ly + 1
    inside = np.take(flat, lx + ly) - np.take(flat, fx + ly) - np.take(flat, lx + fy) + np.take(flat, fx + fy)
    return inside > 0


def _records(first, last):
    """Every (box, cell x, cell y) that boxes from cell ``first`` to ``last``
    (inclusive; each two columns, x and y) meet, and whether the cell is the
    box's first in x (1) plus whether it is its first in y (2)."""
    across = last[0] - first[0] + 1
    per_box = across * (last[1] - first[1] + 1)
    owner = np.repeat(np.arange(len(across)), per_box)
    local = np.arange(int(per_box.sum())) - np.repeat(np.cumsum(per_box) - per_box, per_box)
    width = across[owner]
    step_y = (local / width).astype(np.int64)          # (exact: a float quotient of ints < 2**31 truncates right)
    step_x = local - step_y * width
    corner = (step_x == 0).astype(np.int8) + 2 * (step_y == 0).astype(np.int8)
    return owner, first[0][owner] + step_x, first[1][owner] + step_y, corner.astype(np.int8)
