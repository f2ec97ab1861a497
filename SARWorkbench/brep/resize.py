"""The exact resize of solids: on the source's own faces where it can, else cut at the slab
planes, move, extrude, fuse, unify what was cut.

Per axis each active slab grows by its share of the size change (:mod:`SARWorkbench.core.axismap`).
Outside the active slabs the map is a translation, so a piece there only moves. Inside a slab
the piece is a prism along the axis and the map is affine, so the prism of its low cap face
extruded to the mapped length is the stretched piece exactly: planes stay planes, cylinders stay
cylinders (a non-uniform scale would turn every surface into a B-spline).

Mostly no cut is needed: a face that the map does not only move lies on a plane or a cylinder
along the axis, which the map leaves in place, so the solid is rebuilt on its own faces with
their edges moved or stretched (:mod:`.stretch`), in the source's order. Where that does not
cover a solid, the pieces are fused back and only the faces the cut planes split are merged
again (OCC's UnifySameDomain, told to keep every edge the source has between faces of one
surface). Either way the result has the source's faces, no fewer, and the exact volume
V + sum(growth * cap area).

:class:`ShapeResizer` keeps what does not depend on the size (the plans, the cut pieces when
cut, the source's seams, the solids after the axes whose size did not change), so the edit of
one size costs one rebuild (or one extrude-fuse-unify) of the solids it changes. A solid rebuilt
on its own faces along one axis keeps the source's faces, edges and vertices in their order and
its ranges along the other axes, so the next axis runs on the source's plan for that axis (read
once) rather than walking the new solid's faces again.
"""

import collections

import numpy as np

from ..core import axismap
from ..core import AXES, ResizeError
from .analysis import Part, from_frame, solids_of, to_frame
from .pieces import carried_seams, matching_faces, seam_edges, translated, unify_cut_faces
from .plans import Seams, plan_solid


def resize_shape(shape, shape_analysis, size=(None, None, None), anchor="min"):
    """Resize a solid to new extents, exactly.

    Parameters
    ----------
    shape : Part.Shape
        The analysed shape (same frame as the analysis).
    shape_analysis : ShapeAnalysis
        From :func:`SARWorkbench.brep.analyze_shape` on this shape.
    size : sequence of 3 (float or None)
        Target extents along x, y, z in mm; None keeps an axis.
    anchor : "min", "center", "max" or three of them
        What stays put on each axis.

    Returns
    -------
    Part.Shape
        One solid per solid of the source (a compound when there are several), with the
        source's faces: faces the source keeps apart stay apart.

    Raises
    ------
    ResizeError
        For an unreachable size (naming the minimum), a slab that is not a prism along its
        axis, pieces that would not fuse back into one solid, a source that is not valid, or
        one that also holds faces, shells or wires outside its solids.
    RuntimeError
        When a valid source gives a result that is not valid (a fault of the resize, not of
        the input).
    """
    return ShapeResizer(shape, shape_analysis).resize(size, anchor)


class ShapeResizer:
    """One analysed shape, resized to many sizes (the stateful side of :func:`resize_shape`).

    Parameters
    ----------
    shape : Part.Shape
        One or more solids, in the frame the analysis was made in.
    shape_analysis : ShapeAnalysis
    seam_indices, pieces
        What :meth:`seam_indices` and :meth:`source_pieces` gave before (a document keeps them).
    source_valid : bool or None
        :meth:`source_is_valid` when known from before (a document can keep it too): the first
        edit on the source's own faces then does not run OCC's check of the source again.
    stretch_states : dict, optional
        What :meth:`stretch_states` gave before: the source's faces are not walked again.
    """

    #: Intermediate results kept (the solids after some of the axes, by their sizes).
    STAGES = 8

    def __init__(self, shape, shape_analysis, seam_indices=None, pieces=None, source_valid=None,
                 stretch_states=None):
        self.shape = shape
        self.shape_analysis = shape_analysis
        framed = to_frame(shape, shape_analysis.analysis.frame)
        self.solids = tuple(solids_of(framed))  # never changed in place: moved or rebuilt
        self._seams = None  # per solid: its edges between faces of one surface, found when needed
        if seam_indices is not None and len(seam_indices) == len(self.solids):
            seams = []
            for solid, indices in zip(self.solids, seam_indices):
                edges = solid.Edges
                seams.append(tuple(edges[k] for k in indices))
            self._seams = tuple(seams)
        self._given_pieces = dict(pieces or {})  # (axis, solid) -> the source solid's cut pieces
        self._given_stretch = dict(stretch_states or {})  # (axis, solid) -> a StretchPlan's state
        self._stages = collections.OrderedDict()
        self._plans = {}  # (stage key, axis) -> plans of that stage's solids (a few kept)
        self._source_plans = {}  # axis -> the source solids' plans
        self._last_steps = {}
        self._source_valid = source_valid  # OCC's check of the source, when known (a document's)
        self._checked = set()  # results (by hashCode) that OCC's check passed already
        #: how many times a solid was cut and glued at a stage (the rest were rebuilt on their own
        #: faces or moved): what :class:`~.stepfile.StepVariants` tells the two ways apart by
        self.num_glued = 0

    @property
    def analysis(self):
        return self.shape_analysis.analysis

    def seams(self):
        """Per solid, the edges the source keeps between two faces of one surface."""
        if self._seams is None:
            self._seams = tuple(tuple(seam_edges(solid)) for solid in self.solids)
        return self._seams

    def seam_indices(self):
        """Per solid, the indices of its seams among its edges (what a document keeps, so that a
        reopened one does not look for them again)."""
        out = []
        for solid, seams in zip(self.solids, self.seams()):
            codes = {e.hashCode() for e in seams}
            out.append([k for k, e in enumerate(solid.Edges) if e.hashCode() in codes])
        return out

    def resize(self, size=(None, None, None), anchor="min"):
        """The resized shape (in the shape's own frame): see :func:`resize_shape`."""
        solids = self.resize_solids(size, anchor)
        checked = all(s.hashCode() in self._checked for s in solids)
        self._checked.clear()
        result = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
        result = from_frame(result, self.analysis.frame)
        if not checked and not result.isValid():
            if not self.source_is_valid():  # the input's fault: say so, as bad input
                raise ResizeError("the source solid is not valid (OCC's check fails on it already, "
                                  "e.g. an open shell); repair it first (Part > Check geometry)")
            raise RuntimeError("the resized solid is not valid (OCC's check failed) although the "
                               "source is: please report the part with its sizes")
        return result

    def source_is_valid(self):
        """OCC's check of the source (made once)."""
        if self._source_valid is None:
            self._source_valid = bool(self.shape.isValid())
        return self._source_valid

    def steps(self, size, anchor="min"):
        """What each axis does for a size: (axis, delta, offset) of the axes that move, mm.

        Raises ResizeError for unreachable sizes and slabs that are not prisms.
        """
        analysis = self.analysis
        deltas, offsets = axismap.steps(analysis, size, anchor)  # refuses unreachable sizes
        out = []
        for i in range(3):
            if deltas[i] == 0.0:
                continue
            for middle in self.shape_analysis.not_prismatic[i]:
                raise ResizeError(
                    f"cannot resize {AXES[i]} exactly: between {AXES[i]} = {middle[0]:.6g} and "
                    f"{middle[1]:.6g} the solid has a face that is not parallel to {AXES[i]}, so "
                    f"the piece there is not a prism; switch that slab off (DisabledSlabs) or lower "
                    f"epsilon", axis=i)
            out.append((i, float(deltas[i]), float(offsets[i])))
        return out

    def resize_solids(self, size=(None, None, None), anchor="min"):
        """The resized solids in the analysis frame, one per source solid, same order."""
        steps = self.steps(size, anchor)
        # axes whose size did not change since the last call first: their result is kept
        steps.sort(key=lambda step: (self._last_steps.get(step[0]) != step, step[0]))
        self._last_steps = {step[0]: step for step in steps}
        known = (self._source_valid is True,) * len(self.solids)
        key, state = (), (self.solids, None, (True,) * len(self.solids), known)
        for step in steps:
            following = key + (step,)
            cached = self._stages.get(following)
            if cached is None:
                cached = self._apply(key, state, step)
                self._stages[following] = cached
                while len(self._stages) > self.STAGES:
                    self._stages.popitem(last=False)
            else:
                self._stages.move_to_end(following)
            key, state = following, cached
        solids, _, ordered, valid = state
        out = []
        for j, solid in enumerate(solids):
            if valid[j]:
                self._checked.add(solid.hashCode())
            # built on the source's faces (or moved): in its order already
            out.append(solid if ordered[j] else self._in_source_order(j, solid, steps))
        return out

    def _in_source_order(self, j, solid, steps):
        """The solid with its faces in the source's order (cut and fused faces come back in
        another), so that Face12 of every result is the source's Face12 resized: references to
        faces of the result (a sketch on its top) keep working through resizes."""
        source = self.solids[j]
        faces, own = solid.Faces, source.Faces
        if len(faces) != len(own) or len(faces) < 2:
            return solid
        order = matching_faces(own, faces, lambda box: self._mapped_box(j, box, steps))
        if order is None or order == list(range(len(faces))):
            return solid
        chosen = [faces[k] for k in order]
        shell = Part.Shell(chosen)  # checks the shell, and would sew it were it not valid
        solid = Part.Solid(shell)
        if [f.hashCode() for f in shell.Faces] == [f.hashCode() for f in chosen]:
            self._checked.add(solid.hashCode())  # valid as it is: no need to check it again
        return solid

    def _mapped_box(self, j, box, steps):
        """(2, 3) float: a source face's bounding box through the steps' maps."""
        out = np.array(box, dtype=np.float64)
        for i, delta, offset in steps:
            axis = self.analysis.axes[i]
            centre = self.shape_analysis.rigid[i].get(j)
            if centre is not None:
                out[:, i] += axismap.displacement(axis, delta, offset, centre)
            else:
                out[:, i] = axismap.mapped(axis, delta, offset, out[:, i])
        return out

    def _apply(self, key, state, step):
        """The solids of one stage through one axis' map: their seams carried along (when a
        later stage needs them), whether each still has the source's faces in their order, and
        whether each is known to pass OCC's check."""
        i, delta, offset = step
        solids, seams, ordered, valid = state
        axis = self.analysis.axes[i]
        plans = self._plan(key, solids, i, valid, ordered)
        out, out_seams, out_ordered, out_valid = [], [], [], []
        for j, (solid, plan) in enumerate(zip(solids, plans)):
            centre = self.shape_analysis.rigid[i].get(j)
            if centre is not None or plan is None:  # moves rigidly (with the map at its centre)
                where = centre if centre is not None else solid.CenterOfMass[i]
                shift = axismap.displacement(axis, delta, offset, where)
                out.append(translated(solid, i, shift))
                out_seams.append(Seams(self, seams, j, lambda edges, shift=shift:
                                        tuple(translated(e, i, shift) for e in edges)))
                out_ordered.append(ordered[j])
                out_valid.append(valid[j])  # a moved copy is as valid as the solid
                continue
            stretched = plan.stretched(axis, delta, offset)
            if stretched is not None:  # on the source's own faces: same faces, same order
                out.append(stretched)
                out_seams.append(Seams(self, seams, j, lambda edges, made=stretched:
                                        tuple(carried_seams(made, edges, axis, i, delta, offset))))
                out_ordered.append(ordered[j])
                out_valid.append(True)  # checked as made (:meth:`.stretch.StretchPlan.build`)
                continue
            self.num_glued += 1
            own_seams = Seams.resolve(self, seams, j)
            moved = plan.glue().build(axis, delta, offset)
            joined = unify_cut_faces(moved, carried_seams(moved, own_seams, axis, i, delta, offset),
                                     axis.name)
            out.append(joined)
            out_seams.append(tuple(carried_seams(joined, own_seams, axis, i, delta, offset)))
            out_ordered.append(False)
            out_valid.append(False)
        return tuple(out), tuple(out_seams), tuple(out_ordered), tuple(out_valid)

    def _plan(self, key, solids, i, valid=None, ordered=None):
        """Per solid, how axis i's map is built on it (cached: the cuts do not depend on the
        size); None for a solid that only moves. ``valid``: per solid, whether it is known to
        pass OCC's check (what a stage made is; the source only when the caller said so).
        ``ordered``: per solid of a later stage, whether it still has the source's faces, edges
        and vertices in their order (moved, or stretched on its own faces along another axis):
        its ranges along axis i are the source's too, so the source's plan is carried to it
        instead of walking its faces again."""
        valid = valid or (False,) * len(solids)
        if key == ():
            return self._source_plan(i, valid)
        cached = self._plans.get((key, i))
        if cached is None:
            ordered = ordered or (False,) * len(solids)
            source = self._source_plan(i) if any(ordered) else None
            axis = self.analysis.axes[i]
            plans = []
            for j, solid in enumerate(solids):
                if self.shape_analysis.rigid[i].get(j) is not None:
                    plans.append(None)  # moves rigidly
                elif ordered[j]:  # None where the source's only moves: so does this one
                    plans.append(source[j] and source[j].carried_to(solid, valid[j]))
                else:
                    plans.append(plan_solid(solid, axis, i, None, valid[j]))
            cached = tuple(plans)
            self._plans[(key, i)] = cached
            while len(self._plans) > 2 * self.STAGES:
                self._plans.pop(next(iter(self._plans)))
        return cached

    def _source_plan(self, i, valid=None):
        """The source solids' plans on axis i (kept for the resizer's life: every later stage
        that kept the source's faces takes its plan from them)."""
        cached = self._source_plans.get(i)
        if cached is None:
            valid = valid or (self._source_valid is True,) * len(self.solids)
            axis = self.analysis.axes[i]
            cached = tuple(None if self.shape_analysis.rigid[i].get(j) is not None
                           else plan_solid(solid, axis, i, self._given_pieces.get((i, j)), valid[j],
                                            self._given_stretch.get((i, j)))
                           for j, solid in enumerate(self.solids))
            self._source_plans[i] = cached
        return cached

    def source_pieces(self):
        """The cut pieces of the source's solids on every axis that can change: {(axis, solid):
        list of Part.Solid}. Made now where not yet; what a document keeps so that a reopened
        one does not cut again."""
        out = {}
        for i, axis in enumerate(self.analysis.axes):
            if not axis.active_slabs or self.shape_analysis.not_prismatic[i]:
                continue
            try:
                plans = self._plan((), self.solids, i)
            except ResizeError:
                continue  # refused on that axis: nothing to keep
            for j, plan in enumerate(plans):
                if plan is not None:
                    out[(i, j)] = [piece for piece, _, _, _ in plan.glue().pieces]
        return out

    def prepare(self):
        """Make now the plans the first resize of the source would make (what a reopened
        document does while it opens, so that its first edit costs about a later one)."""
        for i, axis in enumerate(self.analysis.axes):
            if axis.active_slabs and not self.shape_analysis.not_prismatic[i]:
                try:
                    self._plan((), self.solids, i, (self._source_valid is True,) * len(self.solids))
                except ResizeError:
                    pass  # refused on that axis: its first resize says why

    def source_plans(self):
        """{(axis, solid): how the source's plan on that axis was made} of the plans made so far:
        "kept" (on the source's own faces, read from a document's state), "walked" (the same,
        its faces walked now) or "cut" (cut and glued)."""
        out = {}
        for i, plans in self._source_plans.items():
            for j, plan in enumerate(plans):
                if plan is not None:
                    stretch = plan.stretch_plan
                    out[(i, j)] = "cut" if stretch is None else "kept" if stretch.from_state else "walked"
        return out

    def stretch_states(self):
        """{(axis, solid): StretchPlan state} of the source's plans made so far (what a document
        keeps with the cut pieces, so that a reopened one does not walk the faces again)."""
        out = {}
        for i, plans in self._source_plans.items():
            for j, plan in enumerate(plans):
                if plan is not None and plan.stretch_plan is not None:
                    out[(i, j)] = plan.stretch_plan.to_state()
        return out


def stretch_planes(shape_analysis, i):
    """Axis positions of the cut planes on axis i: both ends of every active slab."""
    axis = shape_analysis.analysis.axes[i]
    return sorted({v for slab in axis.active_slabs for v in (slab.lo, slab.hi)})
