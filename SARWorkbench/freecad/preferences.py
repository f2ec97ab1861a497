"""The workbench's defaults, as the preferences page (Edit > Preferences > SAR Workbench) keeps
them in FreeCAD's parameters (BaseApp/Preferences/Mod/SARWorkbench). App side: no GUI needed."""

import FreeCAD

from ..core import defaults

PARAMETERS = "User parameter:BaseApp/Preferences/Mod/SARWorkbench"

#: The product's defaults, used while the user has not set their own.
DEFAULT_EPSILON = defaults.EPSILON
DEFAULT_SHORT_RUN = defaults.SHORT_RUN
#: The largest Width, Depth or Height a Resizable takes, mm: 100 m is beyond any furniture, so a
#: typo's extra zeros (a 100 km table) is refused rather than built; the exact solids' modelling
#: limit (SARWorkbench.brep.tol.MAX_COORDINATE_MM, 10 km) is the most the page lets one set.
DEFAULT_MAX_SIZE_MM = 100000.0
#: Slabs that stretch: yellow, as in the paper's Figure 5 (0xRRGGBBAA, as PrefColorButton keeps it).
DEFAULT_SLAB_COLOR = 0xFFD10000


def parameters():
    return FreeCAD.ParamGet(PARAMETERS)


def epsilon():
    return parameters().GetFloat("Epsilon", DEFAULT_EPSILON)


def short_run():
    return parameters().GetFloat("ShortRun", DEFAULT_SHORT_RUN)


def max_size_mm():
    """The largest size a Resizable takes (the preferences' "Largest size"), mm."""
    value = parameters().GetFloat("MaxSize", DEFAULT_MAX_SIZE_MM)
    return value if value > 0 else DEFAULT_MAX_SIZE_MM


def quiet_export():
    """Whether Export reports in the Report view only, without a message box."""
    return parameters().GetBool("QuietExport", False)


def slab_color():
    """(r, g, b) in 0..1 of the slabs that stretch like naive scaling."""
    packed = parameters().GetUnsigned("SlabColor", DEFAULT_SLAB_COLOR)
    return tuple(((packed >> shift) & 0xFF) / 255.0 for shift in (24, 16, 8))


__all__ = ["PARAMETERS", "epsilon", "max_size_mm", "parameters", "quiet_export", "short_run", "slab_color"]
