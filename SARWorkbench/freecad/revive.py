"""Bring back the workbench's objects in a document saved by a FreeCAD without the workbench.

Such a FreeCAD cannot import the proxies' classes, so it saves their proxies as ``null``: the
objects keep every property (sizes, the analysis, the last result) but nothing computes them any
more, and a later edit would be ignored while Status still said OK. When a document finishes
opening, :func:`revive_document` gives each such object its proxy again (and, in the GUI, its
view provider), migrates it as any restored object, and marks it for the next recompute.
``Init.py`` watches documents for it, importing this module only when one holds such an object.
"""

import FreeCAD

#: What tells a dead Resizable: properties only it has.
RESIZABLE_MARKS = ("SlabBoxes", "SlabFlags", "SourceSize")
#: What tells a dead part of a container result.
RESIZED_PART_MARKS = ("Resizable", "SourcePart")


def is_dead(obj, marks):
    return (obj.TypeId.endswith("Python") and "Proxy" in obj.PropertiesList and obj.Proxy is None
            and all(name in obj.PropertiesList for name in marks))


def dead_objects(doc):
    """(Resizables, resized parts) of the document whose proxies are gone."""
    objects = list(doc.Objects)
    return ([o for o in objects if is_dead(o, RESIZABLE_MARKS)],
            [o for o in objects if is_dead(o, RESIZED_PART_MARKS)])


def revive_document(doc):
    """Give the document's dead Resizables and resized parts their proxies again.

    Returns
    -------
    list of str
        The revived objects' names.
    """
    from .resizable import VERSION, Resizable
    from .resized_parts import VERSION as PART_VERSION, ResizedPart

    resizables, parts = dead_objects(doc)
    for obj, cls, version in [(o, Resizable, VERSION) for o in resizables] + \
                             [(o, ResizedPart, PART_VERSION) for o in parts]:
        proxy = cls.__new__(cls)  # not __init__: the object has its properties
        proxy.version = version
        obj.Proxy = proxy
        proxy.onDocumentRestored(obj)
        obj.touch()
    revived = [o.Name for o in resizables + parts]
    if revived and FreeCAD.GuiUp:
        from PySide import QtCore

        # the GUI document reads its view providers after the App document: attach ours then
        QtCore.QTimer.singleShot(0, lambda: revive_views(doc.Name, revived))
    return revived


def revive_views(doc_name, names):
    """Give revived objects their view providers (GUI only), keeping view properties they have."""
    from .gui.view_providers import ViewProviderResizable, ViewProviderResizedPart, apply_part_colours

    doc = FreeCAD.listDocuments().get(doc_name)
    if doc is None:
        return
    for name in names:
        obj = doc.getObject(name)
        view = getattr(obj, "ViewObject", None) if obj is not None else None
        # a document read without its GuiDocument.xml gives 0 for no proxy, one read with it None
        if view is None or isinstance(view.Proxy, (ViewProviderResizable, ViewProviderResizedPart)):
            continue
        if hasattr(obj, "SlabBoxes"):
            ViewProviderResizable(view)
            apply_part_colours(obj)
        else:
            ViewProviderResizedPart(view)


__all__ = ["dead_objects", "revive_document", "revive_views"]
