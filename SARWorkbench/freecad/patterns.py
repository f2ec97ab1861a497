"""A Resizable's rows of repeated elements: the ``Patterns`` property group, and rows kept at
their pitch.

The analysis finds rows of congruent elements at one pitch along an axis (slats, spindles,
shelves: :mod:`SARWorkbench.core.patterns`). Each row found becomes one enumeration of the group
``Patterns``, named by its axis and number (``DepthRow1``: the first row along Depth), with two
read-only figures of the result beside it (``DepthRow1Count``, ``DepthRow1Pitch``):

- ``Regular`` (the default): the count is fixed; the elements move rigidly and the gaps change
  equally;
- ``Pitch``: the count follows the pitch. A row of whole solids (separate parts, the solids of
  a Draft array) is laid out again in the region the regular resize gives it, with copies of its
  first element's resized solid (:func:`SARWorkbench.core.pitch.pitch_counts`: the gaps come
  nearest the source's). A row of features inside one solid (the 32 mm holes of a panel) keeps
  its pitch exactly and its setbacks from the solid's ends, the holes cut again at the new
  places (:mod:`SARWorkbench.brep.pitch`).

The choice is a property like Width: it undoes, saves and reopens with the document. A row that
cannot be laid out (its elements are not whole solids, or not copies of one feature) stays
regular and the status says why.
"""

import FreeCAD
import numpy as np

from ..core import tol as core_tol
from .names import SAME_SIZE_MM, SIZE_NAMES
from .translate import QT_TRANSLATE_NOOP

GROUP = "Patterns"

#: Values of a row's property: the count fixed, or the count following the pitch.
MODES = ("Regular", "Pitch")

# addProperty attribute bits (App::PropertyType)
READ_ONLY, HIDDEN, OUTPUT = 1, 4, 8

_TIP = "App::Property"


def row_names(analysis):
    """[(property name, axis, pattern)] of the analysis' rows, numbered per axis from 1."""
    out = []
    for i, axis in enumerate(analysis.axes):
        for n, pattern in enumerate(axis.patterns, start=1):
            out.append((f"{SIZE_NAMES[i]}Row{n}", i, pattern))
    return out


def _bound(obj):
    return {path for path, _ in (obj.ExpressionEngine or [])}


def sync(obj, analysis):
    """Give the object one enumeration (and its count and pitch) per row of a new analysis.

    A row the object already has keeps the user's choice; one the analysis no longer finds is
    removed (kept while an expression drives it)."""
    if not hasattr(obj, "PatternNames"):
        obj.addProperty("App::PropertyStringList", "PatternNames", "Result",
                        QT_TRANSLATE_NOOP(_TIP, "The rows of repeated elements of the analysis (their "
                                          "properties are in the Patterns group)"), READ_ONLY | HIDDEN | OUTPUT)
    rows = row_names(analysis)
    names = [name for name, _, _ in rows]
    bound = _bound(obj)
    for name in obj.PatternNames:
        if name not in names and hasattr(obj, name) and name not in bound:
            for prop in (name, f"{name}Count", f"{name}Pitch"):
                if hasattr(obj, prop):
                    obj.removeProperty(prop)
    for name, i, pattern in rows:
        if not hasattr(obj, name):
            obj.addProperty("App::PropertyEnumeration", name, GROUP, _tip(i, pattern))
            setattr(obj, name, list(MODES))
            setattr(obj, name, "Regular")
            obj.addProperty("App::PropertyInteger", f"{name}Count", GROUP,
                            QT_TRANSLATE_NOOP(_TIP, "How many elements the row has in the result"),
                            READ_ONLY | OUTPUT)
            obj.addProperty("App::PropertyLength", f"{name}Pitch", GROUP,
                            QT_TRANSLATE_NOOP(_TIP, "The distance between neighbouring elements' starts "
                                              "in the result"), READ_ONLY | OUTPUT)
        setattr(obj, f"{name}Count", pattern.count)
        setattr(obj, f"{name}Pitch", round(pattern.pitch, 9))
        setter = getattr(obj, "setDocumentationOfProperty", None)
        if setter is not None:
            setter(name, _tip(i, pattern))
    if list(obj.PatternNames) != names:
        obj.PatternNames = names


def _tip(i, pattern):
    from .translate import translate

    what = translate(_TIP, "parts") if pattern.source == "parts" else translate(_TIP, "features of one solid")
    return translate(_TIP, "{count} {what} along {size} at a pitch of {pitch:.4g} mm, each {length:.4g} mm, in "
                     "the source. Regular: the count is fixed, the gaps change equally. Pitch: the count "
                     "follows the pitch, elements are added or removed").format(
        count=pattern.count, what=what, size=SIZE_NAMES[i], pitch=pattern.pitch,
        length=pattern.element_length)


def modes(obj):
    """{row name: "Regular" or "Pitch"} of the object's rows."""
    return {name: str(getattr(obj, name)) for name in list(getattr(obj, "PatternNames", []) or [])
            if hasattr(obj, name)}


def apply(obj, cache, result):
    """The result with the rows whose property says Pitch laid out at their pitch, and each
    row's count and pitch in the result written to the object (``...Count``, ``...Pitch``).

    Parameters
    ----------
    obj : App.DocumentObject
        The Resizable.
    cache : SARWorkbench.freecad.cache.PartsCache
        Its analysis.
    result : SARWorkbench.freecad.cache.Result
        The regular resize at the object's sizes.

    Returns
    -------
    Result
        ``result`` itself, or a :class:`PitchResult` where a row gained or lost elements.
    """
    chosen = modes(obj)
    if not chosen:
        return result
    from ..core import axis_maps

    analysis = cache.analysis
    sizes = cache.sizes(obj)
    maps = axis_maps(analysis, sizes, obj.Anchor.lower())
    layouts, notes = [], []
    solids = None
    for name, i, pattern in row_names(analysis):
        if name not in chosen:
            continue
        axis_map = maps[i]
        count, pitch = pattern.count, _mapped_pitch(axis_map, pattern)
        if chosen[name] == "Pitch" and axis_map.delta:
            if cache.resizer is None:
                notes.append(f"{name}: a mesh's row keeps its count here (sar resize --patterns pitch "
                             "copies a mesh's elements)")
            elif pattern.source != "parts":
                layout = _feature_layout(cache, result, pattern, maps, name)
                if isinstance(layout, str):
                    notes.append(layout)
                else:
                    layouts.append(layout)
                    count, pitch = layout["count"], layout["pitch"]
            else:
                if solids is None:
                    solids = _source_boxes(cache)
                layout = _layout(cache, result, pattern, axis_map, solids, name)
                if isinstance(layout, str):
                    notes.append(layout)
                elif layout is not None:
                    layouts.append(layout)
                    count, pitch = layout["count"], layout["pitch"]
        _show(obj, name, count, pitch)
    if not layouts and not notes:
        return result
    return PitchResult(result, layouts, notes)


def _show(obj, name, count, pitch):
    if hasattr(obj, f"{name}Count") and getattr(obj, f"{name}Count") != count:
        setattr(obj, f"{name}Count", int(count))
    if hasattr(obj, f"{name}Pitch") and abs(getattr(obj, f"{name}Pitch").Value - pitch) > SAME_SIZE_MM:
        setattr(obj, f"{name}Pitch", round(float(pitch), 9))


def _mapped_pitch(axis_map, pattern):
    el = pattern.elements
    return float((axis_map(el[-1, 0]) - axis_map(el[0, 0])) / (pattern.count - 1))


def _feature_layout(cache, result, pattern, maps, name):
    """A row of features inside a solid at its pitch (:func:`SARWorkbench.brep.pitch.feature_rows`):
    {"replace": {solid index: [its new solid]}, "count", "pitch", ...}, or why not (str)."""
    from ..brep.pitch import feature_rows

    replaced, ((_, count, pitch),) = feature_rows(cache.compound, result.shape, cache.analysis, maps, [pattern])
    if count is None:
        return f"{name}: {pitch}: regular is used"
    return {"replace": {k: [solid] for k, solid in replaced.items()}, "count": int(count),
            "pitch": float(pitch), "name": name, "before": pattern.count}


def _source_boxes(cache):
    """(s, 2, 3) float: every source solid's box in the analysis frame, in the result's order."""
    from ..brep.analysis import to_frame

    framed = to_frame(cache.compound, cache.analysis.frame)
    boxes = [s.BoundBox for s in framed.Solids]
    return np.array([[(b.XMin, b.YMin, b.ZMin), (b.XMax, b.YMax, b.ZMax)] for b in boxes]).reshape(-1, 2, 3)


def _layout(cache, result, pattern, axis_map, boxes, name):
    """A row's layout at its pitch: {"solids": the source solids of its elements, "copies":
    their replacement, "count", "pitch"}; None when the count does not change; a note (str)
    when the row's elements are not whole solids."""
    from ..core.pitch import row_layout

    i = pattern.axis
    el = pattern.elements
    extents = boxes[:, 1] - boxes[:, 0]
    match = core_tol.PATTERN_MATCH * float(extents.max()) if len(boxes) else 0.0
    # an element is the one solid whose range along the axis is its range and whose box is the
    # first element's: separate parts, or a Draft array's solids
    hits = [np.flatnonzero((np.abs(boxes[:, 0, i] - lo) <= match) & (np.abs(boxes[:, 1, i] - hi) <= match))
            for lo, hi in el]
    if any(len(h) != 1 for h in hits):
        return f"{name}: its elements are not whole solids: regular is used"
    members = np.array([h[0] for h in hits])
    if not np.all(np.abs(extents[members] - extents[members[0]]) <= match):
        return f"{name}: its elements are not whole solids: regular is used"
    number, new_gap, offsets = row_layout(pattern, axis_map)
    if offsets is None:
        return None
    element = axis_map(el[0, 1]) - axis_map(el[0, 0])
    frame = cache.analysis.frame
    direction = np.eye(3)[i] if frame is None else np.asarray(frame)[i]
    first = result.shape.Solids[int(members[0])] if len(result.shape.Solids) > 1 else result.shape
    copies = []
    for offset in offsets:
        copy = first.copy()
        copy.translate(FreeCAD.Vector(*(float(offset) * direction)))
        copies.append(copy)
    # element j of the source holds copy j, the last one also the copies beyond the source's
    # count; elements beyond the new count hold nothing
    replace = {int(member): copies[j:j + 1] for j, member in enumerate(members)}
    if len(copies) > len(members):
        replace[int(members[-1])] = copies[len(members) - 1:]
    return {"replace": replace, "count": int(number), "pitch": float(element + new_gap), "name": name,
            "before": pattern.count}


class PitchResult:
    """A resize result whose rows at their pitch gained or lost elements.

    It reads as the regular result it was made from (:class:`SARWorkbench.freecad.cache.Result`),
    with some solids replaced: a row of parts' elements by the copies (an element beyond the
    new count holds nothing: an export skips it, the cut list counts the copies), the solid of a
    row of features by the solid with the features laid out again.
    """

    def __init__(self, base, layouts, notes):
        import Part

        self.__dict__.update(base.__dict__)
        self.base = base
        self.layouts = layouts
        solids = list(base.shape.Solids) if base.shape is not None else []
        slots = [[s] for s in solids]
        for layout in layouts:
            for k, replacement in layout["replace"].items():
                slots[k] = replacement
        self.slots = slots
        flat = [s for slot in slots for s in slot]
        if flat:
            self.shape = flat[0] if len(flat) == 1 else Part.makeCompound(flat)
        words = [f"{lay['name']} {lay['before']} -> {lay['count']} at a pitch of {lay['pitch']:.4g} mm"
                 for lay in layouts]
        self.status = "; ".join([base.status] + words + list(notes))

    def changes(self):
        return self.base.changes()

    def mesh_object(self):
        return self.base.mesh_object()

    def part_geometry(self, k):
        """Part k's solids in the result (an empty compound for an element the row no longer
        has), or its mesh."""
        import Part

        cache = self.cache
        if cache.parts[k].kind != "solid":
            return self.base.part_geometry(k)
        start = sum(cache.part_solids[:k])
        own = [s for slot in self.slots[start:start + cache.part_solids[k]] for s in slot]
        return own[0] if len(own) == 1 else Part.makeCompound(own)

    def store(self, obj):
        from .cache import Result

        Result.store(self, obj)


__all__ = ["GROUP", "MODES", "PitchResult", "apply", "modes", "row_names", "sync"]
