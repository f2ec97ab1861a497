"""User-visible strings through FreeCAD's translation functions (ready for .qm files).

``translate(context, text)`` translates now; ``QT_TRANSLATE_NOOP(context, text)`` marks a string
that FreeCAD translates where it shows it (property tooltips, command texts). Both are FreeCAD's
own (``FreeCAD.Qt``), so lupdate finds the strings and a translator installed by FreeCAD applies.
"""

import FreeCAD

try:
    _qt = FreeCAD.Qt
    translate = _qt.translate
    QT_TRANSLATE_NOOP = _qt.QT_TRANSLATE_NOOP
except AttributeError:  # a FreeCAD without FreeCAD.Qt: the strings as they are
    def translate(context, text):
        return text

    def QT_TRANSLATE_NOOP(context, text):
        return text

__all__ = ["QT_TRANSLATE_NOOP", "translate"]
