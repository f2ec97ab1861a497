"""Sizes as a user gives them (by name, in a unit, perhaps typed with one), in a file's units.

A size is a number in the unit of the sizes (``--unit``, else the file's own) or a string that
names its unit ("2600mm", "2.6m", "102in"). A bare number far out of scale with the model, that
a unit would bring back in scale, gets the reading the user probably meant: a GLB's numbers are
metres, and "--width 2600" on a 2.2 m sofa means 2600 mm. Growing that far is refused with it; a
refused shrink says it after its limit (:func:`scale_hint`).
"""

from ..core import ResizeError
from ..io import units
from ..io.names import AXIS_OF, MM_PER_UNIT, parse_length

#: A bare size within this factor of the model's own extent is taken as typed; beyond it, and
#: when another unit would put it within :data:`LIKELY_FACTOR`, a unit was probably meant.
OUT_OF_SCALE = 20.0
LIKELY_FACTOR = 5.0

#: How a model is said to be along each size.
_ADJECTIVE = {"width": "wide", "depth": "deep", "height": "tall"}


def file_sizes(requested, up, size_unit, file_unit, extents=None):
    """Sizes by name into targets along x, y, z in the file's unit.

    Parameters
    ----------
    requested : dict of str to (float, str or None)
        "width", "depth", "height" to a size (None keeps it).
    up : "y" or "z"
        Which of y and z is height.
    size_unit, file_unit : str
        The unit of bare numbers, and the file's.
    extents : (3,) float, optional
        The model's extents in the file's unit, to catch a bare number out of scale (give them
        only when the user did not choose the unit of bare numbers).

    Returns
    -------
    list of 3 (float or None)

    Raises
    ------
    ResizeError
        A size that is not a positive number or names an unknown unit, or a bare one that would
        grow the model out of scale (bad input: exit code 2).
    """
    out = [None] * 3
    for name, value in requested.items():
        if value is None:
            continue
        try:
            number, unit = parse_length(value)
        except ValueError as error:
            raise ResizeError(f"{name}: {error}") from None
        index = AXIS_OF[up][name]
        out[index] = number * units.scale_factor(unit or size_unit, file_unit)
        if unit is None and extents is not None and number > OUT_OF_SCALE * extents[index]:
            hint = scale_hint(name, number, file_unit, float(extents[index]))
            if hint:
                raise ResizeError(f"{name} {number:g} is out of scale: {hint}")
    return out


def scale_hint(name, number, file_unit, extent):
    """The reading a bare size out of scale probably meant, or None.

    Returns
    -------
    str or None
        E.g. "the model is 2.2 m wide and bare sizes are in m, the file's unit; did you mean 2.6
        or 2600mm?"; None when the size is in scale, or no other unit brings it in scale.
    """
    if not extent > 0 or 1 / OUT_OF_SCALE <= number / extent <= OUT_OF_SCALE:
        return None
    file_mm = MM_PER_UNIT[units.unit_name(file_unit) or "mm"]
    for unit, mm in MM_PER_UNIT.items():
        meant = number * mm / file_mm
        if unit != file_unit and 1 / LIKELY_FACTOR <= meant / extent <= LIKELY_FACTOR:
            return (f"the model is {extent:.4g} {file_unit} {_ADJECTIVE[name]} and bare sizes are in "
                    f"{file_unit}, the file's unit; did you mean {meant:.6g} or {number:g}{unit}?")
    return None
