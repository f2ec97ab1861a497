"""Analyse a model file: what stretches and what keeps its shape, per axis."""

from dataclasses import dataclass, field
from pathlib import Path

from .. import io
from ..core import Analysis, analyze, defaults
from ..io import units
from ..io.names import size_names


def _quiet(message):
    """The default progress callback: says nothing."""


@dataclass
class FileAnalysis:
    """A model file read and analysed.

    Attributes
    ----------
    path : Path
    asset : io.Asset
        The file's mesh, parts, materials and unit as read.
    analysis : core.Analysis
    up : "y" or "z"
        The file's up axis (which of y and z is height).
    unit : str
        The unit of the file's numbers ("mm" when it states none).
    unit_stated : bool
        Whether the file states it.
    size_unit : str
        The unit sizes are given in (``unit=`` of :func:`analyze_file`, else the file's).
    unit_note : str or None
        One line when millimetres were assumed, or when the sizes' unit differs from the file's.
    warnings : list of str
        What reading the file noticed (materials skipped, triangles dropped...).
    """

    path: Path
    asset: object
    analysis: Analysis
    up: str
    unit: str
    unit_stated: bool
    size_unit: str
    unit_note: str = None
    warnings: list = field(default_factory=list)

    @property
    def names(self):
        """The x, y, z sizes as the user calls them, e.g. ("width", "depth", "height")."""
        return size_names(self.up)

    @property
    def per_size_unit(self):
        """File units per size unit: multiply a size typed by the user by this."""
        return units.scale_factor(self.size_unit, self.unit)

    def to_dict(self):
        """What ``sar analyze --json`` prints."""
        data = self.analysis.to_dict()
        data["input"] = str(self.path)
        data["unit"] = self.unit
        data["unit_stated"] = self.unit_stated
        data["up"] = self.up
        data["sizes"] = {self.names[i]: axis for i, axis in enumerate("xyz")}
        data["warnings"] = self.warnings
        return data


def analyze_file(path, *, up=None, unit=None, kind=None, epsilon=defaults.EPSILON, short_run=defaults.SHORT_RUN,
                 frame=None, output_kind=None, status=None, patterns=defaults.PATTERNS):
    """Read a model file and analyse it.

    Parameters
    ----------
    path : str or Path
        A mesh file (OBJ, glTF/GLB, STL, PLY, OFF, 3MF) or a STEP file (tessellated).
    up : "y", "z" or None
        The file's up axis; None takes what its format fixes (y for glTF), else z.
    unit : str or None
        The unit of a file that states none, and of the sizes given for it.
    kind : "seating", "bed", "table", "storage", "other" or None
        What the model is for, instead of what its geometry says (:mod:`SARWorkbench.core.function`).
    epsilon, short_run : float
        As in :func:`SARWorkbench.core.analyze`.
    frame : None or "natural"
        "natural": analyse in the frame that lines the part's faces up with the axes.
    patterns : "regular", "pitch" or "stretch"
        What a resize does to rows of congruent elements (:func:`SARWorkbench.core.analyze`).
    output_kind : str, optional
        The format the result will be written as (some readers keep more for some outputs).
    status : callable or None
        Called with a short line before each step, for progress displays.

    Returns
    -------
    FileAnalysis

    Raises
    ------
    FileError
        A file that cannot be read.
    """
    path, status = Path(path), status or _quiet
    status(f"reading {path.name}")
    asset = io.load(path, output_kind=output_kind)
    status(f"analysing {asset.mesh.num_faces:,} triangles")
    # the file's objects and nodes are parts too: two of them whose corners meet stay two (one
    # part needs no groups: 8 bytes a vertex saved, and the weld's work)
    groups = asset.part_masks() if asset.num_parts > 1 else None
    up = units.up_of(path.suffix.lower().lstrip("."), up)
    analysis = analyze(asset.mesh, epsilon=epsilon, short_run=short_run, frame=frame, groups=groups, up=up,
                       kind=kind, patterns=patterns)
    file_unit, size_unit, note = units.resolve_unit(asset.unit, unit)
    return FileAnalysis(path, asset, analysis, up, file_unit, asset.unit is not None, size_unit, note,
                        list(asset.warnings))
