"""The command line's promises, as a property over random meshes, sizes and formats.

For any input and any sizes `sar resize` ends with 0 (done), 2 (bad input) or 3 (a size the
model or the output format cannot take), never 1 (a fault of ours). A failure is one line and
leaves no output and no temporary file; a success writes exactly the sizes asked (to the file's
32-bit precision) and stays watertight when the input was; the input never changes.
"""

import contextlib
import hashlib
import io as text_io
import tempfile
from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from SARWorkbench import io
from SARWorkbench.cli import main
from SARWorkbench.io import units
from SARWorkbench.ops.watertight import check_mesh

from .hostile import temp_files

FORMATS = ("stl", "glb", "obj", "ply", "off", "3mf")

#: Sizes relative to the model's extent along the axis: ordinary ones (twice as often), and tiny to
#: absurd ones.
FACTORS = st.one_of(st.floats(0.05, 20.0), st.floats(0.05, 20.0),
                    st.sampled_from([1e-300, 1e-12, 1e-6, 1e-3, 0.3, 0.9, 1.0, 1.25, 3.0, 1e4, 1e12, 1e40,
                                     1e300]))

#: What else can be typed as a size.
TYPED = st.sampled_from(["nan", "inf", "-inf", "0", "-5", "1e400", "abc", ""])


@st.composite
def meshes(draw):
    """A few boxes (watertight, separate parts), or a soup of random triangles (open)."""
    scale = 10.0 ** draw(st.integers(-2, 4))
    if draw(st.integers(0, 3)) < 3:  # boxes three times in four
        parts = []
        for _ in range(draw(st.integers(1, 3))):
            extents = [draw(st.floats(0.5, 100.0)) * scale for _ in range(3)]
            offset = [draw(st.floats(-200.0, 200.0)) * scale for _ in range(3)]
            parts.append(trimesh.creation.box(extents=extents,
                                              transform=trimesh.transformations.translation_matrix(offset)))
        return trimesh.util.concatenate(parts)
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    count = draw(st.integers(1, 40))
    return trimesh.Trimesh(rng.uniform(-100, 100, (3 * count, 3)) * scale,
                           np.arange(3 * count).reshape(-1, 3), process=False)


@st.composite
def size_args(draw, extents):
    """--width/--depth/--height arguments (at least one axis) and the asked size per axis."""
    asked, args = [None, None, None], []
    axes = draw(st.lists(st.integers(0, 2), min_size=1, max_size=3, unique=True))
    for axis in axes:
        flag = ("--width", "--depth", "--height")[axis]
        if draw(st.integers(0, 9)) == 9:  # one time in ten
            args.append(f"{flag}={draw(TYPED)}")
            continue
        value = float(draw(FACTORS)) * max(float(extents[axis]), 1e-9)
        asked[axis] = value
        args.append(f"{flag}={value!r}")
    return args, asked


def sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@pytest.mark.slow
@settings(max_examples=150, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mesh=meshes(), fmt=st.sampled_from(FORMATS), anchor=st.sampled_from(["min", "center", "max"]),
       data=st.data())
def test_resize_keeps_its_promises(mesh, fmt, anchor, data):
    extents = np.ptp(mesh.vertices, axis=0)
    args, asked = data.draw(size_args(extents))
    with tempfile.TemporaryDirectory(prefix="sar-property-") as scratch:
        folder = Path(scratch)
        source = folder / "in.stl"
        mesh.export(source)
        before = sha(source)
        out = folder / f"out.{fmt}"
        stderr = text_io.StringIO()
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(text_io.StringIO()):
            try:
                code = main(["resize", str(source), "-o", str(out), "--anchor", anchor, *args])
            except SystemExit as stop:  # argparse refuses what it cannot parse: exit 2
                code = stop.code
        lines = [line for line in stderr.getvalue().splitlines() if line.strip()]
        errors = [line for line in lines if not line.startswith("warning: ")]

        event(f"exit {code}" + (": " + " ".join(errors[0].split()[2:5]) if errors else ""))
        assert code in (0, 2, 3), (code, lines)
        assert sha(source) == before
        assert not temp_files(folder)
        if code != 0:
            assert len(errors) == 1 and errors[0].startswith("sar"), lines
            assert "Traceback" not in stderr.getvalue() and "internal error" not in errors[0]
            assert sorted(p.name for p in folder.iterdir()) == ["in.stl"]
            return
        assert errors == [], lines
        written = io.load(out)
        points = units.asset_points(written, "mm", "z")[np.unique(written.mesh.faces)]
        got = np.ptp(points, axis=0)
        for axis in range(3):
            expected = asked[axis] if asked[axis] is not None else extents[axis]
            assert got[axis] == pytest.approx(expected, rel=2e-4, abs=1e-6 * max(extents.max(), 1e-9))
        if check_mesh(io.load(source).mesh)["is_watertight"]:
            assert check_mesh(written.mesh)["is_watertight"]
