"""The analysis of a solid: tessellate it, run the core analysis, fit the slabs to the B-rep.

The core finds slabs on the tessellation. A triangle of a rounded edge that leans on the axis
by less than epsilon can end a protected range a little inside the fillet, so each slab's ends
are then pulled in to where the B-rep's faces that are not sides of a prism along the axis end
(a fillet's boundary, an end face). The slabs of the result never reach into such faces, so the
pieces between the cut planes are prisms, and the extent is the B-rep's own, not the
tessellation's.
"""

import collections
import dataclasses
import math

import numpy as np

from ..core import AXES, Analysis, Mesh, ResizeError, analyze
from ..core import tol as core_tol
from ..core.defaults import ANGULAR_DEFLECTION_DEG, EPSILON, LINEAR_DEFLECTION_MM, PATTERNS, SHORT_RUN
from . import tol
from .freecad_env import import_freecad
from .state import axis_from_state, axis_state

import_freecad()
import FreeCAD  # noqa: E402
import Part  # noqa: E402

from ..core.frame import natural_frame
from ..core.function import Function
from .meshkernel import dump

# The tessellation's defaults (core.defaults) are fine enough that a 10 mm fillet gets a dozen
# facets; the slabs are fitted to the B-rep after, so a coarser one changes the speed, not the result.

#: Fallbacks that keep solids exact: rigid parts only translate. The ``epsilon`` fallback would
#: stretch leaning faces, which cannot be done exactly, so solids do not use it.
SOLID_STRATEGIES = ("rigid-parts",)


@dataclasses.dataclass
class ShapeAnalysis:
    """The analysis of a solid, in its own frame (or the analysis frame when one is given).

    analysis : Analysis
        The core analysis of the tessellation, with slab ends and extents fitted to the B-rep.
    mesh : Mesh
        The tessellation (the solids' meshes one after another).
    solid_vertices : list of (start, stop)
        The rows of ``mesh.vertices`` of each of the shape's solids.
    rigid : list of dict
        Per axis, solid index -> axis coordinate it moves with (solids that move rigidly).
    not_prismatic : list of list of (lo, hi)
        Per axis, slabs holding a face that is not a side of a prism along the axis: resizing
        that axis is refused while they are active.
    """

    analysis: Analysis
    mesh: Mesh
    solid_vertices: list
    rigid: list
    not_prismatic: list
    #: Rows of ``mesh.vertices`` of each extra mesh analysed with the solids (after theirs).
    mesh_vertices: list = dataclasses.field(default_factory=list)

    @property
    def axes(self):
        return self.analysis.axes

    def axis(self, name):
        return self.analysis.axis(name)

    def to_state(self):
        """Everything a resize needs, as JSON-able data (the tessellation is left out).

        Returns
        -------
        dict
            ``axes`` (the fitted :class:`AxisAnalysis` fields per axis), ``frame``,
            ``parameters``, ``rigid``, ``not_prismatic``, ``solid_vertices``, ``mesh_vertices``,
            ``function`` (the functional surfaces and named dimensions, or None).
        """
        analysis = self.analysis
        return {
            "axes": [axis_state(axis) for axis in analysis.axes],
            "frame": None if analysis.frame is None else np.asarray(analysis.frame).tolist(),
            "parameters": analysis.parameters,
            "rigid": [{str(j): float(c) for j, c in moving.items()} for moving in self.rigid],
            "not_prismatic": [[list(map(float, r)) for r in middles] for middles in self.not_prismatic],
            "solid_vertices": [list(map(int, r)) for r in self.solid_vertices],
            "mesh_vertices": [list(map(int, r)) for r in self.mesh_vertices],
            "function": None if analysis.function is None else analysis.function.to_dict(),
        }

    @classmethod
    def from_state(cls, state, mesh=None):
        """The analysis :meth:`to_state` gave, without tessellating again.

        Parameters
        ----------
        state : dict
        mesh : Mesh, optional
            The tessellation, when the caller has it (previews need one; a resize does not).
        """
        axes = [axis_from_state(a) for a in state["axes"]]
        frame = None if state.get("frame") is None else np.asarray(state["frame"], dtype=np.float64)
        analysis = Analysis(mesh, axes, frame, dict(state.get("parameters") or {}))
        if state.get("function") is not None:
            analysis.function = Function.from_dict(state["function"])
        rigid = [{int(j): float(c) for j, c in moving.items()} for moving in state["rigid"]]
        middles = [[tuple(r) for r in m] for m in state["not_prismatic"]]
        return cls(analysis, mesh, [tuple(r) for r in state["solid_vertices"]], rigid, middles,
                   [tuple(r) for r in state.get("mesh_vertices", [])])


def solids_of(shape):
    """The solids of a shape; a ResizeError when it has none, or when it also holds faces,
    shells, wires, edges or vertices outside any solid (an exact resize would lose them)."""
    solids = list(shape.Solids)
    if not solids:
        kind = shape.ShapeType
        raise ResizeError(f"exact resizing needs a closed solid; this shape is a {kind} with "
                          f"{len(shape.Faces)} face(s) and no solid (resize its mesh instead)")
    loose = loose_shapes(shape)
    if loose:
        counts = collections.Counter(s.ShapeType.lower() for s in loose)
        what = ", ".join(f"{n} {kind}{'s' if n > 1 else ''}" for kind, n in sorted(counts.items()))
        raise ResizeError(f"exact resizing needs solids only; this {shape.ShapeType.lower()} also "
                          f"holds {what} outside any solid, which the resize would lose: remove "
                          f"them or make them solids (or resize its mesh instead)")
    return solids


def loose_shapes(shape):
    """The parts of a compound that are not solids (faces, shells, wires, edges, vertices).

    Parameters
    ----------
    shape : Part.Shape

    Returns
    -------
    list of Part.Shape
        Empty for a solid, a compsolid, or a compound of those.
    """
    if shape.ShapeType in ("Solid", "CompSolid"):
        return []
    if shape.ShapeType != "Compound":
        return [shape]
    out = []
    for child in shape.childShapes():
        out.extend(loose_shapes(child))
    return out


def tessellate(shape, linear_deflection=LINEAR_DEFLECTION_MM, angular_deflection_deg=ANGULAR_DEFLECTION_DEG):
    """Triangulate a shape solid by solid.

    Parameters
    ----------
    shape : Part.Shape
    linear_deflection : float
        Largest chord deviation, mm.
    angular_deflection_deg : float
        Largest angle between neighbouring facets, degrees.

    Returns
    -------
    mesh : Mesh
        The solids' meshes one after another (points shared between faces of a solid merged).
    solid_vertices : list of (start, stop)
        Rows of each solid in ``mesh.vertices``.
    """
    import MeshPart

    linear_deflection = _positive("linear deflection", linear_deflection)
    angular = math.radians(_positive("angular deflection", angular_deflection_deg))
    points, faces, ranges, start = [], [], [], 0
    for solid in solids_of(shape):
        mesh_object = MeshPart.meshFromShape(Shape=solid, LinearDeflection=linear_deflection,
                                             AngularDeflection=angular, Relative=False)
        template = dump(mesh_object)
        points.append(template.points())
        faces.append(template.faces() + start)
        ranges.append((start, start + template.num_points))
        start += template.num_points
    return Mesh(np.vstack(points), np.vstack(faces)), ranges


def analyze_shape(shape, epsilon=EPSILON, short_run=SHORT_RUN, *, disabled=None, manual=None,
                  linear_deflection=LINEAR_DEFLECTION_MM, angular_deflection_deg=ANGULAR_DEFLECTION_DEG,
                  frame=None, turn=None, meshes=(), kind=None, patterns=PATTERNS):
    """Analyse a solid for exact resizing.

    Parameters
    ----------
    shape : Part.Shape
        One or more solids, in the frame whose x, y, z the sizes refer to (reset the placement of
        a document object's shape to analyse it in its own frame).
    epsilon, short_run, disabled, manual
        As in :func:`SARWorkbench.core.analyze`.
    linear_deflection : float
        Tessellation chord deviation, mm.
    angular_deflection_deg : float
        Tessellation angle, degrees.
    frame : None or "natural"
        "natural" analyses in the frame that lines the part's faces up with the axes.
    turn : (3, 3) float, optional
        A signed permutation of the axes (rows: which of the shape's axes, with which sign, is
        the analysis' x, y and z), applied after the natural frame: for parts whose up is not z.
    patterns : "regular" or "stretch"
        Rows of congruent elements kept regular or stretched (:func:`SARWorkbench.core.analyze`;
        "pitch" is refused: an exact solid gets no copies of a feature).
    meshes : sequence of Mesh
        Meshes analysed together with the solids (in the shape's frame): furniture of solids
        and meshes. They keep slabs off what they protect; resizing them is the core's job,
        on ``mesh`` (their rows are ``mesh_vertices``).
    kind : str or None
        What the piece is for (:mod:`SARWorkbench.core.function`); None reads it from the geometry.

    Returns
    -------
    ShapeAnalysis
    """
    mesh, ranges = tessellate(shape, linear_deflection, angular_deflection_deg)
    mesh_rows = []
    if meshes:
        points, faces, start = [mesh.vertices], [mesh.faces], mesh.num_vertices
        for extra in meshes:
            points.append(extra.vertices)
            faces.append(extra.faces + start)
            mesh_rows.append((start, start + extra.num_vertices))
            start += extra.num_vertices
        mesh = Mesh(np.vstack(points), np.vstack(faces))
    turn = None if turn is None else np.asarray(turn, dtype=np.float64)
    given = turn
    if frame is not None:
        if frame != "natural":
            raise ResizeError(f"unknown frame {frame!r}; use 'natural' or None")
        # the mesh's frame is good to ~1e-8 rad; the B-rep's planes give it to float precision,
        # which the prism test (1e-9) needs
        given = refine_frame(shape, _natural(mesh))
        if turn is not None:
            given = turn @ given
    analysis = analyze(mesh, epsilon, short_run, disabled=disabled, manual=manual,
                       strategies=SOLID_STRATEGIES, frame=given, fold_check=False, kind=kind,
                       patterns=_solid_patterns(patterns))
    framed = to_frame(shape, analysis.frame)
    solids = solids_of(framed)
    bounds = exact_bounds(framed)
    for extra in meshes:
        points = extra.vertices if analysis.frame is None else extra.vertices @ analysis.frame.T
        bounds[0] = np.minimum(bounds[0], points.min(axis=0))
        bounds[1] = np.maximum(bounds[1], points.max(axis=0))
    axes, rigid, not_prismatic = [], [], []
    for i, axis in enumerate(analysis.axes):
        moving = _rigid_solids(axis, ranges)
        for j, centre in moving.items():
            if math.isfinite(centre):  # the B-rep's own centre, not the tessellation's
                box = solids[j].copy().BoundBox
                moving[j] = 0.5 * ((box.XMin, box.YMin, box.ZMin)[i] + (box.XMax, box.YMax, box.ZMax)[i])
        kept = [solid for j, solid in enumerate(solids) if j not in moving]
        faces = [face for solid in kept for face in solid.Faces]
        vertices = np.unique([v.Point[i] for solid in kept for v in solid.Vertexes])
        fitted, middles = _fit_axis(axis, faces, vertices, i, bounds[:, i])
        axes.append(fitted)
        rigid.append(moving)
        not_prismatic.append(middles)
    fitted_analysis = Analysis(mesh, axes, analysis.frame, dict(analysis.parameters, exact=True))
    fitted_analysis.function = analysis.function  # what the piece is for: the slabs' fit keeps it
    return ShapeAnalysis(fitted_analysis, mesh, ranges, rigid, not_prismatic, mesh_rows)


def _solid_patterns(patterns):
    """The patterns mode an exact solid is analysed in: "pitch" would copy features, which an
    exact resize does not do (refused)."""
    if patterns == "pitch":
        raise ResizeError("patterns='pitch' adds or removes elements of meshes; an exact solid keeps its "
                          "features (copies of a feature are not made): use 'regular' or 'stretch'")
    return patterns


def _natural(mesh):
    return natural_frame(mesh)


def refine_frame(shape, frame):
    """A frame close to the given one whose axes are the shape's own plane normals and
    cylinder axes (area-weighted), orthonormal to float precision.

    Parameters
    ----------
    shape : Part.Shape
    frame : (3, 3) float
        Rows are the approximate axes.

    Returns
    -------
    (3, 3) float
        The refined rotation, or ``frame`` when fewer than two axes have such faces.
    """
    frame = np.asarray(frame, dtype=np.float64)
    sums = np.zeros((3, 3))
    weights = np.zeros(3)
    for face in shape.Faces:
        surface = face.Surface
        if not isinstance(surface, (Part.Plane, Part.Cylinder)):
            continue
        direction = np.array(tuple(surface.Axis), dtype=np.float64)
        local = frame @ direction
        k = int(np.argmax(np.abs(local)))
        if abs(local[k]) < 1.0 - tol.FRAME_SNAP:
            continue
        sums[k] += face.Area * np.sign(local[k]) * direction
        weights[k] += face.Area
    voted = np.argsort(-weights)[:2]
    if weights[voted[1]] <= 0:
        return frame
    axes = [None, None, None]
    first, second = sorted(voted)
    a = sums[first] / np.linalg.norm(sums[first])
    b = sums[second] - (sums[second] @ a) * a
    b /= np.linalg.norm(b)
    axes[first], axes[second] = a, b
    third = 3 - first - second
    c = np.cross(a, b)
    # keep a right-handed frame with the rows in x, y, z order
    axes[third] = c if (first, second) != (0, 2) else -c
    out = np.array(axes)
    return out if np.linalg.det(out) > 0 else frame


def to_frame(shape, frame):
    """A copy of the shape turned into the analysis frame (rows of ``frame`` become x, y, z)."""
    if frame is None:
        return shape
    return _rotated(shape, np.asarray(frame))


def from_frame(shape, frame):
    """Undo :func:`to_frame`."""
    if frame is None:
        return shape
    return _rotated(shape, np.asarray(frame).T)


def _rotated(shape, rotation):
    values = [float(rotation[r, c]) for r in range(3) for c in range(3)]
    matrix = FreeCAD.Matrix(values[0], values[1], values[2], 0.0,
                            values[3], values[4], values[5], 0.0,
                            values[6], values[7], values[8], 0.0,
                            0.0, 0.0, 0.0, 1.0)
    return baked(shape, matrix)


def baked(shape, matrix=None):
    """A shape whose placement (and a rigid ``matrix`` on top) is in its geometry, its own
    placement the identity (the shape itself when there is nothing to bake, else a copy). A document object's Shape takes the object's Placement at every
    recompute, replacing the shape's own: what the shape holds must be in its geometry."""
    located = shape.Placement.toMatrix()
    if matrix is None and located == FreeCAD.Matrix():
        return shape
    out = shape.copy()
    out.Placement = FreeCAD.Placement()
    out.transformShape((matrix if matrix is not None else FreeCAD.Matrix()).multiply(located), True)
    return out


def exact_bounds(shape):
    """(2, 3) float: the shape's exact extent along x, y and z.

    ``Shape.BoundBox`` is exact for planes and the quadrics of fillets but padded for B-splines,
    and once a shape is meshed it bounds the mesh nodes, which can miss a curved face's extreme.
    So each side is found on the faces that reach it: a flat face across the axis gives it
    exactly; otherwise the distance from a plane beyond the padded box to those faces, which is
    exact for any surface. (The distance to the whole shape is exact too, but takes seconds
    on furniture of a few hundred faces.)
    """
    box = shape.copy().BoundBox  # a copy holds no mesh, so this box bounds the geometry
    lows = [box.XMin, box.YMin, box.ZMin]
    highs = [box.XMax, box.YMax, box.ZMax]
    margin = tol.PLANE_MARGIN * max(box.DiagonalLength, 1.0)
    near = tol.BOUNDS_NEAR_MM + tol.BOUNDS_NEAR * max(box.DiagonalLength, 1.0)
    faces = shape.Faces
    face_boxes = np.array([[(b.XMin, b.YMin, b.ZMin), (b.XMax, b.YMax, b.ZMax)]
                           for b in (f.copy().BoundBox for f in faces)]).reshape(len(faces), 2, 3)
    out = np.array([lows, highs], dtype=np.float64)
    for i in range(3):
        for side, position in ((0, lows[i] - margin), (1, highs[i] + margin)):
            edge = (lows if side == 0 else highs)[i]
            reach = face_boxes[:, side, i]
            touching = [faces[k] for k in np.flatnonzero(np.abs(reach - edge) <= near)]
            caps = [k for k in np.flatnonzero(np.abs(reach - edge) <= near)
                    if face_kind(faces[k], i) == "cap" and isinstance(faces[k].Surface, Part.Plane)]
            if caps:
                values = [face_range(faces[k], i)[0] for k in caps]
                flat = min(values) if side == 0 else max(values)
                beyond = reach - flat if side == 1 else flat - reach
                if beyond.max() <= near:
                    # a flat face across the axis is the side; the others reach no further than
                    # their boxes' padding (tangent fillets, sides ending on it)
                    out[side, i] = flat
                    continue
            plane = cut_plane(i, position, lows, highs, margin)
            target = Part.makeCompound(touching) if touching else shape
            distance = plane.distToShape(target)[0]
            out[side, i] = position + distance if side == 0 else position - distance
    return out


def cut_plane(i, position, lows, highs, margin):
    """A square face across axis i at a position, reaching ``margin`` beyond the given box."""
    j, k = [a for a in range(3) if a != i]
    corners = []
    for a, b in ((lows[j] - margin, lows[k] - margin), (highs[j] + margin, lows[k] - margin),
                 (highs[j] + margin, highs[k] + margin), (lows[j] - margin, highs[k] + margin)):
        point = [0.0, 0.0, 0.0]
        point[i], point[j], point[k] = position, a, b
        corners.append(FreeCAD.Vector(*point))
    return Part.Face(Part.makePolygon(corners + corners[:1]))


def axis_vector(i):
    return FreeCAD.Vector(*(1.0 if k == i else 0.0 for k in range(3)))


def face_kind(face, i):
    """How a face sits along axis i: "cap" (a plane across it), "side" (a side of a prism
    along it: its normal is perpendicular to the axis everywhere) or "other"."""
    surface = face.Surface
    a = axis_vector(i)
    if isinstance(surface, Part.Plane):
        along = abs(surface.Axis.dot(a))
        return "cap" if along > 1.0 - tol.PRISM_NORMAL else "side" if along < tol.PRISM_NORMAL else "other"
    if isinstance(surface, Part.Cylinder):
        return "side" if abs(surface.Axis.dot(a)) > 1.0 - tol.PRISM_NORMAL else "other"
    if isinstance(surface, Part.SurfaceOfExtrusion):
        direction = FreeCAD.Vector(surface.Direction)
        direction.normalize()
        return "side" if abs(direction.dot(a)) > 1.0 - tol.PRISM_NORMAL else "other"
    if isinstance(surface, (Part.Cone, Part.Sphere, Part.Toroid)):
        return "other"
    u0, u1, v0, v1 = face.ParameterRange
    n = tol.NORMAL_SAMPLES
    along = []
    for u in np.linspace(u0, u1, n):
        for v in np.linspace(v0, v1, n):
            try:
                along.append(abs(face.normalAt(float(u), float(v)).dot(a)))
            except Part.OCCError:
                continue  # a singular point (a pole): says nothing about the rest
    if along and max(along) < tol.PRISM_NORMAL:
        return "side"
    if along and min(along) > 1.0 - tol.PRISM_NORMAL:
        # a flat face across the axis held as a B-spline (lofts, STEP exports): a cap when flat
        box = face.copy().BoundBox
        thickness = (box.XLength, box.YLength, box.ZLength)[i]
        if thickness <= tol.SNAP_MM:
            return "cap"
    return "other"


def face_range(face, i):
    """(lo, hi) of a face along axis i: exact for a cap, never too short for any other face."""
    surface = face.Surface
    if isinstance(surface, Part.Plane) and abs(surface.Axis[i]) > 1.0 - tol.PRISM_NORMAL:
        position = face.Vertexes[0].Point[i] if face.Vertexes else surface.Position[i]
        return position, position
    box = face.copy().BoundBox  # the geometry's box, not the display mesh's
    return ((box.XMin, box.XMax), (box.YMin, box.YMax), (box.ZMin, box.ZMax))[i]


def _snap(value, candidates):
    """The candidate within the tessellation's error of value (``tol.SNAP_MM``, or
    ``tol.TESSELLATION_REL`` of the coordinate where that is more), else value."""
    if len(candidates):
        k = int(np.argmin(np.abs(candidates - value)))
        if abs(candidates[k] - value) <= max(tol.SNAP_MM, abs(value) * tol.TESSELLATION_REL):
            return float(candidates[k])
    return value


def _rigid_solids(axis, ranges):
    """Solid index -> axis coordinate it moves with, for the solids the analysis moves rigidly."""
    if axis.rigid_vertices is None or not len(axis.rigid_vertices):
        return {}
    centre_of = dict(zip(axis.rigid_vertices.tolist(), axis.rigid_samples.tolist()))
    out = {}
    for j, (start, stop) in enumerate(ranges):
        if stop > start and all(k in centre_of for k in (start, stop - 1)):
            out[j] = centre_of[start]
    return out


def _fit_axis(axis, faces, vertices, i, bounds):
    """The axis analysis with slab ends pulled in to the B-rep's protected faces and the B-rep's
    exact extent; plus the slabs that hold a non-prism face in their middle."""
    lo, hi = float(bounds[0]), float(bounds[1])
    if not axis.slabs:
        return dataclasses.replace(axis, lo=lo, hi=hi, fold_low=-np.inf, fold_high=np.inf), []
    protected = sorted(face_range(face, i) for face in faces if face_kind(face, i) != "side")
    slabs, middles, notes = [], [], list(axis.notes)
    for k, slab in enumerate(axis.slabs):
        # onto the vertices first: a float32 end just past a shelf's face would hold that face
        s_lo, s_hi = _snap(slab.lo, vertices), _snap(slab.hi, vertices)
        moved = True
        while moved:
            moved = False
            for r_lo, r_hi in protected:
                if r_hi <= s_lo + tol.PLANE_MM or r_lo >= s_hi - tol.PLANE_MM:
                    continue  # no overlap with the slab's inside
                if r_lo <= s_lo + tol.PLANE_MM:
                    s_lo, moved = r_hi, True
                elif r_hi >= s_hi - tol.PLANE_MM:
                    s_hi, moved = r_lo, True
        s_lo, s_hi = _snap(s_lo, vertices), _snap(s_hi, vertices)
        s_hi = max(s_hi, s_lo)
        inside = [r for r in protected if r[0] > s_lo + tol.PLANE_MM and r[1] < s_hi - tol.PLANE_MM]
        if inside and slab.active:
            middles.append((s_lo, s_hi))
            notes.append(f"slab {k} on {axis.name} ({s_lo:.6g} .. {s_hi:.6g}) holds a face that is "
                         f"not parallel to {axis.name}: an exact resize of {axis.name} is refused "
                         f"while it is active")
        if slab.length - (s_hi - s_lo) > 1e3 * tol.PLANE_MM:
            notes.append(f"slab {k} on {axis.name} fitted to the solid's faces: "
                         f"{slab.lo:.6g} .. {slab.hi:.6g} -> {s_lo:.6g} .. {s_hi:.6g}")
        slabs.append((slab, s_lo, s_hi))
    # every direction's shares follow the fitted lengths (a run's density stays), renormalised
    kept = [s.active and b - a > tol.PLANE_MM for s, a, b in slabs]
    shares = {}
    for direction in ("grow", "shrink", "deep"):
        raw = [s.share(direction) * (b - a) / s.length if on and s.length > 0 else 0.0
               for (s, a, b), on in zip(slabs, kept)]
        total = sum(raw)
        shares[direction] = [r / total if total > 0 else 0.0 for r in raw]
    fitted = tuple(
        dataclasses.replace(s, lo=a, hi=b, active=on and any(shares[d][k] > 0 for d in shares),
                            ratio=shares["grow"][k], shrink_ratio=shares["shrink"][k], deep_ratio=shares["deep"][k])
        for k, ((s, a, b), on) in enumerate(zip(slabs, kept)))
    deep_from = None
    if axis.deep_from is not None and any(shares["deep"]):
        # the first stage takes the shrink runs down to the slope floor, on their fitted lengths
        deep_from = -(1.0 - core_tol.SHRINK_MIN_SLOPE) * sum(
            b - a for (s, a, b), r in zip(slabs, shares["shrink"]) if r > 0)
    strategy = axis.strategy if any(shares["grow"]) else "none"
    shrink_strategy = axis.shrink_strategy if any(shares["shrink"]) else "none"
    return dataclasses.replace(axis, lo=lo, hi=hi, slabs=fitted, strategy=strategy, shrink_strategy=shrink_strategy,
                               deep_from=deep_from, deep_strategy=axis.deep_strategy if deep_from else None,
                               fold_low=-np.inf, fold_high=np.inf, notes=tuple(notes)), middles


def _positive(name, value):
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ResizeError(f"{name} must be a positive number, got {value:g}")
    return value


__all__ = ["ANGULAR_DEFLECTION_DEG", "AXES", "LINEAR_DEFLECTION_MM", "ShapeAnalysis",
           "analyze_shape", "face_kind", "exact_bounds", "loose_shapes", "solids_of", "tessellate"]
