# SARWorkbench: structure-aware resizing of furniture models (GUI side).
# Thin on purpose: the commands, view providers and task panel live in SARWorkbench.freecad.gui
# and are imported when the workbench is first activated.


class SARWorkbench(Workbench):  # noqa: F821 (FreeCAD runs this file with Workbench defined)
    """Structure-aware resizing: stretch the straight runs, keep features as they are."""

    # imports inside the class: FreeCAD runs this file with separate globals and locals, so
    # names defined at its top level are not visible in a class body
    import os as _os
    import SARWorkbench as _package

    MenuText = "SAR Workbench"
    ToolTip = ("Structure-aware resizing of furniture: stretch only the straight runs (slabs), "
               "keep rounded edges, legs and knobs as they are; exact for solids")
    Icon = _os.path.join(_os.path.dirname(_package.__file__), "freecad", "gui", "icons",
                         "SARWorkbench.svg")

    def Initialize(self):
        from SARWorkbench.freecad.gui import commands

        names = commands.register()
        self.appendToolbar("SAR", names)
        self.appendMenu("&SAR", names)

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def ContextMenu(self, recipient):
        from SARWorkbench.freecad.gui import commands

        self.appendContextMenu("SAR", [n for n in commands.COMMANDS])

    def GetClassName(self):
        return "Gui::PythonWorkbench"


def _add_preference_page():
    """Edit > Preferences > SAR Workbench: the defaults (epsilon, short run, slab colour, quiet
    export), kept by FreeCAD in BaseApp/Preferences/Mod/SARWorkbench."""
    import os

    import SARWorkbench

    gui = os.path.join(os.path.dirname(SARWorkbench.__file__), "freecad", "gui")
    Gui.addIconPath(os.path.join(gui, "icons"))  # noqa: F821 (the page's icon: preferences-sar_workbench)
    Gui.addPreferencePage(os.path.join(gui, "preferences.ui"), "SAR Workbench")  # noqa: F821


Gui.addWorkbench(SARWorkbench())  # noqa: F821
_add_preference_page()
