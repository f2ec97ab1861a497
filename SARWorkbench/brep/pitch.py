"""Rows of features inside a solid laid out at their pitch: holes added or removed.

A row of features (the 32 mm shelf-pin holes of a panel: protected ranges of one length at one
pitch along axis a, :func:`SARWorkbench.core.patterns.range_patterns`) first moves with the
solid's regular resize. Laid out at its pitch, the row keeps its source pitch p exactly and its
elements' length e, and fills the span R that keeps its setbacks: from the solid's resized start
plus the source's distance from the solid's start to the first element, to its resized end less
the source's distance from the last element to the solid's end; centred in it:

    m = floor((|R| - e) / p) + 1,    s_j = r_0 + (|R| - (m - 1) p - e) / 2 + j p

In the solid, element k is what lies in its slab [w(a_k), w(b_k)]. Outside the features the solid
is a prism along a there: the section in the middle of the first gap, extruded over a slab, is
the plain solid. The feature is the difference: material the prism lacks (a knob: *added*)
and material the solid lacks (a hole: *removed*). The old elements are made plain (their slab
filled with the prism), and at each s_j the first element's removed part is cut and its added
part fused, translated along a: copies of the hole's faces, cut again. Solids whose elements
are not copies of one feature (their slabs' material differs) are left as the regular resize
made them.
"""

import math

import numpy as np

from . import tol
from .analysis import from_frame, to_frame


def pitch_count(span, element, pitch):
    """The count and the start offset of a row at its pitch in a span (the module docstring).

    Parameters
    ----------
    span, element, pitch : float
        |R|, e and p (mm).

    Returns
    -------
    count : int
    offset : float
        From the span's start to the first element's start (mm).
    """
    count = max(1, int(math.floor((span - element + tol.FEATURE_FIT_MM) / pitch)) + 1)
    return count, (span - (count - 1) * pitch - element) / 2.0


def feature_rows(source, shape, analysis, axis_maps, rows):
    """The resized shape with some rows of features laid out at their pitch.

    Parameters
    ----------
    source : Part.Shape
        What was resized: its solids in the order of ``shape``'s.
    shape : Part.Shape
        The regular resize (one solid or a compound), in the analysis' source frame.
    analysis : SARWorkbench.core.Analysis
        What it was resized with (``analysis.frame`` turns the shape into the slabs' frame).
    axis_maps : tuple of 3 AxisMap
        The sizes' maps (:func:`SARWorkbench.core.axis_maps`).
    rows : sequence of Pattern
        Rows of protected ranges (``source == "ranges"``) to lay out.

    Returns
    -------
    replaced : dict of int to Part.Solid
        The solids (numbered as in ``shape.Solids``) that hold a row, laid out.
    laid : list of (Pattern, count, pitch) or (Pattern, None, reason)
        What each row became, or why it was left regular.
    """
    frame = analysis.frame
    solids = [to_frame(s, frame) for s in shape.Solids]
    sources = [to_frame(s, frame) for s in source.Solids]
    replaced, laid = {}, []
    for pattern in rows:
        axis_map = axis_maps[pattern.axis]
        if not axis_map.delta:
            laid.append((pattern, pattern.count, pattern.pitch))
            continue
        done = None
        for k, (solid, before) in enumerate(zip(solids, sources)):
            made = _lay_out(before, solid, pattern, axis_map)
            if isinstance(made, str):
                done = done or made
                continue
            solids[k], done = made[0], made[1:]
            replaced[k] = solids[k]
        if isinstance(done, tuple):
            laid.append((pattern,) + done)
        else:
            laid.append((pattern, None, done or "no solid holds its features"))
    return {k: from_frame(s, frame) for k, s in replaced.items()}, laid


def _slab_box(solid, i, lo, hi):
    import FreeCAD
    import Part

    box = solid.BoundBox
    low = np.array([box.XMin, box.YMin, box.ZMin]) - tol.FEATURE_BOX_MARGIN_MM
    high = np.array([box.XMax, box.YMax, box.ZMax]) + tol.FEATURE_BOX_MARGIN_MM
    low[i], high[i] = lo, hi
    return Part.makeBox(*(high - low), FreeCAD.Vector(*low))


def _prism(solid, i, at, lo, hi):
    """The solid's section at ``at`` along axis i, extruded over [lo, hi]."""
    import FreeCAD
    import Part

    normal = FreeCAD.Vector(*np.eye(3)[i])
    wires = solid.slice(normal, float(at))
    if not wires:
        return None
    face = Part.makeFace(wires, "Part::FaceMakerBullseye")
    face.translate(normal * float(lo - at))
    return face.extrude(normal * float(hi - lo))


def _ends(solid, i):
    box = solid.BoundBox
    return (box.XMin, box.YMin, box.ZMin)[i], (box.XMax, box.YMax, box.ZMax)[i]


def _lay_out(before, solid, pattern, axis_map):
    """(new solid, count, pitch), or why not (str)."""
    import FreeCAD

    i = pattern.axis
    el = pattern.elements
    was = _ends(before, i)
    if el[0, 0] < was[0] or el[-1, 1] > was[1]:
        return "its features are not inside one solid"
    ends = _ends(solid, i)
    starts = np.array([axis_map(a) for a in el[:, 0]])
    stops = np.array([axis_map(b) for b in el[:, 1]])
    span = (ends[0] + (el[0, 0] - was[0]), ends[1] - (was[1] - el[-1, 1]))
    element, pitch = float(stops[0] - starts[0]), float(pattern.pitch)
    middle = 0.5 * (stops[0] + starts[1])
    contents = [solid.common(_slab_box(solid, i, a, b)) for a, b in zip(starts, stops)]
    first = contents[0].Volume
    if first <= 0 or any(abs(c.Volume - first) > tol.FEATURE_VOLUME * first for c in contents):
        return "its elements are not copies of one feature"
    plain = _prism(solid, i, middle, starts[0], stops[0])
    if plain is None:
        return "its gaps hold no section of the solid"
    removed = plain.cut(contents[0])
    added = contents[0].cut(plain)
    if removed.Volume <= tol.FEATURE_VOLUME * first and added.Volume <= tol.FEATURE_VOLUME * first:
        return "its elements are plain: nothing to copy"
    if span[1] - span[0] < element:
        return "its span holds no element"
    count, offset = pitch_count(float(span[1] - span[0]), element, pitch)
    direction = FreeCAD.Vector(*np.eye(3)[i])
    old = [direction * float(a - starts[0]) for a in starts]
    new = [direction * float(span[0] + offset + j * pitch - starts[0]) for j in range(count)]
    out = solid
    # the old elements made plain, then the feature again at each new place (one boolean each)
    if removed.Volume > 0:
        out = out.fuse([removed.translated(v) for v in old])
    if added.Volume > 0:
        out = out.cut([added.translated(v) for v in old]).fuse([added.translated(v) for v in new])
    if removed.Volume > 0:
        out = out.cut([removed.translated(v) for v in new])
    out = out.removeSplitter()
    if len(out.Solids) != 1 or not out.isValid():
        return "its copies do not make one valid solid"
    return out.Solids[0], count, pitch


__all__ = ["feature_rows", "pitch_count"]
