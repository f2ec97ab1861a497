"""Parts of a model, each as its own file, and the cut list of them: what ``sar parts`` and the
catalogue's ``--parts`` write.

A part is a connected component of a mesh part (an OBJ group, a glTF node, a 3MF object), or a
solid of a STEP compound. Part files and the cut list are in millimetres with Z up, as a
workshop's tools expect (3MF and STEP state it; STL by convention).
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import io
from ..core import Mesh
from ..core.components import connected_components
from ..io import stepxcaf, units
from ..io.step import _fingerprint, step_bytes, tessellate, volume_mm3
from ..io.topology import welded
from ..io.writing import _main_color
from . import cutlist
from .render import compose_png, render_png

#: Part file formats: meshes write STL or 3MF, solids also STEP.
PART_FORMATS = ("stl", "3mf", "step")
CUTLIST_NAME = "cutlist.csv"
#: The folder beside the part files that holds them laid flat for nesting.
FLAT_FOLDER = "flat"
#: The part sheet beside the cut list: each board drawn with its sizes, grain and banding.
SHEET_SVG_NAME = "sheet.svg"


def cutlist_name(layout="sar"):
    """The cut list's file name in a layout: ``cutlist.csv``, ``cutlist-opencutlist.csv``..."""
    return CUTLIST_NAME if layout == "sar" else f"cutlist-{layout}.csv"


def cutlist_files(rows, layouts=(), title="Part sheet"):
    """The cut list as files by name: ``cutlist.csv``, one per optimiser layout asked for, and
    the part sheet ``sheet.svg`` (:func:`SARWorkbench.ops.cutlist.part_sheet_svg`).

    Parameters
    ----------
    rows : list of cutlist.CutListRow
    layouts : iterable of str
        Of :data:`SARWorkbench.ops.cutlist.LAYOUTS` ("sar" is always written).
    title : str
        The part sheet's heading.
    """
    wanted = ["sar", *(layout for layout in layouts if layout != "sar")]
    files = {cutlist_name(layout): cutlist.cutlist_csv(rows, layout).encode() for layout in dict.fromkeys(wanted)}
    files[SHEET_SVG_NAME] = cutlist.part_sheet_svg(rows, title).encode()
    return files


@dataclass
class MeshPart:
    """One part of a mesh, in mm with Z up.

    name : str
    material : str
    vertices : (n, 3) float
    faces : (m, 3) int
    color : (4,) uint8 or None
    grain : (3,) float or None
        The grain's direction (a family's definition); None: along the longest face edge.
    banded : (k, 3) float or None
        Outward normals of its banded edges (a family's definition); None: none.
    """

    name: str
    material: str
    vertices: np.ndarray
    faces: np.ndarray
    color: object = None
    grain: object = None
    banded: object = None


def mesh_parts(asset, mesh=None, unit=None, up=None, names=None):
    """Split a loaded file (optionally resized) into its parts.

    Parameters
    ----------
    asset : io.Asset
    mesh : core Mesh, optional
        The asset's mesh resized (same vertices); the asset's own by default.
    unit, up : str, optional
        The file's unit and up axis where it states none (``--unit``, ``--up``).
    names : list of (name, material), optional
        Names for the connected components in order (a family's parts); by default each
        component takes its group's or node's name (numbered when a group holds several) and
        its material's name.

    Returns
    -------
    list of MeshPart
    """
    mesh = asset.mesh if mesh is None else mesh
    file_unit = units.resolve_unit(asset.unit, unit)[0]
    points = units.convert_points(mesh.vertices, file_unit, units.up_of(asset.kind, up), "mm", "z")
    groups = asset.parts or [None]
    out = []
    for group in groups:
        rows = slice(0, mesh.num_vertices) if group is None else group.vertices
        face_rows = slice(0, mesh.num_faces) if group is None else group.faces
        local_faces = mesh.faces[face_rows] - (rows.start or 0)
        shared, faces, _ = welded(points[rows], local_faces)
        labels = connected_components(faces, len(shared))
        face_label = labels[faces[:, 0]]
        found = np.unique(face_label)
        material, color = _material_of(asset, group)
        # formats without object names (STL, PLY, OFF) give the file name: call them parts
        base = "part" if group is None or asset.kind in ("stl", "ply", "off") else group.name
        for k, label in enumerate(found):
            keep = faces[face_label == label]
            used = np.unique(keep)
            renumber = np.full(len(shared), -1, dtype=np.int64)
            renumber[used] = np.arange(len(used))
            name = base if len(found) == 1 else f"{base} {k + 1}"
            out.append(MeshPart(name, material, shared[used], renumber[keep], color))
    if names is not None:
        if len(names) != len(out):
            raise io.FileError(f"expected {len(names)} parts, found {len(out)} separate pieces")
        for part, (name, material) in zip(out, names):
            part.name, part.material = name, material
    return out


def _material_of(asset, group):
    if group is None or asset.scene is None:
        return "", None

    visual = asset.scene.geometry[group.geometry].visual
    material = getattr(visual, "material", None)
    name = getattr(material, "name", None) or ""
    return str(name), _main_color(visual)


def measure_solid(shape, name="part", material="", grain=None, banded=None):
    """A solid's cut-list record, its box from the exact geometry (never its tessellation).

    Parameters
    ----------
    shape : OCP TopoDS_Shape
        In mm.
    name, material : str
    grain, banded : optional
        As :func:`SARWorkbench.ops.cutlist.measure_part` takes them.

    Returns
    -------
    cutlist.PartRecord
    """
    vertices, faces = tessellate(shape)
    frame = cutlist.box_frame(vertices, faces)  # the tessellation finds the axes, the solid the sizes
    return cutlist.measure_part(vertices, faces, name, material, volume_mm3=volume_mm3(shape), grain=grain,
                                banded=banded, extents_mm=exact_extents(shape, frame), frame=frame)


def band_visible_edges(records, lows, highs):
    """Give each board without banding its edges that show in the assembly
    (:func:`SARWorkbench.ops.cutlist.visible_edges`): the banding where no family defines one.

    Parameters
    ----------
    records : list of cutlist.PartRecord
        The parts, measured (changed in place).
    lows, highs : (k, 3) float
        Their boxes where they stand (mm, z up, the front at the smallest y).
    """
    normals = cutlist.visible_edges(lows, highs, [r.axes for r in records], [r.is_board for r in records])
    for record, shown in zip(records, normals):
        if record.is_board and not record.banding:
            record.banding = cutlist.banded_sides(record.axes, shown)


def exact_box(shape):
    """(3,) lows and (3,) highs of a solid's box from its exact geometry (mm)."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, box, False, False)
    x0, y0, z0, x1, y1, z1 = box.Get()
    return np.array([x0, y0, z0]), np.array([x1, y1, z1])


def exact_extents(shape, frame=np.eye(3)):
    """The edges of a solid's tightest box along the rows of ``frame``, from its exact geometry.

    Parameters
    ----------
    shape : OCP TopoDS_Shape
    frame : (3, 3) float
        Orthonormal rows: the box's axes.

    Returns
    -------
    (3,) float
        In the shape's unit (mm).
    """
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.gp import gp_Trsf

    frame = np.asarray(frame, dtype=np.float64).reshape(3, 3)
    if np.linalg.det(frame) < 0:  # gp_Trsf takes rotations only: turn the third axis round
        frame = np.array([frame[0], frame[1], -frame[2]])
    if not np.allclose(frame, np.eye(3)):
        turn = gp_Trsf()
        turn.SetValues(*frame[0], 0.0, *frame[1], 0.0, *frame[2], 0.0)
        shape = BRepBuilderAPI_Transform(shape, turn, True).Shape()
    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, box, False, False)
    x0, y0, z0, x1, y1, z1 = box.Get()
    return np.array([x1 - x0, y1 - y0, z1 - z0])


def write_parts(parts, folder, fmt="stl", stem="", protect=None, records=None, layouts=(), flat=False):
    """Write each mesh part as its own file and the cut list beside them, all or nothing.

    Parameters
    ----------
    parts : list of MeshPart
    folder : str or Path
        Created when missing.
    fmt : "stl" or "3mf"
    stem : str
        Prefix of the part files' names.
    protect : iterable of Path, optional
        Files no part file may overwrite (the input and the files it uses): refused before
        anything is written.
    records : list of cutlist.PartRecord, optional
        The parts measured on their exact solids (see :func:`part_files`).
    layouts : iterable of str
        Cut-list layouts to write beside ``cutlist.csv`` (:func:`cutlist_files`).
    flat : bool
        Also each part laid flat for nesting, in ``folder/flat/`` (:func:`part_files`).

    Returns
    -------
    list of cutlist.CutListRow
    """
    folder = Path(folder)
    files, rows = part_files(parts, fmt, stem, records, layouts, flat)
    targets = {folder / name: data for name, data in files.items()}
    io.atomic.refuse_protected(targets, protect)
    for parent in sorted({target.parent for target in targets}):  # the folder, and flat/ in it
        parent.mkdir(parents=True, exist_ok=True)
    io.atomic_write_all(targets, protect)
    return rows


def part_files(parts, fmt="stl", stem="", records=None, layouts=(), flat=False):
    """The part files and the cut list of mesh parts, as bytes by file name (nothing written).

    Parameters
    ----------
    parts : list of MeshPart
    fmt : "stl" or "3mf"
    stem : str
    records : list of cutlist.PartRecord, optional
        The parts measured on their exact solids (:func:`measure_solid`), in the same order;
        else each is measured on its mesh.
    layouts : iterable of str
        Cut-list layouts beside ``cutlist.csv`` (:func:`cutlist_files`).
    flat : bool
        Also each part laid flat for nesting as ``flat/NAME``: its length (along the grain)
        along x, its width along y, its thickness along z, its box's corner at the origin.

    Returns
    -------
    files : dict of str to bytes
        Part files (and ``flat/`` ones), then ``cutlist.csv``.
    rows : list of cutlist.CutListRow
    """

    exact = records
    if exact is not None and len(exact) != len(parts):
        raise ValueError(f"{len(exact)} measured parts for {len(parts)} parts")
    files, records, taken = {}, [], set()
    for part in parts:
        name = _file_name(f"{stem}{part.name}", taken) + f".{fmt}"
        if exact is None:
            record = cutlist.measure_part(part.vertices, part.faces, part.name, part.material,
                                          grain=part.grain, banded=part.banded)
        else:
            record = exact[len(records)]
        files[name] = _mesh_bytes(part, part.vertices, fmt)
        if flat:
            files[f"{FLAT_FOLDER}/{name}"] = _mesh_bytes(part, cutlist.flat_vertices(part.vertices, record.axes), fmt)
        record.file = name
        records.append(record)
    if exact is None and all(part.banded is None for part in parts) and parts:
        # no family says which edges are banded: those that show
        band_visible_edges(records, [p.vertices.min(axis=0) for p in parts], [p.vertices.max(axis=0) for p in parts])
    rows = cutlist.group_parts(records)
    files.update(cutlist_files(rows, layouts))
    return files, rows


def step_products(path, solids):
    """The colour and material of each solid of a STEP from its product structure.

    Parameters
    ----------
    path : str or Path
    solids : list of (name, material, OCP TopoDS_Shape)
        The file's solids (:func:`SARWorkbench.io.step.read_step_solids`).

    Returns
    -------
    list of (rgba or None, material)
        (None, "") for each solid when the file has no product structure.
    """
    products = stepxcaf.read_products(path)
    keys = [_fingerprint(shape) for _, _, shape in solids]
    if not keys:
        return []
    diagonal = float(np.linalg.norm(np.ptp(np.array(keys)[:, 1:], axis=0))) or 1.0
    matched = stepxcaf.match_products(products, keys, diagonal)
    return [(None, "")] * len(solids) if matched is None else [(color, material) for _, color, material in matched]


def _mesh_bytes(part, vertices, fmt):
    import trimesh

    if fmt == "3mf":
        return bytes(io.threemf.threemf_bytes([{"name": part.name, "vertices": vertices, "faces": part.faces,
                                                "color": part.color, "material_name": part.material or None}],
                                              unit="mm"))
    if fmt == "stl":
        return bytes(trimesh.Trimesh(vertices, part.faces, process=False).export(file_type="stl"))
    raise io.FileError(f"mesh parts are written as stl or 3mf, not {fmt}")


def flat_solid(shape, axes):
    """A solid laid flat for nesting (see :func:`part_files`): OCP TopoDS_Shape, mm."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.gp import gp_Trsf, gp_Vec

    axes = np.asarray(axes, dtype=np.float64)
    turn = gp_Trsf()
    turn.SetValues(*axes[0], 0.0, *axes[1], 0.0, *axes[2], 0.0)
    turned = BRepBuilderAPI_Transform(shape, turn, True).Shape()
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(turned, box, False, False)
    x0, y0, z0, *_ = box.Get()
    move = gp_Trsf()
    move.SetTranslation(gp_Vec(-x0, -y0, -z0))
    return BRepBuilderAPI_Transform(turned, move, True).Shape()


def write_solid_parts(solids, folder, stem="", protect=None, details=None, layouts=(), colors=None, flat=False):
    """Write each solid as its own STEP file and the cut list beside them, all or nothing.

    Parameters
    ----------
    solids : list of (name, material, OCP TopoDS_Shape)
        In mm, Z up.
    folder : str or Path
    stem : str
    protect : iterable of Path, optional
        As in :func:`write_parts`.
    details : list of dict, optional
        Per solid, ``grain`` and ``banded`` as :func:`measure_solid` takes them.
    layouts : iterable of str
        Cut-list layouts beside ``cutlist.csv`` (:func:`cutlist_files`).
    colors : list of (4,) float or None, optional
        Per solid, its colour (:func:`step_products`): each part's STEP is then a named,
        coloured product with its material (OCC's XCAF, where cadquery is installed).
    flat : bool
        Also each part laid flat for nesting in ``folder/flat/`` (see :func:`part_files`).

    Returns
    -------
    list of cutlist.CutListRow
    """
    folder = Path(folder)
    files, records, taken = {}, [], set()
    with_products = stepxcaf.available()
    for k, (name, material, shape) in enumerate(solids):
        file_name = _file_name(f"{stem}{name}", taken) + ".step"
        color = colors[k] if colors else None
        record = measure_solid(shape, name, material, **(details[k] if details else {}))
        for target, solid in [(folder / file_name, shape)] + (
                [(folder / FLAT_FOLDER / file_name, flat_solid(shape, record.axes))] if flat else []):
            files[target] = (stepxcaf.step_bytes([(name, color, material, solid)]) if with_products
                             else step_bytes(solid, name))
        record.file = file_name
        records.append(record)
    if not details and solids:  # no family says which edges are banded: those that show
        boxes = [exact_box(shape) for _, _, shape in solids]
        band_visible_edges(records, [lo for lo, _ in boxes], [hi for _, hi in boxes])
    return _finish(folder, files, records, protect, layouts)


def _finish(folder, files, records, protect=None, layouts=()):
    rows = cutlist.group_parts(records)
    files.update({folder / name: data for name, data in cutlist_files(rows, layouts).items()})
    io.atomic.refuse_protected(files, protect)
    for parent in sorted({target.parent for target in files}):  # the folder, and flat/ in it
        parent.mkdir(parents=True, exist_ok=True)
    io.atomic_write_all(files, protect)
    return rows


def _file_name(name, taken):
    base = "".join(c if c.isalnum() or c in "-_." else "-" for c in name).strip("-.") or "part"
    candidate, k = base, 2
    while candidate.lower() in taken:
        candidate, k = f"{base}-{k}", k + 1
    taken.add(candidate.lower())
    return candidate


def part_sheet_png(parts, rows, path=None, size=(440, 300), columns=3, protect=None):
    """A part sheet: one picture per distinct part with its quantity and dimensions under it.

    Parameters
    ----------
    parts : list of MeshPart
        The parts (mm, Z up) the rows were measured from, in the same order.
    rows : list of cutlist.CutListRow
    path : str or Path, optional
        Where to write the PNG (atomically).

    Returns
    -------
    bytes
        The PNG.
    """
    pictures, labels = [], []
    for row in rows:
        part = parts[row.members[0]]
        color = None if part.color is None else tuple(c / 255 for c in part.color[:3])
        pictures.append(render_png(Mesh(part.vertices, part.faces), size=size, up="z", color=color))
        length, width, thickness = row.dimensions_mm
        labels.append(f"{row.quantity} x {row.name}: {length:.1f} x {width:.1f} x {thickness:.1f}")
    data = compose_png(pictures, labels=labels, columns=columns, font_px=18)
    if path is not None:
        io.atomic_write(path, data, protect)
    return data
