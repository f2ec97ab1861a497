"""OpenSCAD's own formats, checked against OpenSCAD 2021.01 itself (Debian's `openscad`).

tests/data/openscad/sofa.scad is a design with Customizer parameters (the sofa family's names,
and a label, a flag and a colour as real designs have), sofa.json its parameter file the way
OpenSCAD's Customizer writes it (boost's write_json: every value a string, keys sorted, "/"
escaped as "\\/"). The same file goes to `openscad -p -P` and to `sar catalogue`; the -D
values go to `openscad -D` and to `sar generate -D`.
"""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.openscad import UNDEF, ValueSyntaxError, parse_value

DATA = Path(__file__).parent / "data" / "openscad"
SCAD, SETS = DATA / "sofa.scad", DATA / "sofa.json"


@pytest.fixture(scope="module")
def openscad():
    path = shutil.which("openscad")
    if path is None:
        if os.environ.get("CI"):
            pytest.fail("openscad is not installed (make setup installs it; CI must run these)")
        pytest.skip("openscad is not installed (make setup installs Debian's openscad)")
    return path


def run_openscad(openscad, *args, cwd):
    run = subprocess.run([openscad, *map(str, args)], capture_output=True, encoding="utf-8", timeout=120, cwd=cwd)
    assert run.returncode == 0, run.stderr[-2000:]
    return run


def echoed(path):
    """name -> text of each `name = value` of the ECHO lines OpenSCAD wrote."""
    out = {}
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        if line.startswith("ECHO: "):
            for name, value in re.findall(r'(\w+) = ("(?:[^"\\]|\\.)*"|\[[^\]]*\]|[^,]+)', line[6:]):
                out[name] = value.strip()
    return out


def as_openscad_echoes(value):
    """How OpenSCAD's echo() prints a value (numbers with 6 significant digits)."""
    if value is UNDEF:
        return "undef"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, str):
        return f'"{value}"'
    return "[" + ", ".join(as_openscad_echoes(v) for v in value) + "]"


def sar(*args, cwd):
    return subprocess.run([sys.executable, "-m", "SARWorkbench", *map(str, args)], capture_output=True,
                          encoding="utf-8", timeout=600, cwd=cwd)


def test_the_parameter_file_is_as_openscad_writes_it():
    text = SETS.read_text(encoding="utf-8")
    assert "\\/" in text and text.startswith('{\n    "fileFormatVersion": "1",\n    "parameterSets": {\n')
    sets = json.loads(text)["parameterSets"]
    for values in sets.values():
        assert list(values) == sorted(values)
        assert all(isinstance(v, str) for v in values.values())
        assert {"label", "show_legs", "colour"} <= set(values)


def test_openscad_reads_the_file_as_we_do(openscad, tmp_path):
    from pipeline.catalogue import read_parameter_sets
    from pipeline.families import FAMILIES

    sofa = FAMILIES["sofa"]
    for name, given in read_parameter_sets(SETS).items():
        run_openscad(openscad, "-p", SETS, "-P", name, "-o", tmp_path / f"{name}.echo", SCAD, cwd=tmp_path)
        theirs = echoed(tmp_path / f"{name}.echo")
        ours = sofa.resolve(given)
        for key in ("width", "depth", "height", "cushions"):
            assert float(theirs[key]) == ours[key], (name, key)
        assert theirs["label"] == f'"{given["label"]}"'  # "\/" read as "/" by both
        assert "/" in given["label"] or name != "compact"


def test_one_file_two_tools_the_same_sizes(openscad, tmp_path):
    import trimesh

    sizes = {}
    for name in ("compact", "grand"):
        run_openscad(openscad, "-p", SETS, "-P", name, "-o", tmp_path / f"{name}.stl", SCAD, cwd=tmp_path)
        mesh = trimesh.load(tmp_path / f"{name}.stl")
        sizes[name] = mesh.extents
    run = sar("catalogue", "sofa", "-p", SETS, "-o", tmp_path / "sofas", "--formats", "stl", "--no-truth",
              cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    warnings = [line for line in run.stderr.splitlines() if line.startswith("warning:")]
    # the label is no parameter; the design's colour and show_legs are options the family lacks
    assert warnings == ["warning: sofa has no colour, show_legs: those variants are made without, marked "
                        "approximate"]
    manifest = json.loads((tmp_path / "sofas" / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["ignored_parameters"] == ["colour", "show_legs"]
    for variant in manifest["variants"]:
        assert variant["status"] == "approximate" and "sofa has no design option colour" in variant["approximate"]
        np.testing.assert_allclose(variant["size"], sizes[variant["name"]], atol=1e-6)
        ours = trimesh.load(tmp_path / "sofas" / variant["files"]["stl"])
        np.testing.assert_allclose(ours.extents, sizes[variant["name"]], atol=1e-3)
    # --strict refuses the file as before, nothing written
    run = sar("catalogue", "sofa", "-p", SETS, "-o", tmp_path / "strict", "--strict", cwd=tmp_path)
    assert run.returncode == 2 and "sofa has no parameter 'colour'" in run.stderr
    assert not (tmp_path / "strict").exists()


def test_a_missing_set_openscad_ignores_is_an_error_listing_the_sets(openscad, tmp_path):
    run_openscad(openscad, "-p", SETS, "-P", "huge", "-o", tmp_path / "huge.echo", SCAD, cwd=tmp_path)
    assert echoed(tmp_path / "huge.echo")["width"] == "2200"  # OpenSCAD: silently the defaults
    run = sar("catalogue", "sofa", "-p", SETS, "-P", "huge", "-o", tmp_path / "out", cwd=tmp_path)
    assert run.returncode == 2
    assert run.stderr.strip() == "sar catalogue: sofa.json has no parameter set 'huge' (sets: compact, grand)"
    run = sar("generate", "sofa", "-p", SETS, "-o", tmp_path / "sofa.stl", cwd=tmp_path)
    assert run.returncode == 2
    assert run.stderr.strip() == ("sar generate: sofa.json has 2 parameter sets: pick one with -P "
                                  "(sets: compact, grand)")
    assert not (tmp_path / "sofa.stl").exists()


#: -D values as people type them, OpenSCAD's precedence and escapes among them.
D_VALUES = ['2100', '"2100"', '2000+100', '[500]', '2100;', 'true', 'false', 'undef', '-2^2', '2^-1',
            '2^3^2', '-(3)', '7%3', '-7%3', '2+3*4^2', '1e3/4', '.5', '1.', '[1, [2, "a"], true, undef]',
            '"a\\\\b"', '"\\x41\\u263A"', '  12 ; ', '+5', '--5', '2*-3', '(1+2)*3', '[]', '1/3', '10/4*2']


def test_d_values_read_as_openscad_reads_them(openscad, tmp_path):
    names = [f"v{i}" for i in range(len(D_VALUES))]
    scad = tmp_path / "values.scad"
    scad.write_text("".join(f"{n} = 0;\n" for n in names) + "".join(f"echo({n} = {n});\n" for n in names),
                    encoding="utf-8")
    args = [a for n, v in zip(names, D_VALUES) for a in ("-D", f"{n}={v}")]
    run_openscad(openscad, *args, "-o", tmp_path / "values.echo", scad, cwd=tmp_path)
    theirs = dict(re.findall(r"^ECHO: (\w+) = (.*)$", (tmp_path / "values.echo").read_text(encoding="utf-8"), flags=re.M))
    assert len(theirs) == len(names)
    for name, text in zip(names, D_VALUES):
        assert as_openscad_echoes(parse_value(text)) == theirs[name], text


@pytest.mark.parametrize("text, message", [
    ("4OO", "unexpected 'O' at character 2 of the value"),
    ("400+", "a value is missing at the end of the value"),
    ("width*2", "'width' is not a value at character 1 of the value"),
    ("[1:3]", "ranges [a:b] are not values a parameter takes at character 3 of the value"),
    ('"open', "the string is not closed at character 1 of the value"),
    ('"a"+1', "'+' works on numbers, not a string at character 1 of the value"),
    ("1/0", "division by zero at character 2 of the value"),
    ("(1", "')' is missing at the end of the value"),
    ("[1 2]", "expected ',' or ']' at character 4 of the value"),
    ("1;2", "unexpected '2' at character 3 of the value"),
    ("[" * 100, "nested deeper than 64"),
])
def test_anything_else_is_refused_at_its_character(text, message):
    with pytest.raises(ValueSyntaxError) as info:
        parse_value(text)
    assert str(info.value).startswith(message)


def test_generate_takes_what_openscad_takes(tmp_path):
    pytest.importorskip("cadquery")
    import trimesh

    run = sar("generate", "stool", "-D", "width=300+50;", "-D", 'depth="380"', "-D", "height=undef",
              "-D", 'label="Oslo"', "-D", "legs=true", "-o", tmp_path / "stool.stl", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert run.stderr.strip() == "warning: stool has no legs: made without, so the model is approximate"
    np.testing.assert_allclose(trimesh.load(tmp_path / "stool.stl").extents, [350, 380, 450], atol=1e-6)


def test_openscad_resize_widens_arms_and_feet_ours_keeps_them(openscad, tmp_path):
    pytest.importorskip("cadquery")
    from scripts import openscad_resize

    figures = openscad_resize.compare(tmp_path)
    base, scale = figures["base"], openscad_resize.TARGET_WIDTH / openscad_resize.BASE_WIDTH
    for key in ("sar", "truth", "openscad"):
        assert figures[key]["width_mm"] == pytest.approx(openscad_resize.TARGET_WIDTH, abs=1e-3)
    for feature in ("arm_mm", "foot_mm"):
        # ours keeps the feature as the rebuilt sofa has it; OpenSCAD's resize() scales it
        assert figures["sar"][feature] == pytest.approx(base[feature], abs=0.05)
        assert figures["truth"][feature] == pytest.approx(base[feature], abs=0.1)
        assert figures["openscad"][feature] == pytest.approx(base[feature] * scale, rel=1e-3)
    # docs/pipeline.md shows this very table, and the picture openscad drew of it
    doc = (Path(__file__).resolve().parent.parent / "docs" / "pipeline.md").read_text(encoding="utf-8")
    assert openscad_resize.table(figures) in doc
    assert "(images/openscad-resize-vs-sar.png)" in doc
    picture = Path(__file__).resolve().parent.parent / "docs" / "images" / "openscad-resize-vs-sar.png"
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # openscad draws it here too: the three sofas in their colours
    from PIL import Image

    openscad_resize.picture(tmp_path, tmp_path / "picture.png", size=(800, 550))
    pixels = np.asarray(Image.open(tmp_path / "picture.png").convert("RGB")).astype(int)
    brightest = np.maximum(pixels.max(axis=2, keepdims=True), 1)
    for colour in ((0.85, 0.45, 0.35), (0.35, 0.55, 0.8)):  # OpenSCAD's resize, ours
        hue = np.array(colour) / max(colour)
        near = np.abs(pixels / brightest - hue).sum(axis=2) < 0.08
        assert near.mean() > 0.02, f"the sofa in {colour} is drawn"
    grey = (np.ptp(pixels, axis=2) < 12) & (pixels.max(axis=2) < 190) & (pixels.max(axis=2) > 90)  # the base
    assert grey.mean() > 0.02, "the base sofa is drawn"
