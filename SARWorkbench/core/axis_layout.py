"""Where the parts of a mesh lie along one axis (:class:`PartLayout`): which move rigidly, which
are boards, what touches, and the setbacks of hardware from a panel's edges."""

from dataclasses import dataclass, field

import numpy as np

from . import tol
from .hardware import plates, setback_ranges, sunk_triangles
from .parts import board_ranges, group_labels, rigid_groups
from .ranges import merge_ranges, mirrored, union


@dataclass
class PartLayout:
    """The parts along one axis: which are small, which may move rigidly, how they group."""

    ctx: object
    i: int
    small: np.ndarray       # (k,) bool
    rigid: np.ndarray       # (k,) bool: small, or separate with no run of their own
    groups0: object         # RigidGroups of the small parts
    groups: object          # RigidGroups of all rigid parts
    boards: np.ndarray      # (b, 2) thickness of boards inside deforming parts
    gamma: np.ndarray       # (m,) |n . axis|
    setbacks: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))  # (s, 2) kept runs
    _memo: dict = field(default_factory=dict)

    @classmethod
    def of(cls, ctx, i, gamma, tri_lo, tri_hi, above=None):
        """The layout along axis i; parts reaching above ``above`` (a seat's height) are never
        rigid features: the back cushions of a sofa grow with its back."""
        parts = ctx.parts
        lo, hi = float(ctx.lo[i]), float(ctx.hi[i])
        extent = hi - lo
        k = parts.count
        across = [ctx.tri_range(j) for j in range(3) if j != i]
        if k:
            member, part_area = ctx.part_areas
            boards = board_ranges(parts, ctx.volumes, part_area, ctx.normals, gamma, ctx.areas, member,
                                  lambda index: ctx.centroids(i, index), across, i, extent)
        else:
            boards = np.empty((0, 2))
        if k < 2:
            empty = np.zeros(k, bool)
            groups = rigid_groups(parts, empty, i, lo, hi, ctx.pairs, 0.0)
            return cls(ctx, i, empty, empty, groups, groups, boards, gamma,
                       setbacks(ctx, i, gamma, tri_lo, tri_hi, ctx.hardware, extent) if k else np.empty((0, 2)))
        touch = tol.TOUCH * float((ctx.hi - ctx.lo).max())
        size = parts.extents[:, i]
        small = size < tol.SMALL_PART * extent
        if i != ctx.up:
            small |= ctx.accessories  # pillows and vases never stretch across: they ride
        hardware = ctx.hardware
        small |= hardware.found & (hardware.normal != i)  # a handle keeps its centres
        if small.all():
            small = np.zeros(k, bool)  # nothing would be left to stretch: the layout is the shape
        # parts with (almost) no gently curved run of their own: rigid when they can ride along
        own = free_share(ctx, i, gamma, tri_lo, tri_hi, size)
        at_end = (parts.lo[:, i] <= lo + touch) | (parts.hi[:, i] >= hi - touch)
        feature = ~small & (own < tol.FEATURE_FREE) & ~at_end & (size <= tol.RIGID_FEATURE * extent)
        if above is not None:
            feature &= parts.hi[:, i] <= above
        loose = ctx.accessories if i != ctx.up else None
        groups0 = layout_groups(parts, small, i, lo, hi, ctx.pairs, touch, extent, loose)
        feature &= ~bridges(parts, feature, groups0, ctx.pairs)
        rigid = small | feature
        return cls(ctx, i, small, rigid, groups0, layout_groups(parts, rigid, i, lo, hi, ctx.pairs, touch, extent, loose),
                   boards, gamma, setbacks(ctx, i, gamma, tri_lo, tri_hi, hardware, extent))

    def riding(self):
        """(g,) bool: the groups of small parts (:attr:`groups0`) made of accessories alone that
        no end or neighbour holds: they ride on the part under them in every tier."""
        groups = self.groups0
        accessory = self.ctx.accessories if self.i != self.ctx.up else np.zeros(self.ctx.parts.count, bool)
        member = groups.part_group >= 0
        other = np.bincount(groups.part_group[member], weights=~accessory[member], minlength=groups.count)
        return (other == 0) & ~groups.anchored & (np.bincount(groups.part_group[member], minlength=groups.count) > 0)

    def deform(self, which):
        """(m,) bool: triangles that follow the map, outside the "small" or the "rigid" parts
        (computed once each)."""
        key = ("deform", which)
        if key not in self._memo:
            rigid = self.small if which == "small" else self.rigid
            face_part = self.ctx.parts.face_part
            # dust (-1) reads the appended False: it follows the map
            self._memo[key] = ~np.r_[rigid, False][face_part]
        return self._memo[key]

    def steep_ranges(self, which, limit):
        """(r, 2): the merged ranges of the solid triangles of :meth:`deform` leaning more than
        ``limit`` on the axis (computed once each)."""
        key = ("steep", which, limit)
        if key not in self._memo:
            pick = self.ctx.solid & self.deform(which) & (self.gamma > limit)
            tri_lo, tri_hi = self.ctx.tri_range(self.i)
            self._memo[key] = merge_ranges(tri_lo[pick], tri_hi[pick])
        return self._memo[key]

    def members(self, symmetric, lo, hi):
        """(r, 2): the merged ranges of the straight members that deform (:func:`.smooth.straight_parts`),
        with their mirror images on a symmetric axis (computed once)."""
        key = ("members", symmetric)
        if key not in self._memo:
            parts = self.ctx.parts
            straight = self.ctx.straight & ~self.rigid
            ranges = merge_ranges(parts.lo[straight, self.i], parts.hi[straight, self.i])
            self._memo[key] = union(ranges, mirrored(ranges, lo, hi)) if symmetric and len(ranges) else ranges
        return self._memo[key]

    def group_ranges(self, groups, anchored_only=False, boards=True, riding=None):
        """(r, 2): the ranges of the groups (the anchored ones only) and of the boards, less the
        ``riding`` groups ((g,) bool, if given)."""
        keep = groups.anchored if anchored_only else np.ones(groups.count, bool)
        if riding is not None:
            keep = keep & ~riding
        ranges = np.column_stack([groups.lo[keep], groups.hi[keep]])
        return np.vstack([ranges, self.boards]) if boards else ranges


def setbacks(ctx, i, gamma, tri_lo, tri_hi, hardware, extent):
    """(s, 2): the runs between an edge and the hardware or holes near it, which keep their
    size (:func:`.hardware.setback_ranges`)."""
    parts = ctx.parts
    plate, thin = plates(parts, i)
    if not (plate.any() or hardware.found.any()):
        return np.empty((0, 2))
    sunk = np.flatnonzero(sunk_triangles(parts, plate, thin, parts.face_part, ctx.geometry.lo, ctx.geometry.hi,
                                         tol.TOUCH * float((ctx.hi - ctx.lo).max())) & ctx.solid)
    return setback_ranges(parts, hardware, i, tri_lo[sunk], tri_hi[sunk], parts.face_part[sunk],
                          tol.MIN_SLAB * extent)


def layout_groups(parts, rigid, i, lo, hi, pairs, touch, extent, loose=None):
    """Touching rigid parts grouped, except that a group reaching from one end of the axis to
    the other (knobs side by side along a bar) cannot move as one while the piece grows: its
    parts move each on its own. An accessory (``loose``, (k,) bool) joins no group of other
    parts: a pillow against a bed's post rides on the mattress, the post stays with the frame."""
    if loose is not None and loose.any() and len(pairs):
        pairs = pairs[loose[pairs[:, 0]] == loose[pairs[:, 1]]]
    groups = rigid_groups(parts, rigid, i, lo, hi, pairs, touch)
    wide = np.flatnonzero((groups.lo <= lo + touch) & (groups.hi >= hi - touch))
    if not len(wide):
        return groups
    apart = np.isin(groups.part_group, wide)
    keep = ~(apart[pairs[:, 0]] | apart[pairs[:, 1]]) if len(pairs) else np.zeros(0, bool)
    return rigid_groups(parts, rigid, i, lo, hi, pairs[keep], touch)


def bridges(parts, feature, small_groups, pairs):
    """(k,) bool: feature parts in a cluster of touching features that joins two or more groups
    of small parts (braces between two trestles, a stretcher between two legs): such a cluster
    spans between parts that must move apart, so it deforms with the map instead."""
    out = np.zeros(parts.count, bool)
    if not feature.any() or not len(pairs):
        return out
    index = np.flatnonzero(feature)
    local = np.full(parts.count, -1, np.int64)
    local[index] = np.arange(len(index))
    both = feature[pairs[:, 0]] & feature[pairs[:, 1]]
    cluster = group_labels(len(index), local[pairs[both]])
    a, b = pairs[:, 0], pairs[:, 1]
    small_part = small_groups.part_group
    # (feature cluster, small group) for every feature touching a small part
    f = np.where(feature[a] & (small_part[b] >= 0), a, np.where(feature[b] & (small_part[a] >= 0), b, -1))
    g = np.where(f == a, small_part[b], small_part[a])
    keep = f >= 0
    if not keep.any():
        return out
    links = np.unique(np.column_stack([cluster[local[f[keep]]], g[keep]]), axis=0)
    clusters, counts = np.unique(links[:, 0], return_counts=True)
    joining = clusters[counts >= 2]
    out[index[np.isin(cluster, joining)]] = True
    return out




def free_share(ctx, i, gamma, tri_lo, tri_hi, size):
    """(k,) float: per part, the share of its own extent that no steep triangle of it covers."""
    parts = ctx.parts
    pick = ctx.solid & (parts.face_part >= 0) & (gamma > tol.SOFT_GAMMA)
    covered = np.zeros(parts.count)
    if pick.any():
        lo = float(ctx.lo[i])
        stride = 2.0 * float(ctx.hi[i] - lo) + 1.0  # parts laid end to end so their ranges never merge
        part = parts.face_part[pick]
        merged = merge_ranges(tri_lo[pick] - lo + part * stride, tri_hi[pick] - lo + part * stride)
        owner = np.floor(merged[:, 0] / stride).astype(np.int64)
        covered = np.bincount(owner, weights=merged[:, 1] - merged[:, 0], minlength=parts.count)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(size > 0, np.clip(1.0 - covered / np.where(size > 0, size, 1.0), 0.0, 1.0), 0.0)
