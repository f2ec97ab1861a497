"""Refusals as data: one error type for sizes a model cannot take, worded in one place.

Whoever refuses a size fills the fields (which axis, what was asked, the limit, why); whoever
shows it (the command line, FreeCAD, the catalogue) words it with :func:`refusal_text` in the
user's axis names and unit. Nothing parses a message back.
"""

import re

#: Why a size is refused: the ``reason`` of a :class:`ResizeError`, and the words that follow
#: the limit in a message.
REASONS = {
    "protected": "protected features take that much",
    "fold": "{side} it a stretched triangle would fold over",
    "fold_together": "triangles bent by both maps would fold over",
    "rigid_parts": "below it the parts that move rigidly no longer fit",
    "no_stretch": "nothing along it can stretch",
    "coordinate_limit": "an exact solid's coordinates stay within the modelling limit",
    "min_prism": "each run of an exact solid keeps a minimum length",
    "not_parallel": "a face inside a stretching run is not parallel to the axis",
    "float32": "the file holds 32-bit floats",
    "dimension": "the dimension's own range cannot take it",
}


class ResizeError(ValueError):
    """Bad input or an unreachable target. The message says what was expected and what came.

    For an unreachable target ``axis`` (0, 1, 2) and ``target`` are set, with ``minimum`` (the
    size it must exceed) or ``maximum`` (the size it must stay below), or neither when nothing
    along that axis can stretch, and ``reason`` (a key of :data:`REASONS`). A named dimension
    that cannot take its length also sets ``dimension``. Sizes are in the model's unit.

    Parameters
    ----------
    message : str or None
        The text; None words it from the fields with x, y, z and no unit.
    """

    def __init__(self, message=None, axis=None, minimum=None, maximum=None, target=None, *,
                 reason=None, dimension=None, detail=None, together=()):
        self.axis = axis
        self.minimum = minimum
        self.maximum = maximum
        self.target = target
        self.reason = reason
        self.dimension = dimension
        #: tuple of int: every axis of a refusal of several axes at once ("fold_together")
        self.together = tuple(together)
        #: str or None: the reason in words when :data:`REASONS` alone would not say enough
        #: (which file format, which slab, the axis' own note)
        self.detail = detail
        super().__init__(message if message is not None else refusal_text(self))

    @property
    def unreachable(self):
        """True when the input was fine but the target size cannot be reached (an axis is set;
        a dimension alone names what a bad input was about)."""
        return self.axis is not None

    def worded(self, names=("x", "y", "z"), unit="", per_model_unit=1.0):
        """The same refusal, its message in the user's words (see :func:`refusal_text`); as it
        is when its fields are too few to word it (no target, or no limit and no known reason)."""
        if not self.unreachable or not (self.together or self.target is not None and (
                self.minimum is not None or self.maximum is not None or self.reason in REASONS)):
            return self
        return ResizeError(refusal_text(self, names, unit, per_model_unit), self.axis, self.minimum,
                           self.maximum, self.target, reason=self.reason, dimension=self.dimension,
                           detail=self.detail, together=self.together)


def refusal_text(error, names=("x", "y", "z"), unit="", per_model_unit=1.0):
    """A refusal in the user's words: "cannot make the width 100 mm: it must stay above 412.5 mm
    (protected features take that much)".

    Parameters
    ----------
    error : ResizeError
        With ``axis`` or ``dimension`` set; any other is returned as its message.
    names : sequence of 3 str
        How the user calls the axes (width, depth, height).
    unit : str
        The unit to print after every size ("mm"), or "".
    per_model_unit : float
        How many of the user's units make one of the model's, so the numbers come back in the
        unit the user typed (sizes typed in cm for a model in mm: 0.1).
    """
    if error.axis is None:
        return error.args[0] if error.args else ""
    what = error.dimension.replace("_", " ") if error.dimension else names[error.axis]
    if error.together:
        what = " and ".join(names[i] for i in error.together)
        return f"cannot resize the {what} together to these sizes: {error.detail or REASONS['fold_together']}"
    suffix = f" {unit}" if unit else ""

    def size(value):
        return f"{value * per_model_unit:.6g}{suffix}"

    asked = f"cannot make the {what}" + (f" {size(error.target)}" if error.target is not None else "")
    if error.minimum is not None and error.maximum is not None:
        limit = f"it must stay between {size(error.minimum)} and {size(error.maximum)}"
    elif error.minimum is not None:
        limit = f"it must stay above {size(error.minimum)}"
    elif error.maximum is not None:
        limit = f"it must stay below {size(error.maximum)}"
    elif error.reason in (None, "no_stretch"):
        limit = REASONS["no_stretch"]
    else:  # the reason is the whole story (a file format's limit)
        return f"{asked}: {error.detail or REASONS.get(error.reason, error.reason)}"
    why = (error.detail or REASONS.get(error.reason, "")).replace(
        "{side}", "below" if error.maximum is None else "beyond")
    if limit == REASONS["no_stretch"] and not error.detail:
        why = ""
    return f"{asked}: {limit}" + (f" ({why})" if why else "")


def out_of_memory(error):
    """One line for a MemoryError, with the amount when numpy says it."""
    amount = re.search(r"allocate (\d+(?:\.\d*)?) ?([KMGTPE]?i?B)", str(error))
    asked = f" (could not allocate {float(amount.group(1)):g} {amount.group(2)})" if amount else ""
    return (f"out of memory{asked}: the model is too large for the memory this machine or this "
            "process may use (no file is left half-written)")
