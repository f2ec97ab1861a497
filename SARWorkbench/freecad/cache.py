"""A Resizable's analysis and its resize to any size, for one part or many.

All parts of a source are analysed together in the Resizable's frame (so a leg's protected range
keeps the top's slab off it) and moved by one map per axis: each solid is resized exactly as
B-rep (:mod:`SARWorkbench.brep`), each mesh as a mesh (:mod:`SARWorkbench.core`).

The analysis is cached on the proxy (transient) and, for solids, also kept in the document (the
hidden ``AnalysisState``), keyed by what identifies the parts across a save and reopen, so the
first edit after reopening does not tessellate and analyse again.
"""

import collections
import math

import numpy as np

import FreeCAD

from ..core import ResizeError, axismap
from . import parts as source_parts
from .checks import mesh_is_watertight, shape_is_closed
from .dimensions import kind_of
from .display import frame_bounds, frame_placement, slab_boxes
from .keys import (analysis_frame, analysis_key, assembly, disabled_slabs, lasting_key, part_stretch, rigid_parts,
                   turn_of, unit_factor, up_from_floor)
from .names import MAX_NAMES, MIN_NAMES, SAME_SIZE_MM, SIZE_NAMES, SLAB_NAMES
from .stored import _stored_pieces, _stored_state


class PartsCache:
    """The analysis of a Resizable's parts, and their resize to any size.

    Parameters
    ----------
    obj : App.DocumentObject
        The Resizable (its analysis properties are read).
    key : tuple
        :func:`analysis_key`.
    found : Assembly
        The parts.
    """

    def __init__(self, obj, key, found):
        from ..core import Mesh
        from ..brep.meshkernel import dump

        self.key = key
        #: What identifies the analysis across saving (None: meshes, never kept)
        self.lasting = None
        self.assembly = found
        self.parts = list(found.parts)
        self.restored = False
        factor = unit_factor(obj)
        self.disabled = disabled_slabs(obj.DisabledSlabs)
        #: Parts that keep their size (PartStretch): their solids and meshes move rigidly
        self.modes = part_stretch(list(getattr(obj, "PartStretch", []) or []), self.parts)
        self.rigid = rigid_parts(self.modes)
        self.templates, self.meshes, self.mesh_watertight = [], [], []
        self.shapes, self.part_solids = [], []
        for part in self.parts:
            if part.kind == "solid":
                shape = source_parts.placed_shape(part)
                self.shapes.append(shape)
                self.part_solids.append(len(shape.Solids))
                self.templates.append(None)
                self.meshes.append(None)
            else:
                template = dump(part.obj.Mesh)
                rotation, translation = source_parts.placement_matrix(part.placement)
                points = (template.points() * factor) @ rotation.T + translation
                self.templates.append(template)
                self.meshes.append(Mesh(points, template.faces()))
                self.part_solids.append(0)
        self._merged_template = None
        self.resizer = None
        meshes = [m for m in self.meshes if m is not None]
        turn = turn_of(obj, found)
        if self.shapes:
            import Part

            from ..brep import analyze_shape
            from ..brep.analysis import ShapeAnalysis
            from ..brep.resize import ShapeResizer

            self.compound = self.shapes[0] if len(self.shapes) == 1 else Part.makeCompound(self.shapes)
            lasting = lasting_key(obj, found) if not meshes else None
            stored = _stored_state(obj, lasting) if lasting is not None else None
            if stored is not None:
                self.shape_analysis = ShapeAnalysis.from_state(stored["state"])
                self.resizer = ShapeResizer(self.compound, self.shape_analysis, stored.get("seams"),
                                            _stored_pieces(obj, stored), stored.get("source_valid"),
                                            {(i, j): state for i, j, state in stored.get("stretch", [])})
                self.restored = True
            else:
                self.shape_analysis = analyze_shape(
                    self.compound, obj.Epsilon, obj.ShortRun, disabled=self.disabled,
                    linear_deflection=obj.LinearDeflection.Value,
                    angular_deflection_deg=obj.AngularDeflection.Value, frame=analysis_frame(obj),
                    turn=turn, meshes=meshes, kind=kind_of(obj))
                self._keep_solids(self.rigid)
                self.resizer = ShapeResizer(self.compound, self.shape_analysis)
                # kept in the document when it is saved (keep_analysis), not now: the plans of
                # every axis it keeps cost more than the analysis (2.9 s of Make resizable's 4.5
                # on a panel with 76 holes), and an edit needs only its own axis' plan
                self.lasting = lasting
            self.analysis = self.shape_analysis.analysis
        else:
            from ..core import analyze

            merged = _merge(meshes)
            frame = analysis_frame(obj)
            if turn is not None:
                if frame is not None:
                    from ..core.frame import natural_frame

                    turn = turn @ natural_frame(merged)
                frame = turn
            self.analysis = analyze(merged, obj.Epsilon, obj.ShortRun, disabled=self.disabled, frame=frame,
                                    kind=kind_of(obj))
            self.shape_analysis = None
            self.merged = merged
        if meshes:
            for part, mesh, template in zip(self.parts, self.meshes, self.templates):
                if mesh is not None:
                    self.mesh_watertight.append(mesh_is_watertight(mesh, part.obj.Mesh))

    def _keep_solids(self, rigid):
        """Move the solids of these parts rigidly on every axis, with the map at their centre
        (as the analysis moves a leg), before the resizer plans anything."""
        if not rigid:
            return
        frame = self.shape_analysis.analysis.frame
        solids = self.compound.Solids
        for k in rigid:
            if self.parts[k].kind != "solid":
                continue
            start = sum(self.part_solids[:k])
            for j in range(start, start + self.part_solids[k]):
                if frame is None:
                    box = solids[j].BoundBox
                else:
                    from ..brep.analysis import to_frame

                    box = to_frame(solids[j], frame).BoundBox
                centre = ((box.XMin + box.XMax) / 2, (box.YMin + box.YMax) / 2, (box.ZMin + box.ZMax) / 2)
                for i in range(3):
                    self.shape_analysis.rigid[i][j] = float(centre[i])

    def _keep_meshes(self, moved, deltas, offsets):
        """Mesh parts that keep their size: their points moved rigidly, with the map at their
        centre, instead of stretched."""
        frame = self.analysis.frame
        mesh_index = [k for k, p in enumerate(self.parts) if p.kind == "mesh"]
        for n, k in enumerate(mesh_index):
            if k not in self.rigid:
                continue
            points = np.asarray(self.meshes[k].vertices, dtype=np.float64)
            local = points if frame is None else points @ np.asarray(frame).T
            shift = np.zeros(3)
            for i, axis in enumerate(self.axes):
                if deltas[i] or offsets[i]:
                    centre = 0.5 * (local[:, i].min() + local[:, i].max())
                    shift[i] = axismap.displacement(axis, deltas[i], offsets[i], centre)
            moved[n] = points + (shift if frame is None else shift @ np.asarray(frame))

    # -- what the analysis says -------------------------------------------------------------
    @property
    def axes(self):
        return self.analysis.axes

    @property
    def extents(self):
        return np.array([a.extent for a in self.axes])

    @property
    def mesh(self):
        """The analysed mesh (the tessellation of the solids, then the meshes)."""
        return self.analysis.mesh

    def sizes(self, obj, sizes=None):
        """Target sizes: the object's Width, Depth, Height, or the given ones where not None;
        None for an axis whose target is its current extent."""
        own = [float(getattr(obj, name).Value) for name in SIZE_NAMES]
        if sizes is not None:
            own = [own[i] if sizes[i] is None else float(sizes[i]) for i in range(3)]
        return tuple(None if abs(target - extent) <= SAME_SIZE_MM else target
                     for target, extent in zip(own, self.extents))

    def store_analysis(self, obj):
        from .wording import length, slab_line, user_unit

        notes = []
        unit = user_unit(float(np.max(self.extents)))
        for i, axis in enumerate(self.axes):
            setattr(obj, SLAB_NAMES[i], [slab_line(k, slab, k in self.disabled.get(axis.name, ()), unit)
                                         for k, slab in enumerate(axis.slabs)])
            setattr(obj, MIN_NAMES[i], max(float(axis.min_extent), 0.0))
            setattr(obj, MAX_NAMES[i], float(axis.max_extent) if math.isfinite(axis.max_extent) else 0.0)
            notes.append(f"{SIZE_NAMES[i]} ({axis.name}): strategy {axis.strategy}, "
                         f"{len(axis.active_slabs)} of {axis.num_slabs} slab(s) stretch, min "
                         f"{length(max(float(axis.min_extent), 0.0), unit)}")
            notes.extend(f"{axis.name}: {note}" for note in axis.notes)
        frame = self.analysis.frame
        if frame is not None:
            from ..core.frame import rotation_deg

            turn = turn_of(obj, self.assembly)
            if turn is not None:
                names = ["xyz"[int(np.argmax(np.abs(row)))] for row in turn]
                why = (": the mesh stands on y = 0, as Y-up models do; set Up to Z if it does not"
                       if up_from_floor(obj, self.assembly) else "")
                notes.insert(0, f"width, depth, height along the part's own {', '.join(names)} "
                                f"(Up = {getattr(obj, 'Up', 'Z')}{why})")
                natural = turn.T @ frame
            else:
                natural = frame
            if getattr(obj, "Frame", "Own") == "Natural":
                notes.insert(0, f"natural frame: turned {rotation_deg(natural):.3f} degrees from "
                                "the source's axes")
        meshes = [p for p in self.parts if p.kind == "mesh"]
        if meshes:
            unit = getattr(obj, "SourceUnit", "mm")
            notes.append(f"mesh numbers read as {unit} (SourceUnit): mesh files (OBJ, STL, PLY, "
                         "OFF) state no unit; set SourceUnit to cm, m or in if the file used one")
        if len(self.parts) > 1 or self.assembly.is_container:
            notes.insert(0, f"{len(self.parts)} part(s) resized together: "
                            f"{', '.join(p.label for p in self.parts)}")
        if self.restored:
            notes.append("analysis read from the document (not redone on reopening)")
        obj.Notes = notes
        obj.SourceSize = FreeCAD.Vector(*map(float, self.extents))
        if hasattr(obj, "PartNames"):
            obj.PartNames = [p.label for p in self.parts]
            obj.PartSolids = list(self.part_solids)

    # -- resizing ---------------------------------------------------------------------------
    def steps(self, obj, sizes=None):
        """(sizes, anchor, deltas, offsets) for the object's sizes or the given ones; sizes
        above the preferences' largest size are refused."""
        sizes = self.sizes(obj, sizes)
        check_largest(sizes)
        anchor = obj.Anchor.lower()
        deltas, offsets = axismap.steps(self.analysis, sizes, anchor)  # refuses unreachable sizes
        return sizes, anchor, list(deltas), list(offsets)

    def resize(self, obj, sizes=None):
        """The result at the object's sizes and named dimensions (or at the given sizes, without
        touching the object)."""
        from . import dimensions

        own, freed = sizes is None, []
        dims = dimensions.requested(obj, self.analysis) if own else {}
        dimensions.refuse_solids(dims, self.resizer is not None)
        sizes = self.sizes(obj, sizes)
        if own:  # the sizes the dimensions drove follow them
            sizes, freed = dimensions.free_sizes(obj, sizes)
        axes = {self.analysis.dimension(n).axis for n in dims}
        driven = sorted(i for i in axes if sizes[i] is None)
        # the dimensions' axes go by their own terms (core.dimensions); the others as sizes
        plain = [self.extents[i] if i in axes or sizes[i] is None else sizes[i] for i in range(3)]
        _, anchor, deltas, offsets = self.steps(obj, plain)
        if axes:
            check_largest(sizes)
        frame = self.analysis.frame
        shape = None
        if self.resizer is not None:
            shape = self.resizer.resize(sizes, anchor)
        moved = None
        if any(m is not None for m in self.meshes):
            from ..core import resize

            if self.shape_analysis is not None:
                everything = resize(self.analysis.mesh, self.analysis, sizes, anchor=anchor, uv="off")
                moved = [everything.vertices[a:b] for a, b in self.shape_analysis.mesh_vertices]
            else:
                everything = resize(self.merged, self.analysis, sizes, anchor=anchor, uv="off", dims=dims or None)
                moved, start = [], 0
                for mesh in self.meshes:
                    if mesh is not None:
                        moved.append(everything.vertices[start:start + mesh.num_vertices])
                        start += mesh.num_vertices
        if moved is not None and self.rigid:
            self._keep_meshes(moved, deltas, offsets)
        bounds = self._bounds(shape, moved, frame)
        boxes = slab_boxes(self.axes, deltas, offsets, bounds, self.disabled)
        watertight = ((shape is None or shape_is_closed(shape))
                      and all(self.mesh_watertight))
        from .wording import status_line

        made = bounds[1] - bounds[0]
        status = status_line([made[i] if i in driven else sizes[i] for i in range(3)], self.axes)
        if dims:
            status += dimensions.status_text(dims, self.analysis)
        result = Result(self, shape, moved, watertight, status, boxes, frame)
        # the sizes to show the size made: those the dimensions drive now or drove till now
        result.driven_axes, result.free_axes, result.made_size = driven, sorted(set(driven) | set(freed)), made
        return result

    def _bounds(self, shape, moved, frame):
        boxes = []
        if shape is not None:
            from ..brep.analysis import to_frame

            box = (shape if frame is None else to_frame(shape, frame)).BoundBox
            boxes.append(np.array([[box.XMin, box.YMin, box.ZMin], [box.XMax, box.YMax, box.ZMax]]))
        for points in moved or ():
            boxes.append(frame_bounds(points, frame))
        return np.array([np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)])

    def merged_template(self):
        """One FreeCAD mesh dump of every mesh part, facets in the parts' order (built once; a
        result swaps in the new points only)."""
        if self._merged_template is None:
            from ..brep.meshkernel import MeshTemplate

            templates = [t for t in self.templates if t is not None]
            self._merged_template = (templates[0] if len(templates) == 1
                                     else MeshTemplate.concatenate(templates))
        return self._merged_template

    def preview(self, obj, sizes):
        """A resized tessellation of every part for the task panel while a slider is held:
        (points (n, 3), faces (m, 3), slab corners, flags, densities). A few ms."""
        sizes, anchor, deltas, offsets = self.steps(obj, sizes)
        mesh = self.preview_mesh()
        frame = self.analysis.frame
        points = self.analysis.frame_vertices(mesh.vertices) if frame is not None else mesh.vertices
        moved = np.array(points)
        for i, axis in enumerate(self.axes):
            if not deltas[i] and not offsets[i]:
                continue
            moved[:, i] = axismap.mapped(axis, deltas[i], offsets[i], points[:, i])
            if self.shape_analysis is not None:
                for j, centre in self.shape_analysis.rigid[i].items():
                    a, b = self.shape_analysis.solid_vertices[j]
                    moved[a:b, i] = points[a:b, i] + axismap.displacement(axis, deltas[i], offsets[i], centre)
        bounds = np.array([moved.min(axis=0), moved.max(axis=0)])
        boxes = slab_boxes(self.axes, deltas, offsets, bounds, self.disabled)
        if frame is not None:
            moved = moved @ frame
        return moved, mesh.faces, boxes

    def preview_mesh(self):
        mesh = self.analysis.mesh
        if mesh is None:  # an analysis read from the document: tessellate for the preview now
            from ..brep import tessellate

            mesh, _ = tessellate(self.compound)
            self.analysis.mesh = mesh
            self.shape_analysis.mesh = mesh
        return mesh


def check_largest(sizes):
    """Refuse a target above the preferences' largest size (a ResizeError naming the axis)."""
    from .preferences import max_size_mm

    limit = max_size_mm()
    for i, size in enumerate(sizes):
        if size is not None and size > limit:
            raise ResizeError(None, axis=i, maximum=limit, target=float(size), reason="preference",
                              detail="the largest size in Edit > Preferences > SAR Workbench")


def _merge(meshes):
    from ..core import Mesh

    points, faces, start = [], [], 0
    for mesh in meshes:
        points.append(mesh.vertices)
        faces.append(mesh.faces + start)
        start += mesh.num_vertices
    return Mesh(np.vstack(points), np.vstack(faces))


#: Analyses shared between Resizables of the same parts with the same parameters (variants),
#: most recently made last; transient like the proxies' own.
SHARED = collections.OrderedDict()


SHARED_ANALYSES = 8


def shared_cache(obj, key, found):
    """The PartsCache of these parts, from :data:`SHARED` or made now and kept there."""
    cache = SHARED.get(key)
    if cache is None:
        cache = PartsCache(obj, key, found)
        SHARED[key] = cache
        while len(SHARED) > SHARED_ANALYSES:
            SHARED.popitem(last=False)
    return cache


def prepare_restored(obj):
    """Make ready, while a document opens, the resize of a Resizable of solids whose analysis
    the document keeps (the analysis, the source's plans), so that the first edit costs about a
    later one. Nothing is made where the document keeps no matching analysis (a re-analysis is
    left to the first recompute, not to opening). Returns the PartsCache or None."""
    found = assembly(obj)
    if found.kinds != {"solid"} or _stored_state(obj, lasting_key(obj, found)) is None:
        return None
    cache = shared_cache(obj, analysis_key(obj, found), found)
    if cache.resizer is not None:
        cache.resizer.prepare()
    return cache


class Result:
    """A resize result ready to store: the geometry, its watertightness and a status line.

    shape : Part.Shape or None
        Every solid part's solids, in the parts' order (one solid or a compound).
    moved : list of (n, 3) float or None
        Every mesh part's new points in the Resizable's frame.
    """

    def __init__(self, cache, shape, moved, watertight, status, boxes, frame=None):
        self.cache = cache
        self.shape, self.moved = shape, moved
        self.watertight, self.status, self.boxes, self.frame = watertight, status, boxes, frame

    def changes(self):
        """What the resize did to each part, against the source: {"grew": [...], "shrank": [...],
        "moved": [...], "kept": [...]} of part labels (a part that grew on one axis and shrank
        on another is in both; one that only moved keeps its size)."""
        out = {"grew": [], "shrank": [], "moved": [], "kept": []}
        cache = self.cache
        mesh_rows = iter(range(len(self.moved or ())))
        for k, part in enumerate(cache.parts):
            if part.kind == "solid":
                start = sum(cache.part_solids[:k])
                before = _box_of(cache.compound.Solids[start:start + cache.part_solids[k]])
                after = _box_of(self.shape.Solids[start:start + cache.part_solids[k]])
            else:
                before = frame_bounds(cache.meshes[k].vertices, None)
                after = frame_bounds(self.moved[next(mesh_rows)], None)
            grown = (after[1] - after[0]) - (before[1] - before[0])
            if (grown > SAME_SIZE_MM).any():
                out["grew"].append(part.label)
            if (grown < -SAME_SIZE_MM).any():
                out["shrank"].append(part.label)
            if (np.abs(grown) <= SAME_SIZE_MM).all():
                moved = (np.abs(after - before) > SAME_SIZE_MM).any()
                out["moved" if moved else "kept"].append(part.label)
        return out

    def mesh_object(self):
        """Every mesh part as one ``Mesh.Mesh`` (None when there is none)."""
        if not self.moved:
            return None
        cache = self.cache
        template = cache.merged_template()
        points = np.vstack(self.moved)
        return template.mesh_object(points)

    def part_geometry(self, k):
        """Part k's resized solids (a shape) or mesh (a ``Mesh.Mesh``), in the Resizable's frame."""
        cache = self.cache
        part = cache.parts[k]
        if part.kind == "solid":
            import Part

            start = sum(cache.part_solids[:k])
            solids = self.shape.Solids[start:start + cache.part_solids[k]]
            return solids[0] if len(solids) == 1 else Part.makeCompound(solids)
        index = sum(1 for p in cache.parts[:k] if p.kind == "mesh")
        return cache.templates[k].mesh_object(self.moved[index])

    def store(self, obj):
        if obj.isDerivedFrom("Mesh::Feature"):
            mesh = self.mesh_object()
            mesh.Placement = obj.Placement  # assigning a mesh takes its placement
            obj.Mesh = mesh
        else:
            shape = self.shape
            if shape is None:
                import Part

                shape = Part.Compound([])
            else:
                view = getattr(obj, "ViewObject", None) if FreeCAD.GuiUp else None
                shape = displayed_shape(shape, self.cache.compound, bool(view is not None and view.Visibility))
            obj.Shape = shape
            if hasattr(obj, "ResultMesh") and self.moved:
                obj.ResultMesh = self.mesh_object()
        obj.Watertight = bool(self.watertight)
        obj.Status = self.status
        corners, flags, densities = self.boxes
        obj.SlabBoxes = [FreeCAD.Vector(*p) for pair in corners for p in pair]
        obj.SlabFlags = flags
        if hasattr(obj, "SlabDensities"):
            obj.SlabDensities = [float(d) for d in densities]
        if hasattr(obj, "SlabFrame"):
            obj.SlabFrame = frame_placement(self.frame)


def displayed_shape(shape, source=None, drawn=True):
    """The result as the object keeps it: its placement baked into its geometry (the object's
    Placement replaces the shape's own), and, where the view draws it, a copy of its own unless
    it is the source itself.

    The resize moves a source's faces as located copies of them (the same faces placed
    elsewhere, :mod:`SARWorkbench.brep.stretch`). FreeCAD's view meshes what it shows into the
    faces themselves, and a result holding the source's faces placed elsewhere took 2 to 3 times
    as long to draw as a copy holding none (1.2 s against 0.5 s on the panel with 76 holes, the
    copy's 0.06 s included). The source itself at its own size (what Make resizable shows first)
    is drawn on the meshes its analysis left in its faces; a result nothing draws (no GUI, a
    hidden Resizable whose resized parts show it) needs no copy.
    """
    from ..brep.analysis import baked

    out = baked(shape)
    if out is not shape or not drawn or (source is not None and shape.isSame(source)):
        return out
    return shape.copy()


def _box_of(solids):
    """(2, 3) float: the bounding box of some solids, mm."""
    lows, highs = [], []
    for solid in solids:
        box = solid.BoundBox
        lows.append((box.XMin, box.YMin, box.ZMin))
        highs.append((box.XMax, box.YMax, box.ZMax))
    return np.array([np.min(lows, axis=0), np.max(highs, axis=0)])
