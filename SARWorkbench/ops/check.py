"""Check a mesh file: watertight for every reader a workshop uses, volume, genus, parts."""

from pathlib import Path

from .. import io
from ..io import units
from ..watertight import check_mesh
from .analyze import _quiet


def check_file(path, *, unit=None, status=None):
    """Read a mesh file and check it (:func:`SARWorkbench.watertight.check_mesh`).

    Parameters
    ----------
    path : str or Path
    unit : str or None
        The unit of a file that states none (for the volume's unit).
    status : callable or None

    Returns
    -------
    dict
        ``check_mesh``'s report (``is_watertight``, ``status``, ``volume``, ``genus``,
        ``num_parts``, ``num_triangles``, ``notes``...) with ``input`` and ``unit``.
    """
    path, status = Path(path), status or _quiet
    status(f"reading {path.name}")
    asset = io.load(path)
    status("checking with manifold3d")
    report = check_mesh(asset.mesh)
    report["input"] = str(path)
    report["unit"] = units.resolve_unit(asset.unit, unit)[0]
    return report
