"""`sar families`, `sar generate`, `sar catalogue` as users run them: exit codes, one-line
errors, no partial files."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("cadquery")

from .hostile import run_here  # noqa: E402

DATA = Path(__file__).parent / "data" / "corpus"
CHAIR = DATA / "chair2" / "chair2.obj"


def sar(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "SARWorkbench", *map(str, args)],
                          capture_output=True, encoding="utf-8", timeout=300, cwd=cwd)


def one_line(err):
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_families_json_and_table():
    run = sar("families", "--json")
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert {"stool", "bench", "table", "sofa", "bookcase", "sideboard"} <= set(data)
    width = data["sofa"]["parameters"]["width"]
    assert set(width) >= {"default", "unit", "min", "max", "description"} and width["unit"] == "mm"
    assert data["sofa"]["description"]
    run = sar("families")
    assert run.returncode == 0
    assert "sofa: " in run.stdout and "1800..3000 mm" in run.stdout


def test_generate_writes_the_format_of_the_extension(tmp_path, capsys):
    code, out, err = run_here(capsys, "generate", "bench", "-D", "width=1500", "-D", "height=450",
                              "-o", tmp_path / "bench.glb")
    assert code == 0, err
    assert "wrote" in out and "1500 x 380 x 450 mm" in out and "watertight" in out
    code, out, err = run_here(capsys, "generate", "bench", "-o", tmp_path / "bench.step")
    assert code == 0 and "one valid solid" in out
    assert (tmp_path / "bench.step").read_bytes().startswith(b"ISO-10303-21")


@pytest.mark.parametrize("args, message", [
    (["sofaa"], "sar generate: unknown family 'sofaa' (families: "),
    (["sofa", "-D", "colour=\"red\"", "--strict"], "sar generate: sofa has no parameter 'colour'"),
    (["sofa", "-D", "width=4OO"], "sar generate: -D width=4OO: unexpected 'O' at character 2 of the value"),
    (["sofa", "-D", "width=true"], "sar generate: sofa: width must be a number, got true"),
    (["sofa", "-P", "compact"], "sar generate: -P names a set of a parameter file: give the file with -p"),
    (["sofa", "-D", "width=5000"], "sar generate: sofa: width 5000 is out of range: allowed 1800..3000 mm"),
    (["sofa", "-D", "width"], "sar generate: -D wants name=value, got 'width'"),
])
def test_generate_refuses_bad_input(tmp_path, capsys, args, message):
    code, out, err = run_here(capsys, "generate", *args, "-o", tmp_path / "sofa.stl")
    assert code == 2
    assert one_line(err).startswith(message)
    assert list(tmp_path.iterdir()) == []


def test_generate_refuses_an_unknown_format(tmp_path, capsys):
    code, _, err = run_here(capsys, "generate", "sofa", "-o", tmp_path / "sofa.dwg")
    assert code == 2
    assert one_line(err) == ("sar generate: cannot write sofa.dwg: unknown format .dwg "
                             "(use one of step, stp, brep, stl, 3mf, obj, glb)")
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def sets_file(tmp_path):
    def write(sets, text=None):
        path = tmp_path / "sets.json"
        path.write_text(text if text is not None else json.dumps({"fileFormatVersion": "1", "parameterSets": sets}))
        return path
    return write


@pytest.mark.parametrize("source, sets, extra, message", [
    ("sofaa", {"a": {}}, [], "sar catalogue: unknown family 'sofaa' (families: "),
    ("stool", {"a": {"colour": 1}}, ["--strict"],
     "sar catalogue: no parameter set can be made: set 'a': stool has no parameter 'colour'"),
    ("stool", {"a": {"height": "2000"}}, [],
     "sar catalogue: no parameter set can be made: set 'a': height 2000 is out of range: allowed 350..800 mm"),
    ("stool", None, [], "sar catalogue: sets.json: not valid JSON"),
    ("stool", {"a": {}}, ["--formats", "stl,dwg"], "sar catalogue: unknown output format 'dwg'"),
    ("stool", {"a": {}}, ["-P", "b"], "sar catalogue: sets.json has no parameter set 'b' (sets: a)"),
    ("stool", {"a": {}}, ["--jobs", "0"], "sar catalogue: --jobs must be at least 1, got 0"),
    (CHAIR, {"a": {}}, ["--formats", "step"], "sar catalogue: step output needs a STEP input"),
])
def test_catalogue_refuses_bad_input_and_writes_nothing(tmp_path, capsys, sets_file, source, sets, extra, message):
    path = sets_file(sets, text="{broken" if sets is None else None)
    out = tmp_path / "out"
    code, _, err = run_here(capsys, "catalogue", source, "-p", path, "-o", out, *extra)
    assert code == 2
    assert one_line(err).startswith(message)
    assert not out.exists()


def test_catalogue_exit_code_when_a_variant_fails(tmp_path, sets_file):
    path = sets_file({"wide": {"width": 80}, "narrow": {"width": 30}})
    run = sar("catalogue", CHAIR, "--up", "y", "-p", path, "-o", tmp_path / "out", "--formats", "glb")
    assert run.returncode == 3, run.stderr  # the only failure is a size that cannot be reached
    assert "variant narrow: failed: cannot make the width 30 mm: it must stay above" in run.stderr
    assert "Traceback" not in run.stderr
    assert "1 of 2 variant(s)" in run.stdout
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text(encoding="utf-8"))
    assert [v["status"] for v in manifest["variants"]] == ["ok", "failed"]
    # a rerun remakes only the failed one (and fails again)
    run = sar("catalogue", CHAIR, "--up", "y", "-p", path, "-o", tmp_path / "out", "--formats", "glb")
    assert run.returncode == 3 and "1 up to date" in run.stdout


def test_catalogue_of_a_family_as_documented(tmp_path, sets_file):
    path = sets_file({"compact": {"width": "320"}, "tall": {"height": 700}})
    run = sar("catalogue", "stool", "-p", path, "-P", "tall", "-o", tmp_path / "out", "--jobs", "1")
    assert run.returncode == 0, run.stderr
    assert "1 of 1 variant(s)" in run.stdout and "largest deviation from the rebuilt truth" in run.stdout
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text(encoding="utf-8"))
    assert [v["name"] for v in manifest["variants"]] == ["tall"]


def test_catalogue_truth_all_checks_every_set_and_none_checks_none(tmp_path, sets_file):
    path = sets_file({"compact": {"width": "320"}, "tall": {"height": 700}, "base": {}})
    run = sar("catalogue", "stool", "-p", path, "-o", tmp_path / "all", "--formats", "stl", "--truth", "all")
    assert run.returncode == 0, run.stderr
    assert "(3 checked)" in run.stdout
    manifest = json.loads((tmp_path / "all" / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["truth"]["mode"] == "all" and manifest["truth"]["checked"] == ["compact", "tall", "base"]
    run = sar("catalogue", "stool", "-p", path, "-o", tmp_path / "none", "--formats", "stl", "--no-truth")
    assert run.returncode == 0, run.stderr
    assert "deviation" not in run.stdout
    manifest = json.loads((tmp_path / "none" / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["truth"]["checked"] == [] and all(v["deviation_mm"] is None for v in manifest["variants"])
    run = sar("catalogue", "stool", "-p", path, "-o", tmp_path / "bad", "--truth", "some")
    assert run.returncode == 2 and "Traceback" not in run.stderr


def test_catalogue_skips_the_sets_it_refuses_names_them_and_exits_3(tmp_path, capsys, sets_file):
    path = sets_file({"small": {"width": 320, "label": "Small"}, "typo": {"widht": 350}, "big": {"width": "900"}})
    out = tmp_path / "out"
    code, stdout, err = run_here(capsys, "catalogue", "stool", "-p", path, "-o", out, "--formats", "stl",
                                 "--no-truth")
    assert code == 3, err
    assert "warning: set 'typo': unknown parameter 'widht': did you mean 'width'?" in err
    assert "warning: set 'big': width 900 is out of range: allowed 300..600 mm: skipped" in err
    assert "Traceback" not in err and "1 of 3 variant(s)" in stdout and "2 set(s) refused: typo, big" in stdout
    assert (out / "small" / "small.stl").is_file() and not (out / "typo").exists()
    # --ignore-unknown makes the misspelt set without the name, marked approximate
    code, stdout, err = run_here(capsys, "catalogue", "stool", "-p", path, "-o", out, "--formats", "stl",
                                 "--no-truth", "--ignore-unknown", "--json")
    manifest = json.loads(stdout)
    assert code == 3 and [r["name"] for r in manifest["rejected"]] == ["big"]
    assert {v["name"]: v["status"] for v in manifest["variants"]} == {"small": "ok", "typo": "approximate"}


def test_generate_refuses_a_misspelt_name_with_the_one_it_resembles(tmp_path, capsys):
    code, _, err = run_here(capsys, "generate", "stool", "-D", "heigth=500", "-o", tmp_path / "s.stl")
    assert code == 2 and one_line(err) == ("sar generate: unknown parameter 'heigth': did you mean 'height'? "
                                           "(--ignore-unknown makes it anyway, without it)")
    assert not (tmp_path / "s.stl").exists()


@pytest.mark.parametrize("umask", [0o022, 0o002])
def test_generate_writes_every_format_with_the_same_mode_under_the_umask(tmp_path, umask):
    import os
    import stat

    modes = {}
    for name in ("stool.step", "stool.brep", "stool.stl", "cabinet.step"):
        run = subprocess.run([sys.executable, "-m", "SARWorkbench", "generate", name.split(".")[0], "-o",
                              str(tmp_path / name)], capture_output=True, encoding="utf-8", timeout=300,
                             preexec_fn=lambda: os.umask(umask))
        assert run.returncode == 0, run.stderr
        modes[name] = stat.S_IMODE((tmp_path / name).stat().st_mode)
    assert set(modes.values()) == {0o666 & ~umask}, {k: oct(v) for k, v in modes.items()}
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporaries left
