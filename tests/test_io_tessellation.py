"""The fast paths of STEP tessellation and edge counting against slow references kept here:
the per-node loop over OCP's triangulations, and np.unique over rows."""

import numpy as np
import pytest

from SARWorkbench.io import topology
from SARWorkbench.io.step import _triangles

cq = pytest.importorskip("cadquery")


def per_node_triangles(shape):
    """What _triangles gave before: one OCP call a node (placed by gp_Pnt.Transformed) and
    one a triangle."""
    from OCP.BRep import BRep_Tool
    from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopLoc import TopLoc_Location
    from OCP.TopoDS import TopoDS

    points, triangles, offset = [], [], 0
    explorer = TopExp_Explorer(shape, TopAbs_FACE)
    while explorer.More():
        face = TopoDS.Face_s(explorer.Current())
        location = TopLoc_Location()
        mesh = BRep_Tool.Triangulation_s(face, location)
        explorer.Next()
        if mesh is None:
            continue
        transform = location.Transformation()
        placed = (mesh.Node(k).Transformed(transform) for k in range(1, mesh.NbNodes() + 1))
        nodes = np.array([(p.X(), p.Y(), p.Z()) for p in placed])
        tris = np.array([mesh.Triangle(k).Get() for k in range(1, mesh.NbTriangles() + 1)]) - 1
        if face.Orientation() == TopAbs_REVERSED:
            tris = tris[:, ::-1]
        points.append(nodes)
        triangles.append(tris + offset)
        offset += len(nodes)
    return np.vstack(points), np.vstack(triangles)


def _located_shapes():
    """Shapes whose faces carry every kind of location OCC distinguishes, curved faces and
    reversed ones (the holes), and a solid placed twice (two faces, one triangulation)."""
    from OCP.gp import gp_Pnt, gp_Trsf
    from OCP.TopLoc import TopLoc_Location

    part = (cq.Workplane().box(60, 40, 20).edges("|Z").fillet(6).faces(">Z").workplane()
            .hole(12).val())
    assembly = cq.Assembly()
    assembly.add(part, name="moved", loc=cq.Location(cq.Vector(10.5, -3.25, 7.125)))
    assembly.add(part, name="turned", loc=cq.Location(cq.Vector(90.0, 3.0, 0.0), cq.Vector(1, 1, 0.3), 113.0))
    assembly.add(cq.Workplane().sphere(15.0).val(), name="ball",
                 loc=cq.Location(cq.Vector(0, 0, 80.0), cq.Vector(0.2, 0.9, 0.1), -71.0))
    scaled, mirrored = gp_Trsf(), gp_Trsf()
    scaled.SetScale(gp_Pnt(3.0, 1.0, 2.0), 1.7)
    mirrored.SetMirror(gp_Pnt(3.0, 1.0, 2.0))
    return {"plain": part.wrapped, "assembly": assembly.toCompound().wrapped,
            "scaled": part.wrapped.Moved(TopLoc_Location(scaled)),
            "point-mirrored": part.wrapped.Moved(TopLoc_Location(mirrored))}


@pytest.mark.parametrize("name", ["plain", "assembly", "scaled", "point-mirrored"])
def test_triangles_are_the_per_node_loops_bit_for_bit(name):
    from OCP.BRepMesh import BRepMesh_IncrementalMesh

    shape = _located_shapes()[name]
    BRepMesh_IncrementalMesh(shape, 0.05, False, 0.2, True)
    points, triangles = _triangles(shape)
    expected_points, expected_triangles = per_node_triangles(shape)
    assert points.dtype == np.float64 and triangles.dtype == np.int64
    assert len(points) > 100  # curved faces: a real mesh
    np.testing.assert_array_equal(points, expected_points)
    np.testing.assert_array_equal(triangles, expected_triangles)


def test_another_occ_layout_reads_the_triangulations_a_node_at_a_time(monkeypatch):
    """Where OCC's binary writer lays them out otherwise (another OCC than the pinned one), the
    slow reading gives the same arrays instead of an error."""
    from OCP.BRepMesh import BRepMesh_IncrementalMesh

    from SARWorkbench.io import step

    def unknown(meshes):
        raise step._UnknownLayout("a test's OCC")

    shape = _located_shapes()["assembly"]
    BRepMesh_IncrementalMesh(shape, 0.05, False, 0.2, True)
    fast = _triangles(shape)
    monkeypatch.setattr(step, "_triangulation_arrays", unknown)
    slow = _triangles(shape)
    for a, b in zip(fast, slow):
        np.testing.assert_array_equal(a, b)


def unique_row_groups(rows):
    _, group = np.unique(np.asarray(rows, dtype=np.int64), axis=0, return_inverse=True)
    return group.ravel()


def test_row_groups_are_np_uniques():
    rng = np.random.default_rng(4)
    for shape, high in (((5000, 2), 300), ((5000, 3), 40), ((3000, 3), 2**40)):  # the last overflows keys
        rows = rng.integers(0, high, size=shape)
        np.testing.assert_array_equal(topology.row_groups(rows), unique_row_groups(rows))
    assert topology.row_groups(np.zeros((0, 2), np.int64)).shape == (0,)


def slow_edge_use(faces):
    """edge_use as it was: np.unique(axis=0) over the sorted edges."""
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed = directed[directed[:, 0] != directed[:, 1]]
    _, group, counts = np.unique(np.sort(directed, axis=1), axis=0, return_inverse=True, return_counts=True)
    ups = np.bincount(group.ravel(), weights=(directed[:, 0] < directed[:, 1]).astype(float))
    return (len(counts), int(np.sum(counts == 1)), int(np.sum(counts > 2)),
            int(np.sum((counts == 2) & (ups != 1))))


def test_edge_use_counts_what_np_unique_counts_on_damaged_meshes():
    import trimesh

    rng = np.random.default_rng(8)
    faces = np.asarray(trimesh.creation.icosphere(subdivisions=3).faces)
    # open it, flip some, repeat some, collapse some corners
    damaged = np.vstack([faces[40:], faces[:30, ::-1], faces[rng.integers(0, len(faces), 25)]])
    collapsed = rng.integers(0, len(damaged), 10)
    damaged[collapsed, 1] = damaged[collapsed, 0]
    for case in (faces, damaged):
        use = topology.edge_use(case)
        assert (use["num_edges"], use["num_boundary_edges"], use["num_nonmanifold_edges"],
                use["num_misoriented_edges"]) == slow_edge_use(case)
    counts = slow_edge_use(damaged)
    assert counts[1] > 0 and counts[2] > 0 and counts[3] > 0  # the damage is there to be counted
    assert topology.edge_use(damaged)["num_duplicate_faces"] > 0
