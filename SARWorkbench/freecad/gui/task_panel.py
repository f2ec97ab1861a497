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

from ..keys import disabled_slabs
from ..names import MAX_NAMES, MIN_NAMES, SIZE_NAMES, SLAB_NAMES
from ..translate import translate
from .view_providers import DENSITY_HIGH, SLAB_MODES, density_color

#: Colour of the refusal at the panel's top.
REFUSAL_RED = "#b00020"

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
        self.doc.openTransaction(translate("SARWorkbench", "Resize {label}").format(label=obj.Label))
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.timeout.connect(self.recompute)
        self.form = QtWidgets.QWidget()
        self.form.setWindowTitle(translate("SARWorkbench", "Resize {label}").format(label=obj.Label))
        layout = QtWidgets.QVBoxLayout(self.form)
        self.refusal = QtWidgets.QLabel()
        self.refusal.setWordWrap(True)
        self.refusal.setStyleSheet(f"color: {REFUSAL_RED}; font-weight: bold")
        self.refusal.setVisible(False)
        layout.addWidget(self.refusal)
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
        group = QtWidgets.QGroupBox(translate("SARWorkbench", "Size"))
        grid = QtWidgets.QGridLayout(group)
        bound = {path for path, _ in (self.obj.ExpressionEngine or [])}
        self.spins, self.sliders = {}, {}
        for row, name in enumerate(SIZE_NAMES):
            spin = quantity_spin_box()
            spin.setKeyboardTracking(False)
            spin.setToolTip(self.obj.getDocumentationOfProperty(name))
            slider = QtWidgets.QSlider(QtCore.Qt.Horizontal)
            slider.setRange(0, SLIDER_STEPS)
            slider.setToolTip(translate("SARWorkbench", "Drag to resize live"))
            spin.valueChanged.connect(lambda _quantity, n=name, w=spin: self.on_spin(n, spin_value(w)))
            slider.valueChanged.connect(lambda step, n=name: self.on_slider(n, step))
            slider.sliderReleased.connect(self.on_release)
            if name in bound:
                tip = translate("SARWorkbench", "{name} follows an expression; edit it in the "
                                                "property editor").format(name=name)
                for widget in (spin, slider):
                    widget.setEnabled(False)
                    widget.setToolTip(tip)
            grid.addWidget(QtWidgets.QLabel(translate("SARWorkbench", name)), 2 * row, 0)
            grid.addWidget(spin, 2 * row, 1)
            grid.addWidget(slider, 2 * row + 1, 0, 1, 2)
            self.spins[name], self.sliders[name] = spin, slider
        self.anchor = QtWidgets.QComboBox()
        self.anchor.addItems(self.obj.getEnumerationsOfProperty("Anchor"))
        self.anchor.setToolTip(self.obj.getDocumentationOfProperty("Anchor"))
        self.anchor.currentTextChanged.connect(lambda text: self.set_property("Anchor", text))
        grid.addWidget(QtWidgets.QLabel(translate("SARWorkbench", "Anchor")), 6, 0)
        grid.addWidget(self.anchor, 6, 1)
        return group

    def _slab_group(self):
        group = QtWidgets.QGroupBox(translate("SARWorkbench", "Slabs"))
        layout = QtWidgets.QVBoxLayout(group)
        row = QtWidgets.QHBoxLayout()
        row.addWidget(QtWidgets.QLabel(translate("SARWorkbench", "Show")))
        self.show_slabs = QtWidgets.QComboBox()
        self.show_slabs.addItems(list(SLAB_MODES))
        self.show_slabs.setToolTip(translate("SARWorkbench", "Which axis' slabs to show as boxes "
                                                             "around the part"))
        self.show_slabs.currentTextChanged.connect(self.on_show_slabs)
        row.addWidget(self.show_slabs)
        layout.addLayout(row)
        self.legend = density_legend(tuple(getattr(self.obj.ViewObject, "SlabColor", (1.0, 0.82, 0.0)))[:3]
                                     if self.obj.ViewObject is not None else (1.0, 0.82, 0.0))
        layout.addWidget(self.legend)
        self.slab_list = QtWidgets.QListWidget()
        self.slab_list.setToolTip(translate("SARWorkbench", "Untick a slab to switch it off (it "
                                                            "keeps its size); grey slabs are short "
                                                            "runs that keep their size anyway"))
        self.slab_list.itemChanged.connect(self.on_slab_ticked)
        layout.addWidget(self.slab_list)
        return group

    def _analysis_group(self):
        group = QtWidgets.QGroupBox(translate("SARWorkbench", "Analysis"))
        grid = QtWidgets.QGridLayout(group)
        self.epsilon = self._parameter_spin("Epsilon", 0.0, 0.5, 0.005, 3)
        self.short_run = self._parameter_spin("ShortRun", 0.0, 1.0, 0.05, 2)
        grid.addWidget(QtWidgets.QLabel(translate("SARWorkbench", "Epsilon")), 0, 0)
        grid.addWidget(self.epsilon, 0, 1)
        grid.addWidget(QtWidgets.QLabel(translate("SARWorkbench", "Short run")), 1, 0)
        grid.addWidget(self.short_run, 1, 1)
        self.frame = QtWidgets.QComboBox()
        if hasattr(self.obj, "Frame"):
            self.frame.addItems(self.obj.getEnumerationsOfProperty("Frame"))
            self.frame.setToolTip(self.obj.getDocumentationOfProperty("Frame"))
            self.frame.currentTextChanged.connect(lambda text: self.set_property("Frame", text))
            grid.addWidget(QtWidgets.QLabel(translate("SARWorkbench", "Frame")), 2, 0)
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

    def slider_value(self, name, step):
        """The size a slider step stands for, mm: a round number in the user's unit (1 mm steps
        on a 2 m sofa's slider, not 2250.40 mm), within the slider's range."""
        low, high = self.slider_range(name)
        return round_size(low + (high - low) * step / SLIDER_STEPS, (high - low) / SLIDER_STEPS, low, high)

    def on_slider(self, name, step):
        if self._updating:
            return
        value = self.slider_value(name, step)
        self._updating = True
        set_spin_value(self.spins[name], value)
        self._updating = False
        if self.is_solid and self.sliders[name].isSliderDown() and self.preview(name, value):
            return  # the exact solid is made when the slider is let go
        self.set_property(name, value)

    @property
    def is_solid(self):
        return not self.obj.isDerivedFrom("Mesh::Feature")

    def preview(self, name, value):
        """While a solid's slider is dragged: its tessellation resized (a few ms) instead of the
        exact solid (a tenth of a second and more). Returns False when no preview can be shown."""
        from ...core import ResizeError

        vobj = self.obj.ViewObject
        if vobj is None or not hasattr(vobj.Proxy, "show_preview"):
            return False
        self.pending[name] = value
        override = [None, None, None]
        override[SIZE_NAMES.index(name)] = value
        try:
            cache = self.obj.Proxy.analysis(self.obj)
            points, faces, (corners, flags, densities) = cache.preview(self.obj, override)
        except ResizeError:
            return False
        vobj.Proxy.show_preview(vobj, points, faces, [FreeCAD.Vector(*p) for pair in corners for p in pair],
                                flags, densities)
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
                set_spin_value(spin, float(getattr(self.obj, name).Value))
                self._sync_slider(name, float(getattr(self.obj, name).Value))
                if not can_resize:
                    self.sliders[name].setEnabled(False)
                    self.sliders[name].setToolTip(translate("SARWorkbench", "nothing along this axis "
                                                                            "can stretch"))
            self.anchor.setCurrentText(self.obj.Anchor)
            self.epsilon.setValue(self.obj.Epsilon)
            self.short_run.setValue(self.obj.ShortRun)
            if hasattr(self.obj, "Frame"):
                self.frame.setCurrentText(self.obj.Frame)
            if self.obj.ViewObject is not None:
                self.show_slabs.setCurrentText(self.obj.ViewObject.ShowSlabs)
            self._fill_slab_list()
            refused = str(self.obj.Status).startswith("Refused")
            failed = "Invalid" in self.obj.State or str(self.obj.Status).startswith("Failed")
            self.refusal.setText(refusal_text(self.obj) if refused else "")
            self.refusal.setVisible(refused)
            self.status.setText(self.obj.Status)
            self.status.setStyleSheet(f"color: {REFUSAL_RED}" if failed or refused else "")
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


def quantity_spin_box():
    """FreeCAD's own length spin box: it shows the value in the user's unit schema (mm,
    inches, ...), as the property editor does."""
    spin = Gui.UiLoader().createWidget("Gui::QuantitySpinBox")
    spin.setProperty("unit", "mm")
    spin.setProperty("minimum", 0.0)
    spin.setProperty("maximum", 1e7)
    return spin


def spin_value(spin):
    """A quantity spin box's value in mm."""
    return float(spin.property("rawValue"))


def set_spin_value(spin, value_mm):
    spin.setProperty("rawValue", float(value_mm))


def round_size(value_mm, step_mm, low_mm, high_mm):
    """``value_mm`` rounded to the power of ten (in the user's unit) at or below ``step_mm``,
    kept within [low_mm, high_mm] (rounded inwards at the ends)."""
    import math

    from ..wording import user_unit

    _, per_mm = user_unit(value_mm)
    if step_mm <= 0:
        return value_mm
    quantum = 10.0 ** math.floor(math.log10(step_mm * per_mm)) / per_mm
    value = round(value_mm / quantum) * quantum
    if value < low_mm:
        value = math.ceil(low_mm / quantum) * quantum
    if value > high_mm:
        value = math.floor(high_mm / quantum) * quantum
    return float(min(max(value, low_mm), high_mm))


def length_text(value_mm):
    """A length in the user's unit schema, as FreeCAD shows it everywhere."""
    return FreeCAD.Units.Quantity(float(value_mm), FreeCAD.Units.Length).UserString


def refusal_text(obj):
    """The refusal for the panel's top: what was refused and the sizes allowed."""
    status = str(obj.Status)
    message = status[len("Refused: "):] if status.startswith("Refused: ") else status
    size = getattr(obj, "RefusedSize", "")
    if size in SIZE_NAMES:
        i = SIZE_NAMES.index(size)
        low = float(getattr(obj, MIN_NAMES[i]).Value)
        high = float(getattr(obj, MAX_NAMES[i]).Value)
        extent = float(obj.SourceSize[i])
        if low >= extent - 1e-9 and not high:
            allowed = translate("SARWorkbench", "{size} cannot change from {extent}").format(
                size=size, extent=length_text(extent))
        elif high:
            allowed = translate("SARWorkbench", "{size} allowed: more than {low} and less than "
                                                "{high}").format(size=size, low=length_text(low),
                                                                 high=length_text(high))
        else:
            allowed = translate("SARWorkbench", "{size} allowed: more than {low}").format(
                size=size, low=length_text(low))
        return f"{allowed}\n{message}"
    return message


def density_legend(naive_color, width=220, height=14):
    """The colour scale of the slab boxes: a gradient from 'keeps its size' through 'like naive
    scaling' to 'stretches 3x as much', with its labels."""
    widget = QtWidgets.QWidget()
    layout = QtWidgets.QVBoxLayout(widget)
    layout.setContentsMargins(0, 0, 0, 0)
    bar = QtWidgets.QLabel()
    image = QtGui.QPixmap(width, height)
    painter = QtGui.QPainter(image)
    gradient = QtGui.QLinearGradient(0, 0, width, 0)
    for stop in (0.0, 0.25, 0.5, 0.75, 1.0):
        # the left half spans densities 0 to 1, the right half 1 to DENSITY_HIGH
        density = 2.0 * stop if stop <= 0.5 else 1.0 + (2.0 * stop - 1.0) * (DENSITY_HIGH - 1.0)
        r, g, b = density_color(density, naive_color)
        gradient.setColorAt(stop, QtGui.QColor(int(255 * r), int(255 * g), int(255 * b)))
    painter.fillRect(0, 0, width, height, QtGui.QBrush(gradient))
    painter.end()
    bar.setPixmap(image)
    bar.setToolTip(translate("SARWorkbench", "Stretch density of a slab: how much it stretches "
                                             "compared with naive scaling of its axis"))
    layout.addWidget(bar)
    labels = QtWidgets.QHBoxLayout()
    for k, text in enumerate((translate("SARWorkbench", "0 keeps its size"),
                              translate("SARWorkbench", "1 like naive scaling"),
                              translate("SARWorkbench", "{n:g}x").format(n=DENSITY_HIGH))):
        label = QtWidgets.QLabel(text)
        label.setAlignment([QtCore.Qt.AlignLeft, QtCore.Qt.AlignHCenter, QtCore.Qt.AlignRight][k])
        labels.addWidget(label)
    layout.addLayout(labels)
    widget.setObjectName("SARDensityLegend")
    return widget


__all__ = ["ResizeTaskPanel", "density_legend", "quantity_spin_box", "refusal_text", "round_size"]
