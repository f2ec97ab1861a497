"""STEP files that hung or crashed OCC and FreeCAD: each is refused with one line, exit 2,
before a reader in this process parses it (io/stepcheck.py), or read first in a child whose
crash becomes the line (io/step.py: read_in_a_child); within 2 GiB of address space."""

import pytest

from .hostile import one_line_error, sar_bounded, snapshot, temp_files

pytest.importorskip("cadquery")

#: (name, the line of a cadquery box's STEP it replaces, what replaces it, what the message says)
HOSTILE_STEP = [
    ("nan", "#23 = CARTESIAN_POINT('',(-50.,-25.,-15.));", "#23 = CARTESIAN_POINT('',(NAN,-25.,-15.));",
     "holds the number NAN, which is not a finite number"),
    ("exponent", "#23 = CARTESIAN_POINT('',(-50.,-25.,-15.));", "#23 = CARTESIAN_POINT('',(-50.,-25.,1.E999));",
     "beyond what a double holds"),
    ("nested", "DATA;\n", "DATA;\n#999999 = CARTESIAN_POINT('',(" + "(" * 200_000 + "0." + ")" * 200_000 + "));\n",
     "nests parentheses more than 64 deep"),
    ("face_bound", "#18 = FACE_BOUND('',#19,.F.);", "#18 = FACE_BOUND('',#18,.F.);", "#18 refers to itself"),
    ("placement", "#11 = AXIS2_PLACEMENT_3D('',#12,#13,#14);", "#11 = AXIS2_PLACEMENT_3D('',#11,#13,#14);",
     "#11 refers to itself"),
    ("cycle", "#19 = EDGE_LOOP('',(#20,#55,#83,#111));", "#19 = EDGE_LOOP('',(#20,#55,#83,#111,#18));",
     "#18 refers to itself through 1 other entity (#18, #19, #18)"),
    ("duplicate", "#12 = CARTESIAN_POINT('',(0.,0.,0.));",
     "#12 = CARTESIAN_POINT('',(0.,0.,0.));\n#12 = AXIS2_PLACEMENT_3D('',#12,#13,#14);",
     "defines #12 a second time"),
    # passes every check, and OCC segfaults on it (FreeCAD's reader ends its process)
    ("no_coordinates", "#23 = CARTESIAN_POINT('',(-50.,-25.,-15.));", "#23 = CARTESIAN_POINT('',());",
     "the STEP reader crashed on it"),
]


@pytest.fixture(scope="module")
def box_step(tmp_path_factory):
    import cadquery as cq

    path = tmp_path_factory.mktemp("box") / "box.step"
    cq.exporters.export(cq.Workplane().box(100, 50, 30), str(path))
    return path.read_text()


@pytest.mark.parametrize("name, old, new, fragment", HOSTILE_STEP, ids=[case[0] for case in HOSTILE_STEP])
def test_step_that_hung_or_crashed_a_reader_is_one_line(tmp_path, box_step, name, old, new, fragment):
    assert old in box_step
    folder = tmp_path / "in"
    folder.mkdir()
    source = folder / f"{name}.step"
    source.write_text(box_step.replace(old, new, 1))
    before = snapshot(folder)
    commands = [("resize", source, "-o", tmp_path / "out.step", "--width", 150),
                ("resize", source, "-o", tmp_path / "out.stl", "--width", 150)]
    if name in ("nan", "nested", "no_coordinates"):  # every command reads the same way
        commands += [("analyze", source), ("check", source)]
    for args in commands:
        run, _ = sar_bounded(tmp_path, *args)
        message = one_line_error(run, 2)
        assert f"cannot read {name}.step as STEP" in message and fragment in message, (args, message)
        assert snapshot(folder) == before and not temp_files(tmp_path)
        assert not (tmp_path / "out.step").exists() and not (tmp_path / "out.stl").exists()


def test_the_check_passes_real_step_files(tmp_path, box_step):
    """Strings and comments may hold anything: brackets, NAN, #12 = ...; an assembly's file reads."""
    import cadquery as cq

    from SARWorkbench.io.stepcheck import check_step_data

    tricky = box_step.replace("#2 = APPLICATION_CONTEXT(", "/* NAN ((((( #12 = */ #2 = APPLICATION_CONTEXT(",
                              1).replace("'core data for", "'NAN ))) #3 = (((( it''s core data for", 1)
    check_step_data(tmp_path / "tricky.step", tricky.encode())
    assembly = cq.Assembly(name="chair").add(cq.Workplane().box(10, 10, 10), name="seat").add(
        cq.Workplane().box(2, 2, 40), name="leg", loc=cq.Location((20, 0, 0)))
    path = tmp_path / "chair.step"
    assembly.save(str(path))
    check_step_data(path, path.read_bytes())
