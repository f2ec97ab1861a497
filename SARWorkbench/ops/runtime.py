"""Write a GLB that carries its own analysis, for run-time resizing (web/sar-runtime.js)."""

from dataclasses import dataclass, field
from pathlib import Path

from .. import io
from ..core import Analysis, ResizeError, analyze, defaults
from ..io import units
from ..io.names import size_names
from ..io.glb import read_glb
from ..io.runtime import export_runtime
from .analyze import _quiet


@dataclass
class RuntimeExport:
    """What :func:`export_runtime_file` wrote.

    Attributes
    ----------
    input, output : str
    num_bytes : int
    layout : list of dict
        Per part: ``textured``, ``uv_shares`` (whether it carries the texture correction's rates).
    recipe : dict
        ``scenes[0].extras.sar`` as written.
    analysis : core.Analysis
    unit : str
        The file's unit as the recipe states it ("" when it states none).
    up : "y" or "z"
    warnings : list of str
    """

    input: str
    output: str
    num_bytes: int
    layout: list
    recipe: dict
    analysis: Analysis
    unit: str
    up: str
    warnings: list = field(default_factory=list)

    @property
    def names(self):
        return size_names(self.up)

    def to_dict(self):
        """What ``sar export-runtime --json`` prints."""
        return {"input": self.input, "output": self.output, "bytes": self.num_bytes,
                "num_parts": len(self.layout), "num_textured_parts": sum(e["textured"] for e in self.layout),
                "num_parts_with_uv_shares": sum(e["uv_shares"] for e in self.layout),
                "sizes": {self.names[i]: a for i, a in enumerate("xyz")},
                "recipe": self.recipe, "warnings": self.warnings}


def export_runtime_file(input, output, *, up=None, unit=None, uv=defaults.UV_MODE, epsilon=defaults.EPSILON,
                        short_run=defaults.SHORT_RUN, frame=None, status=None, patterns=defaults.PATTERNS):
    """Analyse a model file and write it as a run-time GLB (:func:`SARWorkbench.io.runtime.export_runtime`).

    Parameters
    ----------
    input, output : str or Path
        The output must be a ``.glb``.
    up : "y", "z" or None
        The input's up axis.
    unit : str or None
        The unit of a file that states none, written into the recipe (without it such a recipe
        states no unit); refused for a file that states its own.
    uv : "gradient", "paper" or "off"
        Which texture correction's rates to store.
    epsilon, short_run, frame, patterns
        As in :func:`.analyze_file`. The run time moves vertices and cannot add any: "pitch"
        keeps rows of elements regular there instead, and says so.

    Returns
    -------
    RuntimeExport
    """
    input, output, status = Path(input), Path(output), status or _quiet
    if output.suffix.lower() != ".glb":
        raise ResizeError(f"the run-time format is GLB: name the output *.glb, got {output.name}")
    io.check_output(output, input)
    status(f"reading {input.name}")
    asset = io.load(input)
    note = _state_unit(asset, unit)
    status(f"analysing {asset.mesh.num_faces:,} triangles")
    up = units.up_of(input.suffix.lower().lstrip("."), up)
    an = analyze(asset.mesh, epsilon=epsilon, short_run=short_run, frame=frame, groups=asset.part_masks(), up=up,
                 patterns=patterns)
    if patterns == "pitch" and any(p.source == "parts" for p in an.patterns):
        note = "; ".join(filter(None, [note, "the run time cannot add vertices: rows of elements keep "
                                       "regular spacing there, not their pitch (sar resize --patterns pitch does)"]))
    status(f"writing {output.name}")
    data, layout = export_runtime(asset, an, up=up, uv=uv)
    io.atomic_write(output, data, protect=asset.sources)
    recipe = read_glb(data)[0]["scenes"][0]["extras"]["sar"]
    return RuntimeExport(str(input), str(output), len(data), layout, recipe, an, units.unit_label(asset.unit),
                         up, asset.warnings + ([note] if note else []))


def _state_unit(asset, given):
    """Put the user's unit on a file that states none (the recipe then says it); a note when the
    recipe will state no unit; refused when it differs from what the file states."""
    stated = units.unit_name(asset.unit)
    if stated is None:
        if given is None:
            return "the file states no unit, so neither does the recipe (give --unit)"
        asset.unit = given
        return None
    if given is not None and given != stated:
        raise ResizeError(f"{Path(asset.path).name} states its unit ({stated}); --unit {given} is for files "
                          "that state none")
    return None
