"""Straight stays straight, round stays smooth: the distribution's stretch made even along
straight members and free of creases.

A distribution (:mod:`.distribution`) gives each bin j a stretch c_j (slope 1 + c_j). Two
things it may do that a furniture maker would not:

- **bend a straight member.** A straight part (a star base's arm, a splayed leg) spanning bins
  with different c is bent, its pieces at different slopes. Its bins get one stretch, their
  length-weighted mean: sum_j L_j c_j over them is kept.
- **crease a curved surface.** Where c jumps between neighbouring bins (a gently curved band
  stretching beside a fixed range, a round top narrowed in a band), the surface's normals
  jump: a crease, or a point where an outline narrows. With J = ``tol.MAX_SLOPE_CHANGE``, the
  stretch changes by at most J from a bin to the next and by at most J per grid cell of length
  (K = J ``tol.GRID_CELLS`` / extent), taken as the largest c' <= c that holds both: the lower
  envelopes

      c'_j = min_k ( c_k + K |m_j - m_k| )   and   c'_j = min_k ( c_k + J |j - k| )

  (m the bins' middles) applied in turn until both hold, and the amount it lost is put back:
  first by scaling every bin alike, c (1 + lambda) (capped), where the distribution put the
  stretch (its choice of bins, and with it its low normal change, is kept), else by raising
  every free bin alike, c + lambda; the envelopes are applied again after either, lambda found
  by bisection (the envelope is monotone in its input, so the total is monotone in lambda).
  Fixed bins keep c = 0, so the stretch ramps up from them.

Both keep the size change exact and every c within [0, cap].
"""

import numpy as np

from . import tol


def lipschitz_envelope(c, middles, slope):
    """(B,) float: the largest c' <= c with |c'_j - c'_k| <= slope |m_j - m_k|.

    Parameters
    ----------
    c : (B,) float
    middles : (B,) float
        Ascending positions of the bins (mesh unit).
    slope : float
        Largest change of c per unit length.
    """
    forward = slope * middles + np.minimum.accumulate(c - slope * middles)
    backward = -slope * middles + np.minimum.accumulate((c + slope * middles)[::-1])[::-1]
    return np.minimum(forward, backward)


def smooth_envelope(c, middles, per_length, per_bin, rounds=4):
    """(B,) float: the largest c' <= c (to rounding) whose change is at most ``per_length``
    per unit length between bins' middles and at most ``per_bin`` from a bin to the next."""
    index = np.arange(len(c), dtype=np.float64)
    for _ in range(rounds):  # each envelope only lowers: a few turns and both hold
        c = lipschitz_envelope(lipschitz_envelope(c, middles, per_length), index, per_bin)
    return c


def tie_members(c, lengths, groups):
    """(B,) float: c with each group of bins given its length-weighted mean.

    Parameters
    ----------
    c, lengths : (B,) float
    groups : (B,) int64
        A group per bin, -1 for none.
    """
    tied = groups >= 0
    if not tied.any():
        return c
    count = int(groups.max()) + 1
    weight = np.bincount(groups[tied], weights=lengths[tied], minlength=count)
    total = np.bincount(groups[tied], weights=(lengths * c)[tied], minlength=count)
    out = c.copy()
    with np.errstate(invalid="ignore", divide="ignore"):
        out[tied] = np.where(weight > 0, total / np.where(weight > 0, weight, 1.0), 0.0)[groups[tied]]
    return out


def member_groups(middles, free, members):
    """(B,) int64: per bin, the straight member it lies in (-1: none). A member over a fixed bin
    cannot take one stretch there and is left alone.

    Parameters
    ----------
    middles : (B,) float
    free : (B,) bool
    members : (r, 2) float
        Members' ranges along the axis, merged (ascending, disjoint).
    """
    groups = np.full(len(middles), -1, np.int64)
    if not len(members):
        return groups
    k = np.searchsorted(members[:, 0], middles, side="right") - 1
    inside = (k >= 0) & (middles <= members[np.maximum(k, 0), 1])
    groups[inside] = k[inside]
    held = np.unique(groups[inside & ~free])
    groups[np.isin(groups, held)] = -1
    return groups


def smooth_stretch(c, lengths, middles, free, caps, amount, extent, members=None):
    """The stretch of a distribution made one per straight member and free of creases (see the
    module docstring); None when the bins cannot hold the amount that way.

    Parameters
    ----------
    c, lengths, middles, caps : (B,) float
        A distribution's stretch per bin, the bins' lengths and middles, the caps (may be inf).
    free : (B,) bool
    amount : float
        sum_j L_j c_j, > 0.
    extent : float
        The axis' extent: the slope bound is per grid cell of it.
    members : (r, 2) float, optional
        Straight members' ranges along the axis (merged).

    Returns
    -------
    (B,) float or None
    """
    per_length = tol.MAX_SLOPE_CHANGE * tol.GRID_CELLS / extent
    groups = member_groups(middles, free, np.empty((0, 2)) if members is None else members)
    caps = np.where(free, caps, 0.0)

    def shaped(lift, scaled):
        raised = c * (1.0 + lift) if scaled else c + lift
        raised = np.clip(np.where(free, raised, 0.0), 0.0, caps)
        return smooth_envelope(tie_members(raised, lengths, groups), middles, per_length, tol.MAX_SLOPE_CHANGE)

    def put_back(scaled):
        """The shaped stretch holding the amount, raised by the smallest lift; None if none does."""
        def total(lift):
            return float(np.dot(lengths, shaped(lift, scaled)))

        if total(0.0) >= amount:
            return shaped(0.0, scaled)
        high = max(float(np.max(c)), 1.0)
        raised = free & (c > 0) if scaled else free  # the bins a lift raises
        for _ in range(60):
            if total(high) >= amount:
                break
            # a cap reached everywhere the lift reaches: no lift holds the amount
            lifted = c[raised] * (1.0 + high) if scaled else c[raised] + high
            if np.all(np.isfinite(caps[raised])) and np.all(lifted > 2.0 * caps[raised] + 1.0):
                return None
            high *= 2.0
        else:
            return None
        low = 0.0
        for _ in range(tol.DISTRIBUTION_STEPS):
            middle = 0.5 * (low + high)
            if total(middle) >= amount:
                high = middle
            else:
                low = middle
        return shaped(high, scaled)

    # the stretch the envelope took off goes back first in proportion to where the distribution
    # put it (its choice of bins, and so its low normal change, kept), else alike to every free bin
    out = put_back(True)
    if out is None:
        out = put_back(False)
    if out is None:
        return None
    reached = float(np.dot(lengths, out))
    return out * (amount / reached) if reached > 0 else None


def principal_axes(points, vertex_part, count):
    """Each part's centre, principal direction and extent along it, from its vertices.

    Parameters
    ----------
    points : (n, 3) float
    vertex_part : (n,) int64
        Part of each vertex, -1 for none.
    count : int

    Returns
    -------
    centre, direction : (k, 3) float
        The mean of the part's vertices and the unit leading eigenvector of their covariance.
    low, length : (k,) float
        Where the vertices start along that direction (from the centre) and how far they reach.
    spread : (k, 3) float
        The covariance's eigenvalues, ascending (the vertices' variance along and across).
    """
    member = vertex_part >= 0
    part = vertex_part[member]
    p = points[member]
    size = np.bincount(part, minlength=count).astype(np.float64)
    centre = np.stack([np.bincount(part, weights=p[:, k], minlength=count) for k in range(3)], axis=1)
    centre /= np.maximum(size, 1.0)[:, None]
    d = p - centre[part]
    cov = np.empty((count, 3, 3))
    for a in range(3):
        for b in range(a, 3):
            cov[:, a, b] = cov[:, b, a] = np.bincount(part, weights=d[:, a] * d[:, b], minlength=count)
    spread, vectors = np.linalg.eigh(cov / np.maximum(size, 1.0)[:, None, None])
    direction = vectors[:, :, 2]
    t = np.einsum("ij,ij->i", d, direction[part])
    low = np.full(count, np.inf)
    high = np.full(count, -np.inf)
    np.minimum.at(low, part, t)
    np.maximum.at(high, part, t)
    return centre, direction, low, np.maximum(high - low, 1e-300), spread


def slice_means(positions, values, vertex_part, count, centre, direction, low, length,
                slices=tol.MEMBER_SLICES):
    """(k, slices, 3) float: per part, the mean of ``values`` over its vertices in slices along
    its principal direction, sliced where ``positions`` lie (NaN in a slice holding none).

    Parameters
    ----------
    positions, values : (n, 3) float
        Where the vertices are sliced (before a change) and what is averaged (after it, or the
        same points).
    vertex_part : (n,) int64
    count : int
    centre, direction, low, length
        As :func:`principal_axes` gives them.
    """
    member = vertex_part >= 0
    part = vertex_part[member]
    t = np.einsum("ij,ij->i", positions[member] - centre[part], direction[part])
    slot = part * slices + np.clip(((t - low[part]) / length[part] * slices).astype(np.int64), 0, slices - 1)
    counts = np.bincount(slot, minlength=count * slices).reshape(count, slices)
    sums = np.stack([np.bincount(slot, weights=values[member, k], minlength=count * slices) for k in range(3)],
                    axis=1).reshape(count, slices, 3)
    with np.errstate(invalid="ignore", divide="ignore"):
        return sums / counts[:, :, None]


def straight_parts(points, vertex_part, count):
    """(k,) bool: the parts that are straight members: at least ``tol.MEMBER_ASPECT`` times
    longer than thick (the spread of their vertices along their principal axis against across
    it), with the centre line (the mean of their vertices in ``tol.MEMBER_SLICES`` slices along
    that axis) within ``tol.MEMBER_STRAIGHT`` of their length of the principal axis.

    Parameters
    ----------
    points : (n, 3) float
    vertex_part : (n,) int64
        Part of each vertex, -1 for none.
    count : int
        Number of parts.
    """
    if count == 0 or not (vertex_part >= 0).any():
        return np.zeros(count, bool)
    centre, direction, low, length, spread = principal_axes(points, vertex_part, count)
    long = (spread[:, 2] > tol.MEMBER_ASPECT ** 2 * np.maximum(spread[:, 1], 0.0)) & (spread[:, 2] > 0)
    if not long.any():
        return long
    line = slice_means(points, points, vertex_part, count, centre, direction, low, length)
    # the centre line's distance from the principal axis through the centre (a straight
    # member's is nil all along)
    off = line - centre[:, None, :]
    off -= np.einsum("psk,pk->ps", off, direction)[:, :, None] * direction[:, None, :]
    distance = np.nan_to_num(np.linalg.norm(off, axis=2), nan=0.0).max(axis=1)
    return long & (distance <= tol.MEMBER_STRAIGHT * length)
