"""The exact resize of a solid along one axis on its own faces: no cut, no fuse, no sewing.

Along the axis the map is a translation outside the active slabs and affine inside them, where
the solid is a prism (:func:`~.pieces.check_prisms`). So every face of the source either lies
where the map only translates (it moves, as a located copy of itself) or lies on a surface the
map leaves in place (a plane or a cylinder along the axis, crossed by slabs): only the edges of
such a face move, and a line along the axis stays a line between its moved ends. Each such face
is the source face with its edges replaced (OCC's ``BRepTools_ReShape``), and the solid is the
source with its faces replaced, in place: the result has the source's faces in the source's
order and its edges shared the same way, with nothing to merge, sew or reorder.

A face on a cylinder needs its edges' curves on the cylinder (OCC's pcurves); its edges are
fresh copies here (the source's are never written to), and ``ShapeFix`` adds the curves. Where
such an edge also bounds a curved face that only moves (a fillet's sphere or torus), its copy is
taken from a copy of that face, so it carries the curve on that face already and ShapeFix never
sees the face. Whatever this does not cover (a crossed face on another surface, an edge inside a
slab that is no line along the axis, a seam on a crossed cylinder, a face OCC's check fails)
gives None: the caller resizes that solid the other way (:class:`~.plans.GluePlan`).
"""

import numpy as np

from ..core import axismap
from . import tol
from .analysis import Part, axis_vector


class _SubShapes:
    """The index of each of a solid's edges (or vertices) by identity: ``index[edge]``.

    OCC's hash codes are bucket numbers, not identities (two edges of a 600-face sofa share
    one now and then), so a bucket holding several is resolved with ``isSame``.
    """

    def __init__(self, shapes):
        self._buckets = {}
        for k, shape in enumerate(shapes):
            self._buckets.setdefault(shape.hashCode(), []).append((k, shape))

    def __getitem__(self, shape):
        bucket = self._buckets[shape.hashCode()]
        if len(bucket) == 1:
            return bucket[0][0]
        return next(k for k, other in bucket if other.isSame(shape))


class StretchPlan:
    """What a size change does to one solid along axis i, worked out once (cheap: no cut).

    Parameters
    ----------
    solid : Part.Solid
    i : int
        The axis, 0..2.
    known_valid : bool
        The solid is known to pass OCC's check (a stage's result, a document's source): the
        first build does not check it again.
    state : dict, optional
        :meth:`to_state` of a plan of this solid (a document keeps it); one that does not fit
        the solid's counts is ignored and the solid walked again.
    """

    def __init__(self, solid, i, known_valid=False, state=None):
        self.solid, self.i = solid, i
        self.faces, self.edges, self.vertices = solid.Faces, solid.Edges, solid.Vertexes
        self._source_valid = True if known_valid else None
        #: whether what the plan reads of the faces came from a state (else they were walked)
        self.from_state = state is not None and self._restore(state)
        if self.from_state:
            return
        edge_index, vertex_index = _SubShapes(self.edges), _SubShapes(self.vertices)
        if any(not face.Vertexes for face in self.faces):
            raise ValueError("a face without vertices")  # a whole sphere, say: the caller falls back
        a = axis_vector(i)
        #: per face: the indices of its edges (in the order the face holds them), its surface
        #: ("plane" or "cylinder" when the map can leave it in place, else None), whether a plane
        self.face_edge_indices, self.face_surface, self.face_is_plane = [], [], []
        face_ranges = np.empty((len(self.faces), 2))
        self.edge_faces = [[] for _ in self.edges]
        for k, face in enumerate(self.faces):
            own = face.Edges
            indices = [edge_index[e] for e in own]
            self.face_edge_indices.append(indices)
            for e in indices:
                self.edge_faces[e].append(k)
            face_ranges[k] = _range(face.BoundBox, i)
            surface = face.Surface
            if isinstance(surface, Part.Plane) and abs(surface.Axis.dot(a)) < tol.PRISM_NORMAL:
                kind = "plane"
            elif (isinstance(surface, Part.Cylinder) and abs(surface.Axis.dot(a)) > 1.0 - tol.PRISM_NORMAL
                  and not any(e.isSeam(face) for e in own)):
                kind = "cylinder"
            else:
                kind = None
            self.face_surface.append(kind)
            self.face_is_plane.append(isinstance(surface, Part.Plane))
        self.face_ranges = face_ranges
        # a vertex of each face: what a face that only moves moves by
        self.face_vertex = np.array([vertex_index[face.Vertexes[0]] for face in self.faces])
        edge_ranges = np.empty((len(self.edges), 2))
        self.edge_ends = np.empty((len(self.edges), 2), dtype=np.int64)
        self.edge_is_axis_line = np.zeros(len(self.edges), dtype=bool)
        for k, e in enumerate(self.edges):
            self.edge_ends[k] = (vertex_index[e.firstVertex()],
                                 vertex_index[e.lastVertex()])
            edge_ranges[k] = _range(e.BoundBox, i)
            try:
                curve = None if e.Degenerated else e.Curve  # a degenerate edge has no curve
            except TypeError:  # a curve FreeCAD has no type for: not a line, whatever it is
                curve = None
            if isinstance(curve, Part.Line):
                self.edge_is_axis_line[k] = abs(curve.Direction.dot(a)) > 1.0 - tol.PRISM_NORMAL
        self.edge_ranges = edge_ranges
        self.vertex_x = np.array([v.Point[i] for v in self.vertices])

    #: What :meth:`to_state` keeps (the rest follows from it or is read from the solid).
    STATE = ("face_edge_indices", "face_surface", "face_is_plane", "face_ranges", "face_vertex",
             "edge_ends", "edge_is_axis_line", "edge_ranges", "vertex_x")

    def to_state(self):
        """What the plan read from the solid's faces and edges, JSON-able: a document keeps it,
        so that a reopened one does not walk the faces again (some 0.1 s on 200 faces)."""
        out = {name: getattr(self, name) for name in self.STATE}
        return {name: value.tolist() if isinstance(value, np.ndarray) else value
                for name, value in out.items()} | {"counts": self._counts()}

    def _counts(self):
        return [len(self.faces), len(self.edges), len(self.vertices)]

    def _restore(self, state):
        """Take a :meth:`to_state` of this solid; False (nothing taken) when it does not fit."""
        try:
            if list(state["counts"]) != self._counts():
                return False
            self.face_edge_indices = [list(map(int, k)) for k in state["face_edge_indices"]]
            self.face_surface = list(state["face_surface"])
            self.face_is_plane = list(map(bool, state["face_is_plane"]))
            self.face_ranges = np.array(state["face_ranges"], dtype=np.float64).reshape(-1, 2)
            self.face_vertex = np.array(state["face_vertex"], dtype=np.int64)
            self.edge_ends = np.array(state["edge_ends"], dtype=np.int64).reshape(-1, 2)
            self.edge_is_axis_line = np.array(state["edge_is_axis_line"], dtype=bool)
            self.edge_ranges = np.array(state["edge_ranges"], dtype=np.float64).reshape(-1, 2)
            self.vertex_x = np.array(state["vertex_x"], dtype=np.float64)
        except (KeyError, TypeError, ValueError):
            return False
        self.edge_faces = [[] for _ in self.edges]
        for k, indices in enumerate(self.face_edge_indices):
            for e in indices:
                self.edge_faces[e].append(k)
        return (len(self.face_edge_indices) == len(self.faces) and len(self.edge_ends) == len(self.edges)
                and len(self.vertex_x) == len(self.vertices))


    def carried_to(self, solid, known_valid=False):
        """This plan for another solid with this one's faces, edges and vertices in their order
        and the same ranges along axis i (this solid stretched on its own faces along another
        axis, or moved across i): what was read of the faces is shared, nothing walked. None when
        the counts differ (the solid is not such a one)."""
        plan = StretchPlan.__new__(StretchPlan)
        plan.solid, plan.i = solid, self.i
        plan.faces, plan.edges, plan.vertices = solid.Faces, solid.Edges, solid.Vertexes
        if plan._counts() != self._counts():
            return None
        plan._source_valid = True if known_valid else None
        plan.from_state = True
        for name in self.STATE + ("edge_faces",):
            setattr(plan, name, getattr(self, name))  # read only: shared
        return plan

    def build(self, axis, delta, offset):
        """The solid through axis i's map, or None where this way does not cover it.

        Parameters
        ----------
        axis : AxisAnalysis
        delta, offset : float
            The axis' size change and the anchor's translation, mm.
        """
        # what is kept or moved is the source's: valid when the source is (checked once), and
        # each face rebuilt is checked below, so the result passes OCC's check as a whole
        if self._source_valid is None:
            self._source_valid = bool(self.solid.isValid())
        if not self._source_valid:
            return None
        move = _Moves(self, axis, delta, offset)
        faces = self.faces
        rigid_faces, face_shift = move.rigid_faces, move.face_shift
        rigid_edges, edge_shift = move.rigid_edges, move.edge_shift
        stretched = np.flatnonzero(~rigid_faces)
        if any(self.face_surface[k] is None for k in stretched):
            return None
        # the edges of the crossed faces that change (each made along its own curve's
        # direction): a moved copy, or for a line along the axis a new line between moved ends
        new_edges = {}
        for k in stretched:
            for e in self.face_edge_indices[k]:
                if e in new_edges:
                    continue
                if rigid_edges[e]:
                    if move.moves(edge_shift[e]):
                        new_edges[e] = _forward(move.edge(e, edge_shift[e]))
                elif self.edge_is_axis_line[e]:
                    first, last = self.edge_ends[e]
                    new_edges[e] = _line_between(move.vertex(first), move.vertex(last))
                else:
                    return None
        # a crossed cylinder's edges take their curves on it from ShapeFix, which writes them into
        # the edges it is given: so every edge it has is the resize's own, never the source's
        # (the edges that only move become fresh copies, in every face that has them). A curved
        # face that only moves holds some of them: there the copy is its own copy's edge, which
        # has the curve on it already (ShapeFix never sees that face: it would redo its seams)
        curved = [k for k in stretched if self.face_surface[k] == "cylinder"]
        fresh, beside_edges = set(), []
        for k in curved:
            for e in self.face_edge_indices[k]:
                if e in fresh or not rigid_edges[e]:
                    continue
                moved = new_edges.get(e) or _forward(self.edges[e])
                neighbour = next((f for f in self.edge_faces[e] if rigid_faces[f] and not self.face_is_plane[f]),
                                 None)
                if neighbour is None:
                    new_edges[e] = _fresh_copy(moved)
                else:
                    new_edges[e] = move.edge_with_curve_on(neighbour, e, moved)
                    beside_edges.append(e)
                fresh.add(e)
        rebuilt = set(stretched.tolist()) | {f for e in fresh for f in self.edge_faces[e]}
        replaced, crossed_cylinders = [], []
        for k in range(len(faces)):
            if k in rebuilt:
                base = faces[k] if not rigid_faces[k] else move.face(k, face_shift[k])
                pairs = []
                for held, e in zip(base.Edges, self.face_edge_indices[k]):
                    if e in new_edges and (not rigid_faces[k] or e in fresh):
                        pairs.append((held, new_edges[e] if held.Orientation == "Forward"
                                      else new_edges[e].reversed()))
                face = base.replaceShape(pairs)
                if not rigid_faces[k] and not self.face_is_plane[k]:  # on edges of its own only
                    crossed_cylinders.append((len(replaced), face))
                replaced.append((faces[k], face))
            elif move.moves(face_shift[k]):
                replaced.append((faces[k], move.face(k, face_shift[k])))
        if crossed_cylinders and not _with_pcurves(replaced, crossed_cylinders):
            return None
        # ShapeFix wrote into the edges these share with the cylinders: check those after it
        # (OCC's check of an edge compares each of its curves on a face with its curve in space;
        # the rest of such a face is the source's, moved)
        if not all(new_edges[e].isValid() for e in beside_edges):
            return None
        result = self.solid.replaceShape(replaced) if replaced else self.solid.copy()
        solids = result.Solids
        if (len(solids) != 1 or len(solids[0].Faces) != len(faces) or len(result.Edges) != len(self.edges)
                or len(result.Vertexes) != len(self.vertices)):
            return None  # the faces did not join up as the source's do
        return solids[0]


class _Moves:
    """One size change's displacements along the axis: of each vertex, and of each edge and face
    that only translates (equal to rounding: one value), and the source moved by each of them
    (one located copy per displacement, so that what it holds stays shared)."""

    def __init__(self, plan, axis, delta, offset):
        self.plan = plan
        displacement = lambda x: axismap.displacement(axis, delta, offset, x)  # noqa: E731
        knots = axismap.knots(axis, delta, offset)[0]
        knot_shift = displacement(knots)
        self.vertex_shift = _snapped(displacement(plan.vertex_x))
        rigid = []
        for ranges in (plan.edge_ranges, plan.face_ranges):
            lo = ranges[:, 0] + tol.SHIFT_RANGE_MM
            hi = ranges[:, 1] - tol.SHIFT_RANGE_MM
            flat = hi <= lo  # across the axis: its middle says where it is (boxes pad both sides)
            middle = 0.5 * (ranges[:, 0] + ranges[:, 1])
            lo, hi = np.where(flat, middle, lo), np.where(flat, middle, hi)
            at = displacement(np.concatenate([lo, hi]))
            d_lo, d_hi = at[:len(lo)], at[len(lo):]
            # the displacement is piecewise linear: the same at both ends and at every
            # breakpoint between them, it is the same all along
            inside = (knots[None, :] > lo[:, None]) & (knots[None, :] < hi[:, None])
            off = np.where(inside, np.abs(knot_shift[None, :] - d_lo[:, None]), 0.0)
            spread = np.maximum(np.abs(d_hi - d_lo), off.max(axis=1, initial=0.0))
            rigid.append(spread <= tol.SHIFT_MM)
        self.rigid_edges, self.rigid_faces = rigid
        # what moves rigidly moves with its vertices, so that what shares them stays shared
        self.edge_shift = self.vertex_shift[plan.edge_ends[:, 0]]
        self.face_shift = self.vertex_shift[plan.face_vertex]
        self._copies = {}
        self._face_copies = {}  # face index -> the edges of a copy of it, moved

    @staticmethod
    def moves(shift):
        return abs(shift) > tol.SHIFT_MM

    def copy(self, shift):
        if shift not in self._copies:
            self._copies[shift] = _Moved(self.plan.solid.translated(axis_vector(self.plan.i) * float(shift)))
        return self._copies[shift]

    def vertex(self, v):
        shift = self.vertex_shift[v]
        return self.copy(shift).vertices[v] if self.moves(shift) else self.plan.vertices[v]

    def edge(self, e, shift):
        """Edge e moved by ``shift``: taken from a face of the moved copy that holds it (listing
        a face's few edges rather than the solid's hundreds), the same edge in the same place."""
        if not self.moves(shift):
            return self.plan.edges[e]
        k = self.plan.edge_faces[e][0]
        return self.copy(shift).face_edges(k)[self.plan.face_edge_indices[k].index(e)]

    def face(self, k, shift):
        return self.copy(shift).faces[k] if self.moves(shift) else self.plan.faces[k]

    def edge_with_curve_on(self, k, e, moved):
        """Edge e as an edge of its own that has face k's curve on it: the edge of a copy of face
        k where it moves to (the copy shares its surface, so that curve is the source's), on the
        vertices of ``moved`` (the source's edge e where it moves to).

        A copy of an edge alone keeps only its curve in space; a face's copy keeps its edges'
        curves on the face, and replacing an edge's vertices copies its curves into the new edge.
        """
        if k not in self._face_copies:  # new records on the same geometry
            self._face_copies[k] = self.face(k, self.face_shift[k]).copy(False).Edges
        made = _forward(self._face_copies[k][self.plan.face_edge_indices[k].index(e)])
        return _on_vertices(made, moved.firstVertex(), moved.lastVertex())


class _Moved:
    """The source solid moved by one displacement, its faces and vertices listed when first asked
    for, and the edges of a face (the solid's own list of a 158-face panel is 240 edges, of which
    each of the 20 columns of its holes needs a few; its vertices none)."""

    def __init__(self, solid):
        self.solid = solid
        self._faces = self._vertices = None
        self._face_edges = {}

    @property
    def faces(self):
        if self._faces is None:
            self._faces = self.solid.Faces
        return self._faces

    def face_edges(self, k):
        """Face k's edges, in the order the face holds them."""
        if k not in self._face_edges:
            self._face_edges[k] = self.faces[k].Edges
        return self._face_edges[k]

    @property
    def vertices(self):
        if self._vertices is None:
            self._vertices = self.solid.Vertexes
        return self._vertices


def _with_pcurves(replaced, curved_faces):
    """Give the edges of the rebuilt cylinder faces their curves on the cylinder (ShapeFix, all
    faces in one call, which writes them into those edges); False when that changed their edges
    (no longer shared with their neighbours) or left one OCC's check fails.

    ShapeFix may hand back a face whose wire runs in another order; the face as rebuilt holds
    the same edges (now with their curves on it) in the source's order, and is what is kept: so
    the result has the source's faces, edges and vertices in the source's order, and what a plan
    read of the source holds for it (:meth:`StretchPlan.carried_to`).

    A plane's face needs no such check: it is the source's through an increasing map of the
    plane along the axis, on exact lines and moved copies, valid as the source's is.
    """
    faces = [face for _, face in curved_faces]
    before = [sorted(e.hashCode() for e in face.Edges) for face in faces]
    together = Part.Compound(faces)
    together.fix(tol.FIX_PRECISION_MM, tol.FIX_PRECISION_MM, tol.FIX_PRECISION_MM)
    fixed = together.Faces
    if len(fixed) != len(faces):
        return False
    for face, edges in zip(fixed, before):
        if sorted(e.hashCode() for e in face.Edges) != edges:
            return False
    return all(face.isValid() for face in faces)  # in ``replaced`` already


def _range(box, i):
    return ((box.XMin, box.YMin, box.ZMin)[i], (box.XMax, box.YMax, box.ZMax)[i])


def _fresh_copy(edge):
    """The edge rebuilt from its curve on the same vertices: its own record, which the pcurves
    of a stretched cylinder go into (the moved edge is the source's, never written to)."""
    first, last = edge.firstVertex(), edge.lastVertex()
    return _on_vertices(edge.Curve.toShape(edge.FirstParameter, edge.LastParameter), first, last)


def _line_between(first, last):
    """A line from vertex to vertex, on those vertices (made on its own, then given them: OCC's
    edge from two vertices writes into them, and they are the source's)."""
    return _on_vertices(Part.makeLine(first.Point, last.Point), first, last)


def _on_vertices(made, first, last):
    """An edge given the vertices it is to share: each turned the way the one it replaces is
    in the edge (its start forward, its end reversed), as OCC's ReShape keeps that sense."""
    pairs = []
    for held, vertex in ((made.firstVertex(), first), (made.lastVertex(), last)):
        pairs.append((held, vertex if vertex.Orientation == held.Orientation else vertex.reversed()))
    return made.replaceShape(pairs)


def _forward(edge):
    """The edge the way its curve runs (what a replacement is given in: OCC's ReShape turns it
    the way each face holds the edge it replaces)."""
    return edge if edge.Orientation == "Forward" else edge.reversed()


def _snapped(values):
    """(n,) float: values that differ by rounding only (``tol.SHIFT_MM``) made one (the smallest),
    so that equal displacements share one moved copy."""
    order = np.argsort(values, kind="stable")
    ordered = values[order]
    starts = np.concatenate([[True], np.diff(ordered) > tol.SHIFT_MM])
    out = np.empty_like(values)
    out[order] = ordered[starts][np.cumsum(starts) - 1]
    return out
