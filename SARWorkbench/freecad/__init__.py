"""FreeCAD objects of the workbench (App side); the GUI is in :mod:`.gui`.

>>> import SARWorkbench.freecad as sar
>>> r = sar.make_resizable(doc.getObject("Sofa"))    # a solid or a Mesh::Feature
>>> r.Width = 2400; doc.recompute()
>>> r.setExpression("Width", "Params.CabWidth")       # a spreadsheet drives it

Outside FreeCAD (pytest, scripts) importing this package makes FreeCAD importable first.
"""

from ..brep.freecad_env import import_freecad

import_freecad()

import FreeCAD  # noqa: E402

from ..core import ResizeError  # noqa: E402
from . import parts as _parts  # noqa: E402
from .resizable import (ANCHORS, SIZE_NAMES, UNITS, VERSION, Resizable, add_result_mesh_property,  # noqa: E402
                        fit_sizes, is_shape_source)


def make_resizable(source, name="Resizable", unit=None):
    """Make one Resizable of a solid, a mesh, or furniture of several parts, in the source's
    document and container, standing where the source stands.

    Parameters
    ----------
    source : App.DocumentObject or list of them
        A solid (Part features, an imported STEP, PartDesign bodies), a ``Mesh::Feature``, an
        App::Part, a group, a Part::Compound, an App::Link to any of these, or a list of such
        objects (a multi-selection). All their parts are resized together, by one map; hidden
        parts are parts too. Nothing of the source is modified (in the GUI it is hidden).
    name : str
        Internal name of the new object (FreeCAD makes it unique).
    unit : {"mm", "cm", "m", "in", "ft"}, optional
        The unit of the mesh parts' numbers (SourceUnit); mesh files state none, so mm unless
        given.

    Returns
    -------
    App.DocumentObject
        A ``Part::FeaturePython`` (solids: its Shape is the resized solid, a compound for
        several parts) or ``Mesh::FeaturePython`` (meshes only), recomputed, with Width, Depth
        and Height at the source's extents. A container source also gets a container of resized
        parts beside it, with the parts' names, colours and placements (see ``PartsContainer``).

    Raises
    ------
    ResizeError
        When the source holds neither a solid nor a mesh, or cannot be analysed.
    RuntimeError
        When the first analysis fails for another reason (an OCC error, a mesh FreeCAD cannot
        hand over); the message names the source and the original error, which is chained.

    Whatever fails, nothing is left in the document.
    """
    objects = list(source) if isinstance(source, (list, tuple)) else [source]
    if not objects or any(o is None for o in objects):
        raise ResizeError("nothing to resize: select a solid, a mesh or furniture of several parts")
    for obj in objects:
        if is_shape_source(obj) and not obj.Shape.Solids and not _parts.is_container(obj) \
                and not _parts.is_link(obj):
            raise ResizeError(f"{obj.Label} has no solid (a {obj.Shape.ShapeType}); exact resizing "
                              "needs a closed solid")
        if not _parts.has_geometry(obj):
            raise ResizeError(f"{getattr(obj, 'Label', obj)!r} has neither a solid nor a mesh to resize")
    try:
        found = _parts.assembly_of(objects if len(objects) > 1 else objects[0])
    except ValueError as error:
        raise ResizeError(str(error)) from None
    kinds = found.kinds
    kind = "Mesh::FeaturePython" if kinds == {"mesh"} else "Part::FeaturePython"
    doc = objects[0].Document
    obj = doc.addObject(kind, name)
    container = None
    try:
        proxy = Resizable(obj, is_solid=kind.startswith("Part"))
        if kinds == {"solid", "mesh"}:
            add_result_mesh_property(obj)
        obj.Label = f"{found.label}_resizable"
        if unit is not None:
            if unit not in UNITS:
                raise ResizeError(f"unknown unit {unit!r}; use one of {', '.join(UNITS)}")
            obj.SourceUnit = unit
        if found.parent is not None:
            found.parent.addObject(obj)
        obj.Placement = found.placement
        if len(objects) == 1:
            obj.Source = objects[0]
        else:
            obj.Sources = objects
        proxy._fit_sizes = False
        fit_sizes(obj, proxy.analysis(obj))
        if FreeCAD.GuiUp:
            from .gui.view_providers import attach_view_provider

            attach_view_provider(obj)
        if found.is_container:
            from .resized_parts import make_parts_container

            container = make_parts_container(obj, found)
    except BaseException as error:
        # no half-made object stays behind, whatever went wrong; unlinked first, so that its
        # removal does not show a source the user had hidden
        _remove(doc, obj, container)
        if isinstance(error, ResizeError) or not isinstance(error, Exception):
            raise
        label = ", ".join(o.Label for o in objects)
        raise RuntimeError(f"cannot make {label} resizable: {type(error).__name__}: "
                           f"{error}") from error
    if FreeCAD.GuiUp:
        for shown in objects:
            shown.ViewObject.Visibility = False
    doc.recompute()
    return obj


def _remove(doc, obj, container):
    if container is not None:
        for child in list(container.Group):
            doc.removeObject(child.Name)
        doc.removeObject(container.Name)
    if hasattr(obj, "Source"):
        obj.Source = None
    if hasattr(obj, "Sources"):
        obj.Sources = []
    doc.removeObject(obj.Name)


__all__ = ["ANCHORS", "SIZE_NAMES", "VERSION", "Resizable", "ResizeError", "make_resizable"]
