"""Check a mesh file: watertight for every reader a workshop uses, volume, genus, parts."""

from pathlib import Path

from .. import io
from ..io import units
from ..io.errors import FileError
from .watertight import check_mesh, shell_contacts, union_mesh
from .analyze import _quiet


def check_file(path, *, unit=None, union=None, status=None):
    """Read a mesh file and check it (:func:`SARWorkbench.ops.watertight.check_mesh`).

    Parameters
    ----------
    path : str or Path
    unit : str or None
        The unit of a file that states none (for the volume's unit).
    union : str or Path, optional
        Also write the parts joined into one solid where they touch or overlap (manifold3d's
        union), format from the extension; checked before any work.
    status : callable or None

    Returns
    -------
    dict
        ``check_mesh``'s report (``is_watertight``, ``status``, ``volume``, ``genus``,
        ``num_parts``, ``num_triangles``, ``notes``...) with ``input`` and ``unit``; with
        several parts ``contacts`` (:func:`SARWorkbench.ops.watertight.shell_contacts`); with
        ``union``, ``union``: ``output``, ``is_watertight``, ``num_parts``, ``volume``, ``unit``.

    Raises
    ------
    FileError
        A file that cannot be read or written as asked, or parts that cannot be joined.
    """
    path, status = Path(path), status or _quiet
    if union is not None:
        io.file_format(union, io.WRITE_FORMATS, "write")
        io.check_output(union, path)  # before any work
    status(f"reading {path.name}")
    asset = io.load(path)
    status("checking with manifold3d")
    report = check_mesh(asset.mesh)
    report["unit"] = units.resolve_unit(asset.unit, unit)[0]
    if report["num_parts"] > 1:
        status("finding the parts that touch")
        report["contacts"] = shell_contacts(asset.mesh)
    if union is not None:
        status("joining the parts")
        try:
            joined = union_mesh(asset.mesh)
        except ValueError as error:  # the input's fault: a part that is no closed solid
            raise FileError(f"cannot join the parts: {error}") from None
        written = io.write_mesh(joined, union, unit=report["unit"], up=units.up_of(asset.kind))
        joined_report = check_mesh(joined)
        report["union"] = {"output": str(union), "is_watertight": joined_report["is_watertight"],
                           "num_parts": joined_report["num_parts"], "volume": joined_report["volume"],
                           "unit": written["unit"]}
    report["input"] = str(path)
    return report
