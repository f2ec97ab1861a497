"""The natural frame: furniture a file holds a few degrees off the axes is found and turned back."""

import numpy as np
import pytest

from SARWorkbench import io
from SARWorkbench.core import Mesh, analyze, face_normals, resize
from SARWorkbench.core.frame import aligned_share, natural_frame, rotation_deg

from . import shapes

#: Small real models in tests/data: flat boards (the turn shows on every axis) and a sofa.
BOARDED = ("table", "upperShelves", "wardrobeWithSlidingDoors", "bedsideTable2")
TURNS = (((1, 0, 0), 2.0), ((0, 1, 0), 2.0), ((0, 0, 1), 2.0), ((1, 1, 1), 2.0), ((0, 1, 0), 0.5))


def model(data, name):
    return io.load(data / "corpus" / name / f"{name}.obj").mesh


def turn(axis, degrees):
    import trimesh

    return trimesh.transformations.rotation_matrix(np.radians(degrees), axis)[:3, :3]


@pytest.mark.parametrize("name", BOARDED)
def test_a_real_cabinet_held_a_little_turned_is_turned_back(data, name):
    mesh = model(data, name)
    assert rotation_deg(natural_frame(mesh)) < 1e-9  # aligned in the file: left alone
    for axis, degrees in TURNS:
        matrix = turn(axis, degrees)
        frame = natural_frame(mesh.replace(vertices=mesh.vertices @ matrix.T))
        # the frame undoes the turn: frame @ matrix is the identity, to the 0.002 degrees by
        # which the model's own faces disagree (the table's top and legs)
        assert rotation_deg(frame @ matrix) < 5e-3, (axis, degrees)
        assert rotation_deg(frame) == pytest.approx(degrees, abs=5e-3)


def test_the_turned_wardrobe_resizes_along_its_own_boards(data):
    mesh = model(data, "wardrobeWithSlidingDoors")
    own = analyze(mesh)
    matrix = turn((0, 1, 0), 2.0)
    turned = mesh.replace(vertices=mesh.vertices @ matrix.T)
    an = analyze(turned, frame="natural")
    # the same sizes and the same resize as the file's aligned wardrobe, to a hundredth of a mm
    # (its faces agree on their axes to a few thousandths of a degree)
    np.testing.assert_allclose(an.extents, own.extents, atol=0.01)
    assert an.axis("x").strategy == own.axis("x").strategy
    target = own.extents[0] * 1.3
    out = resize(turned, an, (target, None, None))
    np.testing.assert_allclose(np.ptp(out.vertices @ an.frame.T, axis=0), (target, *an.extents[1:]), rtol=1e-12)
    back = out.vertices @ matrix  # undo the file's turn: the result is the aligned resize
    np.testing.assert_allclose(back, resize(mesh, own, (target, None, None)).vertices, atol=0.01)


def test_a_sofa_turned_is_found_as_far_as_its_flat_faces_show_it(data):
    mesh = model(data, "couch2")
    normals, areas = face_normals(mesh.vertices, mesh.faces)
    keep = areas > 0
    for axis, degrees in TURNS:
        matrix = turn(axis, degrees)
        turned_normals = normals[keep] @ matrix.T
        frame = natural_frame(mesh.replace(vertices=mesh.vertices @ matrix.T))
        # as much of the surface faces the found axes exactly as faced the file's axes
        assert aligned_share(turned_normals, areas[keep], frame) >= aligned_share(
            normals[keep], areas[keep], np.eye(3)) - 0.01, (axis, degrees)
        assert np.all(np.abs(np.diag(frame)) > 0.99)  # axes never swap


def test_a_turn_nothing_flat_shows_keeps_the_files_axes():
    import trimesh

    # a drum: flat top and bottom face y, its side is round (facets too narrow to count);
    # turned about y nothing changes
    drum = trimesh.creation.cylinder(radius=200.0, height=400.0, sections=720)
    vertices = np.asarray(drum.vertices)[:, [0, 2, 1]]  # its axis along y
    mesh = Mesh(vertices @ turn((0, 1, 0), 2.0).T, np.asarray(drum.faces)[:, ::-1])
    assert rotation_deg(natural_frame(mesh)) < 1e-9
    # a soft blob has no flat face at all
    blob = trimesh.creation.icosphere(subdivisions=3, radius=100.0)
    soft = Mesh(np.asarray(blob.vertices) * (1.0, 0.6, 0.8) @ turn((1, 1, 0), 2.0).T, np.asarray(blob.faces))
    assert rotation_deg(natural_frame(soft)) < 1e-9


def test_the_rounded_box_turned_two_degrees_and_a_half():
    turned = shapes.rotated(shapes.rounded_box(200, 80, 40, 4), 2.5)
    assert rotation_deg(natural_frame(turned)) == pytest.approx(2.5, abs=1e-3)
