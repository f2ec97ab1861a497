"""The result of a container source: an App::Part of resized parts, one object per part.

A table made as an App::Part of a top and four legs, made resizable, gets beside it an App::Part
"Table resized" at the table's placement, holding "Top", "Leg1"... with the parts' placements
and (in the GUI) colours. Each is a ``ResizedPart``: its geometry is the Resizable's result for
that part, so it follows every Width, Depth or Height edit of the Resizable, which drives them.
"""

import FreeCAD

from .names import STRETCH_MODES
from .persistence import VersionedProxy
from .translate import QT_TRANSLATE_NOOP

READ_ONLY, HIDDEN = 1, 4
VERSION = 1


def make_parts_container(resizable, found):
    """Build the container of resized parts of a Resizable whose source is a container.

    Parameters
    ----------
    resizable : App.DocumentObject
    found : Assembly
        Its parts (:func:`SARWorkbench.freecad.parts.assembly_of`).

    Returns
    -------
    App.DocumentObject
        The App::Part (in the source's own container, at the source's placement).
    """
    doc = resizable.Document
    container = doc.addObject("App::Part", "Resized")
    container.Label = f"{found.label} resized"
    if found.parent is not None:
        found.parent.addObject(container)
    container.Placement = FreeCAD.Placement(found.placement)
    for part in found.parts:
        kind = "Part::FeaturePython" if part.kind == "solid" else "Mesh::FeaturePython"
        child = doc.addObject(kind, "ResizedPart")
        ResizedPart(child, resizable, part)
        child.Label = f"{part.label}_resized"
        container.addObject(child)
        if FreeCAD.GuiUp:
            from .gui.view_providers import ViewProviderResizedPart

            ViewProviderResizedPart(child.ViewObject)  # without one the part has no drawing
            copy_view(part.obj, child)
    resizable.PartsContainer = container
    if FreeCAD.GuiUp:
        resizable.ViewObject.Visibility = False  # its parts show the result
    return container


def add_container_property(obj):
    obj.addProperty("App::PropertyLinkHidden", "PartsContainer", "Result",
                    QT_TRANSLATE_NOOP("App::Property", "The App::Part of resized parts (for a "
                                                       "container source)"), READ_ONLY)


class ResizedPart(VersionedProxy):
    """Proxy of one part of a container result; holds no state beyond a version."""

    VERSION = VERSION

    def __init__(self, obj, resizable, part):
        obj.Proxy = self
        self.version = VERSION
        obj.addProperty("App::PropertyLinkGlobal", "Resizable", "Source",
                        QT_TRANSLATE_NOOP("App::Property", "The Resizable whose result this part is"),
                        READ_ONLY)
        obj.addProperty("App::PropertyLinkGlobal", "SourcePart", "Source",
                        QT_TRANSLATE_NOOP("App::Property", "The part of the source this is, resized"),
                        READ_ONLY)
        add_key_property(obj)
        add_stretch_property(obj)
        obj.Resizable = resizable
        obj.SourcePart = part.obj
        obj.SourceKey = part.key
        obj.Placement = FreeCAD.Placement(part.placement)

    def onDocumentRestored(self, obj):
        if not hasattr(obj, "SourceKey"):
            add_key_property(obj)  # saved before: found by its SourcePart's name
        if not hasattr(obj, "Stretch"):
            add_stretch_property(obj)

    def onChanged(self, obj, prop):
        """A designer's Stretch goes to the Resizable's PartStretch, which resizes all parts."""
        if prop != "Stretch" or "Restore" in obj.State or getattr(self, "_syncing", False):
            return
        resizable = getattr(obj, "Resizable", None)
        if resizable is None or not hasattr(resizable, "PartStretch") or not getattr(obj, "SourceKey", ""):
            return
        set_part_stretch(resizable, obj.SourceKey, obj.Stretch)

    def execute(self, obj):
        from ..core import ResizeError

        resizable, source = obj.Resizable, obj.SourcePart
        if resizable is None or source is None or not hasattr(resizable, "Proxy"):
            return  # its Resizable is gone: it keeps the shape it has
        try:
            result = resizable.Proxy.result(resizable)
        except ResizeError:
            return  # the Resizable refused a size and says so: the last good part stays
        k = part_index(result.cache.parts, source, getattr(obj, "SourceKey", ""))
        if k is None:
            return
        part = result.cache.parts[k]
        if hasattr(obj, "Stretch"):
            self._show_mode(obj, result.cache.modes[k])
        geometry = result.part_geometry(k)
        if part.kind == "solid":
            _show_if_any(obj, bool(geometry.Solids))
            if not geometry.Solids:
                import Part

                obj.Shape = Part.Shape()  # a null shape draws nothing; a void compound warns
                return
        store_local(obj, geometry, part.placement)

    def _show_mode(self, obj, mode):
        """Stretch as the Resizable's PartStretch says (also when that was edited itself)."""
        if obj.Stretch != mode:
            self._syncing = True
            try:
                obj.Stretch = mode
            finally:
                self._syncing = False


def add_stretch_property(obj):
    obj.addProperty("App::PropertyEnumeration", "Stretch", "Stretch",
                    QT_TRANSLATE_NOOP("App::Property", "auto: the analysis decides what of this part "
                                                       "stretches; never: it keeps its size and moves "
                                                       "with the furniture; only: only the parts set "
                                                       "to only stretch"))
    obj.Stretch = list(STRETCH_MODES)
    obj.Stretch = "auto"


def set_part_stretch(resizable, key, mode):
    """Set one part's line of a Resizable's PartStretch (none for auto); touches it when it
    changes."""
    lines = [line for line in resizable.PartStretch if line.rpartition("=")[0].strip() != key]
    if mode != "auto":
        lines.append(f"{key}={mode}")
    if lines != list(resizable.PartStretch):
        resizable.PartStretch = lines


def add_key_property(obj):
    obj.addProperty("App::PropertyString", "SourceKey", "Source",
                    QT_TRANSLATE_NOOP("App::Property", "Which of the source's parts this is: the "
                                                       "links and containers on its way, and the "
                                                       "part (a leg shown by three links is four "
                                                       "parts)"), READ_ONLY | HIDDEN)


def part_index(parts, source, key):
    """The index of the part among ``parts`` (SourcePart list) that a resized part stands for:
    the one with its key, else (a document saved without keys) the first showing its object."""
    keys = [p.key for p in parts]
    if key and key in keys:
        return keys.index(key)
    names = [p.obj.Name for p in parts]
    return names.index(source.Name) if source.Name in names else None


def _show_if_any(obj, has_solids):
    """Hide a resized part that holds no solid (an element its row, laid out at its pitch, no
    longer has: :mod:`.patterns`), show it again when it holds one; a void shape shown draws
    nothing and fills the Report view with FreeCAD's warnings."""
    view = getattr(obj, "ViewObject", None)
    if view is None:
        return
    if not has_solids and view.Visibility:
        if not hasattr(obj, "HiddenByRow"):
            obj.addProperty("App::PropertyBool", "HiddenByRow", "Result",
                            QT_TRANSLATE_NOOP("App::Property", "Hidden because its row, laid out at its "
                                                               "pitch, no longer has this element"), HIDDEN)
        view.Visibility = False
        obj.HiddenByRow = True
    elif has_solids and getattr(obj, "HiddenByRow", False):
        view.Visibility = True
        obj.HiddenByRow = False


def store_local(obj, geometry, placement):
    """Give an object geometry expressed in its container's frame, keeping ``placement`` as its
    Placement: the geometry is moved into the placement's own coordinates first."""
    if obj.isDerivedFrom("Mesh::Feature"):
        mesh = geometry.copy()
        mesh.transform(placement.inverse().toMatrix())
        mesh.Placement = placement
        obj.Mesh = mesh
        return
    shape = geometry.copy()
    located = shape.Placement
    shape.Placement = FreeCAD.Placement()
    # into the part's own coordinates, baked into the geometry, so that its Placement can be the part's
    shape.transformShape(placement.inverse().multiply(located).toMatrix(), True)
    shape.Placement = placement
    obj.Shape = shape


def copy_view(source, target):
    """The source part's colours on its resized part (GUI only)."""
    view, into = getattr(source, "ViewObject", None), getattr(target, "ViewObject", None)
    if view is None or into is None:
        return
    for name in ("ShapeColor", "LineColor", "PointColor", "Transparency"):
        if hasattr(view, name) and hasattr(into, name):
            setattr(into, name, getattr(view, name))
    mode = getattr(view, "DisplayMode", None)
    if mode is not None and hasattr(into, "DisplayMode") and mode in into.getEnumerationsOfProperty("DisplayMode"):
        into.DisplayMode = mode
    if hasattr(view, "DiffuseColor") and hasattr(into, "DiffuseColor"):
        colours = list(view.DiffuseColor)
        faces = len(getattr(target, "Shape", None).Faces) if hasattr(target, "Shape") else 0
        if len(colours) == faces or len(colours) == 1:
            into.DiffuseColor = colours


__all__ = ["ResizedPart", "add_container_property", "make_parts_container", "store_local"]
