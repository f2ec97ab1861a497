"""What the workbench says about sizes, in the user's unit schema (Edit > Preferences > General >
Units): Status lines, refusals, the slab lists and Notes. One place words them, so the status
bar, the Report view, the object's Status and the task panel say the same thing.

A message takes one unit, the one FreeCAD's schema prefers for its main size (mm under Standard,
in under Imperial decimal and Building US, cm under Building Euro, m under MKS), and prints every
number in it to six significant digits: exact enough to type back, never float noise.
"""

import FreeCAD

from ..core.errors import REASONS, ResizeError, refusal_text
from .names import SIZE_NAMES

#: Lengths below this (mm) are zero in what the workbench prints: OCC and float sums leave
#: -4.44e-16 where a slab starts at 0, far below any size the property editor shows (1e-6 mm).
NOISE_MM = 1e-9


def user_unit(value_mm):
    """(unit, per_mm) the user's unit schema shows a length of ``value_mm`` in: ("in", 1/25.4)
    under Imperial decimal. Schemas that mix units (feet and inches) give their smaller one."""
    _, mm_per_unit, unit = FreeCAD.Units.Quantity(abs(float(value_mm)) or 1.0, FreeCAD.Units.Length).getUserPreferred()
    unit = {'"': "in", "'": "ft"}.get(unit, unit)
    return unit, 1.0 / float(mm_per_unit or 1.0)


def number(value_mm, per_mm):
    """A length as a plain number in the unit ``per_mm`` converts to, float noise dropped."""
    value = 0.0 if abs(value_mm) < NOISE_MM else float(value_mm) * per_mm
    return f"{value:.6g}"


def length(value_mm, unit=None):
    """A length with its unit, in the schema's unit for it (or for ``unit``: (name, per_mm))."""
    name, per_mm = unit or user_unit(value_mm)
    return f"{number(value_mm, per_mm)} {name}"


def refusal(error, largest_mm=None):
    """One line for a refused size: "cannot make the Width 100 mm: it must stay above 190 mm
    (protected features take that much)", in the user's unit schema; any other error as its
    message.

    Parameters
    ----------
    error : ResizeError
    largest_mm : float, optional
        The size that chooses the unit (the model's own size: a 1e8 mm typo is then worded in
        mm, not km); without it the largest size the error names.
    """
    sizes = [v for v in (error.target, error.minimum, error.maximum, largest_mm) if v is not None]
    if not getattr(error, "unreachable", False):
        return str(error)
    unit, per_mm = user_unit(largest_mm if largest_mm is not None else max(sizes, key=abs) if sizes else 1.0)
    limit = limit_property(error)
    if limit is not None:  # the property that holds the limit, where the user can look it up
        why = error.detail or REASONS.get(error.reason, "")
        error = ResizeError(None, error.axis, error.minimum, error.maximum, error.target, reason=error.reason,
                            dimension=error.dimension, detail=f"{limit}; {why}" if why else limit,
                            together=error.together)
    return refusal_text(error, SIZE_NAMES, unit, per_mm)


def limit_property(error):
    """MinWidth, MaxHeight...: the Result property holding the analysis' limit a refusal names
    (None for limits of another kind: the preferences' largest size, a named dimension)."""
    from .names import MAX_NAMES, MIN_NAMES

    if error.axis is None or error.dimension is not None or error.together or error.reason == "preference":
        return None
    if error.minimum is not None and error.maximum is None:
        return MIN_NAMES[error.axis]
    if error.maximum is not None and error.minimum is None:
        return MAX_NAMES[error.axis]
    return None


def status_line(sizes, axes):
    """The Status of a good result: "OK: 2000 x 800 x 750 mm; Width 1400 -> 2000 mm (1 slab(s)
    stretch)".

    Parameters
    ----------
    sizes : sequence of 3 (float or None)
        The targets, mm; None keeps the axis' extent.
    axes : sequence of 3 AxisAnalysis
    """
    from .names import SAME_SIZE_MM

    sizes = [axis.extent if size is None else size for size, axis in zip(sizes, axes)]
    unit, per_mm = user_unit(max(sizes))
    changes = []
    for i, axis in enumerate(axes):
        if abs(sizes[i] - axis.extent) > SAME_SIZE_MM:
            changes.append(f"{SIZE_NAMES[i]} {number(axis.extent, per_mm)} -> {number(sizes[i], per_mm)} {unit} "
                           f"({len(axis.active_slabs)} slab(s) stretch)")
    size_text = " x ".join(number(s, per_mm) for s in sizes)
    return f"OK: {size_text} {unit}" + (f"; {', '.join(changes)}" if changes else "; source size")


def slab_line(k, slab, switched_off, unit=None):
    """One line of SlabsX/SlabsY/SlabsZ: "0: 18 .. 361.8 mm, clean, takes 20% of a growth"."""
    name, per_mm = unit or user_unit(max(abs(slab.lo), abs(slab.hi)))
    if slab.active:
        shrink = "" if abs(slab.shrink_share - slab.ratio) <= 1e-9 else f", {slab.shrink_share:.0%} of a shrink"
        state = f"{slab.kind}, takes {slab.ratio:.0%} of a growth{shrink}"
    else:
        state = "switched off" if switched_off else "short run, keeps its size"
    return f"{k}: {number(slab.lo, per_mm)} .. {number(slab.hi, per_mm)} {name}, {state}"


__all__ = ["NOISE_MM", "length", "limit_property", "number", "refusal", "slab_line", "status_line", "user_unit"]


def change_lines(changes):
    """The change report in words, one line per kind that has parts: "grew: Top", "moved: Leg1,
    Leg2", "kept their size and place: ..."."""
    words = {"grew": "grew", "shrank": "shrank", "moved": "moved, keeping their size",
             "kept": "kept their size and place"}
    return [f"{words[kind]}: {', '.join(labels)}" for kind, labels in changes.items() if labels]
