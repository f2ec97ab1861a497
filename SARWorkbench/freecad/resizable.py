"""The Resizable: a FeaturePython whose result is its source resized, structure-aware.

The source is a solid, a mesh, or furniture of several parts (a multi-selection, an App::Part, a
group, a Part::Compound, an App::Link to any of these): all parts are analysed together and
moved by one map (:mod:`.cache`). Solids give a ``Part::FeaturePython`` whose Shape is the exact
resized solid (a compound for several parts); meshes only give a ``Mesh::FeaturePython``.
``execute`` reads the properties, calls the engine and stores the result: everything else here is
property bookkeeping.

A size that cannot be reached is not an error of the document: the object keeps its last good
result, its sizes go back to that result's, its Status says why (the refused size and the allowed
range, in the user's unit schema), and one line goes to the Report view; no traceback, no
"Recompute failed". A fault of the resize itself is said the same way, as an error line, with
"Failed" in Status and the tree's warning mark.
"""

import FreeCAD

from ..core import AXES, ResizeError
from . import cache as parts_cache, dimensions, keys, patterns, stored
from . import wording
from .names import MAX_NAMES, MIN_NAMES, SAME_SIZE_MM, SIZE_NAMES, SLAB_NAMES, UNITS_MM
from .persistence import VersionedProxy
from .translate import QT_TRANSLATE_NOOP, translate

#: Version of the object's properties; :meth:`Resizable.onDocumentRestored` migrates older ones
#: (2: FittedSize; 3: several parts, Up, SourceUnit, the analysis kept in the document; 4: Kind
#: and the Dimensions group).
VERSION = 4

ANCHORS = ("Min", "Center", "Max")
FRAMES = ("Own", "Natural")
UPS = ("Auto", "Z", "Y")
UNITS = tuple(UNITS_MM)

# addProperty attribute bits (App::PropertyType)
READ_ONLY, HIDDEN, OUTPUT = 1, 4, 8

_TIP = "App::Property"


# -- properties --------------------------------------------------------------------------------

def _add(obj, kind, name, group, tip, attributes=0):
    obj.addProperty(kind, name, group, tip, attributes)


def add_source_properties(obj):
    _add(obj, "App::PropertyLink", "Source", "Source",
         QT_TRANSLATE_NOOP(_TIP, "The solid, mesh, App::Part, group, compound or link to resize; "
                                 "it is never modified"))
    add_parts_properties(obj)


def add_parts_properties(obj):
    _add(obj, "App::PropertyLinkList", "Sources", "Source",
         QT_TRANSLATE_NOOP(_TIP, "Several objects resized together as one piece of furniture "
                                 "(when Source is empty): a multi-selection"))
    _add(obj, "App::PropertyLinkListGlobal", "Parts", "Source",
         QT_TRANSLATE_NOOP(_TIP, "The solids and meshes found in the source, resized together"),
         READ_ONLY | HIDDEN)
    _add(obj, "App::PropertyStringList", "PartNames", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The parts in the result, in order (one file each when exported "
                                 "for manufacturing)"), READ_ONLY | OUTPUT)
    _add(obj, "App::PropertyIntegerList", "PartSolids", "Result",
         QT_TRANSLATE_NOOP(_TIP, "Solids of each part in the result's compound"),
         READ_ONLY | HIDDEN | OUTPUT)
    _add(obj, "App::PropertyEnumeration", "SourceUnit", "Source",
         QT_TRANSLATE_NOOP(_TIP, "The unit of a mesh's numbers: mesh files (OBJ, STL, PLY, OFF) "
                                 "state none and FreeCAD reads them as mm; set cm for a 230 cm "
                                 "couch so that it is 2300 mm wide"))
    obj.SourceUnit = list(UNITS)
    obj.SourceUnit = "mm"
    _add(obj, "App::PropertyString", "AnalysisState", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The analysis, kept in the document so that reopening it does not "
                                 "analyse again"), READ_ONLY | HIDDEN | OUTPUT)
    _add(obj, "Part::PropertyPartShape", "CutPieces", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The source cut at its slabs' ends, kept in the document with the "
                                 "analysis"), READ_ONLY | HIDDEN | OUTPUT)
    _add(obj, "App::PropertyString", "RefusedSize", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The size the last recompute refused (empty when none)"),
         READ_ONLY | HIDDEN | OUTPUT)
    _add(obj, "App::PropertyFloatList", "SlabDensities", "Result",
         QT_TRANSLATE_NOOP(_TIP, "How much each slab box's slab stretches compared with naive "
                                 "scaling (1), for display"), HIDDEN | OUTPUT)
    _add(obj, "App::PropertyLinkHidden", "PartsContainer", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The App::Part of resized parts (for a container source)"), READ_ONLY)


def add_size_properties(obj):
    tips = (QT_TRANSLATE_NOOP(_TIP, "Overall width; only the slabs stretch. Takes expressions, e.g. "
                                    "Params.CabWidth"),
            QT_TRANSLATE_NOOP(_TIP, "Overall depth; only the slabs stretch. Takes expressions"),
            QT_TRANSLATE_NOOP(_TIP, "Overall height; only the slabs stretch. Takes expressions"))
    for name, tip in zip(SIZE_NAMES, tips):
        _add(obj, "App::PropertyLength", name, "Size", tip)
    _add(obj, "App::PropertyEnumeration", "Anchor", "Size",
         QT_TRANSLATE_NOOP(_TIP, "What stays put when a size changes: the minimum, the centre or "
                                 "the maximum of the extent, on every axis"))
    obj.Anchor = list(ANCHORS)
    obj.Anchor = "Min"
    add_up_property(obj)


def add_up_property(obj):
    _add(obj, "App::PropertyEnumeration", "Up", "Size",
         QT_TRANSLATE_NOOP(_TIP, "Which of the source's own axes Height measures: Auto follows the "
                                 "placement (a Y-up OBJ stood up with its Placement has Height along "
                                 "its y), and where the placement turns nothing a mesh's floor (one "
                                 "standing on y = 0, as Y-up models do, has Height along its y); Z "
                                 "and Y choose; Width and Depth are the other two"))
    obj.Up = list(UPS)
    obj.Up = "Auto"


def add_analysis_properties(obj, is_solid):
    from . import preferences

    _add(obj, "App::PropertyFloat", "Epsilon", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "A face whose normal leans more than this on an axis (|n.a| > "
                                 "Epsilon) is a feature that keeps its shape (default 0.02, about "
                                 "1.1 degrees, as in the paper)"))
    obj.Epsilon = preferences.epsilon()
    _add(obj, "App::PropertyFloat", "ShortRun", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "Slabs shorter than this share of the longest slab on their axis "
                                 "keep their size (default 0.2; 0 stretches every slab, as the paper "
                                 "does)"))
    obj.ShortRun = preferences.short_run()
    _add(obj, "App::PropertyStringList", "DisabledSlabs", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "Slabs switched off by hand, one per line as axis and number, e.g. "
                                 "x0 or z2 (numbers as listed in SlabsX/SlabsY/SlabsZ)"))
    add_frame_property(obj)
    add_part_stretch_property(obj)
    if is_solid:
        add_tessellation_properties(obj)


def add_part_stretch_property(obj):
    _add(obj, "App::PropertyStringList", "PartStretch", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "What stretches, per part, one line per part that is not left to "
                                 "the analysis: part=never (it keeps its size and moves with the "
                                 "furniture) or part=only (only such parts stretch; the others keep "
                                 "their size). Parts as in PartNames; a container's resized parts "
                                 "set it through their Stretch property"))


def add_frame_property(obj):
    _add(obj, "App::PropertyEnumeration", "Frame", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "Own: Width, Depth and Height are extents along the source's own "
                                 "axes. Natural: the part is first turned to line its faces up with "
                                 "the axes (for parts drawn a few degrees off); sizes are then "
                                 "extents in that frame"))
    obj.Frame = list(FRAMES)
    obj.Frame = "Own"


def add_tessellation_properties(obj):
    from ..brep.analysis import ANGULAR_DEFLECTION_DEG, LINEAR_DEFLECTION_MM

    _add(obj, "App::PropertyLength", "LinearDeflection", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "Tessellation used to find the slabs: largest chord deviation. "
                                 "The slabs are fitted to the solid's faces afterwards, so this sets "
                                 "speed, not accuracy"))
    obj.LinearDeflection = LINEAR_DEFLECTION_MM
    _add(obj, "App::PropertyAngle", "AngularDeflection", "Analysis",
         QT_TRANSLATE_NOOP(_TIP, "Tessellation used to find the slabs: largest angle between "
                                 "neighbouring facets"))
    obj.AngularDeflection = ANGULAR_DEFLECTION_DEG


def add_result_properties(obj):
    for axis, size, name in zip(AXES, SIZE_NAMES, SLAB_NAMES):
        _add(obj, "App::PropertyStringList", name, "Result",
             translate(_TIP, "Slabs along the {size} axis ({axis}): number, range, length and "
                             "what it does").format(size=size.lower(), axis=axis), READ_ONLY | OUTPUT)
    for size, name in zip(SIZE_NAMES, MIN_NAMES):
        _add(obj, "App::PropertyLength", name, "Result",
             translate(_TIP, "Smallest {size} reachable without distortion (protected features take "
                             "the rest); smaller sizes are refused").format(size=size),
             READ_ONLY | OUTPUT)
    for size, name in zip(SIZE_NAMES, MAX_NAMES):
        _add(obj, "App::PropertyLength", name, "Result",
             translate(_TIP, "Largest {size} before a stretched triangle would fold over (0: no "
                             "limit)").format(size=size), READ_ONLY | OUTPUT)
    _add(obj, "App::PropertyBool", "Watertight", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The result is closed: valid closed solids, or a mesh that "
                                 "manifold3d (or FreeCAD's mesh check) accepts"), READ_ONLY | OUTPUT)
    _add(obj, "App::PropertyString", "Status", "Result",
         QT_TRANSLATE_NOOP(_TIP, "What the last recompute did, or why a size was refused"),
         READ_ONLY | OUTPUT)
    _add(obj, "App::PropertyStringList", "Notes", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The analysis per axis: strategy, and what the user should know"),
         READ_ONLY | OUTPUT)
    _add(obj, "App::PropertyVector", "SourceSize", "Result",
         QT_TRANSLATE_NOOP(_TIP, "Width, depth and height of the source"), READ_ONLY | OUTPUT)
    _add(obj, "App::PropertyVectorList", "SlabBoxes", "Result",
         QT_TRANSLATE_NOOP(_TIP, "Corners (min, max) of a box around each slab of the result, for "
                                 "display"), HIDDEN | OUTPUT)
    _add(obj, "App::PropertyIntegerList", "SlabFlags", "Result",
         QT_TRANSLATE_NOOP(_TIP, "Axis * 4 + state (0 active, 1 short run, 2 switched off) of each "
                                 "slab box"), HIDDEN | OUTPUT)
    add_slab_frame_property(obj)
    add_fitted_size_property(obj)
    add_good_size_property(obj)
    add_changes_property(obj)


def add_changes_property(obj):
    _add(obj, "App::PropertyStringList", "Changes", "Result",
         QT_TRANSLATE_NOOP(_TIP, "What the last resize did to the parts, against the source: which "
                                 "grew or shrank, which moved keeping their size, which kept their "
                                 "size and place"), READ_ONLY | OUTPUT)


def add_good_size_property(obj):
    _add(obj, "App::PropertyVector", "GoodSize", "Result",
         QT_TRANSLATE_NOOP(_TIP, "Width, Depth and Height of the last good result: after a refusal "
                                 "the sizes go back to them, so they show the model's real size"),
         READ_ONLY | HIDDEN | OUTPUT)


def add_fitted_size_property(obj):
    _add(obj, "App::PropertyVector", "FittedSize", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The source's size that Width, Depth and Height last started from "
                                 "or followed: when the source changes, a size still equal to it "
                                 "follows the source's new size, and a size the user set stays"),
         READ_ONLY | HIDDEN | OUTPUT)


def add_slab_frame_property(obj):
    _add(obj, "App::PropertyPlacement", "SlabFrame", "Result",
         QT_TRANSLATE_NOOP(_TIP, "Turns the slab boxes from the analysis frame into the object's "
                                 "(identity unless Frame is Natural or Up turns the axes)"),
         HIDDEN | OUTPUT)


def add_result_mesh_property(obj):
    """Furniture of solids and meshes: the meshes' result beside the solids' Shape."""
    _add(obj, "Mesh::PropertyMeshKernel", "ResultMesh", "Result",
         QT_TRANSLATE_NOOP(_TIP, "The mesh parts, resized (the solid parts are the Shape)"),
         READ_ONLY | HIDDEN | OUTPUT)


# -- source changes ----------------------------------------------------------------------------

_WATCHER = []


class _SourceWatcher:
    """A document observer that keeps Resizables in step with their sources.

    It counts changes of every object's Shape or Mesh, so a cached analysis knows when its
    source changed (meshes have no cheap identity; a shape's hash is checked as well), and
    touches the Resizables of a changed object: FreeCAD's dependency graph does not, for a
    ``Mesh::Feature``'s Mesh is an output property, whose change leaves the feature (and so its
    dependents) untouched. When a Resizable is deleted its source is shown again, unless
    another Resizable still uses it.
    """

    def slotChangedObject(self, obj, prop):
        if prop not in ("Shape", "Mesh"):
            return
        keys.note_change(obj)
        if "Restore" in obj.State or getattr(obj.Document, "Restoring", False):
            return  # a file being opened: its results are already in step
        for user in resizables_of(obj):
            if "Touched" not in user.State:
                user.touch()

    def slotStartSaveDocument(self, doc, filename):
        """Keep each Resizable's analysis in the document being saved (see stored.keep_analysis)."""
        for obj in doc.Objects:
            if isinstance(getattr(obj, "Proxy", None), Resizable):
                try:
                    stored.keep_analysis(obj)
                except Exception as error:  # noqa: BLE001 -- saving must not fail for it: the
                    # document opens and analyses again at its first edit
                    FreeCAD.Console.PrintWarning(f"{obj.Label}: its analysis is not kept in the "
                                                 f"file ({type(error).__name__}: {error})\n")

    def slotDeletedObject(self, obj):
        if isinstance(getattr(obj, "Proxy", None), Resizable):
            show_source(obj)


def resizables_of(source, but=None):
    """The Resizables that resize this object (as their Source, in Sources or among their
    Parts), except ``but``."""
    skip = keys.object_key(but) if but is not None else None
    key = keys.object_key(source)
    out = []
    for user in source.InList:
        if not isinstance(getattr(user, "Proxy", None), Resizable) or keys.object_key(user) == skip:
            continue
        linked = [getattr(user, "Source", None)] + list(getattr(user, "Sources", None) or []) \
            + list(getattr(user, "Parts", None) or [])
        if any(o is not None and keys.object_key(o) == key for o in linked):
            out.append(user)
    return out


def shown_sources(resizable):
    """The objects a Resizable hid when it was made: its Source or Sources."""
    source = getattr(resizable, "Source", None)
    return [source] if source is not None else [o for o in (getattr(resizable, "Sources", None) or [])
                                                 if o is not None]


def show_source(resizable):
    """Show a Resizable's sources again (GUI only), unless another Resizable still uses them."""
    if not FreeCAD.GuiUp:
        return
    for source in shown_sources(resizable):
        view = getattr(source, "ViewObject", None)
        if view is None or view.Visibility or resizables_of(source, but=resizable):
            continue
        view.Visibility = True


def _watch():
    if not _WATCHER:
        _WATCHER.append(_SourceWatcher())
        FreeCAD.addDocumentObserver(_WATCHER[0])


def is_mesh_source(source):
    return source is not None and source.isDerivedFrom("Mesh::Feature")


def is_shape_source(source):
    if source is None or is_mesh_source(source):
        return False
    shape = getattr(source, "Shape", None)
    return shape is not None and not shape.isNull()


# -- the proxy ---------------------------------------------------------------------------------

class Resizable(VersionedProxy):
    """Proxy of a Resizable. Holds no state beyond a version; the analysis cache is transient."""

    VERSION = VERSION

    def __init__(self, obj, is_solid):
        _watch()
        obj.Proxy = self
        self.version = VERSION
        add_source_properties(obj)
        add_size_properties(obj)
        add_analysis_properties(obj, is_solid)
        add_result_properties(obj)
        dimensions.add_properties(obj)

    def onDocumentRestored(self, obj):
        """Migrate objects saved by older versions: add properties they lack."""
        _watch()  # from now on, a change of the source touches this object
        if not hasattr(obj, "Notes"):
            add_result_properties(obj)
        if not hasattr(obj, "Frame"):
            add_frame_property(obj)
        if not hasattr(obj, "SlabFrame"):
            add_slab_frame_property(obj)
        if obj.isDerivedFrom("Part::Feature") and not hasattr(obj, "LinearDeflection"):
            add_tessellation_properties(obj)
        if not hasattr(obj, "FittedSize"):
            add_fitted_size_property(obj)
            obj.FittedSize = obj.SourceSize  # the sizes were fitted to the source as analysed
        if not hasattr(obj, "Sources"):
            add_parts_properties(obj)
        if not hasattr(obj, "Up"):
            add_up_property(obj)
            obj.Up = "Z"  # what older versions measured: the source's own x, y, z
        if not hasattr(obj, "PartStretch"):
            add_part_stretch_property(obj)
        if not hasattr(obj, "Changes"):
            add_changes_property(obj)
        if not hasattr(obj, "GoodSize"):
            add_good_size_property(obj)
            obj.GoodSize = FreeCAD.Vector(*(getattr(obj, n).Value for n in SIZE_NAMES))
        if not hasattr(obj, "Kind"):
            dimensions.add_properties(obj)  # its Dimensions group comes with the next analysis
        self.version = VERSION
        try:
            parts_cache.prepare_restored(obj)
        except Exception:  # noqa: BLE001 -- whatever fails here fails again, and says why, in
            pass           # the first recompute; opening the document must not

    def onChanged(self, obj, prop):
        if prop in ("Source", "Sources") and "Restore" not in obj.State:
            self._fit_sizes = True  # a new source: sizes start at its own

    def execute(self, obj):
        try:
            cache = self.analysis(obj)
            if getattr(self, "_fit_sizes", False):
                self._fit_sizes = False
                fit_sizes(obj, cache)
            else:
                follow_source(obj, cache)
            result = patterns.apply(obj, cache, cache.resize(obj))  # rows at their pitch
        except ResizeError as error:
            self.refuse(obj, error)
            return
        except Exception as error:  # noqa: BLE001 -- a fault, not the input's: say it once, in
            # one line (no traceback, no second "Recompute failed"), never show a stale OK
            first = (str(error).strip().splitlines() or [""])[0]
            obj.Status = (f"Failed: {type(error).__name__}: {first}. Kept the last good result; "
                          "please report the part with its sizes.")
            FreeCAD.Console.PrintError(f"{obj.Label}: {obj.Status}\n")
            return
        result.store(obj)
        if hasattr(obj, "RefusedSize") and obj.RefusedSize:
            obj.RefusedSize = ""
        dimensions.after_result(obj, result)  # the sizes the dimensions drove, GoodSize
        self._result = result
        if hasattr(obj, "Changes") and len(result.cache.parts) > 1:
            changes = result.changes()
            lines = wording.change_lines(changes)
            if lines != list(obj.Changes):
                obj.Changes = lines
                if len(changes["kept"]) < len(result.cache.parts):  # something changed: say what
                    FreeCAD.Console.PrintMessage(f"{obj.Label}: {'; '.join(lines)}\n")

    def refuse(self, obj, error):
        """Keep the last good result; say why, in one line, in Status and the Report view; put
        the sizes back to the good result's (those no expression drives), so that they show the
        model's real size and a later edit of another size starts from there."""
        good = tuple(getattr(obj, "GoodSize", None) or ())
        message = wording.refusal(error, max(good) if good and any(good) else None)
        # the Report view's line first: FreeCAD flashes warnings in the status bar for a moment,
        # and the view provider's longer-lasting message (on Status) must come after it
        FreeCAD.Console.PrintWarning(f"{obj.Label}: {message}\n")
        if hasattr(obj, "RefusedSize"):
            axis = getattr(error, "axis", None)
            obj.RefusedSize = SIZE_NAMES[axis] if axis is not None else "analysis"
        kept = revert_sizes(obj)
        dimensions.revert(obj)
        obj.Status = translate("SARWorkbench", "Refused: {message}. Kept {sizes}.").format(
            message=message, sizes=kept)

    def result(self, obj):
        """The last good result (made now when the object has none in this session)."""
        result = getattr(self, "_result", None)
        if result is None or result.cache is not getattr(self, "_cache", None):
            cache = self.analysis(obj)
            result = patterns.apply(obj, cache, cache.resize(obj))
            self._result = result
        return result

    def analysis(self, obj):
        """The cached analysis of the source, rebuilt when the source or a parameter changed."""
        _watch()
        found = keys.assembly(obj)
        kinds = found.kinds
        if obj.isDerivedFrom("Mesh::Feature") and kinds != {"mesh"}:
            raise ResizeError(f"{found.label} holds a solid, but this Resizable was made for a "
                              "mesh: make a new one")
        if not obj.isDerivedFrom("Mesh::Feature") and kinds == {"mesh"} and found.is_single:
            raise ResizeError(f"{found.label} is a mesh, but this Resizable was made for a solid: "
                              "make a new one")
        key = keys.analysis_key(obj, found)
        cache = getattr(self, "_cache", None)
        if cache is None or cache.key != key:
            cache = parts_cache.shared_cache(obj, key, found)
        if cache is not getattr(self, "_cache", None):
            self._cache = cache
            cache.store_analysis(obj)
            dimensions.sync(obj, cache.analysis)
            patterns.sync(obj, cache.analysis)
            _update_parts(obj, found)
        return cache


def revert_sizes(obj):
    """Put Width, Depth and Height back to the last good result's (GoodSize), except those an
    expression drives; returns those sizes in words ("Width 1400 mm, Depth 800 mm...")."""
    good = tuple(getattr(obj, "GoodSize", None) or ())
    if len(good) != 3 or not any(good):
        return translate("SARWorkbench", "the last good result")
    bound = {path for path, _ in (obj.ExpressionEngine or [])}
    for name, size in zip(SIZE_NAMES, good):
        if name not in bound and abs(getattr(obj, name).Value - size) > SAME_SIZE_MM:
            setattr(obj, name, size)
    unit = wording.user_unit(max(good))
    return ", ".join(f"{name} {wording.length(size, unit)}" for name, size in zip(SIZE_NAMES, good))


def _update_parts(obj, found):
    """Link the parts found (so FreeCAD recomputes the Resizable after them)."""
    if not hasattr(obj, "Parts"):
        return
    names = [p.obj.Name for p in found.parts]
    if [o.Name for o in obj.Parts] != names:
        obj.Parts = [p.obj for p in found.parts]


def fit_sizes(obj, cache):
    """Set Width, Depth and Height to the source's extents (except those bound to expressions)."""
    bound = {path for path, _ in (obj.ExpressionEngine or [])}
    for name, extent in zip(SIZE_NAMES, cache.extents):
        if name not in bound:
            setattr(obj, name, round(float(extent), 9))  # drop float noise of the bounds
    _set_fitted(obj, cache.extents)


def follow_source(obj, cache):
    """When the source's size changed since the sizes were fitted (a new shape or mesh, or
    another Frame), move the sizes the user never changed along with it.

    A size still equal to the old source's size on its axis becomes the new one; a size the
    user set (or an expression drives) stays the target.
    """
    if not hasattr(obj, "FittedSize"):
        return
    fitted = tuple(obj.FittedSize)
    extents = [float(e) for e in cache.extents]
    if all(abs(old - new) <= SAME_SIZE_MM for old, new in zip(fitted, extents)):
        return
    bound = {path for path, _ in (obj.ExpressionEngine or [])}
    for name, old, new in zip(SIZE_NAMES, fitted, extents):
        if name not in bound and abs(getattr(obj, name).Value - old) <= SAME_SIZE_MM:
            setattr(obj, name, round(new, 9))
    _set_fitted(obj, extents)


def _set_fitted(obj, extents):
    if hasattr(obj, "FittedSize"):
        obj.FittedSize = FreeCAD.Vector(*(round(float(e), 9) for e in extents))

