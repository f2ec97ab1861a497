"""The Resizable's view provider: its icon, the slab boxes, and the task panel on double-click.

The slabs are drawn as translucent boxes around the part, from the App object's ``SlabBoxes``,
``SlabFlags`` and ``SlabDensities``, under the object's own transform, so they follow its
placement. Each slab that stretches is coloured by how much it stretches compared with naive
scaling of its axis (the stretch density, :func:`density_color`); slabs that keep their size
are grey. The boxes hang under their own switch, off while the object is hidden, so a hidden
Resizable draws nothing and Fit All ignores it. They are unpickable, so they never get in the
way of selecting the part.

A refused size shows in the status bar (one line) and in the tree (the icon gets a warning mark).
"""

import FreeCADGui as Gui
from pivy import coin

from . import icon_path

#: ``ShowSlabs`` values, in the order SAR_ToggleSlabs cycles through them.
SLAB_MODES = ("None", "X", "Y", "Z", "All")
#: Slabs that do not stretch (short runs, switched off) are drawn grey and fainter.
SLAB_GREY = (0.55, 0.55, 0.55)
EDGE_DARKEN = 0.7
#: The stretch-density scale: a slab that keeps its size (0), one that stretches like naive
#: scaling of its axis (1, the slab colour, yellow by default), and one that takes
#: ``DENSITY_HIGH`` times that or more (red).
DENSITY_KEEPS = (0.45, 0.72, 1.0)
DENSITY_HIGH_COLOR = (0.86, 0.12, 0.1)
DENSITY_HIGH = 3.0
#: How long a refusal stays in the status bar, and how long after the recompute it is shown, ms.
STATUS_BAR_MS = 15000
STATUS_BAR_DELAY_MS = 100

_VIEW_PROPERTIES = ("ShowSlabs", "SlabColor", "SlabTransparency")
#: The source's ghost: grey, mostly transparent, drawn over the result.
GHOST_COLOR = (0.45, 0.45, 0.5)
GHOST_TRANSPARENCY = 0.75


#: The refusal line the status bar holds now: ``{"text": str, "until": monotonic s}``.
_HELD_LINE = {}


def _hold_status_line(bar, text):
    """Show ``text`` in the status bar for ``STATUS_BAR_MS``, put back whenever FreeCAD's own
    flash of the Report view's warning (a queued event, late on a busy machine) replaces it.
    A newer refusal takes the place of the one held."""
    import time

    from PySide import QtCore

    first = not _HELD_LINE
    _HELD_LINE.update(text=text, until=time.monotonic() + STATUS_BAR_MS / 1000.0)

    def show():
        if not _HELD_LINE:
            return  # released: another line took its place (show_status_line)
        left = int((_HELD_LINE["until"] - time.monotonic()) * 1000)
        if left > 0 and bar.currentMessage() != _HELD_LINE["text"]:
            bar.showMessage(_HELD_LINE["text"], left)

    def changed(message):
        if not _HELD_LINE:
            bar.messageChanged.disconnect(changed)
            return
        if time.monotonic() >= _HELD_LINE["until"]:
            _HELD_LINE.clear()
            bar.messageChanged.disconnect(changed)
        elif message != _HELD_LINE["text"]:
            QtCore.QTimer.singleShot(STATUS_BAR_DELAY_MS, show)

    if first:
        bar.messageChanged.connect(changed)
    QtCore.QTimer.singleShot(STATUS_BAR_DELAY_MS, show)


def show_status_line(text, ms=STATUS_BAR_MS):
    """Show a line in the status bar in place of any refusal held there."""
    window = Gui.getMainWindow()
    if window is None:
        return
    _HELD_LINE.clear()  # a held refusal stops coming back (its handler disconnects itself)
    window.statusBar().showMessage(text, ms)


def add_slab_view_properties(vobj):
    from ..preferences import slab_color
    from ..translate import QT_TRANSLATE_NOOP

    if "ShowSlabs" in vobj.PropertiesList:
        add_ghost_view_property(vobj)  # saved before the ghost was
        return  # a revived object's view (see SARWorkbench.freecad.revive) keeps its own
    vobj.addProperty("App::PropertyEnumeration", "ShowSlabs", "Slabs",
                     QT_TRANSLATE_NOOP("App::Property", "Whose slabs to show as translucent boxes "
                                                        "around the part: none, one axis (X width, "
                                                        "Y depth, Z height) or all"))
    vobj.ShowSlabs = list(SLAB_MODES)
    vobj.ShowSlabs = "None"
    vobj.addProperty("App::PropertyColor", "SlabColor", "Slabs",
                     QT_TRANSLATE_NOOP("App::Property", "Colour of a slab that stretches like naive "
                                                        "scaling of its axis (stretch density 1); "
                                                        "slabs that stretch less are bluer, more are "
                                                        "redder"))
    vobj.SlabColor = slab_color()
    vobj.addProperty("App::PropertyPercent", "SlabTransparency", "Slabs",
                     QT_TRANSLATE_NOOP("App::Property", "Transparency of the slab boxes, percent"))
    vobj.SlabTransparency = 65
    add_ghost_view_property(vobj)


def add_ghost_view_property(vobj):
    from ..translate import QT_TRANSLATE_NOOP

    if "ShowSource" in vobj.PropertiesList:
        return
    vobj.addProperty("App::PropertyBool", "ShowSource", "Slabs",
                     QT_TRANSLATE_NOOP("App::Property", "Show the source as a grey ghost where it "
                                                        "stands, over the result, to compare them"))
    vobj.ShowSource = False


def attach_view_provider(obj):
    """Give a Resizable its view provider (GUI only), and its parts' colours."""
    ViewProviderResizable(obj.ViewObject)
    apply_part_colours(obj)


def density_color(density, naive=(1.0, 0.82, 0.0)):
    """The colour of a slab that stretches ``density`` times as much as naive scaling would.

    Parameters
    ----------
    density : float
        ratio * extent / length (:func:`SARWorkbench.freecad.display.stretch_density`).
    naive : (3,) float
        The colour at density 1 (the SlabColor).

    Returns
    -------
    (3,) float
        DENSITY_KEEPS at 0, ``naive`` at 1, DENSITY_HIGH_COLOR at DENSITY_HIGH and beyond,
        linear in between.
    """
    d = max(0.0, float(density))
    if d <= 1.0:
        a, b, t = DENSITY_KEEPS, naive, d
    else:
        a, b, t = naive, DENSITY_HIGH_COLOR, min(1.0, (d - 1.0) / (DENSITY_HIGH - 1.0))
    return tuple(x + (y - x) * t for x, y in zip(a, b))


class StatelessViewProvider:
    """A view provider proxy that saves nothing: what it draws is rebuilt from the object."""

    def dumps(self):
        return None

    def loads(self, state):
        return None

    __getstate__ = dumps
    __setstate__ = loads


class ViewProviderResizable(StatelessViewProvider):
    """View provider proxy. Stateless: the coin nodes are rebuilt from the object."""

    def __init__(self, vobj):
        vobj.Proxy = self
        add_slab_view_properties(vobj)

    def attach(self, vobj):
        self.object = vobj.Object
        self.slab_switch = coin.SoSwitch()
        self.slab_switch.setName("SARSlabSwitch")
        self.slab_root = coin.SoSeparator()
        self.slab_root.setName("SARSlabs")
        self.slab_switch.addChild(self.slab_root)
        vobj.RootNode.addChild(self.slab_switch)
        self.ghost_root = coin.SoSeparator()
        self.ghost_root.setName("SARGhost")
        self.slab_switch.addChild(self.ghost_root)
        self._show_switch(vobj)

    def getIcon(self):
        obj = getattr(self, "object", None)
        refused = obj is not None and str(getattr(obj, "Status", "")).startswith(("Refused", "Failed"))
        return icon_path("ResizableRefused" if refused else "Resizable")

    def claimChildren(self):
        obj = getattr(self, "object", None)
        if obj is None:
            return []
        source = getattr(obj, "Source", None)
        if source is not None:
            return [source]
        return [o for o in (getattr(obj, "Sources", None) or []) if o is not None]

    def updateData(self, obj, prop):
        if prop in ("SlabBoxes", "SlabFlags", "SlabDensities"):
            self.redraw(obj.ViewObject)
        elif prop == "SourceSize" and getattr(obj.ViewObject, "ShowSource", False):
            self.draw_ghost(obj.ViewObject)  # a new analysis: a new source
        elif prop == "Status":
            self._status_changed(obj)
        elif prop == "Shape" and len(getattr(obj, "PartNames", []) or []) > 1:
            apply_part_colours(obj)

    def onChanged(self, vobj, prop):
        if prop in _VIEW_PROPERTIES:
            self.redraw(vobj)
        elif prop == "ShowSource":
            self.draw_ghost(vobj)
        elif prop == "Visibility":
            self._show_switch(vobj)
            self.redraw(vobj)
            self.draw_ghost(vobj)

    def _show_switch(self, vobj):
        switch = getattr(self, "slab_switch", None)
        if switch is not None:
            # -3: all children (the slabs and the ghost); -1: nothing drawn, nothing fitted
            switch.whichChild = -3 if slabs_visible(vobj) else -1

    def draw_ghost(self, vobj):
        """The source's tessellation, grey and translucent, where the source stands in the
        Resizable's frame; unpickable. Drawn while ShowSource is on."""
        root = getattr(self, "ghost_root", None)
        if root is None or not hasattr(vobj, "ShowSource"):
            return
        root.removeAllChildren()
        self._show_switch(vobj)
        if not vobj.ShowSource:
            return
        obj = vobj.Object
        try:
            cache = obj.Proxy.analysis(obj)
            mesh = cache.preview_mesh() if cache.shape_analysis is not None else cache.analysis.mesh
        except Exception:  # noqa: BLE001 -- no analysis (a refused source): nothing to show
            return
        pick = coin.SoPickStyle()
        pick.style = coin.SoPickStyle.UNPICKABLE
        material = coin.SoMaterial()
        material.diffuseColor.setValue(*GHOST_COLOR)
        material.transparency.setValue(GHOST_TRANSPARENCY)
        points = coin.SoCoordinate3()
        points.point.setValues(0, len(mesh.vertices), [tuple(map(float, p)) for p in mesh.vertices])
        surface = coin.SoIndexedFaceSet()
        index = [int(v) for row in mesh.faces for v in (row[0], row[1], row[2], -1)]
        surface.coordIndex.setValues(0, len(index), index)
        for node in (pick, material, points, surface):
            root.addChild(node)

    def _status_changed(self, obj):
        status = str(obj.Status)
        refused = status.startswith(("Refused", "Failed"))
        if refused:
            window = Gui.getMainWindow()
            if window is not None:
                _hold_status_line(window.statusBar(), f"{obj.Label}: {status}")
        if refused != getattr(self, "_was_refused", False):
            self._was_refused = refused
            vobj = obj.ViewObject
            if vobj is not None and hasattr(vobj, "signalChangeIcon"):
                vobj.signalChangeIcon()

    def redraw(self, vobj):
        root = getattr(self, "slab_root", None)
        if root is None or not all(hasattr(vobj, p) for p in _VIEW_PROPERTIES):
            return  # attached before its properties were restored: drawn when they are
        root.removeAllChildren()
        obj = vobj.Object
        mode = vobj.ShowSlabs
        self._show_switch(vobj)
        if mode == "None" or not slabs_visible(vobj) or not hasattr(obj, "SlabBoxes"):
            return
        root.addChild(_frame_node(obj))
        root.addChild(slab_nodes(obj.SlabBoxes, obj.SlabFlags, mode, tuple(vobj.SlabColor)[:3],
                                 vobj.SlabTransparency / 100.0, getattr(obj, "SlabDensities", None)))

    # -- a quick preview while a solid's slider is dragged (the exact solid comes on release) --
    def show_preview(self, vobj, points, faces, corners, flags, densities=None):
        """Show a resized tessellation instead of the shape, and these slab boxes.

        Parameters
        ----------
        points : (n, 3) float
        faces : (m, 3) int
        corners, flags, densities
            As the object's SlabBoxes, SlabFlags and SlabDensities.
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
                                                   vobj.SlabTransparency / 100.0, densities))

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
        from ..translate import translate

        action = menu.addAction(translate("SARWorkbench", "Resize interactively..."))
        action.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object.Name, 0))

    def onDelete(self, vobj, subelements):
        """Deleting a Resizable in the GUI deletes its container of resized parts with it (they
        are its result, nothing else drives them). The App side shows the source again, whichever
        way it is deleted (see resizable.show_source)."""
        obj = vobj.Object
        container = getattr(obj, "PartsContainer", None)
        if container is not None and not subelements:
            doc = obj.Document
            children = [c.Name for c in container.Group]
            name = container.Name
            obj.PartsContainer = None
            for child in children:
                if doc.getObject(child) is not None:
                    doc.removeObject(child)
            doc.removeObject(name)
        return True


def slabs_visible(vobj):
    """Whether a Resizable's slab boxes may be drawn: it is shown, or (hidden by design) it
    drives a container of resized parts that is shown, whose slabs they are."""
    if vobj.Visibility:
        return True
    container = getattr(vobj.Object, "PartsContainer", None)
    view = getattr(container, "ViewObject", None) if container is not None else None
    return bool(view is not None and view.Visibility)


def driver_of(obj):
    """The Resizable a selected object stands for: itself, or the one driving a container of
    resized parts or one of its parts (None for anything else)."""
    if obj is None:
        return None
    if hasattr(obj, "SlabBoxes") and hasattr(obj, "Source"):
        return obj
    driver = getattr(obj, "Resizable", None)
    if driver is not None and hasattr(driver, "SlabBoxes"):
        return driver
    for child in getattr(obj, "Group", None) or []:  # a container of resized parts
        driver = getattr(child, "Resizable", None)
        container = getattr(driver, "PartsContainer", None)
        if container is not None and container.Name == obj.Name:
            return driver
    return None


class ViewProviderResizedPart(StatelessViewProvider):
    """View provider proxy of one part of a container result: FreeCAD draws a Python feature
    only once it has one. Its icon is the Resizable's; the tree shows it under its container."""

    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        self.object = vobj.Object

    def getIcon(self):
        return icon_path("Resizable")


def apply_part_colours(obj):
    """A Resizable of several parts shows each part in its own colour (DiffuseColor per face)."""
    names = list(getattr(obj, "PartNames", []) or [])
    vobj = getattr(obj, "ViewObject", None)
    if len(names) < 2 or vobj is None or not hasattr(vobj, "DiffuseColor") or not hasattr(obj, "Parts"):
        return
    counts = list(getattr(obj, "PartSolids", []) or [])
    solids = obj.Shape.Solids
    parts = list(obj.Parts)
    if len(counts) != len(parts) or sum(counts) != len(solids):
        return
    colours, start = [], 0
    for part, count in zip(parts, counts):
        faces = sum(len(s.Faces) for s in solids[start:start + count])
        start += count
        view = getattr(part, "ViewObject", None)
        own = list(getattr(view, "DiffuseColor", []) or []) if view is not None else []
        if len(own) == faces:
            colours.extend(own)
        else:
            colour = tuple(getattr(view, "ShapeColor", (0.8, 0.8, 0.8))) if view is not None else (0.8, 0.8, 0.8)
            colours.extend([colour] * faces)
    if colours and len(colours) == len(obj.Shape.Faces) and list(vobj.DiffuseColor) != colours:
        vobj.DiffuseColor = colours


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
        if child.isOfType(coin.SoSwitch.getClassTypeId()) and child.getName() != "SARSlabSwitch":
            return child
    return None


def slab_nodes(corners, flags, mode, color, transparency, densities=None):
    """Coin nodes of the slab boxes to show.

    Parameters
    ----------
    corners : list of FreeCAD.Vector
        Min and max corner of each box, one after the other.
    flags : list of int
        axis * 4 + state per box (see :mod:`SARWorkbench.freecad.display`).
    mode : str
        One of ``SLAB_MODES`` except "None".
    color : (3,) float
        The colour of stretch density 1 (like naive scaling).
    transparency : float
        0 opaque .. 1 invisible.
    densities : list of float, optional
        Stretch density of each box's slab; without them every active slab is ``color``.
    """
    root = coin.SoSeparator()
    pick = coin.SoPickStyle()
    pick.style = coin.SoPickStyle.UNPICKABLE
    root.addChild(pick)
    light = coin.SoLightModel()
    light.model = coin.SoLightModel.BASE_COLOR
    root.addChild(light)
    densities = list(densities) if densities is not None and len(densities) == len(flags) else None
    for k, flag in enumerate(flags):
        axis, state = divmod(int(flag), 4)
        if mode != "All" and mode != "XYZ"[axis]:
            continue
        lo, hi = corners[2 * k], corners[2 * k + 1]
        active = state == 0
        if not active:
            fill = SLAB_GREY
        else:
            fill = density_color(densities[k], color) if densities is not None else color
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


__all__ = ["SLAB_MODES", "ViewProviderResizable", "ViewProviderResizedPart", "apply_part_colours",
           "attach_view_provider",
           "density_color", "next_slab_mode", "slab_nodes"]
