"""STEP files, tessellated through cadquery's OCP for analysis and mesh output.

Exact STEP output (resizing the B-rep itself) is :mod:`SARWorkbench.brep`.
"""

import contextlib
import io
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np

from ..core import Mesh, ResizeError, defaults
from . import limits
from .asset import Asset
from .errors import FileError
from .scratch import written_bytes
from .stepcheck import check_step_data
from .topology import clean_faces, welded

#: Default tessellation: chord deviation in mm and angle in radians. Fine enough that a 10 mm
#: fillet gets a dozen facets, coarse enough that a sofa stays under a million triangles.
LINEAR_DEFLECTION_MM = defaults.LINEAR_DEFLECTION_MM
ANGULAR_DEFLECTION_RAD = defaults.STEP_ANGULAR_DEFLECTION_RAD


@contextlib.contextmanager
def _native_output_silenced():
    """OCC's STEP reader prints its failures to the process' standard output (file descriptor 1),
    where a command's result goes; send them nowhere while it reads."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no standard output at all
        yield
        return
    try:
        with open(os.devnull, "wb") as sink:
            os.dup2(sink.fileno(), 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _read_step_file(reader, path):
    with _native_output_silenced():
        return reader.ReadFile(str(path))


def check_step_header(path):
    """Refuse a file that is not STEP at all before a STEP reader parses a byte of it.

    A STEP file (ISO 10303-21) starts with ``ISO-10303-21;`` (after an optional byte-order mark
    and white space) and a ``HEADER;`` section; OCC would otherwise read a large junk file to its
    end, slowly and with gigabytes of memory, before it fails.

    Raises
    ------
    FileError
    """
    path = Path(path)
    try:
        with open(path, "rb") as stream:
            head = stream.read(limits.STEP_HEADER_BYTES)
    except OSError as error:
        raise FileError(f"cannot read {path.name}: {error.strerror or error}") from None
    start = head.lstrip(b"\xef\xbb\xbf").lstrip()
    if not start.upper().startswith(limits.STEP_MAGIC):
        raise FileError(f"cannot read {path.name} as STEP: it does not start with the "
                        "ISO-10303-21 header a STEP file has")
    if b"HEADER" not in start.upper():
        raise FileError(f"cannot read {path.name} as STEP: it has no HEADER section after its "
                        "ISO-10303-21 line")


def check_step(path, reader="ocp"):
    """Refuse a file that is not STEP, or whose content would hang or crash a STEP reader
    (:mod:`.stepcheck`, then :func:`read_in_a_child` with ``reader``), before OCC or FreeCAD
    parses a byte of it in this process.

    Raises
    ------
    FileError
    """
    path = Path(path)
    check_step_header(path)
    try:
        with open(path, "rb") as stream:
            data = stream.read()
    except OSError as error:
        raise FileError(f"cannot read {path.name}: {error.strerror or error}") from None
    check_step_data(path, data)
    del data
    read_in_a_child(path, reader)


#: What a child runs to read a STEP file as the parent is about to: OCC's reader and its
#: transfer (cadquery's OCP, else FreeCAD's, which reads with its own OCC).
_CHILD_READER = """
import os, sys
os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
if sys.argv[2] == "freecad":  # our own import outside the try: a broken one must not pass for a read
    from SARWorkbench.brep.freecad_env import import_freecad
try:
    if sys.argv[2] == "freecad":
        import_freecad()
        import Part
        Part.read(sys.argv[1])
    else:
        from OCP.STEPControl import STEPControl_Reader
        reader = STEPControl_Reader()
        if reader.ReadFile(sys.argv[1]) == 1:
            reader.TransferRoots()
except Exception:
    pass  # refused (or not installed): the parent says so in its own words
sys.exit(0)
"""

#: Files a child has read already in this process, by reader and (device, inode, size, time).
_READ_IN_A_CHILD = set()


def read_in_a_child(path, reader="ocp"):
    """Read a STEP file in a child process first, so that a crash of OCC or FreeCAD on it (a
    segfault, an abort, a stack overflow) becomes one line instead of ending this process.

    Parameters
    ----------
    path : str or Path
    reader : "ocp" or "freecad"
        The reader this process is about to use: cadquery's OCP or FreeCAD's Part.read.

    Raises
    ------
    FileError
        When the child dies by a signal, or reads past :data:`.limits.STEP_READ_SECONDS`.
    """
    path = Path(path)
    if "python" not in Path(sys.executable).name.lower():  # inside FreeCAD: no Python to run a child with
        return
    info = path.stat()
    key = (reader, info.st_dev, info.st_ino, info.st_size, info.st_mtime_ns)
    if key in _READ_IN_A_CHILD:
        return
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(Path(__file__).resolve().parents[2]), *filter(None, [os.environ.get("PYTHONPATH")])]))
    try:
        child = subprocess.run([sys.executable, "-c", _CHILD_READER, str(path.resolve()), reader], env=env,
                               stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               timeout=limits.STEP_READ_SECONDS)
    except subprocess.TimeoutExpired:
        raise FileError(f"cannot read {path.name} as STEP: the STEP reader was still reading it after "
                        f"{limits.STEP_READ_SECONDS} s") from None
    if child.returncode != 0:  # the child ends with 0 unless the reader took the process down
        try:
            name = signal.Signals(-child.returncode).name if child.returncode < 0 else \
                f"it ended the process with exit code {child.returncode}"
        except ValueError:
            name = f"signal {-child.returncode}"
        raise FileError(f"cannot read {path.name} as STEP: the STEP reader crashed on it ({name}); the file is "
                        "damaged or not a valid STEP file")
    _READ_IN_A_CHILD.add(key)


def load_step(path, linear_deflection=LINEAR_DEFLECTION_MM, angular_deflection=ANGULAR_DEFLECTION_RAD):
    """Read a STEP file and tessellate it into a welded triangle mesh (mm).

    Returns
    -------
    Asset
        ``scene`` is None; ``parts`` is empty; ``unit`` is "millimeters".
    """
    check_step_header(path)  # before OCC (and its 200 MB of libraries) is even loaded
    try:
        from OCP.IFSelect import IFSelect_RetDone
        from OCP.STEPControl import STEPControl_Reader
    except ImportError:
        raise FileError("reading STEP needs cadquery's OCP: pip install 'sarworkbench[pipeline]' "
                        "(in a checkout: make setup)") from None
    check_step(path)  # before this process' OCC parses a byte of it
    reader = STEPControl_Reader()
    if _read_step_file(reader, path) != IFSelect_RetDone:
        raise FileError(f"cannot read {path.name} as STEP: not a valid STEP file")
    reader.TransferRoots()
    shape = reader.OneShape()
    if shape is None or shape.IsNull():
        raise FileError(f"{path.name} holds no shape")
    vertices, faces = tessellate(shape, linear_deflection, angular_deflection)
    if not len(faces):
        raise FileError(f"{path.name} holds no faces to tessellate")
    try:
        mesh = Mesh(vertices, faces)
    except ResizeError as error:
        raise FileError(f"{path.name}: {error}") from None
    return Asset(path, mesh, None, [], "millimeters", [])


def tessellate(shape, linear_deflection=LINEAR_DEFLECTION_MM, angular_deflection=ANGULAR_DEFLECTION_RAD):
    """Triangulate an OCP shape into a mesh every reader agrees is closed.

    Within each solid, vertices the faces share are welded; solids keep their own vertices, so
    two boards that touch stay two closed parts. Triangles the mesher leaves with a repeated
    corner (at cone apexes and where a fillet runs out) and duplicate triangles are dropped:
    neither removal opens a hole (see :mod:`.topology`).

    Returns
    -------
    vertices : (n, 3) float
    faces : (m, 3) int
        Oriented outwards (reversed faces are flipped), solid by solid.
    """
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    BRepMesh_IncrementalMesh(shape, linear_deflection, False, angular_deflection, True)
    pieces = []
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    while explorer.More():
        pieces.append(explorer.Current())
        explorer.Next()
    vertices, faces, offset = [], [], 0
    for piece in pieces or [shape]:
        points, triangles = _triangles(piece)
        if not len(triangles):
            continue
        points, triangles, _ = welded(points, triangles)
        triangles, _ = clean_faces(triangles)
        used = np.unique(triangles)
        renumber = np.full(len(points), -1, dtype=np.int64)
        renumber[used] = np.arange(len(used))
        vertices.append(points[used])
        faces.append(renumber[triangles] + offset)
        offset += len(used)
    if not vertices:
        return np.empty((0, 3)), np.empty((0, 3), np.int64)
    return np.vstack(vertices), np.vstack(faces)


def _triangles(shape):
    """The triangulation OCC attached to each face of a shape, unwelded.

    Returns
    -------
    points : (n, 3) float64
        Each face's nodes in OCC's order, placed by the face's location, face after face.
    triangles : (m, 3) int64
        Reversed faces' triangles turned the other way.
    """
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location
    from OCP.TopoDS import TopoDS

    meshes, transforms, reversed_faces = [], [], []
    explorer = TopExp_Explorer(shape, TopAbs_FACE)
    while explorer.More():
        face = TopoDS.Face_s(explorer.Current())
        location = TopLoc_Location()
        mesh = BRep_Tool.Triangulation_s(face, location)
        explorer.Next()
        if mesh is None:
            continue
        meshes.append(mesh)
        transforms.append(location.Transformation())
        reversed_faces.append(face.Orientation() == TopAbs_REVERSED)
    if not meshes:
        return np.empty((0, 3)), np.empty((0, 3), np.int64)
    try:
        arrays = _triangulation_arrays(meshes)
    except _UnknownLayout:  # another OCC than the pinned one: read them a node at a time
        arrays = [_triangulation_read(mesh) for mesh in meshes]
    points, triangles, offset = [], [], 0
    for (nodes, tris), transform, flip in zip(arrays, transforms, reversed_faces):
        if flip:
            tris = tris[:, ::-1]
        points.append(_transformed(nodes, transform))
        triangles.append(tris + offset)
        offset += len(nodes)
    return np.vstack(points), np.vstack(triangles)


def _triangulation_arrays(meshes):
    """The nodes and triangles of OCC triangulations as numpy arrays, bit for bit.

    OCP's bindings read a node or a triangle at a time (four Python calls a node and triangle,
    most of a sofa's tessellation time); OCC's binary BRep writer puts them all in a byte
    string in one call, its doubles as they are. The triangulations are written on faces of
    their own (no surfaces, no locations), each a copy so that none is written once for two
    faces, in a format version whose layout is fixed (BinTools_ShapeSet::WriteTriangulation,
    version 3: node and triangle counts, a UV flag, the deflection, the nodes, the UV nodes,
    the triangles; little-endian).

    Parameters
    ----------
    meshes : list of OCP Poly_Triangulation

    Returns
    -------
    list of (nodes (k, 3) float64, triangles (t, 3) int64)
        Per triangulation, its nodes in its own coordinates and its triangles (0-based).
    """
    from OCP.BinTools import BinTools, BinTools_FormatVersion
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound, TopoDS_Face

    builder, compound = BRep_Builder(), TopoDS_Compound()
    builder.MakeCompound(compound)
    copies = [mesh.Copy() for mesh in meshes]
    for copy in copies:
        face = TopoDS_Face()
        builder.MakeFace(face, copy)
        builder.Add(compound, face)
    stream = io.BytesIO()
    BinTools.Write_s(compound, stream, True, False, BinTools_FormatVersion.BinTools_FormatVersion_VERSION_3)
    data = stream.getvalue()
    header = f"\nTriangulations {len(meshes)}\n".encode()
    at = data.find(header)
    if at < 0:
        raise _UnknownLayout(f"OCC wrote no section of {len(meshes)} triangulations")
    at += len(header)
    out = []
    for mesh in meshes:
        num_nodes, num_triangles = (int(n) for n in np.frombuffer(data, "<i4", 2, at))
        if (num_nodes, num_triangles) != (mesh.NbNodes(), mesh.NbTriangles()):
            raise _UnknownLayout("OCC's binary BRep triangulations are not in the layout this reader knows")
        has_uv = data[at + 8] != 0
        at += 8 + 1 + 8  # counts, UV flag, deflection
        nodes = np.frombuffer(data, "<f8", 3 * num_nodes, at).reshape(num_nodes, 3).astype(np.float64)
        at += 24 * num_nodes + (16 * num_nodes if has_uv else 0)
        tris = np.frombuffer(data, "<i4", 3 * num_triangles, at).reshape(num_triangles, 3).astype(np.int64) - 1
        at += 12 * num_triangles
        out.append((nodes, tris))
    return out


class _UnknownLayout(Exception):
    """OCC's binary BRep writer laid the triangulations out otherwise than this reader knows."""


def _triangulation_read(mesh):
    """One triangulation's nodes and triangles read through OCP a node and a triangle at a time
    (slow: what :func:`_triangulation_arrays` gives, where its reading does not apply)."""
    nodes = np.array([mesh.Node(k).Coord() for k in range(1, mesh.NbNodes() + 1)], dtype=np.float64)
    tris = np.array([mesh.Triangle(k).Get() for k in range(1, mesh.NbTriangles() + 1)], dtype=np.int64)
    return nodes.reshape(-1, 3), tris.reshape(-1, 3) - 1


def _transformed(points, transform):
    """Points moved by an OCC gp_Trsf, with the arithmetic of gp_Pnt::Transformed, operation for
    operation (so the same bits as OCC's own, which a matrix product would not promise).

    Parameters
    ----------
    points : (n, 3) float64
    transform : OCP gp_Trsf

    Returns
    -------
    (n, 3) float64
    """
    from OCP.gp import gp_TrsfForm

    form = transform.Form()
    if form == gp_TrsfForm.gp_Identity:
        return points
    shift = np.array(transform.TranslationPart().Coord())
    if form == gp_TrsfForm.gp_Translation:
        return points + shift
    scale = transform.ScaleFactor()
    if form == gp_TrsfForm.gp_Scale:
        return points * scale + shift
    if form == gp_TrsfForm.gp_PntMirror:
        return -points + shift
    # gp_Trsf::Transforms: the rotation row by row, summed left to right, then scale, then shift
    matrix = transform.HVectorialPart()
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    out = np.stack([matrix.Value(row, 1) * x + matrix.Value(row, 2) * y + matrix.Value(row, 3) * z
                    for row in (1, 2, 3)], axis=1)
    if scale != 1.0:
        out = out * scale
    return out + shift


def read_step_solids(path, names=None):
    """The solids of a STEP file, in the file's order, with the names its product structure
    gives them (a cadquery or CAD assembly) or "part N".

    Parameters
    ----------
    path : str or Path
    names : list of (name, material), optional
        Names to give the solids in order instead (e.g. the input's, for an exact resize of it
        that a writer without product structure wrote).

    Returns
    -------
    list of (name, material, OCP TopoDS_Shape)
    """
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    check_step(path)
    reader = STEPControl_Reader()
    if _read_step_file(reader, path) != IFSelect_RetDone:
        raise FileError(f"cannot read {Path(path).name} as STEP: not a valid STEP file")
    reader.TransferRoots()
    shape = reader.OneShape()
    solids = []
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    while explorer.More():
        solids.append(explorer.Current())
        explorer.Next()
    if not solids:
        raise FileError(f"{Path(path).name} holds no solid")
    if names is not None:
        if len(names) != len(solids):
            raise FileError(f"{Path(path).name} holds {len(solids)} solids, expected {len(names)}")
        return [(n, m, s) for (n, m), s in zip(names, solids)]
    named = _assembly_names(path)
    out = []
    for k, solid in enumerate(solids):
        key = _fingerprint(solid)
        name = next((n for n, f in named if np.allclose(f, key, rtol=0, atol=1e-6)), f"part {k + 1}")
        out.append((name, "", solid))
    return out


def _assembly_names(path):
    """(name, fingerprint) of each named solid in a STEP's product structure (cadquery's
    reader); empty when there is none or cadquery is not there."""
    try:
        import cadquery as cq
        assembly = cq.Assembly.importStep(str(path))
    except Exception:  # no product structure, or a reader that refuses it: no names
        return []
    out = []
    for name, child in assembly.traverse():
        if child.obj is None or not hasattr(child.obj, "Solids"):
            continue
        for solid in child.obj.Solids():
            placed = solid.moved(child.loc) if child.loc is not None else solid
            out.append((name, _fingerprint(placed.wrapped)))
    return out


def _fingerprint(solid):
    """Volume and centre of mass of a solid: the same solid read twice gives the same."""
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(solid, props)
    c = props.CentreOfMass()
    return np.array([props.Mass(), c.X(), c.Y(), c.Z()])


def volume_mm3(shape):
    """The exact volume of a shape (mm^3)."""
    return float(_fingerprint(shape)[0])


def step_bytes(shape, name="part"):
    """A shape as STEP bytes (mm), its product named ``name``."""
    from OCP.Interface import Interface_Static
    from OCP.STEPControl import STEPControl_AsIs, STEPControl_Writer

    writer = STEPControl_Writer()
    Interface_Static.SetCVal_s("write.step.unit", "MM")
    Interface_Static.SetCVal_s("write.step.product.name", str(name))
    writer.Transfer(shape, STEPControl_AsIs)
    return written_bytes(writer.Write, "part.step", prefix="sar-step-")
