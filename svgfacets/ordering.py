"""The drawing order: back-face culling, the ground plane's split, the painter's
sort and the dispatch to the exact order, as index arrays and batches."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from . import pairs as pairing
from .facets import Facets
from .geometry import clip_above, clip_halfspace, rotation, signed_area2
from .heightfield import back_to_front
from .occlusion import survey
from .pairs import overlap_pairs
from .validate import SceneError
from .visibility import TooManyPairs, exact_order, peel


def facing(normals: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """``(n,) float``: cosine between each unit normal and the eye direction."""
    return normals @ eye


def cull(normals: np.ndarray, eye: np.ndarray, closed: np.ndarray) -> np.ndarray:
    """Mask of facets to keep, ``(n,) bool``.

    A facet of a closed shape is kept when it faces the eye (``N . O > 0``,
    the seed's ``dist < 0`` generalised to any position and shape); an edge-on
    facet, which projects to a segment, is dropped. Facets of open
    (two-sided) shapes are always kept.
    """
    return ~closed | (facing(normals, eye) > 1e-12)


def painter(depths: np.ndarray) -> np.ndarray:
    """Back-to-front order: decreasing depth, ties by increasing index.

    Parameters
    ----------
    depths : (n,) float
        One depth per facet, larger = farther.

    Returns
    -------
    (n,) int64 permutation: draw ``order[0]`` first.

    A stable sort, so identical input gives the identical order; it equals
    the seed's O(n^2) exchange sort on distinct keys (tests/test_ordering.py).
    """
    return np.lexsort((np.arange(len(depths)), -depths))


# --------------------------------------------------------------------------
# The order of a frame's facets, by the scene's method


@dataclass(frozen=True)
class Batch:
    """The visible facets of one side of the ground plane, and their order.

    Attributes
    ----------
    facets : Facets
        The batch's facets (parts of facets, where the ground's plane cut them).
    free : (n,) bool
        Facets that overlap no other: drawn in any order (as colour bands).
    polygons : (m, K, 3) float
        The others, or their fragments, back to front.
    parents : (m,) int
        The facet of each polygon.
    pairs : (a, b) int arrays, or None
        The overlapping facets found (``a < b``); ``None`` when not known.
    method : str
        How the batch was ordered (for ``<desc>`` and ``-v``).
    shortfall : (needed, budget) or None
        When the exact order fell back to the painter's: the candidate pairs
        it would examine (``None`` if not counted) and the pair budget.
    occluded : int
        Facets proven hidden before the order (:mod:`svgfacets.occlusion`),
        left out of ``facets``.
    """

    facets: Facets
    free: np.ndarray
    polygons: np.ndarray
    parents: np.ndarray
    pairs: tuple | None
    method: str
    shortfall: tuple | None = None
    occluded: int = 0


class PairBudgetWarning(RuntimeWarning):
    """The exact order needed more candidate pairs than the pair budget and fell back to the painter's."""


@dataclass(frozen=True)
class Arrangement:
    """A frame's visible facets in batches, far side of the ground first."""

    batches: list
    ground_slot: int        # how many batches are drawn before the ground
    culled: int             # facets turned away from the eye
    eye_above: bool         # the eye looks down on the ground's plane

    @property
    def method(self) -> str:
        """The batches' methods, each side named when the ground splits them."""
        if len(self.batches) < 2:
            return self.batches[0].method if self.batches else ""
        names = ("below the ground", "above the ground")
        names = names if self.eye_above else names[::-1]
        return " | ".join(f"{name}: {batch.method}" for name, batch in zip(names, self.batches))


def arrange(frame) -> Arrangement:
    """Cull, split at the ground's plane, and order each side (:func:`order`)."""
    facets = frame.facets
    visible = cull(facets.normal, frame.view.eye, ~facets.two_sided)
    sides, slot = ground_sides(frame, facets.take(visible))
    batches = [order(frame, side) for side in sides]
    short = [batch.shortfall for batch in batches if batch.shortfall is not None]
    if short:                                   # one warning for the render, however many sides fell back
        counts = [needed for needed, _ in short if needed is not None]
        limit = short[0][1]
        need = f"{max(counts):,} candidate pairs" if counts else f"more than {limit:,} candidate pairs"
        warnings.warn(
            f"the exact order fell back to the painter's (sorted by mean depth, which can be wrong where "
            f"facets interleave): it would examine {need} of overlapping facets, over the pair budget "
            f"of {limit:,}; raise it with pair_budget = {max(counts, default=limit + 1)} in the scene "
            "file or the environment variable SVGFACETS_MAX_PAIRS", PairBudgetWarning, stacklevel=3)
    above = frame.view.looks_down_on(frame.scene.ground.z) if frame.scene.ground is not None else True
    return Arrangement(batches, slot, int((~visible).sum()), above)


def ground_sides(frame, facets: Facets) -> tuple[list, int]:
    """The facets on each side of the ground plane, far side first, and the ground's slot.

    The ground's plane is the root of a BSP tree: whatever lies beyond it
    (seen from the eye) is drawn before the ground and its shadow, the rest
    after. Facets crossing the plane are cut in two.
    """
    scene = frame.scene
    if scene.ground is None or len(facets) == 0 or scene.order == "painter":
        # The painter's algorithm as the seed draws it: the ground first
        # (socle()), then the sorted facets, whatever lies below the ground.
        return [facets], 0
    z = scene.ground.z
    above_eye = frame.view.looks_down_on(z)
    if frame.view.perspective:
        # The ground's plane in view space (a plane still, on the same side
        # of it as in the world: svgfacets.projection.View.warp_plane).
        # Written per component (shared corners get bit-equal values, so
        # cuts match); values within the tolerance count as on the plane
        # (a box standing on the ground is not cut by rounding).
        normal, offset = frame.view.warp_plane((0.0, 0.0, 1.0), -z)
        c = facets.corners
        heights = c[..., 0] * normal[0] + c[..., 1] * normal[1] + c[..., 2] * normal[2] + offset
        heights = np.where(np.abs(heights) <= frame.tolerance, 0.0, heights)
        z = 0.0
    else:
        normal, heights = None, facets.corners[..., 2]
    if above_eye and heights.min() >= z:
        return [facets], 0                          # everything stands on the ground
    if not above_eye and heights.max() <= z:
        return [facets], 1                          # everything hangs below it
    up, down = _side(facets, z, +1, normal, heights), _side(facets, z, -1, normal, heights)
    return ([down, up], 1) if above_eye else ([up, down], 1)


def _side(facets: Facets, z: float, sign: int, normal=None, heights=None) -> Facets:
    """The parts of the facets above (sign +1) or below (-1) the plane z, or,
    given a view-space plane's ``normal``, on that side of where ``heights``
    (the plane's values at the corners) are 0."""
    if normal is not None:
        cut, count = clip_halfspace(facets.corners, sign * heights, width=2 * facets.corners.shape[1])
        kept = count >= 3
        return facets.take(kept).replace(corners=cut[kept])
    flip = np.array([1.0, 1.0, sign])
    cut, kept = clip_above(facets.corners * flip, sign * z)
    return facets.take(kept).replace(corners=cut[kept] * flip)


def order(frame, facets: Facets) -> Batch:
    """Which facets need an order, and that order, by the scene's method.

    * one closed convex shape (``auto``): culling alone, nothing to order;
    * ``painter``: the seed's sort on each facet's mean depth;
    * ``given``: the order the shapes made the facets in;
    * ``auto`` and ``exact`` for the facets of one height field (a grid of
      heights over a rectilinear lattice) in a parallel view: the order of
      its cells along the view (:func:`svgfacets.heightfield.back_to_front`),
      no pair test;
    * ``auto`` otherwise, and ``exact``: :func:`svgfacets.visibility.exact_order`,
      proven for every overlapping pair, splitting only facets in cycles,
      after :func:`svgfacets.occlusion.survey` has left out the facets it
      proves hidden and spared the pair tests to those it proves alone.
    """
    scene, view = frame.scene, frame.view
    n = len(facets)
    nothing = (np.zeros(0, np.int64), np.zeros(0, np.int64))
    if n == 0:
        return Batch(facets, np.zeros(0, bool), facets.corners, np.zeros(0, np.int64), nothing, "")
    if scene.order == "auto" and frame.convex:
        return Batch(facets, np.ones(n, bool), facets.corners[:0], np.zeros(0, np.int64), nothing,
                     "cull (one closed convex shape)")
    if scene.order in ("painter", "given"):
        sequence = painter(view.depth(facets.corners).mean(axis=1)) if scene.order == "painter" else np.arange(n)
        pairs = overlap_pairs(frame.to_units(facets.corners), tally=pairing.Tally(pairing.pair_budget(scene.pair_budget)))
        free = np.zeros(n, dtype=bool) if pairs is None else ~np.isin(np.arange(n), np.concatenate(pairs))
        kept = sequence[~free[sequence]]
        name = "painter (sorted by mean depth)" if scene.order == "painter" else "given (the facets' own order)"
        return Batch(facets, free, facets.corners[kept], kept, pairs,
                     f"{name}; {int((~free).sum())} of {n} facets overlap others")
    screen = view.project(facets.corners)
    sequence = height_field_order(frame, facets)
    if sequence is not None:
        return _height_field_batch(frame, facets, screen, sequence)
    # Facets proven hidden behind others are not drawn; those proven to
    # overlap nothing need no pair test (svgfacets.occlusion).
    proof = survey(screen, view.depth(facets.corners), facets.corners, ~frame.wire[facets.shape], frame.tolerance)
    proven = int(proof.hidden.sum())
    if proven:
        facets, screen, alone = facets.take(~proof.hidden), screen[~proof.hidden], proof.alone[~proof.hidden]
        n = len(facets)
    else:
        alone = proof.alone
    rest = np.flatnonzero(~alone)
    tally = pairing.Tally(pairing.pair_budget(scene.pair_budget))
    try:
        ordered = exact_order(facets.corners[rest], screen[rest], facets.normal[rest], view.eye,
                              view.depth, frame.size, tally)
    except TooManyPairs:
        need = (f"{tally.needed:,} candidate pairs" if tally.needed is not None
                else f"more than {tally.limit:,} candidate pairs")
        over = f"{need} of overlapping facets, over the pair budget of {tally.limit:,}"
        if scene.order == "exact":
            raise SceneError("order", f"'exact' would examine {over}; raise pair_budget (or the environment "
                                      "variable SVGFACETS_MAX_PAIRS), or use order = 'painter' or 'auto'") from None
        sequence = painter(view.depth(facets.corners).mean(axis=1))
        return Batch(facets, np.zeros(n, bool), facets.corners[sequence], sequence, None,
                     f"painter (exact skipped: {over})", (tally.needed, tally.limit), proven)
    ordered = ordered.within(rest, n)
    drawn = int(ordered.free.sum()) + len(ordered.parents)
    return Batch(facets, ordered.free, ordered.polygons, ordered.parents, ordered.overlaps,
                 f"exact; {int((~ordered.free).sum())} of {n} facets overlap others ({ordered.pairs} pairs), "
                 f"{ordered.cyclic} in cycles, {ordered.split} split; {drawn} polygons ordered"
                 + (f"; {proven} proven hidden first" if proven else ""), occluded=proven)


def height_field_order(frame, facets: Facets) -> np.ndarray | None:
    """Back to front, when ``facets`` all come from one height field seen in a parallel view
    (:mod:`svgfacets.heightfield`); else ``None``."""
    if frame.view.perspective or len(facets) == 0 or np.any(facets.shape != facets.shape[0]):
        return None
    shape = frame.scene.shapes[int(facets.shape[0])]
    grid = getattr(shape, "lattice", None)
    if grid is None:
        return None
    # The grid's own frame: world = local @ R.T + center.
    turn = rotation(shape.rotate)
    local = (facets.corners - np.asarray(shape.center, dtype=float)) @ turn
    direction = -frame.view.eye @ turn
    return back_to_front(local, grid, direction, facets.palette * 256 + facets.index)


def _height_field_batch(frame, facets: Facets, screen: np.ndarray, sequence: np.ndarray) -> Batch:
    """The batch of a height field in its order; the overlapping pairs are still found
    (the hidden parts are cut along them), but none is tested for depth."""
    n = len(facets)
    tally = pairing.Tally(pairing.pair_budget(frame.scene.pair_budget))
    scale = max(1.0, float(np.abs(screen).max(initial=1.0)))
    pairs = overlap_pairs(screen, slack=1e-6 * scale, tally=tally)
    name = "height field (cells along the view)"
    if pairs is None:
        # The order holds without the pairs; only the cutting to visible parts is lost.
        return Batch(facets, np.zeros(n, bool), facets.corners[sequence], sequence, None,
                     f"{name}; over the pair budget of {tally.limit:,} for cutting hidden parts")
    a, b = pairs
    # Seen edge-on, a facet is a segment: it hides nothing (as in the exact order).
    flat = 0.5 * np.abs(signed_area2(screen)) <= 1e-9 * scale
    keep = ~flat[a] & ~flat[b]
    a, b = a[keep], b[keep]
    free = np.ones(n, dtype=bool)
    free[a] = free[b] = False
    # Only the overlapping pairs need the order: each frontier of what they
    # leave free is drawn by colour, so that runs of one colour (one path
    # each) are long (measured: 5 times fewer runs than the sorted cells).
    place = np.empty(n, np.int64)
    place[sequence] = np.arange(n)
    first = place[a] < place[b]
    colour = (facets.palette * 256 + facets.index).astype(np.float64)
    # (Constraints that all follow one order have no cycle: nothing stalls.)
    kept, _ = peel(n, np.where(first, a, b), np.where(first, b, a), np.flatnonzero(~free), -colour)
    return Batch(facets, free, facets.corners[kept], kept, (a, b),
                 f"{name}; {n - int(free.sum())} of {n} facets overlap others ({len(a)} pairs)")
