"""The analysis phase: :func:`analyze` a mesh once, then resize it to any size.

Per axis (:mod:`.axis`): the protected ranges, the runs between them and the share of a size
change each run takes, chosen in tiers (``slabs``, ``soft``, ``spread``, ``rigid-parts``); the
result holds one :class:`~.slabs.AxisAnalysis` per axis (``docs/method.md`` has the equations).
"""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from . import tol
from .axis import analyze_axis
from .axis_context import Context, Options
from .defaults import EPSILON, SHORT_RUN
from .errors import ResizeError
from .frame import natural_frame
from .function import KINDS, find_function
from .mesh import Mesh, face_geometry, nondegenerate
from .parts import find_parts
from .patterns import PATTERN_MODES
from .slabs import AXES
from .uv import kept_islands

#: Fallbacks beyond the clean runs, in order (see :mod:`.axis`).
STRATEGIES = ("rigid-parts", "soft", "spread")

class Analysis:
    """The result of :func:`analyze`: one :class:`AxisAnalysis` per axis, for one mesh.

    Attributes
    ----------
    mesh : Mesh
        The analysed mesh (its arrays are read-only, so caches against it stay valid).
    axes : tuple of AxisAnalysis
        x, y, z of the analysis frame.
    frame : (3, 3) float or None
        Rows are the frame's axes in the mesh's coordinates; None means the mesh's own x, y, z.
    parameters : dict
        The arguments that produced it.
    """

    def __init__(self, mesh, axes, frame, parameters):
        self.mesh = mesh
        self.axes = tuple(axes)
        self.frame = frame
        self.parameters = parameters
        self._samples = None
        self._anchored = {}
        #: float or None: area of the mesh's non-degenerate triangles (set by :func:`analyze`)
        self.solid_area = None
        #: (m, 3) float and (m,) float, or None: the triangles' unit normals in the analysis frame
        #: and their areas, as the analysis found them (set by :func:`analyze`): what the figures
        #: a resize prints read instead of computing them again (:func:`.metrics.resize_normal_change`)
        self.normals = self.areas = None
        #: Function or None: functional surfaces, kind and named dimensions (:mod:`.function`)
        self.function = None
        # the vertex groups the analysis was given, to analyse a dimension's runs on demand
        self._groups = None
        self._dimension_axes = {}
        self._context = None
        self._variants = {}

    @property
    def kind(self):
        """str: "seating", "bed", "table", "storage" or "other" (:mod:`.function`)."""
        return self.function.kind if self.function is not None else "other"

    @property
    def dimensions(self):
        """tuple of Dimension: the named functional dimensions (``seat_height``, ...)."""
        return self.function.dimensions if self.function is not None else ()

    def context(self):
        """The per-mesh data its axes were analysed from, built again on first use and kept
        (only resizes by a named dimension need it: :mod:`.dimensions`)."""
        if self._context is None:
            points = np.array(self.frame_vertices(self.mesh.vertices), dtype=np.float64)
            geometry, lo, hi = _face_data(points, self.mesh.faces)
            solid = nondegenerate(geometry.areas, float((hi - lo).max()))
            self._context = Context(points, self.mesh.faces, geometry, solid, lo, hi, self._groups,
                                    textured=self.mesh.uvs is not None,
                                    up=AXES.index(self.parameters["up"]) if self.parameters["strategies"] else None)
        return self._context

    def options(self):
        """The analysis' options, as :func:`.axis.analyze_axis` takes them."""
        p = self.parameters
        return Options(p["epsilon"], p["short_run"], tuple(p["strategies"]), np.radians(p["max_distortion_deg"]),
                       p["reference_growth"], p["reference_shrink"], p["fold_check"],
                       _shares_mode(p.get("patterns", "regular")))

    @property
    def patterns(self):
        """tuple of Pattern: the repeated elements found, every axis' (:mod:`.patterns`)."""
        return tuple(p for a in self.axes for p in a.patterns)

    def with_patterns(self, mode):
        """This analysis, or the same mesh analysed with the same parameters and another
        ``patterns`` mode ("regular", "pitch", "stretch"; "pitch" plans the shares as
        "regular" does), made once and kept."""
        if mode not in PATTERN_MODES:
            raise ResizeError(f"unknown patterns mode {mode!r}; use {', '.join(PATTERN_MODES)}")
        if _shares_mode(mode) == _shares_mode(self.parameters.get("patterns", "regular")):
            return self
        if mode not in self._variants:
            p = self.parameters
            self._variants[mode] = analyze(
                self.mesh, p["epsilon"], p["short_run"], disabled=p["disabled"], manual=p["manual"],
                strategies=p["strategies"], max_distortion_deg=p["max_distortion_deg"],
                reference_growth=p["reference_growth"], reference_shrink=p["reference_shrink"],
                frame=self.frame, fold_check=p["fold_check"], groups=self._groups, up=p["up"], kind=p["kind"],
                patterns=mode)
        return self._variants[mode]

    def dimension(self, name):
        """The :class:`~.function.Dimension` called name; ResizeError naming those there are."""
        found = next((d for d in self.dimensions if d.name == name), None)
        if found is None:
            have = ", ".join(d.name for d in self.dimensions) or "none"
            raise ResizeError(f"this {self.kind} model has no dimension {name!r} (it has: {have})",
                              reason="no_dimension", dimension=name)
        return found

    def axis(self, name):
        """The :class:`AxisAnalysis` of "x", "y", "z" or 0, 1, 2."""
        index = AXES.index(name) if isinstance(name, str) else int(name)
        return self.axes[index]

    @property
    def extents(self):
        """(3,) float: the part's size along the frame's axes."""
        return np.array([a.extent for a in self.axes])

    @property
    def min_extents(self):
        return np.array([a.min_extent for a in self.axes])

    def frame_vertices(self, vertices):
        """Vertices in the analysis frame."""
        return vertices if self.frame is None else vertices @ self.frame.T

    def _own(self, mesh):
        return mesh is None or mesh is self.mesh or mesh.vertices is self.mesh.vertices

    def sample_points(self, mesh=None):
        """(n, 3) float: where each vertex evaluates each axis' map, in the analysis frame.

        A vertex's own coordinates, except that vertices of rigidly moving parts take their part's
        sample point, so the part translates without deforming. Cached for the analysed mesh.
        """
        if self._own(mesh) and self._samples is not None:
            return self._samples
        mesh = self.mesh if mesh is None else mesh
        points = np.array(self.frame_vertices(mesh.vertices), dtype=np.float64)
        for i, axis in enumerate(self.axes):
            if axis.rigid_vertices is not None and len(axis.rigid_vertices):
                points[axis.rigid_vertices, i] = axis.rigid_samples
        points.flags.writeable = False
        if self._own(mesh):
            self._samples = points
        return points

    def anchored_shares(self, anchors, directions, mesh=None):
        """(n, 3) float: w(sample) - w(anchor) per vertex and axis for the given directions, so
        that a change of delta along an axis moves each vertex by delta times its column
        (a shrink's two stages add two such terms; see :meth:`AxisAnalysis.terms`). Cached for
        the analysed mesh.

        Parameters
        ----------
        anchors : tuple of 3 str
            "min", "center" or "max" per axis.
        directions : tuple of 3 str
            "grow", "shrink" or "deep" per axis.
        """
        key = (tuple(anchors), tuple(directions))
        if self._own(mesh) and key in self._anchored:
            return self._anchored[key]
        samples = self.sample_points(mesh)
        out = np.empty(samples.shape)
        for i, axis in enumerate(self.axes):
            out[:, i] = axis.share_coordinate(samples[:, i], key[1][i]) - ANCHOR_SHARE[key[0][i]]
        out.flags.writeable = False
        if self._own(mesh):
            self._anchored[key] = out
        return out

    def structure(self):
        """What a resize keeps whole besides the runs: the accessories (parts resting loose on the
        piece), the hardware on panels and the texture islands that do not tile.

        Returns
        -------
        dict
            ``accessories`` (part numbers), ``hardware`` (parts and the panels they stand on),
            ``texture_islands`` (counts of islands, atlas regions and prints, or None without
            UVs). Parts are numbered as :func:`.parts.find_parts` numbers them.
        """
        ctx = self.context()
        islands = kept_islands(self.mesh, self)[0].to_dict() if self.mesh.uvs is not None else None
        accessories = np.flatnonzero(ctx.accessories) if ctx.up is not None else np.empty(0, np.int64)
        return {"num_parts": int(ctx.parts.count), "accessories": [int(j) for j in accessories][:100],
                "num_accessories": int(len(accessories)), "hardware": ctx.hardware.to_dict(),
                "texture_islands": islands}

    def to_dict(self):
        return {
            "parameters": self.parameters,
            "structure": self.structure(),
            "frame": None if self.frame is None else self.frame.tolist(),
            "extents": self.extents.tolist(),
            "min_extents": self.min_extents.tolist(),
            "axes": {a.name: a.to_dict() for a in self.axes},
            "function": None if self.function is None else self.function.to_dict(),
        }


#: w at the anchor: the low end holds 0 of the change below it, the centre half, the high end all.
ANCHOR_SHARE = {"min": 0.0, "center": 0.5, "max": 1.0}


def analyze(mesh, epsilon=EPSILON, short_run=SHORT_RUN, *, disabled=None, manual=None,
            strategies=STRATEGIES, max_distortion_deg=1.0, reference_growth=1.5,
            reference_shrink=0.8, frame=None, fold_check=True, groups=None, up="z", kind=None,
            patterns="regular"):
    """Find, per axis, where a size change goes.

    Parameters
    ----------
    mesh : Mesh
    epsilon : float
        A triangle is protected on an axis when |n . axis| > epsilon (the paper's 0.02).
    short_run : float
        Clean runs shorter than this share of the longest on their axis keep their size;
        0 reproduces the paper.
    disabled : dict of str to list of int, optional
        Runs to switch off per axis, e.g. {"x": [0]}, numbered as the analysis lists them.
    manual : dict of str to list of (lo, hi), optional
        Runs to add by hand per axis, in the analysis frame's coordinates.
    strategies : sequence of str
        What may run beyond the clean runs (see the module docstring): "rigid-parts" (parts
        move rigidly and small parts never stretch), "soft", "spread". Empty gives the paper's
        rule (with short runs) only.
    max_distortion_deg : float
        Budget of the "soft" tier: predicted area-weighted mean normal change, degrees.
    reference_growth, reference_shrink : float
        The size (target / extent) at which a growth and a shrink are planned and their
        distortion predicted.
    frame : None, "natural" or (3, 3) float
        None analyses along the mesh's own x, y, z (sizes then mean extents along them).
        "natural" finds the rotation that best aligns the part's faces with the axes, for parts a
        file holds slightly rotated; sizes then mean extents along that frame's axes.
    fold_check : bool
        Limit each axis to the sizes at which no triangle folds over: ``min_extent`` may rise
        and ``max_extent`` becomes finite. The paper's rule exactly is
        ``short_run=0, strategies=(), fold_check=False``.
    groups : (n,) int, optional
        A group per vertex (the file's objects, groups or nodes): parts never span two groups.
    up : "x", "y", "z" or 0, 1, 2
        The up axis of the analysis frame: where seats, tops and heights are read.
    kind : str, optional
        "seating", "bed", "table", "storage" or "other" instead of the kind the geometry gives.
        Seating and beds keep the height of their seat, arms and sleeping surface when the
        height changes: the change goes above them, or below when nothing above can take it
        ("other" keeps the plain rule; so does the paper's, ``strategies=()``).
    patterns : "regular", "pitch" or "stretch"
        What a resize does to repeated elements (:mod:`.patterns`): keep them whole with equal
        gaps ("regular"; "pitch" plans the same shares, :func:`resize` adds or removes elements),
        or stretch them as the rest of the axis ("stretch", the paper's behaviour).

    Returns
    -------
    Analysis
    """
    if not isinstance(mesh, Mesh):
        raise ResizeError(f"analyze needs a Mesh, got {type(mesh).__name__}")
    epsilon = _number("epsilon", epsilon, 0.0, 1.0)
    short_run = _number("short_run", short_run, 0.0, 1.0)
    max_distortion_deg = _number("max_distortion_deg", max_distortion_deg, 0.0, 90.0)
    reference_growth = _number("reference_growth", reference_growth, 1.0, 1e6)
    reference_shrink = _number("reference_shrink", reference_shrink, 0.01, 1.0)
    strategies = tuple(strategies)
    unknown = set(strategies) - set(STRATEGIES)
    if unknown:
        raise ResizeError(f"unknown strategy {sorted(unknown)[0]!r}; choose from {', '.join(STRATEGIES)}")
    up = _up_axis(up)
    if patterns not in PATTERN_MODES:
        raise ResizeError(f"unknown patterns mode {patterns!r}; use {', '.join(PATTERN_MODES)}")
    if kind is not None and kind not in KINDS:
        raise ResizeError(f"unknown kind {kind!r}; choose from {', '.join(KINDS)}")
    disabled = _per_axis(disabled, "disabled")
    manual = _per_axis(manual, "manual")
    if not mesh.num_faces:
        raise ResizeError("the mesh has no triangles")
    if groups is not None:
        groups = np.asarray(groups)
        if groups.shape != (mesh.num_vertices,) or groups.dtype.kind not in "iu":
            raise ResizeError(f"groups must be one integer per vertex ({mesh.num_vertices}), "
                              f"got shape {groups.shape}")

    frame_asked = None if frame is None else frame if isinstance(frame, str) else "given"
    if isinstance(frame, str):
        if frame != "natural":
            raise ResizeError(f"unknown frame {frame!r}; use 'natural' or a 3x3 rotation")
        frame = natural_frame(mesh)
    elif frame is not None:
        frame = np.asarray(frame, dtype=np.float64)
        if frame.shape != (3, 3) or not np.allclose(frame @ frame.T, np.eye(3), atol=1e-9):
            raise ResizeError("frame must be a 3x3 rotation matrix (orthonormal rows)")
    points = mesh.vertices if frame is None else mesh.vertices @ frame.T
    options = Options(epsilon, short_run, strategies, np.radians(max_distortion_deg), reference_growth,
                       reference_shrink, fold_check, _shares_mode(patterns))
    with ThreadPoolExecutor(max_workers=1) as background:
        # a big mesh's parts are found on a second core while this one works through the
        # normals and the triangles' ranges (numpy lets go of the interpreter lock)
        parts = background.submit(find_parts, points, mesh.faces, groups) \
            if "rigid-parts" in strategies and mesh.num_faces >= tol.BACKGROUND_FACES else None
        geometry, lo, hi = _face_data(points, mesh.faces)
        reach = np.maximum(np.abs(lo), np.abs(hi))
        if (np.any((hi - lo < tol.FAR_FROM_ORIGIN * reach) & (hi > lo)) or reach.max() > tol.MAX_COORDINATE
                or not np.all(np.isfinite(hi - lo))):
            raise ResizeError(f"the part lies too far from the origin for its size (coordinates up to "
                              f"{reach.max():.3g}, extents {np.round(hi - lo, 6).tolist()}): double "
                              "precision cannot resize it exactly; move it nearer the origin first")
        solid = nondegenerate(geometry.areas, float((hi - lo).max()))
        ctx = Context(points, mesh.faces, geometry, solid, lo, hi, groups,
                      textured=mesh.uvs is not None, up=up if strategies else None, _parts=parts)
        function = find_function(geometry.normals, geometry.areas, solid, geometry.lo, geometry.hi, up, kind)
        # seating and beds: a height change stays out of the seat, arms and sleeping surface
        # (a seat at the top, a stool's: nothing above can take it, the plain rule is the rule)
        kept = [(float(lo[up]), function.keep)] if strategies and function.keep is not None and \
            function.keep < hi[up] - tol.TOP_BAND * (hi[up] - lo[up]) else None
        # a shrink too large for above the arms keeps the seat alone next (core.shrink_tiers)
        low = max((s.level for s in function.surfaces if s.name in ("seat", "sleeping")), default=None)
        kept_low = [(float(lo[up]), low)] if kept and low is not None and low < function.keep else None
        # work every axis needs and none needs the parts for, done while they are found
        if strategies:
            for i in range(3):
                ctx.symmetric(i, epsilon)
        def axis(i):
            here = i == up and not manual.get(AXES[i])
            return analyze_axis(ctx, i, options, disabled.get(AXES[i], ()), manual.get(AXES[i], ()),
                                kept=kept if here else None, kept_low=kept_low if here else None)

        if parts is None:
            axes = [axis(i) for i in range(3)]
        else:  # x on the second core once the parts are found, y and z here
            first = background.submit(axis, 0)
            rest = [axis(i) for i in (1, 2)]
            axes = [first.result()] + rest
    parameters = {"epsilon": epsilon, "short_run": short_run, "strategies": list(strategies),
                  "max_distortion_deg": max_distortion_deg, "reference_growth": reference_growth,
                  "reference_shrink": reference_shrink, "fold_check": bool(fold_check),
                  "frame": frame_asked, "up": AXES[up], "kind": kind, "patterns": patterns,
                  "disabled": {k: list(map(int, v)) for k, v in disabled.items()},
                  "manual": {k: [list(map(float, r)) for r in v] for k, v in manual.items()}}
    analysis = Analysis(mesh, axes, frame, parameters)
    analysis.solid_area = solid_area(geometry.areas, solid)
    for kept in (geometry.normals, geometry.areas):
        kept.flags.writeable = False  # shared with whoever reads them: never changed
    analysis.normals, analysis.areas = geometry.normals, geometry.areas
    analysis.function = function
    analysis._groups = groups
    return analysis


def _shares_mode(patterns):
    """The shares a patterns mode plans: "pitch" lays its elements out on the regular map."""
    return "stretch" if patterns == "stretch" else "regular"


def _face_data(points, faces):
    """The triangles' geometry (:func:`face_geometry`) and the extent (3,) lo, hi of the
    vertices that faces use (of the triangles' ranges)."""
    # volume terms measured from the middle of the vertices' box: well scaled, and (the
    # volume of an open part depends on it) where parts are judged from
    # (column by column: numpy reduces an (n, 3) array along its rows several times slower)
    box = [(points[:, i].min(), points[:, i].max()) for i in range(3)]
    geometry = face_geometry(points, faces, [0.5 * (low + high) for low, high in box])
    return geometry, geometry.lo.min(axis=1), geometry.hi.max(axis=1)


def solid_area(areas, solid):
    """Total area of the triangles with a trustworthy normal (the weight of a mean normal
    change), kept on the analysis so that :func:`.metrics.resize_normal_change` need not
    compute every triangle's area again."""
    return float(np.dot(areas, solid))


def _number(name, value, low, high):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ResizeError(f"{name} must be a number, got {value!r}") from None
    if not (low <= value <= high):
        raise ResizeError(f"{name} must be between {low:g} and {high:g}, got {value:g}")
    return value


def _up_axis(up):
    if isinstance(up, str) and up in AXES:
        return AXES.index(up)
    if not isinstance(up, bool) and isinstance(up, (int, np.integer)) and 0 <= up < 3:
        return int(up)
    raise ResizeError(f"up must be x, y or z (or 0, 1, 2), got {up!r}")


def _per_axis(mapping, what):
    mapping = dict(mapping or {})
    for key in mapping:
        if key not in AXES:
            raise ResizeError(f"{what}: unknown axis {key!r}; use x, y or z")
    return mapping
