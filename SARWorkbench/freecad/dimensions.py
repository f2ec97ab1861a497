"""A Resizable's named dimensions and kind: the ``Dimensions`` property group and ``Kind``.

The analysis finds a model's named dimensions (``seat_height``, ``arm_height``, ``leg_height``...,
:mod:`SARWorkbench.core.function`); each becomes one ``App::PropertyLength`` of the group
``Dimensions`` (``SeatHeight``...), so it takes expressions and spreadsheet cells, undoes and
saves like Width. A dimension whose property differs from the source's length is passed to the
resize (``resize(..., dims={"seat_height": 480})``): its change stays inside its range, the rest
moves rigidly. An overall size a dimension drove (Height, for a taller seat) is set to the size
made, and follows the dimension while the user leaves it; a size the user sets stays the target
and the dimension's change is then taken from the rest of that axis.

Exact solids are resized by their slabs' planes (:mod:`SARWorkbench.brep`), which take sizes
only: a dimension set on a Resizable of solids is refused in one line.

``Kind`` (Auto, Seating, Bed, Table, Storage, Other) says what the model is for where the
geometry reads it wrongly; it is part of the analysis.
"""

import FreeCAD

from ..core import ResizeError
from .names import SAME_SIZE_MM, SIZE_NAMES
from .translate import QT_TRANSLATE_NOOP

GROUP = "Dimensions"

#: Values of the Kind property; "Auto" is what the geometry says.
KINDS = ("Auto", "Seating", "Bed", "Table", "Storage", "Other")

#: What each dimension measures, for its tooltip.
MEANINGS = {
    "seat_height": QT_TRANSLATE_NOOP("App::Property", "from the floor to the seat"),
    "arm_height": QT_TRANSLATE_NOOP("App::Property", "from the floor to the arms' tops"),
    "back_height": QT_TRANSLATE_NOOP("App::Property", "of the back above the arms (or the seat)"),
    "arm_width": QT_TRANSLATE_NOOP("App::Property", "of each arm (both change alike)"),
    "seat_depth": QT_TRANSLATE_NOOP("App::Property", "of the seat, front to back"),
    "sleeping_height": QT_TRANSLATE_NOOP("App::Property", "from the floor to the sleeping surface"),
    "headboard_height": QT_TRANSLATE_NOOP("App::Property", "of the headboard above the sleeping surface"),
    "leg_height": QT_TRANSLATE_NOOP("App::Property", "of the legs, from the floor"),
    "top_thickness": QT_TRANSLATE_NOOP("App::Property", "of the top"),
}

# addProperty attribute bits (App::PropertyType)
READ_ONLY, HIDDEN, OUTPUT = 1, 4, 8


def property_name(name):
    """"seat_height" -> "SeatHeight"."""
    return "".join(word.capitalize() for word in name.split("_"))


def add_kind_property(obj):
    obj.addProperty("App::PropertyEnumeration", "Kind", "Analysis",
                    QT_TRANSLATE_NOOP("App::Property", "What the model is for: Auto reads it from the "
                                      "geometry (a seat with a back: Seating; a large low surface: Bed; "
                                      "a top on legs: Table); choose when it reads wrong. Seating and "
                                      "beds keep their seat and arm heights when Height changes"))
    obj.Kind = list(KINDS)
    obj.Kind = "Auto"


def add_dimension_bookkeeping(obj):
    """Hidden: the dimensions' names and source lengths as last analysed, the last good result's
    lengths, and the axes whose overall size the dimensions drove in it."""
    tip = "App::Property"
    obj.addProperty("App::PropertyStringList", "DimensionNames", "Result",
                    QT_TRANSLATE_NOOP(tip, "The named dimensions of the analysis (their properties are "
                                      "in the Dimensions group)"), READ_ONLY | HIDDEN | OUTPUT)
    obj.addProperty("App::PropertyFloatList", "DimensionSource", "Result",
                    QT_TRANSLATE_NOOP(tip, "Each named dimension's length in the source, mm"),
                    READ_ONLY | HIDDEN | OUTPUT)
    obj.addProperty("App::PropertyFloatList", "GoodDimensions", "Result",
                    QT_TRANSLATE_NOOP(tip, "Each named dimension's length in the last good result, mm: "
                                      "after a refusal the dimensions go back to them"),
                    READ_ONLY | HIDDEN | OUTPUT)
    obj.addProperty("App::PropertyIntegerList", "DimensionAxes", "Result",
                    QT_TRANSLATE_NOOP(tip, "The axes (0 width, 1 depth, 2 height) whose size the "
                                      "dimensions drove in the last good result"),
                    READ_ONLY | HIDDEN | OUTPUT)


def add_properties(obj):
    add_kind_property(obj)
    add_dimension_bookkeeping(obj)


def kind_of(obj):
    """The kind to analyse with: None (the geometry decides) or "seating", "bed"..."""
    kind = getattr(obj, "Kind", "Auto")
    return None if kind == "Auto" else kind.lower()


def _bound(obj):
    return {path for path, _ in (obj.ExpressionEngine or [])}


def sync(obj, analysis):
    """Give the object one Length property per named dimension of a new analysis.

    A dimension the object already has keeps the user's length, except that one still at the
    old source's length follows the new source's; one the analysis no longer finds is removed
    (kept, when an expression drives it: the resize then refuses it by name)."""
    if not hasattr(obj, "DimensionNames"):
        add_dimension_bookkeeping(obj)
    old = dict(zip(obj.DimensionNames, obj.DimensionSource))
    found = list(analysis.dimensions)
    names = [d.name for d in found]
    bound = _bound(obj)
    for name in old:
        prop = property_name(name)
        if name not in names and hasattr(obj, prop) and prop not in bound:
            obj.removeProperty(prop)
    for dimension in found:
        prop = property_name(dimension.name)
        length = round(float(dimension.length), 9)
        if not hasattr(obj, prop):
            obj.addProperty("App::PropertyLength", prop, GROUP, _tip(dimension))
            setattr(obj, prop, length)
        elif prop not in bound and dimension.name in old and \
                abs(getattr(obj, prop).Value - old[dimension.name]) <= SAME_SIZE_MM:
            setattr(obj, prop, length)
        _document(obj, prop, _tip(dimension))
    obj.DimensionNames = names
    obj.DimensionSource = [round(float(d.length), 9) for d in found]
    if list(obj.GoodDimensions) == [] or len(obj.GoodDimensions) != len(found):
        obj.GoodDimensions = [getattr(obj, property_name(n)).Value for n in names]


def _tip(dimension):
    from .translate import translate

    meaning = translate("App::Property", MEANINGS.get(dimension.name, ""))
    return translate("App::Property", "{name}: the length {meaning}, along {size}; only its own range "
                     "changes, the rest moves rigidly. Takes expressions").format(
        name=dimension.name, meaning=meaning, size=SIZE_NAMES[dimension.axis])


def _document(obj, prop, tip):
    setter = getattr(obj, "setDocumentationOfProperty", None)
    if setter is not None:
        setter(prop, tip)


def requested(obj, analysis):
    """{name: length mm} of the dimensions whose property differs from the source's length."""
    out = {}
    known = {d.name: d for d in analysis.dimensions}
    for name in list(getattr(obj, "DimensionNames", []) or []):
        prop = property_name(name)
        if not hasattr(obj, prop):
            continue
        value = float(getattr(obj, prop).Value)
        dimension = known.get(name)
        if dimension is None:
            raise ResizeError(f"{prop}: the analysis finds no {name} in this source any more; clear "
                              "its expression", dimension=name)
        if abs(value - dimension.length) > SAME_SIZE_MM:
            out[name] = value
    return out


def free_sizes(obj, sizes):
    """The object's sizes with those the dimensions drove set free (None), and which those are:
    an axis whose size the dimensions drove in the last good result and the user has not
    changed since (it still shows that result's size) goes by the dimensions alone, and back to
    the source's when none is set any more (after an undo, say)."""
    driven = set(getattr(obj, "DimensionAxes", []) or [])
    good = tuple(getattr(obj, "GoodSize", None) or ())
    bound = _bound(obj)
    out, freed = list(sizes), []
    for i in sorted(driven):
        if out[i] is None or SIZE_NAMES[i] in bound or len(good) != 3:
            continue
        if abs(float(getattr(obj, SIZE_NAMES[i]).Value) - good[i]) <= SAME_SIZE_MM:
            out[i] = None
            freed.append(i)
    return tuple(out), freed


def status_text(dims, analysis):
    """"; SeatHeight 460 -> 500 mm" for the dimensions set, in the user's unit."""
    from .wording import number, user_unit

    parts = []
    for name, length in dims.items():
        before = analysis.dimension(name).length
        unit, per_mm = user_unit(max(before, length))
        parts.append(f"{property_name(name)} {number(before, per_mm)} -> {number(length, per_mm)} {unit}")
    return "; " + ", ".join(parts) + " (inside it only)"


def refuse_solids(dims, has_solids):
    if dims and has_solids:
        names = ", ".join(property_name(n) for n in dims)
        raise ResizeError(f"{names}: named dimensions resize meshes; exact solids take Width, Depth and "
                          "Height only (make the Resizable of a mesh of the part to set them)",
                          dimension=next(iter(dims)))


def after_result(obj, result):
    """After a good result: the sizes the dimensions drove show the size made (the others not
    set keep their source lengths: setting them would set them); remember them for a refusal."""
    made = getattr(result, "made_size", None)
    driven = list(getattr(result, "driven_axes", ()))
    if made is not None:
        bound = _bound(obj)
        for i in getattr(result, "free_axes", ()):
            if SIZE_NAMES[i] not in bound and abs(getattr(obj, SIZE_NAMES[i]).Value - made[i]) > SAME_SIZE_MM:
                setattr(obj, SIZE_NAMES[i], round(float(made[i]), 9))
    if hasattr(obj, "DimensionAxes") and list(obj.DimensionAxes) != driven:
        obj.DimensionAxes = driven
    if hasattr(obj, "GoodDimensions"):
        good = [getattr(obj, property_name(n)).Value for n in obj.DimensionNames if hasattr(obj, property_name(n))]
        if list(obj.GoodDimensions) != good:
            obj.GoodDimensions = good
    if hasattr(obj, "GoodSize"):
        obj.GoodSize = FreeCAD.Vector(*(getattr(obj, n).Value for n in SIZE_NAMES))


def revert(obj):
    """After a refusal: the dimensions back to the last good result's (those no expression
    drives)."""
    bound = _bound(obj)
    names = list(getattr(obj, "DimensionNames", []) or [])
    good = list(getattr(obj, "GoodDimensions", []) or [])
    if len(good) != len(names):
        return
    for name, length in zip(names, good):
        prop = property_name(name)
        if hasattr(obj, prop) and prop not in bound and abs(getattr(obj, prop).Value - length) > SAME_SIZE_MM:
            setattr(obj, prop, length)


__all__ = ["GROUP", "KINDS", "add_properties", "after_result", "free_sizes", "kind_of",
           "property_name", "refuse_solids", "requested", "revert", "sync"]
