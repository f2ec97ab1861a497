"""FreeCAD objects of the workbench (App side); the GUI is in :mod:`.gui`.

>>> import SARWorkbench.freecad as sar
>>> r = sar.make_resizable(doc.getObject("Sofa"))    # a solid or a Mesh::Feature
>>> r.Width = 2400; doc.recompute()
>>> r.setExpression("Width", "Params.CabWidth")       # a spreadsheet drives it

Outside FreeCAD (pytest, scripts) importing this package makes FreeCAD importable first.
"""

from ..freecad_env import import_freecad

import_freecad()

import FreeCAD  # noqa: E402

from ..core import ResizeError  # noqa: E402
from .resizable import (ANCHORS, SIZE_NAMES, VERSION, Resizable, fit_sizes,  # noqa: E402
                        is_mesh_source, is_shape_source)


def make_resizable(source, name="Resizable"):
    """Make a Resizable of a solid or a mesh, in the source's document.

    Parameters
    ----------
    source : App.DocumentObject
        Anything with a Shape holding a solid (Part features, an imported STEP, PartDesign
        bodies) or a ``Mesh::Feature``. It is never modified (in the GUI it is hidden).
    name : str
        Internal name of the new object (FreeCAD makes it unique).

    Returns
    -------
    App.DocumentObject
        A ``Part::FeaturePython`` (solid source) or ``Mesh::FeaturePython`` (mesh source),
        recomputed, with Width, Depth and Height at the source's extents.

    Raises
    ------
    ResizeError
        When the source has neither a solid nor a mesh, or cannot be analysed.
    RuntimeError
        When the first analysis fails for another reason (an OCC error, a mesh FreeCAD cannot
        hand over); the message names the source and the original error, which is chained.

    Whatever fails, nothing is left in the document.
    """
    if is_mesh_source(source):
        kind = "Mesh::FeaturePython"
    elif is_shape_source(source):
        if not source.Shape.Solids:
            raise ResizeError(f"{source.Label} has no solid (a {source.Shape.ShapeType}); "
                              "exact resizing needs a closed solid")
        kind = "Part::FeaturePython"
    else:
        raise ResizeError(f"{getattr(source, 'Label', source)!r} has neither a solid nor a mesh to resize")
    doc = source.Document
    obj = doc.addObject(kind, name)
    try:
        proxy = Resizable(obj, is_solid=kind.startswith("Part"))
        obj.Label = f"{source.Label}_resizable"
        obj.Source = source
        obj.Placement = source.Placement
        proxy._fit_sizes = False
        fit_sizes(obj, proxy.analysis(obj))
        if FreeCAD.GuiUp:
            from .gui.view_providers import attach_view_provider

            attach_view_provider(obj)
    except BaseException as error:
        # no half-made object stays behind, whatever went wrong; unlinked first, so that its
        # removal does not show a source the user had hidden
        if hasattr(obj, "Source"):
            obj.Source = None
        doc.removeObject(obj.Name)
        if isinstance(error, ResizeError) or not isinstance(error, Exception):
            raise
        raise RuntimeError(f"cannot make {source.Label} resizable: {type(error).__name__}: "
                           f"{error}") from error
    if FreeCAD.GuiUp:
        source.ViewObject.Visibility = False
    doc.recompute()
    return obj


__all__ = ["ANCHORS", "SIZE_NAMES", "VERSION", "Resizable", "ResizeError", "make_resizable"]
