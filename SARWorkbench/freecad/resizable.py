"""The Resizable: a FeaturePython whose result is its source resized, structure-aware.

A solid source gives a ``Part::FeaturePython`` whose Shape is the exact resized solid
(:mod:`SARWorkbench.brep`); a mesh source (``Mesh::Feature``) gives a ``Mesh::FeaturePython``
whose Mesh is the resized mesh (:mod:`SARWorkbench.core`). ``execute`` reads the properties,
calls the engine and stores the result: everything else here is property bookkeeping.

The analysis is cached on the proxy, transient (never saved): it is rebuilt after a reopen and
whenever the source or an analysis parameter changes. A size edit then costs one pass over the
vertices (meshes) or one cut-extrude-fuse (solids).
"""

import collections
import math

import numpy as np

import FreeCAD

from ..core import AXES, ResizeError

#: A size within this of the source's extent is the source's size. OCC measures extents of curved
#: solids to ~1e-9 mm and the property editor shows 1e-6 mm at most, so an unchanged Width must
#: not count as a resize (a flat axis, extent 0, is then simply kept).
SAME_SIZE_MM = 1e-6

#: Version of the object's properties; :meth:`Resizable.onDocumentRestored` migrates older ones
#: (2: FittedSize).
VERSION = 2

ANCHORS = ("Min", "Center", "Max")
SIZE_NAMES = ("Width", "Depth", "Height")
MIN_NAMES = ("MinWidth", "MinDepth", "MinHeight")
MAX_NAMES = ("MaxWidth", "MaxDepth", "MaxHeight")
SLAB_NAMES = ("SlabsX", "SlabsY", "SlabsZ")

# addProperty attribute bits (App::PropertyType)
READ_ONLY, HIDDEN, OUTPUT = 1, 4, 8

#: Properties whose change means a new analysis (the size properties do not), besides the
#: Source itself: the analysis key holds their values, and variants copy them.
ANALYSIS_PROPERTIES = ("Epsilon", "ShortRun", "DisabledSlabs", "Frame", "LinearDeflection",
                       "AngularDeflection")

#: What a slab box's flag says (SlabFlags = axis * 4 + state).
SLAB_ACTIVE, SLAB_SHORT, SLAB_OFF = 0, 1, 2


# -- properties --------------------------------------------------------------------------------

def add_source_properties(obj):
    obj.addProperty("App::PropertyLink", "Source", "Source",
                    "The solid or mesh to resize; it is never modified")


def add_size_properties(obj):
    tips = ("Overall size along the source's own x axis", "Overall size along the source's own y axis",
            "Overall size along the source's own z axis")
    for name, tip in zip(SIZE_NAMES, tips):
        obj.addProperty("App::PropertyLength", name, "Size",
                        f"{tip}; only the slabs stretch. Takes expressions, e.g. Params.CabWidth")
    obj.addProperty("App::PropertyEnumeration", "Anchor", "Size",
                    "What stays put when a size changes: the minimum, the centre or the maximum "
                    "of the extent, on every axis")
    obj.Anchor = list(ANCHORS)
    obj.Anchor = "Min"


def add_analysis_properties(obj, is_solid):
    obj.addProperty("App::PropertyFloat", "Epsilon", "Analysis",
                    "A face whose normal leans more than this on an axis (|n.a| > Epsilon) is a "
                    "feature that keeps its shape (default 0.02, about 1.1 degrees, as in the paper)")
    obj.Epsilon = 0.02
    obj.addProperty("App::PropertyFloat", "ShortRun", "Analysis",
                    "Slabs shorter than this share of the longest slab on their axis keep their "
                    "size (default 0.2; 0 stretches every slab, as the paper does)")
    obj.ShortRun = 0.2
    obj.addProperty("App::PropertyStringList", "DisabledSlabs", "Analysis",
                    "Slabs switched off by hand, one per line as axis and number, e.g. x0 or z2 "
                    "(numbers as listed in SlabsX/SlabsY/SlabsZ)")
    add_frame_property(obj)
    if is_solid:
        add_tessellation_properties(obj)


FRAMES = ("Own", "Natural")


def add_frame_property(obj):
    obj.addProperty("App::PropertyEnumeration", "Frame", "Analysis",
                    "Own: Width, Depth and Height are extents along the source's own x, y, z. "
                    "Natural: the part is first turned to line its faces up with the axes (for "
                    "parts drawn a few degrees off); sizes are then extents in that frame")
    obj.Frame = list(FRAMES)
    obj.Frame = "Own"


def analysis_frame(obj):
    """The core's frame argument for the object's Frame property."""
    return "natural" if getattr(obj, "Frame", "Own") == "Natural" else None


def add_tessellation_properties(obj):
    from ..brep.analysis import ANGULAR_DEFLECTION_DEG, LINEAR_DEFLECTION_MM

    obj.addProperty("App::PropertyLength", "LinearDeflection", "Analysis",
                    "Tessellation used to find the slabs: largest chord deviation. The slabs are "
                    "fitted to the solid's faces afterwards, so this sets speed, not accuracy")
    obj.LinearDeflection = LINEAR_DEFLECTION_MM
    obj.addProperty("App::PropertyAngle", "AngularDeflection", "Analysis",
                    "Tessellation used to find the slabs: largest angle between neighbouring facets")
    obj.AngularDeflection = ANGULAR_DEFLECTION_DEG


def add_result_properties(obj):
    for axis, name in zip(AXES, SLAB_NAMES):
        obj.addProperty("App::PropertyStringList", name, "Result",
                        f"Slabs along {axis}: number, range, length and what it does", READ_ONLY | OUTPUT)
    for size, name in zip(SIZE_NAMES, MIN_NAMES):
        obj.addProperty("App::PropertyLength", name, "Result",
                        f"Smallest {size} reachable without distortion (protected features take "
                        f"the rest); smaller sizes are refused", READ_ONLY | OUTPUT)
    for size, name in zip(SIZE_NAMES, MAX_NAMES):
        obj.addProperty("App::PropertyLength", name, "Result",
                        f"Largest {size} before a stretched triangle would fold over (0: no limit)",
                        READ_ONLY | OUTPUT)
    obj.addProperty("App::PropertyBool", "Watertight", "Result",
                    "The result is closed: valid closed solids, or a mesh that manifold3d (or "
                    "FreeCAD's mesh check) accepts", READ_ONLY | OUTPUT)
    obj.addProperty("App::PropertyString", "Status", "Result",
                    "What the last recompute did, or why a size was refused", READ_ONLY | OUTPUT)
    obj.addProperty("App::PropertyStringList", "Notes", "Result",
                    "The analysis per axis: strategy, and what the user should know", READ_ONLY | OUTPUT)
    obj.addProperty("App::PropertyVector", "SourceSize", "Result",
                    "Extents of the source along its own x, y, z", READ_ONLY | OUTPUT)
    obj.addProperty("App::PropertyVectorList", "SlabBoxes", "Result",
                    "Corners (min, max) of a box around each slab of the result, for display",
                    HIDDEN | OUTPUT)
    obj.addProperty("App::PropertyIntegerList", "SlabFlags", "Result",
                    "Axis * 4 + state (0 active, 1 short run, 2 switched off) of each slab box",
                    HIDDEN | OUTPUT)
    add_slab_frame_property(obj)
    add_fitted_size_property(obj)


def add_fitted_size_property(obj):
    obj.addProperty("App::PropertyVector", "FittedSize", "Result",
                    "The source's size that Width, Depth and Height last started from or followed: "
                    "when the source changes, a size still equal to it follows the source's new "
                    "size, and a size the user set stays", READ_ONLY | HIDDEN | OUTPUT)


def add_slab_frame_property(obj):
    obj.addProperty("App::PropertyPlacement", "SlabFrame", "Result",
                    "Turns the slab boxes from the analysis frame into the object's (identity "
                    "unless Frame is Natural)", HIDDEN | OUTPUT)


# -- source changes ----------------------------------------------------------------------------

_REVISIONS = {}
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
        key = _key(obj)
        _REVISIONS[key] = _REVISIONS.get(key, 0) + 1
        if "Restore" in obj.State or getattr(obj.Document, "Restoring", False):
            return  # a file being opened: its results are already in step
        for user in resizables_of(obj):
            if "Touched" not in user.State:
                user.touch()

    def slotDeletedObject(self, obj):
        if isinstance(getattr(obj, "Proxy", None), Resizable):
            show_source(obj)


def resizables_of(source, but=None):
    """The Resizables whose Source is this object (except ``but``)."""
    skip = _key(but) if but is not None else None
    return [o for o in source.InList
            if isinstance(getattr(o, "Proxy", None), Resizable) and _key(o) != skip
            and getattr(o, "Source", None) is not None and _key(o.Source) == _key(source)]


def show_source(resizable):
    """Show a Resizable's source again (GUI only), unless another Resizable still uses it."""
    if not FreeCAD.GuiUp:
        return
    source = getattr(resizable, "Source", None)
    view = getattr(source, "ViewObject", None) if source is not None else None
    if view is None or view.Visibility or resizables_of(source, but=resizable):
        return
    view.Visibility = True


def _key(obj):
    try:
        return obj.Document.Name, obj.Name
    except (AttributeError, ReferenceError):
        return None, None


def _watch():
    if not _WATCHER:
        _WATCHER.append(_SourceWatcher())
        FreeCAD.addDocumentObserver(_WATCHER[0])


def source_revision(source):
    """Something that changes whenever the source's geometry does."""
    revision = _REVISIONS.get(_key(source), 0)
    if is_mesh_source(source):
        mesh = source.Mesh
        box = mesh.BoundBox
        return (revision, mesh.CountPoints, mesh.CountFacets,
                (box.XMin, box.YMin, box.ZMin, box.XMax, box.YMax, box.ZMax))
    return revision, source.Shape.hashCode()  # the stored shape's, not a copy's (a new TShape)


def is_mesh_source(source):
    return source is not None and source.isDerivedFrom("Mesh::Feature")


def is_shape_source(source):
    if source is None or is_mesh_source(source):
        return False
    shape = getattr(source, "Shape", None)
    return shape is not None and not shape.isNull()


def source_shape(source):
    """The source's shape in its own frame (placement reset), as a copy."""
    shape = source.Shape.copy()
    shape.Placement = FreeCAD.Placement()
    return shape


# -- the proxy ---------------------------------------------------------------------------------

class Resizable:
    """Proxy of a Resizable. Holds no state beyond a version; the analysis cache is transient."""

    def __init__(self, obj, is_solid):
        _watch()
        obj.Proxy = self
        self.version = VERSION
        add_source_properties(obj)
        add_size_properties(obj)
        add_analysis_properties(obj, is_solid)
        add_result_properties(obj)

    # persistence: the version only (FreeCAD 0.20 calls __getstate__, 1.0 calls dumps)
    def dumps(self):
        return {"version": VERSION}

    def loads(self, state):
        self.version = (state or {}).get("version", 0) if isinstance(state, dict) else 0
        return None

    __getstate__ = dumps
    __setstate__ = loads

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
        self.version = VERSION

    def onChanged(self, obj, prop):
        if prop == "Source" and "Restore" not in obj.State:
            self._fit_sizes = True  # a new source: sizes start at its own

    def execute(self, obj):
        try:
            cache = self.analysis(obj)
            if getattr(self, "_fit_sizes", False):
                self._fit_sizes = False
                fit_sizes(obj, cache)
            else:
                follow_source(obj, cache)
            result = cache.resize(obj)
        except ResizeError as error:
            cache = getattr(self, "_cache", None)
            message = describe_error(error, cache.axes if cache is not None else None)
            obj.Status = f"Refused: {message}. Keeping the last good result."
            raise ResizeError(f"{obj.Label}: {message}") from None
        except Exception as error:  # a fault, not the input's: say it, never show a stale OK
            obj.Status = (f"Failed: {type(error).__name__}: {error}. Keeping the last good result; "
                          "please report the part with its sizes.")
            raise
        result.store(obj)

    def analysis(self, obj):
        """The cached analysis of the source, rebuilt when the source or a parameter changed."""
        _watch()
        source = obj.Source
        if source is None:
            raise ResizeError("no source: set Source to a solid or a mesh")
        key = analysis_key(obj)
        cache = getattr(self, "_cache", None)
        if cache is None or cache.key != key:
            cache = _SHARED.get(key)
        if cache is None:
            builder = MeshCache if is_mesh_source(source) else ShapeCache
            if builder is ShapeCache and not is_shape_source(source):
                raise ResizeError(f"{source.Label} has neither a shape nor a mesh to resize")
            if (builder is MeshCache) != obj.isDerivedFrom("Mesh::Feature"):
                kind = "mesh" if builder is MeshCache else "solid"
                raise ResizeError(f"{source.Label} is a {kind}, but this Resizable was made for a "
                                  f"{'solid' if kind == 'mesh' else 'mesh'}: make a new one")
            cache = builder(obj, key)
            _SHARED[key] = cache
            while len(_SHARED) > SHARED_ANALYSES:
                _SHARED.popitem(last=False)
        if cache is not getattr(self, "_cache", None):
            self._cache = cache
            cache.store_analysis(obj)
        return cache


#: Analyses shared between Resizables of the same source with the same parameters (variants),
#: most recently made last; transient like the proxies' own.
_SHARED = collections.OrderedDict()
SHARED_ANALYSES = 8


def analysis_key(obj):
    """What an analysis depends on: the source (document, name, revision) and the parameters."""
    source = obj.Source
    kind = "mesh" if obj.isDerivedFrom("Mesh::Feature") else "solid"
    parameters = tuple(_key_value(getattr(obj, name)) for name in ANALYSIS_PROPERTIES
                       if hasattr(obj, name))
    return kind, source.Document.Name, source.Name, source_revision(source), parameters


def _key_value(value):
    """A property's value as something hashable (lists as tuples, quantities as floats)."""
    if isinstance(value, list):
        return tuple(value)
    return getattr(value, "Value", value)


def disabled_slabs(entries):
    """{"x": [0, 2], ...} from DisabledSlabs lines such as "x0" or "z 2"."""
    out = {}
    for entry in entries:
        text = entry.replace(" ", "").replace(":", "").lower()
        if not text:
            continue
        if text[0] not in AXES or not text[1:].isdigit():
            raise ResizeError(f"DisabledSlabs: {entry!r} is not an axis and slab number such as x0")
        out.setdefault(text[0], []).append(int(text[1:]))
    return out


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


def describe_error(error, axes=None):
    """A refusal in the object's own words (Width rather than x), naming the limit."""
    if getattr(error, "axis", None) is None:
        return str(error)
    name = SIZE_NAMES[error.axis]
    if axes is not None and not axes[error.axis].can_resize:
        return f"{name} cannot change from {axes[error.axis].extent:.6g} mm; {error}"
    if error.minimum is not None and error.maximum is None:
        return f"{name} must stay above {error.minimum:.6g} mm ({MIN_NAMES[error.axis]}); {error}"
    if error.maximum is not None:
        return f"{name} must stay below {error.maximum:.6g} mm ({MAX_NAMES[error.axis]}); {error}"
    return f"{name}: {error}"


class _Cache:
    """What one analysis gives: the slabs per axis and how to resize to any size."""

    def __init__(self, obj, key):
        self.key = key

    @property
    def axes(self):
        return self.analysis.axes

    @property
    def extents(self):
        return np.array([a.extent for a in self.axes])

    def sizes(self, obj, sizes=None):
        """Target sizes: the object's Width, Depth, Height, or the given ones where not None;
        None for an axis whose target is its current extent."""
        own = [float(getattr(obj, name).Value) for name in SIZE_NAMES]
        if sizes is not None:
            own = [own[i] if sizes[i] is None else float(sizes[i]) for i in range(3)]
        return tuple(None if abs(target - extent) <= SAME_SIZE_MM else target
                     for target, extent in zip(own, self.extents))

    def store_analysis(self, obj):
        disabled = disabled_slabs(obj.DisabledSlabs)
        notes = []
        for i, axis in enumerate(self.axes):
            setattr(obj, SLAB_NAMES[i], [slab_line(k, slab, k in disabled.get(axis.name, ()))
                                         for k, slab in enumerate(axis.slabs)])
            setattr(obj, MIN_NAMES[i], max(float(axis.min_extent), 0.0))
            setattr(obj, MAX_NAMES[i], float(axis.max_extent) if math.isfinite(axis.max_extent) else 0.0)
            notes.append(f"{axis.name}: strategy {axis.strategy}, {len(axis.active_slabs)} of "
                         f"{axis.num_slabs} slab(s) stretch, min {axis.min_extent:.6g} mm")
            notes.extend(f"{axis.name}: {note}" for note in axis.notes)
        if self.analysis.frame is not None:
            from ..core.frame import rotation_deg

            notes.insert(0, f"natural frame: turned {rotation_deg(self.analysis.frame):.3f} degrees "
                            "from the source's axes")
        obj.Notes = notes
        obj.SourceSize = FreeCAD.Vector(*map(float, self.extents))


def slab_line(k, slab, switched_off):
    if slab.active:
        shrink = "" if abs(slab.shrink_share - slab.ratio) <= 1e-9 else f", {slab.shrink_share:.0%} of a shrink"
        state = f"{slab.kind}, takes {slab.ratio:.0%} of a growth{shrink}"
    else:
        state = "switched off" if switched_off else "short run, keeps its size"
    return f"{k}: {slab.lo:.6g} .. {slab.hi:.6g} mm, {state}"


def mapped_bounds(maps, bounds):
    """(2, 3) float: a box's corners through the per-axis maps
    (:func:`SARWorkbench.core.axis_maps`)."""
    out = np.array(bounds, dtype=np.float64)
    for i, axis_map in enumerate(maps):
        out[:, i] = axis_map(out[:, i])
    return out


def slab_boxes(maps, bounds, disabled=None, margin_share=0.03):
    """Boxes around each slab of the resized result, for display.

    Parameters
    ----------
    maps : sequence of 3 AxisMap
        The per-axis maps of the result (:func:`SARWorkbench.core.axis_maps`).
    bounds : (2, 3) float
        The result's bounding box, which each box surrounds across its axis.
    disabled : dict of str to list of int, optional
        Slabs switched off by hand (see :func:`disabled_slabs`).
    margin_share : float
        How far a box reaches beyond the part, as a share of its diagonal.

    Returns
    -------
    corners : list of (min, max) tuples of 3 floats
    flags : list of int
        axis * 4 + (SLAB_ACTIVE, SLAB_SHORT or SLAB_OFF).
    """
    lo, hi = np.asarray(bounds[0], float), np.asarray(bounds[1], float)
    margin = margin_share * float(np.linalg.norm(hi - lo))
    corners, flags = [], []
    for i, axis_map in enumerate(maps):
        axis = axis_map.axis
        off = set((disabled or {}).get(axis.name, ()))
        for k, slab in enumerate(axis.slabs):
            a, b = lo - margin, hi + margin
            a[i], b[i] = axis_map(np.array([slab.lo, slab.hi]))
            corners.append((tuple(map(float, a)), tuple(map(float, b))))
            state = SLAB_ACTIVE if slab.active else SLAB_OFF if k in off else SLAB_SHORT
            flags.append(i * 4 + state)
    return corners, flags


class _Result:
    """A resize result ready to store: the geometry, its watertightness and a status line."""

    def __init__(self, geometry, watertight, status, boxes, frame=None):
        self.geometry, self.watertight, self.status, self.boxes = geometry, watertight, status, boxes
        self.frame = frame

    def store(self, obj):
        if obj.isDerivedFrom("Mesh::Feature"):
            self.geometry.Placement = obj.Placement  # assigning a mesh takes its placement
            obj.Mesh = self.geometry
        else:
            obj.Shape = self.geometry
        obj.Watertight = bool(self.watertight)
        obj.Status = self.status
        corners, flags = self.boxes
        obj.SlabBoxes = [FreeCAD.Vector(*p) for pair in corners for p in pair]
        obj.SlabFlags = flags
        if hasattr(obj, "SlabFrame"):
            obj.SlabFrame = frame_placement(self.frame)


def frame_placement(frame):
    """The rotation taking analysis-frame coordinates to the object's (rows of frame are the
    analysis axes, so it is frame transposed), as a Placement; identity for None."""
    if frame is None:
        return FreeCAD.Placement()
    r = np.asarray(frame, dtype=np.float64).T
    matrix = FreeCAD.Matrix(r[0, 0], r[0, 1], r[0, 2], 0.0, r[1, 0], r[1, 1], r[1, 2], 0.0,
                            r[2, 0], r[2, 1], r[2, 2], 0.0, 0.0, 0.0, 0.0, 1.0)
    return FreeCAD.Placement(matrix)


def frame_bounds(points, frame):
    """(2, 3) float: bounding box of points in the analysis frame."""
    points = np.asarray(points, dtype=np.float64)
    if frame is not None:
        points = points @ np.asarray(frame).T
    return np.array([points.min(axis=0), points.max(axis=0)])


def status_line(sizes, maps):
    parts = []
    axes = [m.axis for m in maps]
    sizes = [axis.extent if size is None else size for size, axis in zip(sizes, axes)]
    for i, axis_map in enumerate(maps):
        if not axis_map.is_identity:
            axis = axis_map.axis
            strategy = axis.strategy if axis_map.delta > 0 else axis.shrink_strategy
            parts.append(f"{SIZE_NAMES[i].lower()} {axis.extent:.6g} -> {sizes[i]:.6g} "
                         f"({len(axis.active_slabs)} slab(s), {strategy})")
    size_text = " x ".join(f"{s:.6g}" for s in sizes)
    return f"OK: {size_text} mm" + (f"; {', '.join(parts)}" if parts else "; source size")


class MeshCache(_Cache):
    """The analysis of a mesh source, with its binary dump to rebuild results fast."""

    def __init__(self, obj, key):
        super().__init__(obj, key)
        from ..core import Mesh, analyze
        from .meshkernel import dump

        self.template = dump(obj.Source.Mesh)
        self.mesh = Mesh(self.template.points(), self.template.faces())
        self.analysis = analyze(self.mesh, obj.Epsilon, obj.ShortRun,
                                disabled=disabled_slabs(obj.DisabledSlabs), frame=analysis_frame(obj))
        self.watertight = mesh_is_watertight(self.mesh, obj.Source.Mesh)

    def resize(self, obj, sizes=None):
        """The result at the object's sizes (or at the given ones, without touching the object)."""
        from ..core import resize
        from ..core.resize import axis_maps

        sizes = self.sizes(obj, sizes)
        anchor = obj.Anchor.lower()
        maps = axis_maps(self.analysis, sizes, anchor)
        out = resize(self.mesh, self.analysis, sizes, anchor=anchor, uv="off")
        frame = self.analysis.frame
        if frame is None:
            # each axis' map is increasing, so it takes the box's corners to the new box's corners
            bounds = mapped_bounds(maps, self.template.bounds())
            mesh_object = self.template.mesh_object(out.vertices, bounds)
        else:
            bounds = frame_bounds(out.vertices, frame)
            mesh_object = self.template.mesh_object(out.vertices)
        boxes = slab_boxes(maps, bounds, disabled_slabs(obj.DisabledSlabs))
        # the map is a bijection: a watertight source gives a watertight result (DESIGN.md)
        return _Result(mesh_object, self.watertight, status_line(sizes, maps), boxes, frame)


class ShapeCache(_Cache):
    """The analysis of a solid source, in its own frame."""

    def __init__(self, obj, key):
        super().__init__(obj, key)
        from ..brep import analyze_shape

        self.shape = source_shape(obj.Source)
        self.shape_analysis = analyze_shape(
            self.shape, obj.Epsilon, obj.ShortRun, disabled=disabled_slabs(obj.DisabledSlabs),
            linear_deflection=obj.LinearDeflection.Value,
            angular_deflection_deg=obj.AngularDeflection.Value, frame=analysis_frame(obj))
        self.analysis = self.shape_analysis.analysis

    def resize(self, obj, sizes=None):
        """The result at the object's sizes (or at the given ones, without touching the object)."""
        from ..brep import resize_shape
        from ..core.resize import axis_maps

        sizes = self.sizes(obj, sizes)
        anchor = obj.Anchor.lower()
        maps = axis_maps(self.analysis, sizes, anchor)
        shape = resize_shape(self.shape, self.shape_analysis, sizes, anchor)
        frame = self.analysis.frame
        if frame is None:
            box = shape.BoundBox
        else:
            from ..brep.analysis import to_frame

            box = to_frame(shape, frame).BoundBox
        bounds = np.array([[box.XMin, box.YMin, box.ZMin], [box.XMax, box.YMax, box.ZMax]])
        boxes = slab_boxes(maps, bounds, disabled_slabs(obj.DisabledSlabs))
        return _Result(shape, shape_is_watertight(shape), status_line(sizes, maps), boxes, frame)


def shape_is_watertight(shape):
    """Valid solids with closed shells only."""
    solids = shape.Solids
    return bool(solids) and shape.isValid() and all(sh.isClosed() for s in solids for sh in s.Shells)


def mesh_is_watertight(mesh, mesh_object):
    """manifold3d's verdict where it can be imported (the project venv), else FreeCAD's own
    mesh checks (FreeCAD's Python has no manifold3d)."""
    try:
        import manifold3d  # noqa: F401
    except ImportError:
        return bool(mesh_object.isSolid() and not mesh_object.hasNonManifolds()
                    and not mesh_object.hasNonUniformOrientedFacets())
    from ..watertight import check_mesh

    return bool(check_mesh(mesh)["is_watertight"])
