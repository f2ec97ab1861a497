"""Binary STL (and GLB) read and written with numpy: the same triangles as trimesh reads, the
checks of the general reader kept, and what other readers make of the files written."""

import numpy as np
import pytest
import trimesh

from SARWorkbench import io
from SARWorkbench.io import stlfile

from . import shapes


def _binary_stl(path, mesh, header=b"made by a test"):
    data = bytearray(trimesh.exchange.stl.export_stl(mesh))
    data[:80] = header.ljust(80, b" ")
    path.write_bytes(bytes(data))
    return path


def test_binary_stl_reads_as_trimesh_reads_it(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    box = trimesh.Trimesh(mesh.vertices, mesh.faces)
    path = _binary_stl(tmp_path / "box.stl", box, header=b"solid but binary")  # a header may say "solid"
    asset = io.load(path)
    plain = trimesh.load(path, process=False)
    np.testing.assert_array_equal(asset.mesh.vertices[asset.mesh.faces], plain.vertices[plain.faces])
    merged = trimesh.load(path)  # trimesh's default merges equal corners, as this reader does
    assert asset.mesh.num_vertices == len(merged.vertices)
    assert asset.num_parts == 1 and asset.parts[0].name == "box.stl" and asset.unit is None


def test_binary_stl_written_is_what_trimesh_reads(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    io.write_mesh(mesh, tmp_path / "out.stl")
    data = (tmp_path / "out.stl").read_bytes()
    assert not data.startswith(b"solid") and len(data) == 84 + 50 * mesh.num_faces
    back = trimesh.load(tmp_path / "out.stl")
    assert back.is_watertight and back.is_winding_consistent
    np.testing.assert_allclose(back.extents, mesh.extents, atol=1e-4)
    # the normals written are the corners' own (trimesh recomputes them the same)
    records = np.frombuffer(data[84:], stlfile.RECORD)
    np.testing.assert_allclose(records["normal"], trimesh.load(tmp_path / "out.stl", process=False).face_normals,
                               atol=1e-5)


def test_stl_in_chunks_is_the_stl_at_once(tmp_path, monkeypatch):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    io.write_mesh(mesh, tmp_path / "whole.stl")
    monkeypatch.setattr(stlfile, "CHUNK_TRIANGLES", 7)
    io.write_mesh(mesh, tmp_path / "chunked.stl")
    assert (tmp_path / "whole.stl").read_bytes() == (tmp_path / "chunked.stl").read_bytes()


def test_a_binary_stl_that_lies_about_its_size_goes_to_the_general_reader(tmp_path):
    box = trimesh.creation.box(extents=(10, 20, 30))
    path = _binary_stl(tmp_path / "cut.stl", box)
    path.write_bytes(path.read_bytes()[:-20])  # truncated: the count no longer fits the size
    assert stlfile.binary_triangle_count(path, path.stat().st_size) is None
    with pytest.raises(io.FileError) as error:
        io.load(path)
    assert "\n" not in str(error.value) and "cut.stl" in str(error.value)


def test_an_empty_binary_stl_holds_no_triangles(tmp_path):
    path = tmp_path / "none.stl"
    path.write_bytes(b"x" * 80 + b"\0\0\0\0")
    with pytest.raises(io.FileError, match="none.stl holds no triangles"):
        io.load(path)


def test_a_binary_stl_with_nan_is_refused_in_one_line(tmp_path):
    box = trimesh.creation.box(extents=(10, 20, 30))
    path = _binary_stl(tmp_path / "nan.stl", box)
    data = bytearray(path.read_bytes())
    data[84 + 12: 84 + 16] = np.array([np.nan], "<f4").tobytes()
    path.write_bytes(bytes(data))
    with pytest.raises(io.FileError, match="non-finite coordinate"):
        io.load(path)


def test_welding_survives_a_collision_of_its_key():
    """Two positions whose 64-bit keys collide must stay two (the rows are then compared)."""
    golden = 0x9E3779B97F4A7C15
    a = np.array([[0x3F800000, 0x40000000, 0]], np.uint32)
    b = np.array([[0x3F800000 ^ (golden >> 32), 0x40000000 ^ (golden & 0xFFFFFFFF), 1]], np.uint32)
    points = np.vstack([a, b, a]).view(np.float32)
    ids, first = stlfile.weld_float32(np.ascontiguousarray(points))
    assert ids[0] == ids[2] != ids[1] and len(first) == 2
    rng = np.random.default_rng(0)
    grid = rng.integers(0, 5, (1000, 3)).astype(np.float32)
    ids, first = stlfile.weld_float32(grid)
    np.testing.assert_array_equal(grid[first][ids], grid)
    assert len(first) == len(np.unique(grid, axis=0))
