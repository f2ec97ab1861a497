"""The Resizable's view provider: its icon, the slab boxes, and the task panel on double-click.

The slabs are drawn as translucent boxes around the part (yellow, as in the paper's Figure 5),
from the App object's ``SlabBoxes``/``SlabFlags``, under the object's own transform, so they
follow its placement. They are unpickable, so they never get in the way of selecting the part.
"""

import FreeCADGui as Gui
from pivy import coin

from . import icon_path

#: ``ShowSlabs`` values, in the order SAR_ToggleSlabs cycles through them.
SLAB_MODES = ("None", "X", "Y", "Z", "All")
SLAB_YELLOW = (1.0, 0.82, 0.0)
#: Slabs that do not stretch (short runs, switched off) are drawn grey and fainter.
SLAB_GREY = (0.55, 0.55, 0.55)
EDGE_DARKEN = 0.7


def add_slab_view_properties(vobj):
    vobj.addProperty("App::PropertyEnumeration", "ShowSlabs", "Slabs",
                     "Whose slabs to show as translucent boxes around the part: none, one axis "
                     "(X width, Y depth, Z height) or all")
    vobj.ShowSlabs = list(SLAB_MODES)
    vobj.ShowSlabs = "None"
    vobj.addProperty("App::PropertyColor", "SlabColor", "Slabs", "Colour of the slabs that stretch")
    vobj.SlabColor = SLAB_YELLOW
    vobj.addProperty("App::PropertyPercent", "SlabTransparency", "Slabs",
                     "Transparency of the slab boxes, percent")
    vobj.SlabTransparency = 65


def attach_view_provider(obj):
    """Give a Resizable its view provider (GUI only)."""
    ViewProviderResizable(obj.ViewObject)


class ViewProviderResizable:
    """View provider proxy. Stateless: the coin nodes are rebuilt from the object."""

    def __init__(self, vobj):
        vobj.Proxy = self
        add_slab_view_properties(vobj)

    def attach(self, vobj):
        self.object = vobj.Object
        self.slab_root = coin.SoSeparator()
        self.slab_root.setName("SARSlabs")
        vobj.RootNode.addChild(self.slab_root)

    def dumps(self):
        return None

    def loads(self, state):
        return None

    __getstate__ = dumps
    __setstate__ = loads

    def getIcon(self):
        return icon_path("Resizable")

    def claimChildren(self):
        source = getattr(self.object, "Source", None) if hasattr(self, "object") else None
        return [source] if source is not None else []

    def updateData(self, obj, prop):
        if prop in ("SlabBoxes", "SlabFlags"):
            self.redraw(obj.ViewObject)

    def onChanged(self, vobj, prop):
        if prop in ("ShowSlabs", "SlabColor", "SlabTransparency"):
            self.redraw(vobj)

    def redraw(self, vobj):
        root = getattr(self, "slab_root", None)
        if root is None or not hasattr(vobj, "ShowSlabs"):
            return
        root.removeAllChildren()
        obj = vobj.Object
        mode = vobj.ShowSlabs
        if mode == "None" or not hasattr(obj, "SlabBoxes"):
            return
        color = tuple(vobj.SlabColor)[:3]
        transparency = vobj.SlabTransparency / 100.0
        root.addChild(_frame_node(obj))
        root.addChild(slab_nodes(obj.SlabBoxes, obj.SlabFlags, mode, color, transparency))

    # -- a quick preview while a solid's slider is dragged (the exact solid comes on release) --
    def show_preview(self, vobj, points, faces, corners, flags):
        """Show a resized tessellation instead of the shape, and these slab boxes.

        Parameters
        ----------
        points : (n, 3) float
        faces : (m, 3) int
        corners, flags
            As the object's SlabBoxes and SlabFlags.
        """
        root = vobj.RootNode
        if getattr(self, "preview", None) is None:
            self.preview = coin.SoSeparator()
            hints = coin.SoShapeHints()
            hints.vertexOrdering = coin.SoShapeHints.COUNTERCLOCKWISE
            hints.creaseAngle = 0.6
            material = coin.SoMaterial()
            material.diffuseColor.setValue(*tuple(getattr(vobj, "ShapeColor", (0.8, 0.8, 0.8)))[:3])
            self.preview_points = coin.SoCoordinate3()
            surface = coin.SoIndexedFaceSet()
            index = [int(v) for row in faces for v in (row[0], row[1], row[2], -1)]
            surface.coordIndex.setValues(0, len(index), index)
            for node in (hints, material, self.preview_points, surface):
                self.preview.addChild(node)
            self.hidden_modes = _display_switch(root)
            self.shown_mode = self.hidden_modes.whichChild.getValue() if self.hidden_modes else None
            if self.hidden_modes is not None:
                self.hidden_modes.whichChild = -1  # hide the stale exact shape meanwhile
            root.addChild(self.preview)
        self.preview_points.point.setValues(0, len(points), [tuple(map(float, p)) for p in points])
        mode = vobj.ShowSlabs
        if self.slab_root is not None:
            self.slab_root.removeAllChildren()
            if mode != "None":
                self.slab_root.addChild(_frame_node(vobj.Object))
                self.slab_root.addChild(slab_nodes(corners, flags, mode, tuple(vobj.SlabColor)[:3],
                                                   vobj.SlabTransparency / 100.0))

    def end_preview(self, vobj):
        """Back to the object's own shape and slabs."""
        if getattr(self, "preview", None) is None:
            return
        vobj.RootNode.removeChild(self.preview)
        if self.hidden_modes is not None:
            self.hidden_modes.whichChild = self.shown_mode
        self.preview = None
        self.redraw(vobj)

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return None  # other edit modes (Transform) stay FreeCAD's
        from .task_panel import ResizeTaskPanel

        self.panel = ResizeTaskPanel(vobj.Object)  # transient: scripts and tests reach it here
        Gui.Control.showDialog(self.panel)
        return True

    def unsetEdit(self, vobj, mode=0):
        if mode != 0:
            return None
        Gui.Control.closeDialog()
        self.panel = None
        return True

    def doubleClicked(self, vobj):
        Gui.ActiveDocument.setEdit(vobj.Object.Name, 0)
        return True

    def setupContextMenu(self, vobj, menu):
        action = menu.addAction("Resize interactively...")
        action.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object.Name, 0))

    # No onDelete: the App side shows the source again when a Resizable is deleted, whichever
    # way (Delete key, a script's removeObject, an undo), see resizable.show_source.


def _frame_node(obj):
    """A transform turning the slab boxes from the analysis frame into the object's."""
    node = coin.SoTransform()
    placement = getattr(obj, "SlabFrame", None)
    if placement is not None:
        node.rotation.setValue(*placement.Rotation.Q)
    return node


def _display_switch(root):
    """The view provider's display-mode switch among the root's children (None if absent)."""
    for k in range(root.getNumChildren()):
        child = root.getChild(k)
        if child.isOfType(coin.SoSwitch.getClassTypeId()):
            return child
    return None


def slab_nodes(corners, flags, mode, color, transparency):
    """Coin nodes of the slab boxes to show.

    Parameters
    ----------
    corners : list of FreeCAD.Vector
        Min and max corner of each box, one after the other.
    flags : list of int
        axis * 4 + state per box (see :mod:`SARWorkbench.freecad.resizable`).
    mode : str
        One of ``SLAB_MODES`` except "None".
    color : (3,) float
    transparency : float
        0 opaque .. 1 invisible.
    """
    root = coin.SoSeparator()
    pick = coin.SoPickStyle()
    pick.style = coin.SoPickStyle.UNPICKABLE
    root.addChild(pick)
    light = coin.SoLightModel()
    light.model = coin.SoLightModel.BASE_COLOR
    root.addChild(light)
    for k, flag in enumerate(flags):
        axis, state = divmod(int(flag), 4)
        if mode != "All" and mode != "XYZ"[axis]:
            continue
        lo, hi = corners[2 * k], corners[2 * k + 1]
        active = state == 0
        fill = color if active else SLAB_GREY
        alpha = transparency if active else min(1.0, transparency + 0.6 * (1.0 - transparency))
        root.addChild(_box(lo, hi, fill, alpha))
    return root


def _box(lo, hi, fill, transparency):
    box = coin.SoSeparator()
    move = coin.SoTranslation()
    move.translation.setValue((lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2)
    box.addChild(move)
    cube = coin.SoCube()
    cube.width.setValue(max(hi.x - lo.x, 1e-6))
    cube.height.setValue(max(hi.y - lo.y, 1e-6))
    cube.depth.setValue(max(hi.z - lo.z, 1e-6))
    material = coin.SoMaterial()
    material.diffuseColor.setValue(*fill)
    material.transparency.setValue(transparency)
    box.addChild(material)
    box.addChild(cube)
    edges = coin.SoSeparator()
    style = coin.SoDrawStyle()
    style.style = coin.SoDrawStyle.LINES
    style.lineWidth = 2
    edge_material = coin.SoMaterial()
    edge_material.diffuseColor.setValue(*(c * EDGE_DARKEN for c in fill))
    edges.addChild(style)
    edges.addChild(edge_material)
    edges.addChild(cube)
    box.addChild(edges)
    return box


def next_slab_mode(mode):
    """The ShowSlabs value after this one, cycling None -> X -> Y -> Z -> All -> None."""
    index = SLAB_MODES.index(mode) if mode in SLAB_MODES else 0
    return SLAB_MODES[(index + 1) % len(SLAB_MODES)]


__all__ = ["SLAB_MODES", "ViewProviderResizable", "attach_view_provider", "next_slab_mode",
           "slab_nodes"]
