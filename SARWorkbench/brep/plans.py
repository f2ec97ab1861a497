"""A solid's ways through one axis' map: on its own faces (:class:`.stretch.StretchPlan`, no
cut) where that covers it, else cut at the slabs' ends and glued (:class:`GluePlan`)."""

import collections


from ..core import axismap
from ..core import ResizeError
from . import tol
from .analysis import Part, axis_vector
from .pieces import check_prisms, flat_across, fuse, hi_of, lo_of, slab_prisms, split, translated
from .stretch import StretchPlan


def plan_solid(solid, axis, i, pieces=None, known_valid=False, stretch_state=None):
    """How one solid goes through axis i's map: None when no active slab crosses it (it only
    moves), else a :class:`SolidPlan` (refusing slabs where the solid is no prism)."""
    box = solid.BoundBox
    lo, hi = ((box.XMin, box.YMin, box.ZMin)[i], (box.XMax, box.YMax, box.ZMax)[i])
    crossed = []
    for slab in axis.active_slabs:
        u, v = max(slab.lo, lo), min(slab.hi, hi)
        if v - u > 2 * tol.PLANE_MM:
            crossed.append((slab, u, v))
    if not crossed:
        return None
    check_prisms(solid, axis, i, crossed)
    return SolidPlan(solid, axis, i, crossed, pieces, known_valid, stretch_state)


class SolidPlan:
    """A solid's two ways through axis i's map: on its own faces (:class:`.stretch.StretchPlan`,
    no cut) where that covers it, else cut into pieces and glued (:class:`GluePlan`, made
    when first needed, on the given cut pieces when they are known)."""

    def __init__(self, solid, axis, i, crossed, pieces=None, known_valid=False, stretch_state=None):
        self._args = (solid, axis, i, crossed, pieces)
        self.stretch_plan = stretch_plan_of(solid, i, known_valid, stretch_state)
        self._glue = None

    def carried_to(self, solid, known_valid=False):
        """This plan for ``solid``: the source solid moved, or stretched on its own faces along
        another axis (its faces, edges and vertices the source's in their order, its ranges along
        this axis the same): what the source's faces read carries over, with no walk, and the
        prism check made on the source holds. The cut pieces are the new solid's, cut if needed."""
        plan = SolidPlan.__new__(SolidPlan)
        _, axis, i, crossed, _ = self._args
        plan._args = (solid, axis, i, crossed, None)
        plan.stretch_plan = None
        if self.stretch_plan is not None:  # else the source's sub-shapes were not told apart
            plan.stretch_plan = (self.stretch_plan.carried_to(solid, known_valid)
                                 or stretch_plan_of(solid, i, known_valid))  # other counts: walked
        plan._glue = None
        return plan

    def stretched(self, axis, delta, offset):
        """The solid on its own faces at the new size, or None where that way does not cover it."""
        if self.stretch_plan is None:
            return None
        try:
            return self.stretch_plan.build(axis, delta, offset)
        except Part.OCCError:
            return None  # OCC refused a step of it (never seen): the cut pieces give the solid

    def glue(self):
        if self._glue is None:
            self._glue = GluePlan(*self._args)
        return self._glue


def stretch_plan_of(solid, i, known_valid=False, state=None):
    """A :class:`.stretch.StretchPlan` of the solid, or None for one whose sub-shapes it cannot
    tell apart (cut and glued instead)."""
    try:
        return StretchPlan(solid, i, known_valid, state)
    except (ValueError, Part.OCCError):
        return None


class Seams:
    """A solid's seams after a stage that kept its faces, found only when a later stage cuts
    (the source's seams, carried through what the stage did to the solid)."""

    def __init__(self, resizer, seams, j, carry):
        self.resizer, self.seams, self.j, self.carry = resizer, seams, j, carry
        self._edges = None

    @staticmethod
    def resolve(resizer, seams, j):
        if seams is None:
            return resizer.seams()[j]
        own = seams[j]
        return own.edges() if isinstance(own, Seams) else own

    def edges(self):
        if self._edges is None:
            self._edges = self.carry(Seams.resolve(self.resizer, self.seams, self.j))
        return self._edges


class GluePlan:
    """A solid cut at both ends of every slab it crosses (the pieces, cached). An edit moves the
    pieces beside the slabs by the map's displacement there, rebuilds each piece inside a slab
    as the prism of its cut face at the slab's new length (the stretched or shrunk piece
    exactly), and sews the faces along the cuts: no boolean runs. Should the sewing not close
    (never seen), the same pieces are fused instead."""

    def __init__(self, solid, axis, i, crossed, pieces=None):
        self.i = i
        self.crossed = crossed
        self.cuts = sorted({x for _, u, v in crossed for x in (u, v)
                            if lo_of(solid, i) + tol.PLANE_MM < x < hi_of(solid, i) - tol.PLANE_MM})
        if pieces is None:
            # the sewing writes its curves into the edges of the faces it is given: a copy's
            pieces = split(solid, i, self.cuts) if self.cuts else [solid.copy()]
        # a face two pieces share is where a cut went through: inside the result, never kept
        seen = collections.Counter(f.hashCode() for piece in pieces for f in piece.Faces)
        self.pieces, self.sewable = [], True
        for piece in pieces:
            middle = piece.CenterOfMass[i]
            inside = next(((u, v) for _, u, v in crossed
                           if u + tol.PLANE_MM < middle < v - tol.PLANE_MM), None)
            own = piece.Faces
            shared = [seen[f.hashCode()] > 1 for f in own]
            if inside is None:
                self.pieces.append((piece, None, [k for k in range(len(own)) if not shared[k]],
                                    (middle, piece.Volume)))
                continue
            ends = []
            for x in inside:
                at = [k for k, f in enumerate(own) if flat_across(f, i)
                      and abs(f.CenterOfMass[i] - x) <= 10 * tol.PLANE_MM]
                if not at:
                    raise ResizeError(f"cannot resize {axis.name} exactly: no flat face across "
                                      f"{axis.name} at {axis.name} = {x:.6g}", axis=i)
                cut = {shared[k] for k in at}
                if len(cut) > 1:
                    self.sewable = False  # partly a cut, partly the source's own end: fused
                ends.append((at, not any(shared[k] for k in at)))
            # the prism of its low faces replaces the piece; an end that is no cut (a leg's
            # foot, the part's own end) is a face of the source, kept
            areas = sum(own[k].Area for k in ends[0][0])
            self.pieces.append((piece, inside, ends[0][0], (ends[0][1], ends[1][1], areas)))

    def build(self, axis, delta, offset):
        if not self.sewable:
            return self.fused(axis, delta, offset)
        i = self.i
        faces, volume = [], 0.0
        for piece, inside, chosen, ends in self.pieces:
            if inside is None:
                middle, own_volume = ends
                shift = axismap.displacement(axis, delta, offset, middle)
                moved = piece.Solids[0]  # another handle on the same solid: moved, not copied
                if shift:
                    moved.translate(axis_vector(i) * shift)
                own = moved.Faces
                faces.extend(own[k] for k in chosen)
                volume += own_volume
                continue
            low_end, high_end, area = ends
            prisms = slab_prisms(piece, inside, chosen, axis, i, delta, offset)
            volume += area * prisms[0][2]
            for prism, start, _ in prisms:
                for f in prism.Faces:
                    if not flat_across(f, i):
                        faces.append(f)
                    elif (low_end if abs(f.CenterOfMass[i] - start) <= 10 * tol.PLANE_MM else high_end):
                        faces.append(f)
        sewn = Part.Compound(faces)
        sewn.sewShape()
        shells = sewn.Shells
        if len(shells) == 1 and shells[0].isClosed() and len(shells[0].Faces) == len(sewn.Faces):
            solid = Part.Solid(shells[0])
            # the pieces and prisms fill the result exactly; sewing that went wrong (cuts
            # tangent to a hole, say) shows in the volume
            if abs(solid.Volume - volume) <= tol.PRISM_VOLUME * volume:
                return solid
        return self.fused(axis, delta, offset)

    def fused(self, axis, delta, offset):
        """The same pieces and prisms, joined by a boolean fuse (slower, always closes)."""
        i = self.i
        parts = []
        for piece, inside, chosen, ends in self.pieces:
            if inside is None:
                shift = axismap.displacement(axis, delta, offset, ends[0])
                parts.append(translated(piece, i, shift))
            else:
                parts.extend(prism for prism, _, _ in slab_prisms(piece, inside, chosen, axis, i, delta, offset))
        return fuse(parts, axis.name)
