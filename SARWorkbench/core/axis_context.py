"""What one analysis reads of the mesh, once for every axis (:class:`Context`), its options, and
the plan a tier makes for one direction of one axis (:class:`Plan`)."""

from concurrent.futures import Future
from dataclasses import dataclass, field

import numpy as np

from . import tol
from .accessories import find_accessories
from .distribution import (is_mirror_symmetric)
from .hardware import find_hardware
from .folds import bent_triangles, crossing_triangles
from .mesh import FaceGeometry
from .smooth import straight_parts
from .parts import find_parts, part_areas, signed_volumes, touching_pairs


@dataclass(frozen=True)
class Options:
    epsilon: float
    short_run: float
    strategies: tuple
    budget_rad: float
    growth: float
    shrink: float
    fold_check: bool
    patterns: str = "regular"   # :data:`.patterns.PATTERN_MODES`: what a resize does to a pattern


@dataclass
class Context:
    """Per-mesh data shared by the axes of one analysis."""

    points: np.ndarray      # (n, 3) vertices in the analysis frame
    faces: np.ndarray
    geometry: FaceGeometry  # normals (zero for degenerate triangles), areas, ranges, volume terms
    solid: np.ndarray       # (m,) bool: triangles with a trustworthy normal
    lo: np.ndarray          # (3,) extent of the referenced vertices
    hi: np.ndarray
    groups: np.ndarray = None
    textured: bool = False  # the mesh has UVs
    up: int = None          # the up axis, where accessories rest (None: none are looked for)
    _volumes: np.ndarray = None
    _part_areas: tuple = None
    _bent: dict = field(default_factory=dict)
    _symmetric: dict = field(default_factory=dict)
    _parts: object = None   # Parts, or a Future of them being found in the background
    _pairs: np.ndarray = None
    _straight: np.ndarray = None
    _accessories: np.ndarray = None
    _hardware: object = None

    @property
    def normals(self):
        """(m, 3) float: unit normals in the frame, zero for degenerate triangles."""
        return self.geometry.normals

    @property
    def areas(self):
        return self.geometry.areas

    def tri_range(self, i):
        """Per triangle along axis i: its lowest and its highest corner, (m,) arrays."""
        return self.geometry.lo[i], self.geometry.hi[i]

    def centroids(self, i, index):
        """(t,) float: the centroids along axis i of the triangles index (t,) int, computed as
        the analysis' one pass computes them (only a few are ever needed)."""
        a, b, c = (self.points[self.faces[index, k], i] for k in range(3))
        centre = a + b
        centre += c
        centre /= 3.0
        return centre

    def symmetric(self, i, epsilon):
        """Whether the surface looks mirror-symmetric along axis i (:func:`is_mirror_symmetric`
        of the area per class of lean: clean, gently curved, steep). Computed once per axis."""
        if i not in self._symmetric:
            lo, hi = float(self.lo[i]), float(self.hi[i])
            tri_lo, tri_hi = self.tri_range(i)
            # a statistic of the area: a big mesh is judged on an even sample of its triangles
            step = max(1, -(-len(self.areas) // tol.SYMMETRY_SAMPLE))
            gamma = np.abs(self.normals[::step, i])
            classes = (gamma > epsilon).astype(np.int64) + (gamma > tol.SOFT_GAMMA)
            areas = self.areas[::step] * self.solid[::step]
            self._symmetric[i] = is_mirror_symmetric(tri_lo[::step], tri_hi[::step], areas, classes, lo, hi)
        return self._symmetric[i]

    def bent(self, i, candidates, knots):
        """(b,) int64: the candidates that a map of axis i with these knots bends
        (:func:`bent_triangles`); the knots' bent triangles are found once."""
        if not len(knots) or not candidates.any():
            return np.empty(0, np.int64)
        key = (i, np.asarray(knots, dtype=np.float64).tobytes())
        if key not in self._bent:
            lo, hi = self.tri_range(i)
            self._bent[key] = bent_triangles(self.points, self.faces, crossing_triangles(lo, hi, knots), i,
                                             float(self.hi[i] - self.lo[i]))
        index = self._bent[key]
        return index[candidates[index]]

    @property
    def part_areas(self):
        """(m,) bool solid triangles of a part, (k,) float each part's area (:func:`part_areas`)."""
        if self._part_areas is None:
            self._part_areas = part_areas(self.parts, self.areas, self.solid)
        return self._part_areas

    @property
    def volumes(self):
        """(k,) float: the parts' signed volumes (:func:`signed_volumes`)."""
        if self._volumes is None:
            self._volumes = signed_volumes(self.parts, self.areas, self.geometry.flux)
        return self._volumes

    @property
    def parts(self):
        if self._parts is None:
            self._parts = find_parts(self.points, self.faces, self.groups)
        elif isinstance(self._parts, Future):
            self._parts = self._parts.result()
        return self._parts

    @property
    def straight(self):
        """(k,) bool: the parts that are straight members (:func:`.smooth.straight_parts`)."""
        if self._straight is None:
            parts = self.parts
            self._straight = straight_parts(self.points, parts.vertex_part, parts.count)
        return self._straight

    @property
    def pairs(self):
        """Touching parts, (p, 2)."""
        if self._pairs is None:
            parts = self.parts
            self._pairs = touching_pairs(parts.lo, parts.hi, tol.TOUCH * float((self.hi - self.lo).max()))
        return self._pairs


    @property
    def accessories(self):
        """(k,) bool: parts that rest loose on the piece (:func:`.accessories.find_accessories`)."""
        if self._accessories is None:
            parts = self.parts
            if self.up is None:
                self._accessories = np.zeros(parts.count, bool)
            else:
                self._accessories = find_accessories(parts.lo, parts.hi, self.pairs, self.up, self.lo, self.hi,
                                                     tol.TOUCH * float((self.hi - self.lo).max()))
        return self._accessories

    @property
    def hardware(self):
        """Hardware: handles and knobs on panels (:func:`.hardware.find_hardware`)."""
        if self._hardware is None:
            parts = self.parts
            self._hardware = find_hardware(parts.lo, parts.hi, self.pairs, self.up, self.lo, self.hi,
                                           tol.TOUCH * float((self.hi - self.lo).max()))
        return self._hardware




@dataclass
class Plan:
    """A distribution for one sign: runs (lo, hi, share, kind) and what produced it."""

    strategy: str
    runs: list              # [(lo, hi, share, kind)], sorted, shares sum to 1
    protected: np.ndarray   # (r, 2)
    rigid: object = None    # RigidGroups whose free groups move rigidly, or None
    distortion: float = 0.0
    inactive: list = field(default_factory=list)  # [(lo, hi)] short runs shown as inactive

    @property
    def length(self):
        return sum(b - a for a, b, s, _ in self.runs if s > 0)

    def outer_share(self, lo, hi):
        """Share of the change in the outer fifths of [lo, hi] (both ends together)."""
        fifth = 0.2 * (hi - lo)
        total = 0.0
        for a, b, share, _ in self.runs:
            for start, stop in ((lo, lo + fifth), (hi - fifth, hi)):
                overlap = min(b, stop) - max(a, start)
                if overlap > 0:
                    total += share * overlap / (b - a)
        return total
