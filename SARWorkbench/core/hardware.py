"""Hardware and setbacks: what a cabinet maker measures from an edge.

A drawer front's bar handle on 128 mm centres is 128 mm at any width, centred on its front; a
knob sits at its offset from the nearest edge of its door; shelf-pin holes on the 32 mm system
stay 37 mm from the front edge. The change goes into the panel between (``docs/method.md``,
section 3).

*Hardware* is a separate part H on a face of a part P (its panel), the face's normal along an
axis n other than up:

- H touches P, lies within P's box along the two other axes and its centre lies outside P's
  range along n (it stands out of the face);
- H stands out of the face by under ``SMALL_PART`` of the panel's longer side, and is under
  ``SMALL_PART`` of the model along its own narrower side of the two other axes (a bar handle
  may be long; a back cushion leaning on a sofa's back is not small across);
- H has a body (every extent at least ``HARDWARE_BODY`` of the panel's longer side) and spans at
  most ``HARDWARE_SPAN`` of the panel along each axis of the face (a trim strip is no handle);
- of several such panels, P is the one with the smallest face.

Along an axis i other than n, hardware never stretches (it is a small part there). Its *features*
on P along i are its ranges, and, when P is a *plate* (its thickness at most ``PLATE_THIN`` of its
second-smallest extent, across an axis other than i), the merged ranges of its triangles sunk
into it (on neither big face, not across its whole thickness: a hole's wall and bottom, a
groove) that reach neither end of P. With P = [a, b] along i and its
features merged into clusters c_1 < ... < c_r:

    L = lo(c_1) - a,  R = b - hi(c_r)       (the outer runs: the setbacks)
    L' = lo(c_2) - hi(c_1), R' = lo(c_r) - hi(c_{r-1})   (r >= 2),  L' = R, R' = L  (r = 1)

The setback [a, lo(c_1)] keeps its size when L < L' - CENTRED (b - a), and [hi(c_r), b] when
R < R' - CENTRED (b - a): a feature keeps its offset from the nearest edge, a centred one (L = R,
one cluster) stays centred as both sides share the change, and two rows of holes keep their
setbacks while the panel between them takes the change.
"""

from dataclasses import dataclass

import numpy as np

from . import tol
from .parts import pairs_both_ways
from .ranges import merge_ranges


@dataclass(frozen=True)
class Hardware:
    """Hardware found on a model's parts.

    found : (k,) bool
        Parts that are hardware.
    panel : (k,) int64
        The part each one stands on (-1 for the others).
    normal : (k,) int64
        The axis of the face it stands on (-1 for the others).
    """

    found: np.ndarray
    panel: np.ndarray
    normal: np.ndarray

    def to_dict(self):
        index = np.flatnonzero(self.found)
        return {"parts": [int(j) for j in index][:100], "panels": [int(j) for j in self.panel[index]][:100],
                "count": int(len(index))}


def find_hardware(lo, hi, pairs, up, extent_lo, extent_hi, tolerance):
    """Which parts are hardware and the panel each stands on (see the module docstring).

    Parameters
    ----------
    lo, hi : (k, 3) float
        The parts' boxes, mm.
    pairs : (p, 2) int
        Touching parts (:func:`.parts.touching_pairs`).
    up : int or None
        The up axis (faces across it hold no hardware: a cushion on a seat is none); None looks
        on every face.
    extent_lo, extent_hi : (3,) float
        The model's box, mm.
    tolerance : float
        Lengths this close count as touching, mm.

    Returns
    -------
    Hardware
    """
    lo, hi, p, q = pairs_both_ways(lo, hi, pairs)
    k = len(lo)
    panel = np.full(k, -1, np.int64)
    normal = np.full(k, -1, np.int64)
    best = np.full(k, np.inf)
    if k < 2 or not len(p):
        return Hardware(np.zeros(k, bool), panel, normal)
    extent = np.asarray(extent_hi, dtype=np.float64) - np.asarray(extent_lo, dtype=np.float64)
    size = hi - lo
    centre = 0.5 * (lo + hi)
    for n in range(3):
        if n == up:
            continue
        a, b = [c for c in range(3) if c != n]
        across = np.ones(len(p), bool)
        for c in (a, b):
            across &= (lo[q, c] <= lo[p, c] + tolerance) & (hi[p, c] <= hi[q, c] + tolerance)
        proud = (centre[p, n] > hi[q, n]) | (centre[p, n] < lo[q, n])
        narrow = np.minimum(size[p, a], size[p, b]) < tol.SMALL_PART * np.where(size[p, a] <= size[p, b],
                                                                               extent[a], extent[b])
        thin = size[p, n] < tol.SMALL_PART * np.maximum(size[q, a], size[q, b])
        smaller = size[p, a] * size[p, b] < size[q, a] * size[q, b]
        # a handle has a body, and spans at most half its panel: a trim strip or a line drawn as
        # its own part is none
        longer = np.maximum(size[q, a], size[q, b])
        body = np.all(size[p] >= tol.HARDWARE_BODY * longer[:, None], axis=1)
        span = (size[p, a] <= tol.HARDWARE_SPAN * size[q, a]) & (size[p, b] <= tol.HARDWARE_SPAN * size[q, b])
        ok = across & proud & narrow & thin & smaller & body & span
        face = size[q, a] * size[q, b]
        # the smallest face each part stands on, over every axis
        order = np.lexsort((face[ok], p[ok]))
        rows_p, rows_q, rows_face = p[ok][order], q[ok][order], face[ok][order]
        first = np.r_[True, rows_p[1:] != rows_p[:-1]] if len(rows_p) else np.zeros(0, bool)
        rows_p, rows_q, rows_face = rows_p[first], rows_q[first], rows_face[first]
        better = rows_face < best[rows_p]
        best[rows_p[better]] = rows_face[better]
        panel[rows_p[better]] = rows_q[better]
        normal[rows_p[better]] = n
    found = panel >= 0
    # hardware stands on a panel, not on other hardware
    found &= ~np.r_[found, False][panel]
    panel[~found], normal[~found] = -1, -1
    return Hardware(found, panel, normal)


def plates(parts, i):
    """(k,) bool: the parts that are plates across an axis other than i, and (k,) int64 the axis
    of each part's thickness (its smallest extent)."""
    size = parts.extents
    order = np.sort(size, axis=1)
    thin = np.argmin(size, axis=1)
    return (order[:, 0] <= tol.PLATE_THIN * order[:, 1]) & (thin != i), thin


def sunk_triangles(parts, plate, thin, face_part, across_lo, across_hi, tolerance):
    """(m,) bool: triangles of a plate sunk into it: neither on one of its two big faces nor
    across its whole thickness (a hole's wall and bottom, a groove; not its edges).

    Parameters
    ----------
    parts : Parts
    plate, thin : (k,) bool, (k,) int
        :func:`plates`.
    face_part : (m,) int
        Each triangle's part (-1 for dust).
    across_lo, across_hi : (3, m) float
        Each triangle's lowest and highest corner along each axis.
    tolerance : float
        mm.
    """
    out = np.zeros(len(face_part), bool)
    pick = np.flatnonzero((face_part >= 0) & np.r_[plate, False][face_part])
    if not len(pick):
        return out
    part = face_part[pick]
    t = thin[part]
    low, high = across_lo[t, pick], across_hi[t, pick]
    face_lo, face_hi = parts.lo[part, t], parts.hi[part, t]
    through = high - low >= face_hi - face_lo - tolerance
    flat = (high - low <= tolerance) & ((low <= face_lo + tolerance) | (high >= face_hi - tolerance))
    out[pick] = ~through & ~flat
    return out


def setback_ranges(parts, hardware, i, sunk_lo, sunk_hi, sunk_part, min_gap):
    """(s, 2) float: the setbacks along axis i that keep their size (see the module docstring).

    Parameters
    ----------
    parts : Parts
    hardware : Hardware
    i : int
    sunk_lo, sunk_hi : (t,) float
        The ranges along i of the triangles sunk into plates (:func:`sunk_triangles`), mm.
    sunk_part : (t,) int
        Their parts.
    min_gap : float
        Shorter outer runs are no setback (a feature at the edge), mm.
    """
    k = parts.count
    owner_lo, owner_hi = parts.lo[:, i], parts.hi[:, i]
    # the plates' own features, merged per plate; those reaching an end of it are its edges
    hole_part, hole_lo, hole_hi = _merged_per_part(sunk_part, sunk_lo, sunk_hi, owner_lo, owner_hi, k)
    inside = (hole_lo > owner_lo[hole_part] + min_gap) & (hole_hi < owner_hi[hole_part] - min_gap)
    on = hardware.found & (hardware.normal != i)
    feature_part = np.r_[hole_part[inside], hardware.panel[on]]
    feature_lo = np.r_[hole_lo[inside], parts.lo[on, i]]
    feature_hi = np.r_[hole_hi[inside], parts.hi[on, i]]
    if not len(feature_part):
        return np.empty((0, 2))
    owner, c_lo, c_hi = _merged_per_part(feature_part, feature_lo, feature_hi, owner_lo, owner_hi, k)
    start = np.r_[True, owner[1:] != owner[:-1]]
    stop = np.r_[owner[1:] != owner[:-1], True]
    first, last = np.flatnonzero(start), np.flatnonzero(stop)
    panel = owner[first]
    a, b = owner_lo[panel], owner_hi[panel]
    left = c_lo[first] - a
    right = b - c_hi[last]
    single = first == last
    inner_left = np.where(single, right, c_lo[np.minimum(first + 1, len(owner) - 1)] - c_hi[first])
    inner_right = np.where(single, left, c_lo[last] - c_hi[np.maximum(last - 1, 0)])
    off = tol.CENTRED * (b - a)
    keep_left = (left > min_gap) & (left < inner_left - off)
    keep_right = (right > min_gap) & (right < inner_right - off)
    return np.vstack([np.column_stack([a, c_lo[first]])[keep_left],
                      np.column_stack([c_hi[last], b])[keep_right]])


def _merged_per_part(part, lo, hi, owner_lo, owner_hi, k):
    """Ranges merged within each part: (part, lo, hi) of the merged ones, by part then lo."""
    if not len(part):
        return np.zeros(0, np.int64), np.zeros(0), np.zeros(0)
    base = float(owner_lo.min())
    stride = 2.0 * float(owner_hi.max() - base) + 1.0  # parts laid end to end, never merging
    offset = part * stride - base
    merged = merge_ranges(lo + offset, hi + offset)
    owner = np.floor((merged[:, 0] + 0.25 * stride) / stride).astype(np.int64)
    shift = owner * stride - base
    return owner, merged[:, 0] - shift, merged[:, 1] - shift
