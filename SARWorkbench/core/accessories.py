"""Accessories: parts that rest loose on the piece (pillows, throws, books, vases, ornaments).

A sofa made wider keeps its throw pillows as they are: they lie on the seat, they are not
built into it. A part is an *accessory* (``docs/method.md``, section 3) when, with u the up axis
and h the horizontal axes,

- it is off the floor: lo_u > lo_u(model) + ACCESSORY_LIFT * H;
- it is no wider than ACCESSORY_SIZE of the model along each horizontal axis;
- it *rests* on a part it touches: one whose box holds the accessory's centre along h and its
  bottom along u, starting below it (a seat cushion, or a seat welded to its back);
- nothing rests on it: no touching part starts above its middle;
- it lies in no row of its like: no touching candidate stands level with it (bottoms within
  ACCESSORY_LEVEL of the lower one's height) sharing ACCESSORY_BESIDE of that height (seat or
  back cushions side by side are the piece's structure; a pillow leaning on a back cushion
  stands on the seat, higher than the cushion's bottom);
- it lies inside no other part's box (a drawer in its carcass).

Accessories never stretch across the horizontal axes: they move rigidly, riding on the part
under them (:mod:`.axis` treats them as small parts).
"""

import numpy as np

from . import tol
from .parts import pairs_both_ways


def find_accessories(lo, hi, pairs, up, extent_lo, extent_hi, tolerance):
    """Which parts are accessories (see the module docstring).

    Parameters
    ----------
    lo, hi : (k, 3) float
        The parts' boxes, mm.
    pairs : (p, 2) int
        Touching parts (:func:`.parts.touching_pairs`).
    up : int
        The up axis, 0, 1 or 2.
    extent_lo, extent_hi : (3,) float
        The model's box, mm.
    tolerance : float
        Lengths this close count as touching, mm.

    Returns
    -------
    (k,) bool
    """
    lo, hi, p, q = pairs_both_ways(lo, hi, pairs)
    k = len(lo)
    if k < 2 or not len(p):
        return np.zeros(k, bool)
    extent = np.asarray(extent_hi, dtype=np.float64) - np.asarray(extent_lo, dtype=np.float64)
    across = [c for c in range(3) if c != up]
    size = hi - lo
    centre = 0.5 * (lo + hi)
    candidate = (lo[:, up] > extent_lo[up] + tol.ACCESSORY_LIFT * extent[up]) & (size[:, up] > 0)
    for c in across:
        candidate &= size[:, c] <= tol.ACCESSORY_SIZE * extent[c]
    # every touching pair both ways round: p the part judged, q the part it touches
    holds = np.ones(len(p), bool)
    for c in across:
        holds &= (lo[q, c] <= centre[p, c] + tolerance) & (hi[q, c] >= centre[p, c] - tolerance)
    supports = holds & (lo[q, up] < lo[p, up]) & (hi[q, up] >= lo[p, up] - tolerance)
    on_top = lo[q, up] >= centre[p, up] - tolerance
    shared = np.minimum(hi[p, up], hi[q, up]) - np.maximum(lo[p, up], lo[q, up])
    lower = np.minimum(size[p, up], size[q, up])
    beside = candidate[q] & (shared >= tol.ACCESSORY_BESIDE * lower) & (
        np.abs(lo[p, up] - lo[q, up]) <= tol.ACCESSORY_LEVEL * lower)
    inside = np.all((lo[q] <= lo[p] + tolerance) & (hi[q] >= hi[p] - tolerance), axis=1)
    rests = np.bincount(p, weights=supports, minlength=k) > 0
    spoilt = np.bincount(p, weights=on_top | beside | inside, minlength=k) > 0
    return candidate & rests & ~spoilt
