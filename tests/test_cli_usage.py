"""The `sar` command line catches typing mistakes: the closest command, option or choice is
suggested, long options are never abbreviated, an option is given once, a file that is no
model says so; and its shell completion (bash, zsh) is generated from the same parser."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from SARWorkbench.cli import build_parser
from SARWorkbench.cli.parsing import subparsers_of

from .hostile import run_here

HERE = Path(__file__).parent


def usage_error(capsys, *args):
    code, out, err = run_here(capsys, *args)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and "Traceback" not in err, (code, err)
    return lines[0]


@pytest.mark.parametrize("args, message", [
    (["resise", "x.obj"], "sar: unknown command 'resise': did you mean resize? (commands: analyze, resize, "),
    (["anlyze"], "sar: unknown command 'anlyze': did you mean analyze?"),
    (["catalog"], "sar: unknown command 'catalog': did you mean catalogue?"),
    (["frobnicate"], "sar: unknown command 'frobnicate' (commands: "),
    (["resize", "x.obj", "--witdh", "3"], "sar resize: unknown option --witdh: did you mean --width? "
                                          "(see sar resize --help)"),
    (["resize", "x.obj", "-o", "y.obj", "--hieght=3"], "sar resize: unknown option --hieght: did you mean --height?"),
    (["catalogue", "sofa", "-p", "s.json", "-o", "d", "--job", "2"], "sar catalogue: unknown option --job: "
                                                                     "did you mean --jobs?"),
    (["analyze", "x.obj", "--width", "3"], "sar analyze: --width is an option of sar resize or sar parts, not of "
                                           "sar analyze (see sar analyze --help)"),
    (["--frobnicate"], "sar: unknown option --frobnicate (see sar --help)"),
    (["analyze", "a.obj", "b.obj"], "sar analyze: unexpected argument 'b.obj' (see sar analyze --help)"),
    (["resize", "x.obj", "-o", "y.obj", "--anchor", "mid", "--width", "3"],
     "sar resize: argument --anchor: invalid choice 'mid': did you mean min? (choose from min, center, max)"),
])
def test_mistakes_get_the_closest_name_and_the_commands_help(capsys, args, message):
    assert usage_error(capsys, *args).startswith(message)


def test_long_options_are_not_abbreviated(capsys):
    # argparse would take --w for --width and --dep for --depth, silently
    assert usage_error(capsys, "resize", "x.obj", "-o", "y.obj", "--w", "3") == (
        "sar resize: unknown option --w: did you mean --width? (see sar resize --help)")
    assert usage_error(capsys, "resize", "x.obj", "-o", "y.obj", "--dep", "3").startswith(
        "sar resize: unknown option --dep: did you mean --depth?")
    assert usage_error(capsys, "families", "--js").startswith("sar families: unknown option --js: did you mean --json?")


@pytest.mark.parametrize("args, option", [
    (["resize", "x.obj", "-o", "y.obj", "--width", "2", "--width", "3"], "--width"),
    (["resize", "x.obj", "-o", "y.obj", "--output", "z.obj", "--width", "2"], "-o/--output"),
    (["families", "--json", "--json"], "--json"),
    (["resize", "x.obj", "-o", "y.obj", "--anchor", "min", "--anchor", "max", "--width", "2"], "--anchor"),
])
def test_an_option_given_twice_is_an_error(capsys, args, option):
    message = usage_error(capsys, *args)
    assert message.startswith(f"sar {args[0]}: argument {option}: given more than once")


def test_repeatable_options_still_repeat(tmp_path, capsys):
    pytest.importorskip("cadquery")
    code, out, err = run_here(capsys, "generate", "stool", "-D", "width=350", "-D", "depth=380",
                              "-o", tmp_path / "stool.stl")
    assert code == 0, err
    assert "350 x 380 x 450 mm" in out


def test_a_file_that_is_no_model_says_so(tmp_path, capsys):
    assert usage_error(capsys, "analyze", "/etc/passwd") == (
        "sar analyze: passwd is not a model file: it has no extension and is none of obj, glb, gltf, stl, ply, "
        "off, 3mf, step, stp")
    glb = tmp_path / "sofa"  # a GLB that lost its extension
    glb.write_bytes(b"glTF\x02\x00\x00\x00" + bytes(12))
    assert usage_error(capsys, "check", glb) == "sar check: cannot read sofa: it looks like a GLB file, so name it *.glb"
    assert usage_error(capsys, "resize", glb.with_name("box.stl"), "-o", tmp_path / "out", "--width", "2") == (
        "sar resize: cannot write out: add the extension of a format (obj, glb, stl, ply, off, 3mf)")


# ----------------------------------------------------------------------------- completion

def script(shell):
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "completion", shell], capture_output=True,
                         encoding="utf-8", timeout=120)
    assert run.returncode == 0, run.stderr
    return run.stdout


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("completion")
    for name in ("sofa.step", "sofa.stl", "notes.txt"):
        (folder / name).write_text("x", encoding="utf-8")
    (folder / "sofas").mkdir()
    return folder


#: (what was typed, candidates that must be offered, candidates that must not)
CASES = [
    ("sar res", {"resize"}, {"analyze"}),
    ("sar ", {"analyze", "resize", "check", "export-runtime", "parts", "families", "generate", "catalogue",
              "completion"}, set()),
    ("sar resize --an", {"--anchor"}, set()),
    ("sar resize --anchor c", {"center"}, {"min"}),
    ("sar resize sofa.s", {"sofa.step", "sofa.stl"}, {"notes.txt"}),
    ("sar completion ", {"bash", "zsh"}, set()),
    ("sar catalogue so", {"sofa", "sofa.step", "sofa.stl", "sofas"}, set()),
    ("sar export-runtime sofa.stl --uv ", {"gradient", "paper", "off"}, set()),
    ("sar analyze sofa.stl --up ", {"y", "z"}, set()),
]


def bash_candidates(path, typed, cwd):
    words = typed.split() + ([""] if typed.endswith(" ") else [])
    code = ('source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _sar; '
            'printf "%s\\n" "${COMPREPLY[@]}"')
    run = subprocess.run(["bash", "-c", code, "_", str(path), *words], capture_output=True, encoding="utf-8",
                         timeout=30, cwd=cwd)
    assert run.returncode == 0, run.stderr
    return {line.rstrip("/") for line in run.stdout.splitlines() if line}


def test_bash_completion_from_the_parser(tmp_path, files):
    pytest.importorskip("cadquery")  # the family names come from the pipeline
    path = tmp_path / "sar.bash"
    path.write_text(script("bash"), encoding="utf-8")
    assert subprocess.run(["bash", "-n", str(path)]).returncode == 0
    for typed, wanted, unwanted in CASES + [("sar generate s", {"sofa", "stool", "sideboard"}, {"sofa.stl"})]:
        got = bash_candidates(path, typed, files)
        assert wanted <= got and not unwanted & got, (typed, got)
    # every option of every command is in the script: it is the parser's
    text = path.read_text(encoding="utf-8")
    for name, sub in subparsers_of(build_parser()).items():
        for option in sub._option_string_actions:
            assert option in text, (name, option)


def test_zsh_completion_in_a_real_zsh(tmp_path, files):
    pytest.importorskip("cadquery")
    if shutil.which("zsh") is None:
        if os.environ.get("CI"):
            pytest.fail("zsh is not installed (make setup installs it; CI must run this)")
        pytest.skip("zsh is not installed (make setup installs it)")
    folder = tmp_path / "functions"
    folder.mkdir()
    (folder / "_sar").write_text(script("zsh"), encoding="utf-8")
    assert subprocess.run(["zsh", "-n", str(folder / "_sar")]).returncode == 0
    cases = CASES + [("sar generate sofa -D width=3 -", {"-D", "-o", "-p", "-P", "--strict", "--ignore-unknown"}, set())]
    got = {}
    # a terminal on a loaded machine now and then drops the first line typed into a new shell
    # (nothing offered at all): such cases get another shell, twice at most
    for _ in range(3):
        todo = [k for k in range(1, len(cases) + 1) if not got.get(k)]
        if not todo:
            break
        got.update(_zsh_candidates(folder, [cases[k - 1][0] for k in todo], todo, files, tmp_path))
    for k, (typed, wanted, unwanted) in enumerate(cases, 1):
        assert wanted <= got[k] and not unwanted & got[k], (typed, got[k])


def _zsh_candidates(folder, lines, numbers, cwd, tmp_path):
    """What a real interactive zsh offers on Tab after each line: case number -> candidates."""
    run = subprocess.run(["zsh", "-f", str(HERE / "completion_capture.zsh"), str(folder), *lines],
                         capture_output=True, encoding="utf-8", timeout=120, cwd=cwd,
                         env={**os.environ, "TMPDIR": str(tmp_path)})
    output = run.stdout.replace("\r", "\n")
    got = {k: set() for k in range(1, len(lines) + 1)}
    case = None  # the terminal echoes each command line too: a bare <<CASE>> is no case
    for number, hit in re.findall(r"<<CASE>>(\d*)|<<HIT>>([^<\n]*)", output):
        if hit and case:
            got[case].add(hit.strip().rstrip("/"))
        elif not hit:
            case = int(number) if number else None
    return {numbers[k - 1]: hits for k, hits in got.items()}
