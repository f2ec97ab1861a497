"""What a piece of furniture is for, read off its geometry: functional surfaces, a kind, and
the named dimensions a designer sizes it by.

A *functional surface* is where a body meets the piece: a seat, a sleeping surface, the arms,
a table or desk top. Each is found from the triangles that face up (``n . up >
tol.UP_FACING``), gathered into *levels* (heights where much upward area lies), and judged by
what lies around it: a seat has room above it and a back rising behind it, a sleeping surface
is large and low against its own spans, arms are upward levels above a seat at its two sides, a
top is the large level at the top of the piece. From the surfaces a *kind*: "seating", "bed",
"table", "storage" or "other". Nothing here reads a file name.

The *dimensions* are runs of one axis that a designer sets on their own (``seat_height``: the
floor to the seat; ``arm_width``: both arms, mirrored). A dimension's change goes into its
ranges only; see :mod:`.dimensions` for the map and ``docs/method.md`` for the equations.
All lengths are in the mesh's unit; nothing here assumes one.
"""

from dataclasses import dataclass

import numpy as np

from . import tol
from .errors import ResizeError
from .slabs import AXES

#: The kinds of furniture, in the order the analysis tries them.
KINDS = ("seating", "bed", "table", "storage", "other")

#: Named dimensions by kind (those a model has are listed; a bed's back is its headboard).
DIMENSION_NAMES = ("seat_height", "arm_height", "back_height", "arm_width", "seat_depth",
                   "sleeping_height", "headboard_height", "leg_height", "top_thickness")


@dataclass(frozen=True)
class Surface:
    """A functional surface.

    name : str
        "seat", "sleeping", "arms", "top".
    level : float
        Its height: the top of the surface along the up axis, in the mesh's unit.
    area : float
        Upward-facing area at that level, in the square of the mesh's unit.
    box : (2, 3) float
        Where it lies: the low and high corner of its upward triangles (area quantiles).
    """

    name: str
    level: float
    area: float
    box: np.ndarray

    def to_dict(self):
        return {"name": self.name, "level": self.level, "area": self.area, "box": self.box.tolist()}


@dataclass(frozen=True)
class Dimension:
    """A named run (or mirrored runs) of one axis whose length a user can set.

    name : str
    axis : int
        0, 1, 2 of the analysis frame.
    ranges : tuple of (lo, hi)
        The runs it spans along the axis, in the mesh's unit; each changes by the same amount.
    """

    name: str
    axis: int
    ranges: tuple

    @property
    def length(self):
        """Its current length: that of its first range (mirrored ranges are equal)."""
        lo, hi = self.ranges[0]
        return hi - lo

    def to_dict(self):
        return {"name": self.name, "axis": AXES[self.axis], "ranges": [list(r) for r in self.ranges],
                "length": self.length}


@dataclass(frozen=True)
class Function:
    """The functional reading of a model (see the module docstring).

    kind : str
        One of :data:`KINDS`.
    found : str
        The kind the geometry gave (``kind`` differs when the user chose one).
    up : int
        The up axis (0, 1, 2 of the analysis frame).
    surfaces : tuple of Surface
    dimensions : tuple of Dimension
    keep : float or None
        The height up to which an overall height change must not reach (seat, arms, sleeping
        surface), or None when the kind keeps today's rule.
    """

    kind: str
    found: str
    up: int
    surfaces: tuple
    dimensions: tuple
    keep: float = None

    def surface(self, name):
        return next((s for s in self.surfaces if s.name == name), None)

    def to_dict(self):
        return {"kind": self.kind, "found": self.found, "up": self.up, "keep_below": self.keep,
                "surfaces": [s.to_dict() for s in self.surfaces],
                "dimensions": [d.to_dict() for d in self.dimensions]}

    @classmethod
    def from_dict(cls, data):
        """The Function :meth:`to_dict` gave (a saved analysis read back)."""
        surfaces = tuple(Surface(s["name"], float(s["level"]), float(s["area"]),
                                 np.asarray(s["box"], dtype=np.float64)) for s in data["surfaces"])
        dimensions = tuple(Dimension(d["name"], AXES.index(d["axis"]), tuple(tuple(map(float, r)) for r in d["ranges"]))
                           for d in data["dimensions"])
        return cls(data["kind"], data["found"], int(data["up"]), surfaces, dimensions, data.get("keep_below"))


def find_function(normals, areas, solid, lo, hi, up=2, kind=None):
    """Functional surfaces, kind and named dimensions of a model.

    Parameters
    ----------
    normals : (m, 3) float
        Unit normals of the triangles (zero for degenerate ones), in the analysis frame.
    areas : (m,) float
        Triangle areas, square of the mesh's unit.
    solid : (m,) bool
        Triangles with a trustworthy normal.
    lo, hi : (3, m) float
        Each triangle's lowest and highest corner along x, y, z, in the mesh's unit.
    up : int
        The up axis.
    kind : str, optional
        The user's kind, overriding what the geometry says; its surfaces are still the ones
        found (a kind without the surfaces it needs names no dimension).

    Returns
    -------
    Function
    """
    if kind is not None and kind not in KINDS:
        raise ResizeError(f"unknown kind {kind!r}; choose from {', '.join(KINDS)}")
    up = int(up)
    across = [a for a in range(3) if a != up]
    box_lo = lo.min(axis=1)
    box_hi = hi.max(axis=1)
    height = float(box_hi[up] - box_lo[up])
    spans = box_hi[across] - box_lo[across]
    footprint = float(spans[0] * spans[1])
    if height <= 0 or footprint <= 0:
        return Function(kind or "other", "other", up, (), ())
    # statistics of area: a big mesh is read on an even sample of its triangles (each standing
    # for as many), as the symmetry test does
    step = max(1, -(-len(areas) // tol.FUNCTION_SAMPLE))
    if step > 1:
        normals, solid, lo, hi = normals[::step], solid[::step], lo[:, ::step], hi[:, ::step]
        areas = areas[::step] * float(step)
    mid = 0.5 * (lo + hi)   # (3, m) the middle of each triangle's box
    facing = normals[:, up]
    rising = solid & (facing > tol.UP_FACING)
    levels = _levels(mid[up][rising], hi[up][rising], areas[rising], float(box_lo[up]), height)
    surfaces = []
    found = "other"
    seat, back, arms = None, None, None
    for level in sorted(levels, key=lambda lv: -lv.area):   # largest area first
        area, top = level.area, level.top
        rel = (level.z - box_lo[up]) / height
        if area < tol.SEAT_AREA * footprint or rel < tol.SEAT_LOW or rel > tol.SEAT_HIGH:
            continue
        pick = level.pick(rising, mid[up])
        box = _with_level(_box(lo[:, pick], hi[:, pick], areas[pick]), up, top)
        size = box[1, across] - box[0, across]
        if size.min() < tol.SEAT_SPAN * height or not _room_above(mid, areas, solid, facing, box, top, up, area, height):
            continue
        above_floor = top - box_lo[up]
        back = _back(mid, areas, solid, box, top, up, across, height, area)
        arms = None if back is None else _arms(levels, rising, mid, areas, box, top, back, up, box_hi, height)
        enclosed = _walls(mid, areas, solid, facing, up, top, box_lo, spans, height, above=True)
        # a bed's headboard is at an end of its length; a sofa's back along its length
        lengthwise = back is None or size[across.index(back[0])] >= tol.BED_LONG * size.max()
        if (arms is None and lengthwise and enclosed < tol.BED_OPEN and area >= tol.BED_AREA * footprint
                and size.min() >= tol.BED_SPAN * above_floor and size.min() >= tol.BED_SQUARE * size.max()):
            found = "bed"
            seat = Surface("sleeping", top, area, box)
            break
        if back is not None:
            found = "seating"
            seat = Surface("seat", top, area, box)
            break
    if seat is not None:
        surfaces.append(seat)
    else:
        top_level = max((lv for lv in levels if lv.top >= box_hi[up] - tol.TOP_BAND * height),
                        key=lambda lv: lv.top, default=None)
        if top_level is not None and top_level.area >= tol.TOP_AREA * footprint:
            area, top = top_level.area, top_level.top
            pick = top_level.pick(rising, mid[up])
            box = _with_level(_box(lo[:, pick], hi[:, pick], areas[pick]), up, top)
            walls = _walls(mid, areas, solid, facing, up, top, box_lo, spans, height)
            if walls >= tol.WALLS:
                found = "storage"
                surfaces.append(Surface("top", top, area, box))
            elif min(spans) < tol.STOOL_SPAN * height:
                found = "seating"   # a stool or a bench: a seat at the top, no back
                surfaces.append(Surface("seat", top, area, box))
            else:
                found = "table"
                surfaces.append(Surface("top", top, area, box))
    if found == "seating" and arms is not None:
        surfaces.append(arms)
    surfaces = tuple(surfaces)
    chosen = kind or found
    keep = None
    if chosen in ("seating", "bed"):
        keep = max((s.level for s in surfaces if s.name in ("seat", "sleeping", "arms")), default=None)
    dimensions = _dimensions(chosen, surfaces, mid, areas, solid, facing, up, box_lo, box_hi, height, back)
    return Function(chosen, found, up, surfaces, dimensions, keep)


def _levels(z, top, area, low, height):
    """[(z, area, top)]: heights where upward area gathers (local maxima of a smoothed
    histogram), the area within ``tol.LEVEL_WINDOW`` of each and the highest corner there."""
    if not len(z):
        return []
    bins = tol.LEVEL_BINS
    slot = np.clip(((z - low) / height * bins).astype(np.int64), 0, bins - 1)
    hist = np.bincount(slot, weights=area, minlength=bins)
    reach = max(1, int(round(tol.LEVEL_WINDOW * bins)))
    kernel = np.ones(2 * reach + 1)
    smooth = np.convolve(hist, kernel, mode="same")
    padded = np.r_[-1.0, smooth, -1.0]
    peak = np.flatnonzero((smooth >= padded[:-2]) & (smooth > padded[2:]) & (smooth > 0))
    out = []
    for k in peak:
        near = np.abs(slot - k) <= reach
        # the surface's height: its upper edge, where a body rests (a cushion's crown)
        out.append(Level(low + (k + 0.5) * height / bins, float(smooth[k]),
                         float(np.quantile(top[near], tol.LEVEL_TOP)),
                         low + (k - reach) * height / bins, low + (k + reach + 1) * height / bins))
    return out


@dataclass(frozen=True)
class Level:
    """A height where upward area gathers: its middle, area, upper edge and window."""

    z: float
    area: float
    top: float
    low: float
    high: float

    def pick(self, rising, mid_up):
        """(m,) bool: the upward triangles of this level."""
        return rising & (mid_up >= self.low) & (mid_up < self.high)


def _box(lo, hi, weights):
    """(2, 3): where triangles lie, between the area quantiles of their low and of their high
    corners (lo, hi: (3, k)), so one big triangle spans its own extent and a stray one far off
    does not widen the box."""
    out = np.empty((2, 3))
    total = float(weights.sum())
    for row, (corner, q) in enumerate(((lo, tol.BOX_QUANTILE), (hi, 1.0 - tol.BOX_QUANTILE))):
        for i in range(3):
            order = np.argsort(corner[i], kind="stable")
            cumulative = np.cumsum(weights[order]) / total
            out[row, i] = corner[i][order][min(np.searchsorted(cumulative, q), len(order) - 1)]
    return out


def _with_level(box, up, level):
    """The box with its top along the up axis at the level (a surface's own height)."""
    box = box.copy()
    box[1, up] = level
    return box


def _inner(mid, box, axes, share):
    """(m,) bool: triangles whose middle lies within the box shrunk by ``share`` on each side,
    along the given axes."""
    inside = np.ones(mid.shape[1], bool)
    for a in axes:
        margin = share * (box[1, a] - box[0, a])
        inside &= (mid[a] >= box[0, a] + margin) & (mid[a] <= box[1, a] - margin)
    return inside


def _room_above(mid, areas, solid, facing, box, top, up, area, height):
    """Nothing hangs over the middle of a seat: little downward-facing area above it (a shelf
    in a cabinet has the next one's underside there)."""
    across = [a for a in range(3) if a != up]
    over = solid & (facing < -tol.UP_FACING) & (mid[up] > top + tol.ROOM_GAP * height) & _inner(mid, box, across, tol.SURFACE_MIDDLE)
    return float(areas[over].sum()) <= tol.ROOM_SHARE * area


def _walls(mid, areas, solid, facing, up, level, box_lo, spans, height, above=False):
    """Side-facing area under a level (or above it) against the wall area of the model's box
    there, 2 (W + D) h: about 1 or more for a cabinet (sides, front, back), a few tenths for a
    table's legs or a bed's headboard."""
    side = solid & (np.abs(facing) < tol.SIDE_FACING)
    if above:
        side &= mid[up] > level + tol.LEVEL_WINDOW * height
        reach = box_lo[up] + height - level
    else:
        side &= mid[up] < level - tol.LEVEL_WINDOW * height
        reach = level - box_lo[up]
    return float(areas[side].sum()) / (2.0 * float(spans.sum()) * max(reach, tol.LEVEL_WINDOW * height))


def _back(mid, areas, solid, box, top, up, across, height, area):
    """(axis, sign) of the side where something rises above the seat (a back, a headboard),
    or None: the area above the seat in its outer strip on one side, between its ends across,
    must be large and much more than on the opposite side."""
    above = solid & (mid[up] > top + tol.BACK_RISE * height)
    if not above.any():
        return None
    best = None
    for axis in across:
        other = across[0] if axis == across[1] else across[1]
        span = box[1, axis] - box[0, axis]
        between = above & _inner(mid, box, [other], tol.BACK_MARGIN)
        rear = float(areas[between & (mid[axis] >= box[1, axis] - tol.BACK_STRIP * span)].sum())
        front = float(areas[between & (mid[axis] <= box[0, axis] + tol.BACK_STRIP * span)].sum())
        for sign, behind, before in ((1, rear, front), (-1, front, rear)):
            if behind >= tol.BACK_AREA * area and behind >= tol.BACK_DOMINANCE * before:
                if best is None or behind > best[2]:
                    best = (axis, sign, behind)
    return None if best is None else best[:2]


def _arms(levels, rising, mid, areas, seat_box, seat_top, back, up, box_hi, height):
    """Arms: an upward level above the seat with area at both sides of it, outside the seat
    across the back's axis."""
    axis, _ = back
    side = 3 - axis - up
    for level in sorted(levels, key=lambda lv: -lv.area):
        if level.top <= seat_top + tol.ARM_RISE * height or level.top >= box_hi[up] - tol.TOP_BAND * height:
            continue
        pick = level.pick(rising, mid[up])
        left = pick & (mid[side] < seat_box[0, side])
        right = pick & (mid[side] > seat_box[1, side])
        a_left, a_right = float(areas[left].sum()), float(areas[right].sum())
        if min(a_left, a_right) < tol.ARM_BALANCE * max(a_left, a_right) or \
                a_left + a_right < tol.ARM_AREA * level.area:
            continue
        box = seat_box.copy()
        box[:, up] = (level.z, level.top)
        return Surface("arms", level.top, a_left + a_right, box)
    return None


def _dimensions(kind, surfaces, mid, areas, solid, facing, up, box_lo, box_hi, height, back):
    """The named dimensions the surfaces give (see :data:`DIMENSION_NAMES`)."""
    low, top_end = float(box_lo[up]), float(box_hi[up])
    out = []
    by_name = {s.name: s for s in surfaces}
    main = by_name.get("seat") or by_name.get("sleeping") or by_name.get("top")
    if main is None:
        return ()
    under = _underside(mid, areas, solid, facing, main, up, height)
    if kind == "seating" and main.name == "seat":
        out.append(Dimension("seat_height", up, ((low, main.level),)))
        if "arms" in by_name:
            out.append(Dimension("arm_height", up, ((low, by_name["arms"].level),)))
        keep = max(s.level for s in surfaces)
        if top_end - keep > tol.BACK_RISE * height:
            out.append(Dimension("back_height", up, ((keep, top_end),)))
        if back is not None:
            axis = back[0]
            seat_lo, seat_hi = float(main.box[0, axis]), float(main.box[1, axis])
            out.append(Dimension("seat_depth", axis, ((seat_lo, seat_hi),)))
            if "arms" in by_name:
                side = 3 - axis - up
                arm = min(float(main.box[0, side] - box_lo[side]), float(box_hi[side] - main.box[1, side]))
                if arm > 0:
                    out.append(Dimension("arm_width", side, ((float(box_lo[side]), float(box_lo[side]) + arm),
                                                             (float(box_hi[side]) - arm, float(box_hi[side])))))
    elif kind == "bed" and main.name == "sleeping":
        out.append(Dimension("sleeping_height", up, ((low, main.level),)))
        if top_end - main.level > tol.BACK_RISE * height:
            out.append(Dimension("headboard_height", up, ((main.level, top_end),)))
    elif kind in ("table", "storage") and main.name == "top" and under is not None:
        out.append(Dimension("top_thickness", up, ((under, main.level),)))
    if under is not None and under - low > tol.BACK_RISE * height and kind in ("seating", "table", "bed"):
        out.append(Dimension("leg_height", up, ((low, under),)))
    return tuple(out)


def _underside(mid, areas, solid, facing, surface, up, height):
    """The height of the largest downward-facing level under a surface's middle (a top's or a
    seat's underside), or None."""
    across = [a for a in range(3) if a != up]
    below = solid & (facing < -tol.UP_FACING) & (mid[up] < surface.level) & \
        (mid[up] > float(mid[up].min()) + tol.LEVEL_WINDOW * height) & _inner(mid, surface.box, across, tol.SURFACE_MIDDLE)
    if not below.any():
        return None
    z = mid[up][below]
    bins = tol.LEVEL_BINS
    low = float(mid[up].min())
    slot = np.clip(((z - low) / height * bins).astype(np.int64), 0, bins - 1)
    hist = np.bincount(slot, weights=areas[below], minlength=bins)
    k = int(np.argmax(hist))
    near = slot == k
    return float(z[near].min())

