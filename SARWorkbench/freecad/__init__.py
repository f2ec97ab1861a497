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
from .resizable import (ANCHORS, SIZE_NAMES, VERSION, Resizable, is_mesh_source,  # noqa: E402
                        is_shape_source)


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
    proxy = Resizable(obj, is_solid=kind.startswith("Part"))
    obj.Label = f"{source.Label}_resizable"
    obj.Source = source
    obj.Placement = source.Placement
    try:
        proxy._fit_sizes = False
        from .resizable import fit_sizes
        fit_sizes(obj, proxy.analysis(obj))
    except ResizeError:
        doc.removeObject(obj.Name)
        raise
    if FreeCAD.GuiUp:
        from .gui.view_providers import attach_view_provider

        attach_view_provider(obj)
        source.ViewObject.Visibility = False
    doc.recompute()
    return obj


__all__ = ["ANCHORS", "SIZE_NAMES", "VERSION", "Resizable", "ResizeError", "make_resizable"]
