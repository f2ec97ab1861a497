"""The flags of a resize that does not look right (DESIGN.md, "Looks right"), measured on the meshes
before and after. A resize of one axis is flagged when it is

- ``refused``: the engine raised ResizeError;
- ``inexact``: the extent along the axis misses the target, or another axis changed;
- ``gap``: two parts whose boxes touched before no longer touch along the axis (a loose
  accessory is joined to nothing: the ``accessory`` flag judges it);
- ``small-part``: a part under 15% of the axis changed its extent along it by more than 1%;
- ``asymmetric``: on a mirror-symmetric model, more than 75% of the stretch lies on one side of
  the middle;
- ``outer-fifths``: more than 90% of the stretch lies in the outer fifths (both ends together);
- ``sliver``: under 2% of the axis does the stretching;
- ``uneven-gaps``: a row of congruent parts at one pitch (found on the mesh before, as the
  engine finds them: :func:`SARWorkbench.core.patterns.part_patterns`) ends up with gaps whose
  coefficient of variation is over 5% (pitches, for parts side by side);
- ``bent``: a straight member (a part at least 4 times longer than thick whose centre line lies
  within 0.2% of its length of a straight line: :func:`SARWorkbench.core.smooth.straight_parts`)
  ends up with its centre line off its chord by more than 0.5% of its length;
- ``kink``: where the surface is curved along the axis (triangles there lean on it), the slope
  of the map (read at the deforming vertices' own positions) changes between neighbouring bins
  by more than ``KINK_SLOPE`` (a crease or a point);
- ``accessory``: a part resting loose on the piece (a pillow, a vase: the engine's rule,
  :mod:`SARWorkbench.core.accessories`) changed its extent along the axis by more than 1%;
- ``uv-region``: a UV of an island that does not tile (an atlas region or a placed print:
  :mod:`SARWorkbench.core.islands`) left the island's UV box by more than a thousandth of a
  repeat.

Everything is measured on the meshes before and after, so it judges any resize (ours, a
baseline's, naive scaling) the same way. Parts are connected components after welding
vertices that share a position, of at least 8 triangles (``MIN_PART_TRIANGLES``): a loose
triangle or a stray quad is debris on a surface, not a part anyone sees stretch. The stretch is
read off the vertices' displacements along the axis: D(x) sampled on a grid of bins, so shares
and the stretched length need no knowledge of the engine.
"""


import numpy as np

FLAGS = ("refused", "inexact", "gap", "small-part", "asymmetric", "outer-fifths", "sliver", "uneven-gaps", "bent",
         "kink", "accessory", "uv-region")
#: The flags on the shape of the stretch itself: a row's gaps, a straight member, a crease.
SHAPE_FLAGS = ("uneven-gaps", "bent", "kink")

#: A part counts as small along an axis under this share of the axis (DESIGN.md).
SMALL_PART = 0.15
#: ... and as stretched when its extent along the axis changed by more than this share.
SMALL_PART_CHANGE = 0.01
#: Boxes touch when they overlap or lie closer than this share of the model's largest extent.
TOUCH = 1e-4
#: Mirror symmetry: a reflected surface sample lands on the surface within this share of the
#: largest extent, and at least SYMMETRIC_SHARE of them must.
MIRROR_DISTANCE = 0.005
SYMMETRIC_SHARE = 0.95
MIRROR_SAMPLES = 20000
#: More than this share of the stretch on one side of a symmetric model's middle is asymmetric.
ONE_SIDE = 0.75
#: More than this share of the stretch within the outer fifths flags the resize.
OUTER = 0.9
#: Under this share of the axis stretching is a sliver.
SLIVER = 0.02
#: Bins of the displacement profile along the axis.
BINS = 400
#: Extents match their target to this share.
EXACT = 1e-6
#: A UV this far outside its island's box (in repeats of the texture) has left its region.
UV_REGION = 1e-3
#: Components with fewer triangles are debris, not parts (the engine's own rule, tol.MIN_PART_TRIANGLES).
MIN_PART_TRIANGLES = 8
#: Gaps of a row whose coefficient of variation exceeds this are uneven.
UNEVEN_GAPS = 0.05
#: A straight member (as the engine finds them) is bent when its centre line after a resize
#: lies off its chord by more than this share of its length.
BENT = 0.005
#: Curved along the axis: triangles leaning on it more than the engine's epsilon and less than
#: facing it (faces across the axis only translate).
CURVED_LEAN = (0.02, 0.8)
#: Bins of the slope profile for kinks: 1% of the axis each. A change of slope between
#: neighbouring bins over KINK_SLOPE where the surface is curved is a kink or a crease: the
#: engine's bound (SARWorkbench.core.tol.MAX_SLOPE_CHANGE = 0.5 per 1/GRID_CELLS = 1/256 of
#: the axis, and 0.5 at one place) over a bin of this length.
KINK_BINS = 100
KINK_SLOPE = 0.5 * (256 / KINK_BINS + 1)


def part_labels(mesh, min_triangles=MIN_PART_TRIANGLES):
    """(n,) int: the part (connected component after welding, of at least ``min_triangles``) of
    every vertex, -1 for debris and unused vertices; and the number of parts."""
    from SARWorkbench.core.components import connected_components, weld

    ids = weld(mesh.vertices)
    component = connected_components(ids[mesh.faces], int(ids.max()) + 1)[ids]
    sizes = np.bincount(component[mesh.faces[:, 0]], minlength=int(component.max()) + 1)
    number = np.full(len(sizes), -1, np.int64)
    real = sizes >= min_triangles
    number[real] = np.arange(int(real.sum()))
    labels = number[component]
    used = np.zeros(mesh.num_vertices, bool)
    used[mesh.faces.ravel()] = True
    labels[~used] = -1
    return labels, int(real.sum())


def part_boxes(vertices, labels, count):
    """(count, 2, 3) float: each part's bounding box (unused vertices, label -1, skipped)."""
    keep = labels >= 0
    lo = np.full((count, 3), np.inf)
    hi = np.full((count, 3), -np.inf)
    for i in range(3):
        np.minimum.at(lo[:, i], labels[keep], vertices[keep, i])
        np.maximum.at(hi[:, i], labels[keep], vertices[keep, i])
    return np.stack([lo, hi], axis=1)


def touching_pairs(boxes, tolerance):
    """(p, 2) int: pairs of parts whose boxes overlap or are within tolerance on every axis."""
    lo, hi = boxes[:, 0], boxes[:, 1]
    near = np.ones((len(boxes), len(boxes)), bool)
    for i in range(3):
        near &= (lo[:, None, i] <= hi[None, :, i] + tolerance) & (lo[None, :, i] <= hi[:, None, i] + tolerance)
    a, b = np.nonzero(np.triu(near, 1))
    return np.column_stack([a, b])


def is_mirror_symmetric(mesh, axis, samples=MIRROR_SAMPLES, seed=0):
    """Whether surface samples reflected across the axis' middle land on the surface."""
    from pipeline.truth import sample_surface, surface_distance

    points = sample_surface(mesh.vertices, mesh.faces, samples, seed=seed)[-samples:]
    lo, hi = mesh.bounds
    mirrored = points.copy()
    mirrored[:, axis] = lo[axis] + hi[axis] - points[:, axis]
    distance = surface_distance(mirrored, mesh.vertices, mesh.faces)
    scale = float((hi - lo).max())
    return float(np.mean(distance <= MIRROR_DISTANCE * scale)) >= SYMMETRIC_SHARE


def displacement_profile(before, after, axis, labels=None, bins=BINS):
    """The displacement along the axis as a function of position, on a grid.

    The stretch is read on the surface that deforms: vertices of parts that only translated
    (every vertex of the part moved alike along the axis, and the part has some extent along
    it) ride along, and their displacement is the map's at some other place, so they count
    only when no vertex deforms at all.

    Returns
    -------
    edges : (bins + 1,) float
        Bin edges along the axis, from the minimum to the maximum (before).
    shift : (bins + 1,) float
        Displacement at each edge relative to the minimum's, monotone: the median displacement
        of the vertices nearest each edge (within half a bin), interpolated where none are.
    """
    x = before.vertices[:, axis]
    d = after.vertices[:, axis] - x
    used = np.zeros(len(x), bool)
    used[before.faces.ravel()] = True
    riding = np.zeros(len(x), bool)
    if labels is not None:
        count = int(labels.max()) + 1 if len(labels) else 0
        member = labels >= 0
        lo = np.full(count, np.inf)
        hi = np.full(count, -np.inf)
        np.minimum.at(lo, labels[member], d[member])
        np.maximum.at(hi, labels[member], d[member])
        xlo = np.full(count, np.inf)
        xhi = np.full(count, -np.inf)
        np.minimum.at(xlo, labels[member], x[member])
        np.maximum.at(xhi, labels[member], x[member])
        scale = float(np.ptp(x[used])) if used.any() else 1.0
        translated = (hi - lo <= 1e-9 * scale) & (xhi - xlo > 1e-6 * scale)
        riding[member] = translated[labels[member]]
    lo_x, hi_x = float(x[used].min()), float(x[used].max())
    edges = np.linspace(lo_x, hi_x, bins + 1)
    width = (hi_x - lo_x) / bins

    def medians(pick):
        slot = np.clip(np.rint((x[pick] - lo_x) / width).astype(np.int64), 0, bins)
        values = d[pick]
        order = np.lexsort([values, slot])
        slot, values = slot[order], values[order]
        starts = np.searchsorted(slot, np.arange(bins + 1), side="left")
        stops = np.searchsorted(slot, np.arange(bins + 1), side="right")
        has = stops > starts
        median = np.full(bins + 1, np.nan)
        median[has] = 0.5 * (values[((starts + stops - 1) // 2)[has]] + values[((starts + stops) // 2)[has]])
        return median

    median = medians(used & ~riding) if (used & ~riding).any() else medians(used)
    has = ~np.isnan(median)
    shift = np.interp(edges, edges[has], median[has])
    shift -= shift[0]
    total = shift[-1]
    # monotone in the direction of the change: a stretch has one sign
    shift = np.maximum.accumulate(shift) if total >= 0 else np.minimum.accumulate(shift)
    return edges, shift


def stretch_figures(edges, shift):
    """Where the stretch went: left-half share, outer-fifths share, stretched length share."""
    delta = shift[-1]
    if delta == 0:
        return {"left_share": 0.5, "outer_share": 0.0, "stretched_share": 1.0}
    extent = edges[-1] - edges[0]
    share = lambda x: float(np.interp(x, edges, shift)) / delta  # noqa: E731
    fifth = 0.2 * extent
    outer = share(edges[0] + fifth) + 1.0 - share(edges[-1] - fifth)
    step = np.diff(shift)
    width = np.diff(edges)
    # effective stretched length: delta^2 / integral (f' - 1)^2, the length a uniform stretch
    # of the same energy would take (the whole axis for naive scaling)
    energy = float(np.sum(step * step / width))
    stretched = delta * delta / energy / extent if energy > 0 else 1.0
    return {"left_share": share(edges[0] + 0.5 * extent), "outer_share": outer,
            "stretched_share": stretched}


def structure_of(mesh, an):
    """What the engine found that a resize must keep: ``accessory_labels`` (n,) int, the accessory
    of each vertex (-1 for none) and their number, and ``kept_uv`` ((n,) bool the vertices of
    islands that do not tile, (n, 2) and (n, 2) their island's UV box), or None without UVs."""
    from SARWorkbench.core.uv import kept_islands

    ctx = an.context()
    accessory = np.flatnonzero(ctx.accessories)
    number = np.full(ctx.parts.count + 1, -1, np.int64)
    number[accessory] = np.arange(len(accessory))
    out = {"accessory_labels": number[ctx.parts.vertex_part], "num_accessories": len(accessory), "kept_uv": None}
    if mesh.uvs is not None:
        found, islands = kept_islands(mesh, an)
        out["kept_uv"] = (found.fixed[islands], found.lo[islands], found.hi[islands])
    return out


def flags_for(before, after, axis, target, labels, count, symmetric, structure=None):
    """The flags of one resize (see the module docstring) and the figures behind them;
    ``structure`` (:func:`structure_of`) adds the accessory and UV-region flags."""
    lo0, hi0 = before.bounds
    lo1, hi1 = after.bounds
    extent0, extent1 = hi0 - lo0, hi1 - lo1
    flags = []
    others = [i for i in range(3) if i != axis]
    if (abs(extent1[axis] - target) > EXACT * target
            or np.any(np.abs(extent1[others] - extent0[others]) > EXACT * np.maximum(extent0[others], 1e-12))):
        flags.append("inexact")
    tolerance = TOUCH * float(extent0.max())
    boxes0 = part_boxes(before.vertices, labels, count)
    boxes1 = part_boxes(after.vertices, labels, count)
    pairs = touching_pairs(boxes0, tolerance)
    if structure is not None and structure["num_accessories"] and len(pairs):
        # a loose accessory is joined to nothing: it may slide off what it leans on (a pillow
        # riding on the mattress, away from a bed's post); the accessory flag judges it
        loose = np.zeros(count + 1, bool)
        member = labels >= 0
        on = np.bincount(labels[member], weights=structure["accessory_labels"][member] >= 0, minlength=count)
        loose[:count] = on >= np.bincount(labels[member], minlength=count)
        pairs = pairs[~(loose[pairs[:, 0]] | loose[pairs[:, 1]])]
    gaps = []
    if len(pairs):
        a, b = pairs[:, 0], pairs[:, 1]
        apart = np.maximum(boxes1[a, 0, axis] - boxes1[b, 1, axis], boxes1[b, 0, axis] - boxes1[a, 1, axis])
        opened = apart > tolerance
        gaps = pairs[opened].tolist()
        if opened.any():
            flags.append("gap")
    part_extent0 = boxes0[:, 1, axis] - boxes0[:, 0, axis]
    part_extent1 = boxes1[:, 1, axis] - boxes1[:, 0, axis]
    small = part_extent0 < SMALL_PART * extent0[axis]
    changed = np.abs(part_extent1 - part_extent0) > SMALL_PART_CHANGE * np.maximum(part_extent0, 1e-12)
    stretched_small = np.flatnonzero(small & changed & (part_extent0 > 0)).tolist()
    if stretched_small:
        flags.append("small-part")
    uneven = uneven_rows(before, after, axis, labels, count)
    if uneven:
        flags.append("uneven-gaps")
    bent = bent_members(before, after, labels, count)
    if bent:
        flags.append("bent")
    edges, shift = displacement_profile(before, after, axis, labels)
    kinks = kinks_on_curves(before, after, axis, edges, shift, labels)
    if kinks > KINK_SLOPE:
        flags.append("kink")
    stretched_accessories, outside = [], 0
    if structure is not None and structure["num_accessories"]:
        number = structure["num_accessories"]
        boxes_a0 = part_boxes(before.vertices, structure["accessory_labels"], number)
        boxes_a1 = part_boxes(after.vertices, structure["accessory_labels"], number)
        size0 = boxes_a0[:, 1, axis] - boxes_a0[:, 0, axis]
        size1 = boxes_a1[:, 1, axis] - boxes_a1[:, 0, axis]
        stretched_accessories = np.flatnonzero(
            np.abs(size1 - size0) > SMALL_PART_CHANGE * np.maximum(size0, 1e-12)).tolist()
        if stretched_accessories:
            flags.append("accessory")
    if structure is not None and structure["kept_uv"] is not None and after.uvs is not None:
        kept, lo, hi = structure["kept_uv"]
        away = np.maximum(lo - after.uvs, after.uvs - hi).max(axis=1)
        outside = int(np.count_nonzero(kept & (away > UV_REGION)))
        if outside:
            flags.append("uv-region")
    figures = stretch_figures(edges, shift)
    if symmetric and max(figures["left_share"], 1.0 - figures["left_share"]) > ONE_SIDE:
        flags.append("asymmetric")
    if figures["outer_share"] > OUTER:
        flags.append("outer-fifths")
    if figures["stretched_share"] < SLIVER:
        flags.append("sliver")
    return flags, dict(figures, gaps=gaps[:10], small_parts=stretched_small[:10], uneven_rows=uneven[:10],
                       bent_members=bent[:10], largest_slope_change=kinks,
                       num_small_parts_stretched=len(stretched_small),
                       accessories_stretched=stretched_accessories[:10], uvs_outside_region=outside,
                       extent_after=float(extent1[axis]))


def uneven_rows(before, after, axis, labels, count):
    """[(parts, coefficient of variation)] of the rows of congruent parts whose gaps (or
    pitches, for parts side by side) came out uneven."""
    from SARWorkbench.core.patterns import part_patterns

    boxes0 = part_boxes(before.vertices, labels, count)
    boxes1 = part_boxes(after.vertices, labels, count)
    faces = np.bincount(labels[before.faces[:, 0]][labels[before.faces[:, 0]] >= 0], minlength=count)
    scale = float(np.ptp(before.vertices[np.unique(before.faces)], axis=0).max())
    out = []
    for run in part_patterns(boxes0[:, 0], boxes0[:, 1], faces, axis, scale):
        lo0, hi0 = boxes0[run, 0, axis], boxes0[run, 1, axis]
        lo1, hi1 = boxes1[run, 0, axis], boxes1[run, 1, axis]
        side_by_side = np.mean(lo0[1:] - hi0[:-1]) <= 0.01 * np.mean(np.diff(lo0))
        spaces = np.diff(lo1) if side_by_side else lo1[1:] - hi1[:-1]
        mean = float(np.mean(spaces))
        variation = float(np.std(spaces) / abs(mean)) if mean else float("inf")
        if variation > UNEVEN_GAPS:
            out.append((run.tolist(), variation))
    return out


def chord_deviation(lines, length):
    """(p,) float: the largest distance of each centre line from the chord between its first
    and last slices, over the member's length."""
    first = np.array([row[np.flatnonzero(~np.isnan(row[:, 0]))[0]] for row in lines])
    last = np.array([row[np.flatnonzero(~np.isnan(row[:, 0]))[-1]] for row in lines])
    chord = last - first
    chord /= np.maximum(np.linalg.norm(chord, axis=1, keepdims=True), 1e-300)
    off = lines - first[:, None, :]
    off -= np.einsum("psk,pk->ps", off, chord)[:, :, None] * chord[:, None, :]
    return np.nanmax(np.linalg.norm(off, axis=2), axis=1) / length


def bent_members(before, after, labels, count):
    """[(part, deviation)] of the straight members (see the module docstring) a resize bent:
    the members the engine finds (:func:`SARWorkbench.core.smooth.straight_parts`, on the mesh
    before), their centre lines after the resize measured off their chords."""
    from SARWorkbench.core.smooth import principal_axes, slice_means, straight_parts

    if count == 0:
        return []
    parts = np.flatnonzero(straight_parts(before.vertices, labels, count))
    if not len(parts):
        return []
    centre, direction, low, length, _ = principal_axes(before.vertices, labels, count)
    lines = slice_means(before.vertices, after.vertices, labels, count, centre, direction, low, length)[parts]
    ends = np.array([[row[np.flatnonzero(~np.isnan(row[:, 0]))[k]] for k in (0, -1)] for row in lines])
    deviation = chord_deviation(lines, np.maximum(np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1), 1e-300))
    return [(int(p), float(v)) for p, v in zip(parts, deviation) if v > BENT]


def kinks_on_curves(before, after, axis, edges, shift, labels):
    """The largest change of the map's slope between neighbouring bins where the surface is
    curved along the axis in both and either side of them (some triangle of a part that
    deforms leaning on it by more than EPSILON and less than facing it, spanning the bin)."""
    corners = before.vertices[before.faces]
    moved = after.vertices[before.faces[:, 0], axis] - corners[:, 0, axis]
    part = labels[before.faces[:, 0]]
    count = int(labels.max()) + 1 if len(labels) else 0
    low = np.full(count + 1, np.inf)
    high = np.full(count + 1, -np.inf)
    np.minimum.at(low, part, moved)
    np.maximum.at(high, part, moved)
    scale = float(edges[-1] - edges[0])
    translated = (high - low <= 1e-9 * scale)[part] & (part >= 0)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    with np.errstate(invalid="ignore", divide="ignore"):
        gamma = np.nan_to_num(np.abs(normals[:, axis]) / np.linalg.norm(normals, axis=1))
    leaning = (gamma > CURVED_LEAN[0]) & (gamma < CURVED_LEAN[1]) & ~translated
    lo = corners[leaning, :, axis].min(axis=1)
    hi = corners[leaning, :, axis].max(axis=1)
    coarse = np.linspace(edges[0], edges[-1], KINK_BINS + 1)
    # the map read where it is known, at deforming vertices (each moves by the map at its own
    # x): per fine slot the vertex of median displacement at its own x (a rider a part of the
    # survey's drags along is outvoted), not at the slot's edge, which on a steep ramp reads
    # the map up to half a slot away: a slope error of a quarter of the stretch per coarse bin
    x = before.vertices[:, axis]
    d = after.vertices[:, axis] - x
    used = np.zeros(len(x), bool)
    used[before.faces.ravel()] = True
    vertex_part = np.full(len(x), count)
    vertex_part[before.faces.ravel()] = np.repeat(part, 3)
    vertex_part[vertex_part < 0] = count
    pick = np.flatnonzero(used & ~(high - low <= 1e-9 * scale)[vertex_part])
    if len(pick) >= 2:
        slot = np.clip(((x[pick] - edges[0]) / (scale / BINS)).astype(np.int64), 0, BINS - 1)
        order = np.lexsort([d[pick], slot])
        slot, pick = slot[order], pick[order]
        starts = np.searchsorted(slot, np.arange(BINS), side="left")
        stops = np.searchsorted(slot, np.arange(BINS), side="right")
        middle = pick[((starts + stops - 1) // 2)[stops > starts]]
        shift = np.interp(coarse, x[middle], d[middle])
    else:
        shift = np.interp(coarse, edges, shift)
    edges = coarse
    bins = KINK_BINS
    width = (edges[-1] - edges[0]) / bins
    first = np.clip(((lo - edges[0]) / width).astype(np.int64), 0, bins - 1)
    last = np.clip(((hi - edges[0]) / width).astype(np.int64), 0, bins - 1)
    # bins covered by a leaning triangle: +1 at its first bin, -1 after its last
    cover = np.cumsum(np.bincount(first, minlength=bins + 1)[:bins] - np.bincount(last + 1, minlength=bins + 2)[:bins])
    curved = cover > 0
    slope = np.diff(shift) / np.diff(edges) + 1.0
    change = np.abs(np.diff(slope))
    # the pair and a bin either side of it: a bin half in a run that stretches and half in a
    # protected range beside it is no crease
    both = curved[:-1] & curved[1:] & np.r_[False, curved[:-2]] & np.r_[curved[2:], False]
    return float(change[both].max()) if both.any() else 0.0


# ---------------------------------------------------------------------------------------------
# the survey
