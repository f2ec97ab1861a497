"""User-visible strings of the workbench go through FreeCAD's translate() or QT_TRANSLATE_NOOP,
so a translation can reach every one of them (checked on the source, as lupdate reads it)."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GUI = ROOT / "SARWorkbench" / "freecad" / "gui"
#: Calls whose string arguments a user reads.
SHOWN = {"QLabel", "QGroupBox", "setToolTip", "setWindowTitle", "addAction", "warning", "information",
         "question", "getItem", "getSaveFileName", "getOpenFileName", "getExistingDirectory",
         "showMessage", "PrintMessage", "PrintWarning", "openTransaction"}
TRANSLATING = {"translate", "QT_TRANSLATE_NOOP"}


def _name(node):
    if isinstance(node, ast.Attribute):
        return node.attr
    if isinstance(node, ast.Name):
        return node.id
    return None


def _literal_text(node):
    """A string written in the code (a literal, or an f-string with literal text)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value.strip():
        return node.value
    if isinstance(node, ast.JoinedStr):
        parts = [v.value for v in node.values if isinstance(v, ast.Constant)]
        text = "".join(parts).strip(" :\n")
        return text if any(c.isalpha() for c in text) else None
    return None


def untranslated(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _name(node.func) in SHOWN:
            for arg in list(node.args) + [k.value for k in node.keywords]:
                text = _literal_text(arg)
                if text is not None:
                    found.append(f"{path.name}:{node.lineno}: {_name(node.func)}({text!r})")
    return found


@pytest.mark.parametrize("path", sorted(GUI.glob("*.py")), ids=lambda p: p.name)
def test_gui_strings_are_translatable(path):
    assert untranslated(path) == []


def test_commands_texts_are_marked_for_translation():
    tree = ast.parse((GUI / "commands.py").read_text(encoding="utf-8"))
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef) and n.name.endswith("Command")
                and n.name != "BaseCommand"):
        for item in cls.body:
            if isinstance(item, ast.Assign) and _name(item.targets[0]) in ("MENU_TEXT", "TOOLTIP"):
                assert isinstance(item.value, ast.Call) and _name(item.value.func) == "QT_TRANSLATE_NOOP", \
                    f"{cls.name}.{_name(item.targets[0])}"


def test_property_tooltips_are_marked_for_translation():
    """Every property a Resizable shows has its tooltip marked (FreeCAD translates them in the
    property editor, context App::Property)."""
    for name in ("resizable.py", "resized_parts.py", "gui/view_providers.py"):
        tree = ast.parse((ROOT / "SARWorkbench" / "freecad" / name).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            where = {"addProperty": 3, "_add": 4}.get(_name(node.func)) if isinstance(node, ast.Call) else None
            if where is not None and len(node.args) > where:
                tip = node.args[where]
                assert _literal_text(tip) is None, f"{name}:{node.lineno}: a tooltip not marked for translation"
