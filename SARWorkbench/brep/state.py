"""A solid's analysis as JSON-able data: what a FreeCAD document keeps, so a reopened document
resizes without tessellating again (:meth:`.analysis.ShapeAnalysis.to_state`). Arrays go as lists
with their dtype, infinities as their repr."""

import dataclasses
import math

import numpy as np

from ..core import AxisAnalysis, Slab
from ..core.patterns import Pattern


def axis_state(axis):
    """An :class:`AxisAnalysis` as JSON-able data, field by field (arrays as lists)."""
    out = {}
    for f in dataclasses.fields(axis):
        value = getattr(axis, f.name)
        if f.name == "slabs":
            value = [dataclasses.asdict(slab) for slab in value]
        elif f.name == "patterns":
            value = [_pattern_state(pattern) for pattern in value]
        elif isinstance(value, np.ndarray):
            value = {"array": value.tolist(), "dtype": str(value.dtype)}
        elif isinstance(value, tuple):
            value = [list(v) if isinstance(v, tuple) else v for v in value]
        elif isinstance(value, float) and not math.isfinite(value):
            value = {"float": repr(value)}
        elif isinstance(value, (np.floating, np.integer)):
            value = value.item()
        out[f.name] = value
    return out


def axis_from_state(state):
    """The :class:`AxisAnalysis` :func:`axis_state` gave."""
    names = {f.name for f in dataclasses.fields(AxisAnalysis)}
    values = {}
    for name, value in state.items():
        if name not in names:
            continue  # saved by a version with more fields: the rest still describes the axis
        if name == "slabs":
            value = tuple(Slab(**slab) for slab in value)
        elif name == "patterns":
            value = tuple(_pattern_from_state(pattern) for pattern in value)
        elif isinstance(value, dict) and "array" in value:
            value = np.asarray(value["array"], dtype=value["dtype"])
        elif isinstance(value, dict) and "float" in value:
            value = float(value["float"])
        elif isinstance(value, list):
            value = tuple(tuple(v) if isinstance(v, list) else v for v in value)
        values[name] = value
    return AxisAnalysis(**values)


def _pattern_state(pattern):
    """A :class:`SARWorkbench.core.patterns.Pattern` as JSON-able data (arrays as lists)."""
    out = {f.name: getattr(pattern, f.name) for f in dataclasses.fields(pattern)}
    for name in ("elements", "parts"):
        if out[name] is not None:
            out[name] = {"array": np.asarray(out[name]).tolist(), "dtype": str(np.asarray(out[name]).dtype)}
    out["margins"] = list(out["margins"])
    return out


def _pattern_from_state(state):
    values = dict(state)
    for name in ("elements", "parts"):
        if isinstance(values.get(name), dict):
            values[name] = np.asarray(values[name]["array"], dtype=values[name]["dtype"])
    if values.get("elements") is not None:
        values["elements"] = values["elements"].reshape(-1, 2)
    values["margins"] = tuple(values.get("margins", (False, False)))
    return Pattern(**values)
