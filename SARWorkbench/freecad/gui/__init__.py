"""The workbench's GUI: commands, view providers, the task panel and icons.

Imported by ``InitGui.py`` when the workbench is first activated, never by App-only code.
"""

import os

ICONS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "icons")


def icon_path(name):
    """Full path of an icon in icons/ by name without the extension."""
    return os.path.join(ICONS, f"{name}.svg")
