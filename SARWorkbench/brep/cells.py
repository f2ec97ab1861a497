"""The exact resize of one solid to many sizes, cut once: what a catalogue of STEP variants runs
where the resize on the source's own faces (:mod:`.stretch`) does not cover a solid.

:class:`~SARWorkbench.brep.resize.ShapeResizer` cuts along one axis at a time, so a size that
changes all three axes cuts twice more on every call (the second axis cuts the first axis'
result). The slab planes do not move with the size, though: :class:`CellResizer` cuts each solid
once at the planes of every axis that can change, into cells. A size then only rebuilds the
cells: a cell outside every active slab moves; a cell inside slabs is, on each of those axes in
turn, the prism of its low cap at the slab's new length (the stretched cell exactly, as in
:mod:`.resize`). The faces where two cells meet (the cuts) are left out, the others sewn into one
shell, and the faces a cut split merged again (:func:`~.pieces.unify_cut_faces`, keeping the
source's seams). Per size: a few hundred extrusions and translations, one sewing, one unify; no
boolean.

Whatever this path cannot do exactly (a sewing that does not close, a volume that is off, a
cell that is no prism) it hands to :class:`~.resize.ShapeResizer`, which gives the same solid
the slower way.
"""

import numpy as np

from ..core import axismap
from ..core import ResizeError
from . import tol
from .analysis import FreeCAD, Part, axis_vector, cut_plane, face_kind, from_frame
from .pieces import edge_middle, edges_on, flat_across, slab_prisms, unify_cut_faces
from .resize import ShapeResizer


class CellResizer:
    """One analysed shape cut into cells once, resized to many sizes.

    Parameters
    ----------
    shape : Part.Shape
        One or more solids, in the frame the analysis was made in.
    shape_analysis : ShapeAnalysis
    keep_face_order : bool
        Give each result the source's faces in the source's order (references to faces of the
        result keep working, as with :class:`~.resize.ShapeResizer`); a file written once does
        without, and the resize is a fifth faster.
    """

    def __init__(self, shape, shape_analysis, keep_face_order=True):
        self.keep_face_order = keep_face_order
        self.staged = ShapeResizer(shape, shape_analysis)  # refusals, seams, face order, fallback
        self._cells = {}  # solid index -> _Cells, or None where cutting once is not possible
        self.num_fallbacks = 0  # sizes made by the staged path instead (for tests and reports)

    @property
    def analysis(self):
        return self.staged.analysis

    def resize(self, size=(None, None, None), anchor="min"):
        """The resized shape (in the shape's own frame): as :func:`~.resize.resize_shape`."""
        staged = self.staged
        steps = staged.steps(size, anchor)  # refuses unreachable sizes and slabs that are no prisms
        if len(steps) < 2:  # one axis: the staged path cuts nothing either (its pieces are cached)
            return staged.resize(size, anchor)
        solids = []
        for j, solid in enumerate(staged.solids):
            made = self._resize_solid(j, steps)
            if made is None:
                self.num_fallbacks += 1
                return staged.resize(size, anchor)
            solids.append(staged._in_source_order(j, made, steps) if self.keep_face_order else made)
        result = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
        result = from_frame(result, self.analysis.frame)
        checked = all(s.hashCode() in staged._checked for s in solids)  # valid as sewn and ordered
        staged._checked.clear()
        if not checked and not result.isValid():
            self.num_fallbacks += 1
            return staged.resize(size, anchor)
        return result

    def _resize_solid(self, j, steps):
        staged = self.staged
        rigid = {i: staged.shape_analysis.rigid[i].get(j) for i, _, _ in steps}
        solid = staged.solids[j]
        moving = [step for step in steps if rigid[step[0]] is None]
        if not moving:  # moves rigidly on every axis that changes
            out = solid.copy()
            out.translate(self._shift(steps, rigid, solid))
            return out
        cells = self._cells_of(j, tuple(i for i, _, _ in moving))
        if cells is None:
            return None
        try:
            made = cells.build(steps, rigid, self.analysis)
        except (ResizeError, Part.OCCError):
            return None
        if made is None:
            return None
        seams = staged.seams()[j]
        return unify_cut_faces(made, _carried(made, seams, steps, self.analysis), "the cut axes")

    def _shift(self, steps, rigid, shape):
        vector = [0.0, 0.0, 0.0]
        for i, delta, offset in steps:
            where = rigid[i] if rigid[i] is not None else shape.CenterOfMass[i]
            vector[i] = axismap.displacement(self.analysis.axes[i], delta, offset, where)
        return FreeCAD.Vector(*vector)

    def _cells_of(self, j, axes):
        key = (j, axes)
        if key not in self._cells:
            try:
                self._cells[key] = _Cells(self.staged.solids[j], self.analysis, axes)
            except (ResizeError, Part.OCCError):
                self._cells[key] = None
        return self._cells[key]


class _Cells:
    """A solid cut at both ends of every active slab it crosses, on the given axes, once.

    Each cell keeps, per axis, the slab span it lies in (None outside every slab), and the
    indices of its low cap faces there (the faces the prism is extruded from)."""

    def __init__(self, solid, analysis, axes):
        box = solid.BoundBox
        lows, highs = [box.XMin, box.YMin, box.ZMin], [box.XMax, box.YMax, box.ZMax]
        margin = tol.PLANE_MARGIN * max(box.DiagonalLength, 1.0)
        spans, planes = {}, []
        for i in axes:
            crossed = []
            for slab in analysis.axes[i].active_slabs:
                u, v = max(slab.lo, lows[i]), min(slab.hi, highs[i])
                if v - u > 2 * tol.PLANE_MM:
                    crossed.append((u, v))
            spans[i] = crossed
            for x in sorted({x for span in crossed for x in span}):
                if lows[i] + tol.PLANE_MM < x < highs[i] - tol.PLANE_MM:
                    planes.append(cut_plane(i, x, lows, highs, margin))
        # a copy: the cut, and the sewing of the cells' faces, write their curves into the edges
        # they are given (the source's BREP would change under whoever holds it)
        own = solid.copy()
        if planes:
            result, _ = own.generalFuse(planes)
            pieces = list(result.Solids)
        else:
            pieces = [own]
        total = sum(p.Volume for p in pieces)
        if not pieces or abs(total - solid.Volume) > tol.PRISM_VOLUME * abs(solid.Volume) + 1e3 * tol.PLANE_MM:
            raise ResizeError("cutting the solid into cells lost volume")
        self.cells = []
        for piece in pieces:
            middle = piece.CenterOfMass
            inside = {}
            for i in axes:
                span = next(((u, v) for u, v in spans[i]
                             if u + tol.PLANE_MM < middle[i] < v - tol.PLANE_MM), None)
                if span is not None:
                    _check_cell_prism(piece, i, span)
                inside[i] = span
            self.cells.append((piece, inside, piece.Volume, (middle[0], middle[1], middle[2])))

    def build(self, steps, rigid, analysis):
        """The solid at a size from its cells, or None when the sewing does not give it."""
        shapes, volume = [], 0.0
        for piece, inside, own_volume, middle in self.cells:
            current, scale = [piece], 1.0
            for i, delta, offset in steps:
                axis = analysis.axes[i]
                if rigid[i] is not None or inside.get(i) is None:
                    where = rigid[i] if rigid[i] is not None else middle[i]
                    shift = axismap.displacement(axis, delta, offset, where)
                    if shift:
                        current = [_moved(s, i, shift) for s in current]
                    continue
                u, v = inside[i]
                rebuilt = []
                for s in current:
                    faces = s.Faces
                    lows = [k for k, f in enumerate(faces) if flat_across(f, i)
                            and abs(f.CenterOfMass[i] - u) <= 10 * tol.PLANE_MM]
                    if not lows:
                        return None
                    rebuilt.extend(prism for prism, _, _ in slab_prisms(s, (u, v), lows, axis, i, delta, offset))
                scale *= (axismap.mapped(axis, delta, offset, v) - axismap.mapped(axis, delta, offset, u)) / (v - u)
                current = rebuilt
            shapes.extend(current)
            volume += own_volume * scale
        faces = _outer_faces(shapes)
        if faces is None:
            return None
        sewn = Part.Compound(faces)
        sewn.sewShape()
        shells = sewn.Shells
        if len(shells) != 1 or not shells[0].isClosed() or len(shells[0].Faces) != len(faces):
            return None
        solid = Part.Solid(shells[0])
        if abs(solid.Volume - volume) > tol.PRISM_VOLUME * volume:
            return None
        return solid


def _moved(solid, i, shift):
    out = solid.Solids[0]  # another handle on the same solid: moved, not copied
    out.translate(axis_vector(i) * shift)
    return out


def _check_cell_prism(piece, i, span):
    """A cell inside a slab must be a prism along the axis: each face either across it at one of
    the span's ends or along it."""
    u, v = span
    for face in piece.Faces:
        kind = face_kind(face, i)
        if kind == "side":
            continue
        if kind == "cap" and flat_across(face, i) and min(abs(face.CenterOfMass[i] - u),
                                                              abs(face.CenterOfMass[i] - v)) <= 10 * tol.PLANE_MM:
            continue
        raise ResizeError("a cell is not a prism along its slab's axis")


def _outer_faces(shapes):
    """The faces of the rebuilt cells that no other cell shares: two cells that met at a cut
    meet there again, with one face each on the same surface and the same bounds."""
    faces = [f for s in shapes for f in s.Faces]
    if not faces:
        return None
    boxes = np.empty((len(faces), 6))
    for k, face in enumerate(faces):
        b = face.BoundBox
        boxes[k] = (b.XMin, b.YMin, b.ZMin, b.XMax, b.YMax, b.ZMax)
    order = np.lexsort(np.round(boxes / tol.TWIN_FACE_MM).T[::-1])
    twin = np.zeros(len(faces), dtype=bool)
    # twins sort next to each other unless a rounding step falls between them: compare each face
    # with the few that follow it
    for shift in (1, 2, 3):
        a, b = order[:-shift], order[shift:]
        if not len(a):
            break
        same = np.abs(boxes[a] - boxes[b]).max(axis=1) <= tol.TWIN_FACE_MM
        for x, y in zip(a[same], b[same]):
            if not twin[x] and not twin[y] and _alike(faces[x], faces[y]):
                twin[x] = twin[y] = True
    return [f for f, shared in zip(faces, twin) if not shared]


def _alike(a, b):
    """Two faces with the same bounds: also on the same kind of surface, with the same area and
    centre (two fillets meeting at a corner can share bounds and area, not the centre)."""
    if type(a.Surface) is not type(b.Surface):
        return False
    if abs(a.Area - b.Area) > tol.TWIN_FACE_MM * max(1.0, a.Area ** 0.5):
        return False
    return (a.CenterOfMass - b.CenterOfMass).Length <= tol.TWIN_FACE_MM


def _carried(solid, seams, steps, analysis):
    """The edges of a resized solid on the source's seams (mapped back through every axis)."""
    if not seams:
        return []
    edges = solid.Edges
    points = np.array([tuple(edge_middle(e)) for e in edges])
    for i, delta, offset in steps:
        points[:, i] = axismap.inverse(analysis.axes[i], delta, offset, points[:, i])
    return [e for e, on in zip(edges, edges_on(points, seams)) if on]
