"""The task panel a double-click on a Resizable opens: sizes that resize live, the slabs, the
analysis parameters.

Everything goes through the object's properties, so what the panel does is what a script or the
property editor does; the panel only adds widgets and one transaction (OK keeps, Cancel undoes).
A slider drag sets the size and asks for a recompute on the next turn of the event loop, so
events pile into one recompute when the part takes longer than a mouse move.
"""

import FreeCAD
import FreeCADGui as Gui
from PySide import QtCore, QtGui

try:
    from PySide import QtWidgets
except ImportError:  # FreeCAD 0.20's PySide shim keeps the widgets in QtGui
    QtWidgets = QtGui

from ..resizable import MAX_NAMES, MIN_NAMES, SIZE_NAMES, SLAB_NAMES, disabled_slabs
from .view_providers import SLAB_MODES

#: Slider steps across each size's range.
SLIDER_STEPS = 1000
#: The sliders reach from just above the minimum to this many times the source's size.
SLIDER_MAX_FACTOR = 3.0
#: How far above the minimum a slider starts, as a share of the source's size (the minimum
#: itself is refused).
SLIDER_MIN_MARGIN = 0.005


class ResizeTaskPanel:
    """Width/Depth/Height spin boxes and sliders, slab display and analysis parameters."""

    def __init__(self, obj):
        self.obj = obj
        self.pending = {}  # sizes previewed while a solid's slider is down
        self.doc = obj.Document
        self.doc.openTransaction(f"Resize {obj.Label}")
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.timeout.connect(self.recompute)
        self.form = QtWidgets.QWidget()
        self.form.setWindowTitle(f"Resize {obj.Label}")
        layout = QtWidgets.QVBoxLayout(self.form)
        layout.addWidget(self._size_group())
        layout.addWidget(self._slab_group())
        layout.addWidget(self._analysis_group())
        self.status = QtWidgets.QLabel()
        self.status.setWordWrap(True)
        layout.addWidget(self.status)
        layout.addStretch(1)
        self.refresh()

    # -- widgets ---------------------------------------------------------------------------
    def _size_group(self):
        group = QtWidgets.QGroupBox("Size")
        grid = QtWidgets.QGridLayout(group)
        bound = {path for path, _ in (self.obj.ExpressionEngine or [])}
        self.spins, self.sliders = {}, {}
        for row, name in enumerate(SIZE_NAMES):
            spin = QtWidgets.QDoubleSpinBox()
            spin.setDecimals(2)
            spin.setSuffix(" mm")
            spin.setKeyboardTracking(False)
            spin.setToolTip(self.obj.getDocumentationOfProperty(name))
            slider = QtWidgets.QSlider(QtCore.Qt.Horizontal)
            slider.setRange(0, SLIDER_STEPS)
            slider.setToolTip(f"Drag to resize {name.lower()} live")
            spin.valueChanged.connect(lambda value, n=name: self.on_spin(n, value))
            slider.valueChanged.connect(lambda step, n=name: self.on_slider(n, step))
            slider.sliderReleased.connect(self.on_release)
            if name in bound:
                tip = f"{name} follows an expression; edit it in the property editor"
                for widget in (spin, slider):
                    widget.setEnabled(False)
                    widget.setToolTip(tip)
            grid.addWidget(QtWidgets.QLabel(name), 2 * row, 0)
            grid.addWidget(spin, 2 * row, 1)
            grid.addWidget(slider, 2 * row + 1, 0, 1, 2)
            self.spins[name], self.sliders[name] = spin, slider
        self.anchor = QtWidgets.QComboBox()
        self.anchor.addItems(self.obj.getEnumerationsOfProperty("Anchor"))
        self.anchor.setToolTip(self.obj.getDocumentationOfProperty("Anchor"))
        self.anchor.currentTextChanged.connect(lambda text: self.set_property("Anchor", text))
        grid.addWidget(QtWidgets.QLabel("Anchor"), 6, 0)
        grid.addWidget(self.anchor, 6, 1)
        return group

    def _slab_group(self):
        group = QtWidgets.QGroupBox("Slabs")
        layout = QtWidgets.QVBoxLayout(group)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(QtWidgets.QLabel("Show"))
        self.show_slabs = QtWidgets.QComboBox()
        self.show_slabs.addItems(list(SLAB_MODES))
        self.show_slabs.setToolTip("Which axis' slabs to show as yellow boxes around the part")
        self.show_slabs.currentTextChanged.connect(self.on_show_slabs)
        row.addWidget(self.show_slabs)
        layout.addLayout(row)
        self.slab_list = QtWidgets.QListWidget()
        self.slab_list.setToolTip("Untick a slab to switch it off (it keeps its size); grey "
                                  "slabs are short runs that keep their size anyway")
        self.slab_list.itemChanged.connect(self.on_slab_ticked)
        layout.addWidget(self.slab_list)
        return group

    def _analysis_group(self):
        group = QtWidgets.QGroupBox("Analysis")
        grid = QtWidgets.QGridLayout(group)
        self.epsilon = self._parameter_spin("Epsilon", 0.0, 0.5, 0.005, 3)
        self.short_run = self._parameter_spin("ShortRun", 0.0, 1.0, 0.05, 2)
        grid.addWidget(QtWidgets.QLabel("Epsilon"), 0, 0)
        grid.addWidget(self.epsilon, 0, 1)
        grid.addWidget(QtWidgets.QLabel("Short run"), 1, 0)
        grid.addWidget(self.short_run, 1, 1)
        self.frame = QtWidgets.QComboBox()
        if hasattr(self.obj, "Frame"):
            self.frame.addItems(self.obj.getEnumerationsOfProperty("Frame"))
            self.frame.setToolTip(self.obj.getDocumentationOfProperty("Frame"))
            self.frame.currentTextChanged.connect(lambda text: self.set_property("Frame", text))
            grid.addWidget(QtWidgets.QLabel("Frame"), 2, 0)
            grid.addWidget(self.frame, 2, 1)
        return group

    def _parameter_spin(self, name, low, high, step, decimals):
        spin = QtWidgets.QDoubleSpinBox()
        spin.setRange(low, high)
        spin.setSingleStep(step)
        spin.setDecimals(decimals)
        spin.setKeyboardTracking(False)
        spin.setToolTip(self.obj.getDocumentationOfProperty(name))
        spin.valueChanged.connect(lambda value, n=name: self.set_property(n, value))
        return spin

    # -- reactions -------------------------------------------------------------------------
    def slider_range(self, name):
        """(low, high) mm of a size's slider."""
        i = SIZE_NAMES.index(name)
        extent = float(self.obj.SourceSize[i]) or 1.0
        low = float(getattr(self.obj, MIN_NAMES[i]).Value) + SLIDER_MIN_MARGIN * extent
        high = float(getattr(self.obj, MAX_NAMES[i]).Value) or SLIDER_MAX_FACTOR * extent
        high = max(high, low + 1e-6, float(getattr(self.obj, name).Value))
        return low, high

    def on_spin(self, name, value):
        if self._updating:
            return
        self.set_property(name, value)
        self._sync_slider(name, value)

    def on_slider(self, name, step):
        if self._updating:
            return
        low, high = self.slider_range(name)
        value = low + (high - low) * step / SLIDER_STEPS
        self._updating = True
        self.spins[name].setValue(value)
        self._updating = False
        if self.is_solid and self.sliders[name].isSliderDown() and self.preview(name, value):
            return  # the exact solid is made when the slider is let go
        self.set_property(name, value)

    @property
    def is_solid(self):
        return not self.obj.isDerivedFrom("Mesh::Feature")

    def preview(self, name, value):
        """While a solid's slider is dragged: its tessellation resized (a few ms) instead of the
        exact solid (up to seconds). Returns False when no preview can be shown."""
        from ...core import ResizeError, resize
        from ...core.resize import axis_maps
        from ..resizable import frame_bounds, mapped_bounds, slab_boxes

        vobj = self.obj.ViewObject
        if vobj is None or not hasattr(vobj.Proxy, "show_preview"):
            return False
        self.pending[name] = value
        try:
            cache = self.obj.Proxy.analysis(self.obj)
            override = [None, None, None]
            override[SIZE_NAMES.index(name)] = value
            sizes = cache.sizes(self.obj, override)
            anchor = self.obj.Anchor.lower()
            maps = axis_maps(cache.analysis, sizes, anchor)
            mesh = cache.analysis.mesh
            moved = resize(mesh, cache.analysis, sizes, anchor=anchor, uv="off").vertices
        except ResizeError:
            return False
        bounds = mapped_bounds(maps,
                               frame_bounds(mesh.vertices, cache.analysis.frame))
        corners, flags = slab_boxes(maps, bounds,
                                    disabled_slabs(self.obj.DisabledSlabs))
        vobj.Proxy.show_preview(vobj, moved, mesh.faces,
                                [FreeCAD.Vector(*p) for pair in corners for p in pair], flags)
        return True

    def on_release(self):
        vobj = self.obj.ViewObject
        if vobj is not None and hasattr(vobj.Proxy, "end_preview"):
            vobj.Proxy.end_preview(vobj)
        pending, self.pending = self.pending, {}
        for name, value in pending.items():
            setattr(self.obj, name, value)
        self.recompute()

    def set_property(self, name, value):
        if getattr(self, "_updating", False):
            return
        current = getattr(self.obj, name)
        if getattr(current, "Value", current) == value:
            return
        setattr(self.obj, name, value)
        self.timer.start(0)

    def on_show_slabs(self, mode):
        if not getattr(self, "_updating", False) and self.obj.ViewObject is not None:
            self.obj.ViewObject.ShowSlabs = mode

    def on_slab_ticked(self, item):
        if getattr(self, "_updating", False):
            return
        off = []
        for k in range(self.slab_list.count()):
            entry = self.slab_list.item(k)
            key = entry.data(QtCore.Qt.UserRole)
            if key and entry.checkState() != QtCore.Qt.Checked:
                off.append(key)
        self.obj.DisabledSlabs = off
        self.timer.start(0)

    def recompute(self):
        self.timer.stop()
        self.doc.recompute()
        self.refresh()

    def refresh(self):
        """Show the object's current values."""
        self._updating = True
        try:
            for name in SIZE_NAMES:
                i = SIZE_NAMES.index(name)
                minimum = float(getattr(self.obj, MIN_NAMES[i]).Value)
                can_resize = minimum < float(self.obj.SourceSize[i]) - 1e-9
                spin = self.spins[name]
                spin.setRange(0.0, 1e7)
                spin.setValue(float(getattr(self.obj, name).Value))
                self._sync_slider(name, float(getattr(self.obj, name).Value))
                if not can_resize:
                    self.sliders[name].setEnabled(False)
                    self.sliders[name].setToolTip(f"nothing along {'xyz'[i]} can stretch")
            self.anchor.setCurrentText(self.obj.Anchor)
            self.epsilon.setValue(self.obj.Epsilon)
            self.short_run.setValue(self.obj.ShortRun)
            if hasattr(self.obj, "Frame"):
                self.frame.setCurrentText(self.obj.Frame)
            if self.obj.ViewObject is not None:
                self.show_slabs.setCurrentText(self.obj.ViewObject.ShowSlabs)
            self._fill_slab_list()
            failed = "Invalid" in self.obj.State
            self.status.setText(self.obj.Status)
            self.status.setStyleSheet("color: #b00020" if failed else "")
        finally:
            self._updating = False

    _updating = False

    def _sync_slider(self, name, value):
        low, high = self.slider_range(name)
        step = round((value - low) / (high - low) * SLIDER_STEPS) if high > low else 0
        slider = self.sliders[name]
        was = slider.blockSignals(True)
        slider.setValue(int(min(max(step, 0), SLIDER_STEPS)))
        slider.blockSignals(was)

    def _fill_slab_list(self):
        self.slab_list.clear()
        off = disabled_slabs(self.obj.DisabledSlabs)
        for axis, prop in zip("xyz", SLAB_NAMES):
            for line in getattr(self.obj, prop):
                k = int(line.split(":", 1)[0])
                item = QtWidgets.QListWidgetItem(f"{axis}{line}")
                item.setToolTip(f"{axis}{line}")
                switched_off = k in off.get(axis, ())
                if "short run" in line and not switched_off:
                    item.setFlags(item.flags() & ~QtCore.Qt.ItemIsUserCheckable & ~QtCore.Qt.ItemIsEnabled)
                else:
                    item.setFlags(item.flags() | QtCore.Qt.ItemIsUserCheckable)
                    item.setCheckState(QtCore.Qt.Unchecked if switched_off else QtCore.Qt.Checked)
                    item.setData(QtCore.Qt.UserRole, f"{axis}{k}")
                self.slab_list.addItem(item)

    # -- task dialog protocol --------------------------------------------------------------
    def getStandardButtons(self):
        return int(QtWidgets.QDialogButtonBox.Ok | QtWidgets.QDialogButtonBox.Cancel)

    def accept(self):
        self.timer.stop()
        self.doc.recompute()
        self.doc.commitTransaction()
        Gui.ActiveDocument.resetEdit()
        return True

    def reject(self):
        self.timer.stop()
        self.doc.abortTransaction()
        self.doc.recompute()
        Gui.ActiveDocument.resetEdit()
        return True


__all__ = ["ResizeTaskPanel"]
