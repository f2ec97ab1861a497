"""The catalogue under hostile sets, killed runs and leftovers: it never overwrites its
base model, never aborts for one bad variant, caps its processes, and its workers die with it.
Real `sar catalogue` processes on files built here."""

import json
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest
import trimesh

from .hostile import one_line_error, sar, sar_command, snapshot, temp_files, textured_box, wait_for

pytest.importorskip("cadquery")

DATA = Path(__file__).parent / "data" / "corpus"
COUCH = DATA / "couch2" / "couch2.obj"


def write_sets(path, sets):
    path.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": sets}))
    return path


def variant_lines(run):
    return [line for line in run.stderr.splitlines() if line.strip() and not line.startswith("warning: ")]


# ------------------------------------------------------------------ the base model is never written


def test_a_set_named_like_the_base_is_refused_before_anything_is_made(tmp_path):
    """`sar catalogue lib/chair/chair.obj -o lib` with a set named chair wrote the variant over
    lib/chair/chair.obj (exit 0), and a rerun resized the variant again."""
    lib = tmp_path / "lib"
    base = textured_box(lib / "chair", obj="chair.obj", mtl="chair.mtl")
    sets = write_sets(tmp_path / "s.json", {"wide": {"width": 150}, "chair": {"width": 120}})
    before = snapshot(lib)
    run = sar("catalogue", base, "-p", sets, "-o", lib, "--formats", "obj,stl")
    message = one_line_error(run, 2)
    assert "set 'chair' would write" in message and "a file of the base model chair.obj" in message
    assert snapshot(lib) == before  # not even the other set's folder


def test_a_variant_whose_texture_would_land_on_the_bases_fails_alone(tmp_path):
    """The base in lib/small uses small_wood.png; the variant "small" (in lib/small too) would
    name its texture so: that variant fails, the others are made, the base stays as it was."""
    lib = tmp_path / "lib"
    base = textured_box(lib / "small", obj="base.obj", texture="small_wood.png")
    sets = write_sets(tmp_path / "s.json", {"small": {"width": 120}, "large": {"width": 180}})
    before = snapshot(lib / "small")
    run = sar("catalogue", base, "-p", sets, "-o", lib, "--formats", "obj")
    assert run.returncode == 1, run.stderr
    [line] = variant_lines(run)
    assert line.startswith("variant small: failed: cannot write its files: refusing to overwrite")
    manifest = json.loads((lib / "manifest.json").read_text(encoding="utf-8"))
    status = {v["name"]: v["status"] for v in manifest["variants"]}
    assert status == {"small": "failed", "large": "ok"}
    after = snapshot(lib / "small")
    assert {k: v for k, v in after.items() if k != "variant.json"} == before  # only its record added
    assert not temp_files(lib)


# ------------------------------------------------------------------ set names, JSON, sizes, jobs


def test_set_names_of_any_kind_make_safe_bounded_distinct_folders(tmp_path):
    """A 300-character name aborted the run (OSError, exit 1, no manifest); names like the run's
    own files made every variant and then failed to write the manifest (exit 2)."""
    box = tmp_path / "box.stl"
    trimesh.creation.box(extents=(100, 50, 30)).export(box)
    names = ["x" * 300, "y" * 300, "manifest.json", "INDEX.HTML", "../../escape", "con", "/", ".hidden",
             "plain"]
    sets = write_sets(tmp_path / "s.json", {name: {"width": 110 + k} for k, name in enumerate(names)})
    out = tmp_path / "out"
    run = sar("catalogue", box, "-p", sets, "-o", out, "--formats", "stl")
    assert run.returncode == 0, run.stderr
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    assert [v["name"] for v in manifest["variants"]] == names
    assert all(v["status"] == "ok" for v in manifest["variants"])
    folders = {Path(v["files"]["stl"]).parts[0] for v in manifest["variants"]}
    assert len(folders) == len(names)  # distinct
    for folder in folders:
        assert len(folder) <= 64 and not folder.startswith(".") and (out / folder).is_dir()
        assert folder.lower() not in ("manifest.json", "index.html", "con")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["box.stl", "out", "s.json"]  # nothing escaped
    assert (out / "index.html").is_file()


def test_deeply_nested_json_is_bad_input(tmp_path):
    sets = tmp_path / "deep.json"
    sets.write_text('{"fileFormatVersion": "1", "parameterSets": ' + "[" * 200_000 + "]" * 200_000 + "}")
    out = tmp_path / "out"
    run = sar("catalogue", "stool", "-p", sets, "-o", out)
    assert "nested too deeply" in one_line_error(run, 2)
    assert not out.exists()


def test_a_size_no_file_can_hold_fails_only_its_variant(tmp_path):
    """width 1e308 in a set gave exit 1 "internal error" (infinite coordinates reached the check)."""
    box = tmp_path / "box.stl"
    trimesh.creation.box(extents=(100, 50, 30)).export(box)
    sets = write_sets(tmp_path / "s.json", {"huge": {"width": 1e308}, "tiny": {"width": 1e-300},
                                            "fine": {"width": 120}})
    out = tmp_path / "out"
    # in worker processes, which share the terminal: no library warning may reach it from them
    run = sar("catalogue", box, "-p", sets, "-o", out, "--formats", "stl,glb", "--jobs", 2)
    assert run.returncode == 3, run.stderr  # every failure is a size that cannot be reached
    assert "Warning" not in run.stderr
    lines = variant_lines(run)
    assert len(lines) == 2 and all("internal error" not in line for line in lines)
    assert any(line.startswith("variant huge: failed: cannot make the width 1e+308 mm: ") and "overflow" in line
               for line in lines)
    assert any(line.startswith("variant tiny: failed: cannot make the width 1e-300 mm: ") for line in lines)
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    fine = next(v for v in manifest["variants"] if v["name"] == "fine")
    assert fine["status"] == "ok" and fine["size"][0] == pytest.approx(120)
    assert {v["error_kind"] for v in manifest["variants"] if v["status"] != "ok"} == {"unreachable"}


def test_jobs_are_capped_at_the_cores_available(tmp_path):
    sets = write_sets(tmp_path / "s.json", {f"w{k}": {"width": 250 + k} for k in range(3)})
    run = sar("catalogue", COUCH, "--up", "y", "--unit", "cm", "-p", sets, "-o", tmp_path / "out",
              "--formats", "glb", "--jobs", "1000")
    assert run.returncode == 0, run.stderr
    cores = len(os.sched_getaffinity(0))
    [warning] = [line for line in run.stderr.splitlines() if "--jobs" in line]
    assert warning == (f"warning: --jobs 1000 is more than the {cores} core(s) here: running {cores} "
                       "worker process(es)")
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["num_failed"] == 0 and manifest["num_variants"] == 3


def test_a_loaded_model_ships_to_worker_processes():
    """Workers receive the base model pickled; a loaded OBJ keeps its (safe) resolver, which must
    pickle too."""
    from SARWorkbench.io import load

    asset = load(COUCH)
    again = pickle.loads(pickle.dumps(asset))
    assert again.mesh.num_faces == asset.mesh.num_faces and again.sources == asset.sources


# ------------------------------------------------------------------ killed runs


def start_catalogue(tmp_path, count=16, jobs=2):
    sets = write_sets(tmp_path / "s.json", {f"w{k}": {"width": 250 + k} for k in range(count)})
    out = tmp_path / "out"
    command = sar_command("catalogue", COUCH, "--up", "y", "--unit", "cm", "-p", sets, "-o", out,
                          "--formats", "obj,glb,3mf", "--jobs", jobs)
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, encoding="utf-8")
    return process, out


def descendants(pid):
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def alive(processes):
    out = []
    for p in processes:
        try:
            if p.status() != psutil.STATUS_ZOMBIE:
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


@pytest.mark.parametrize("signal_number", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
def test_workers_die_with_their_catalogue(tmp_path, signal_number):
    """kill -9 (or SIGTERM) of `sar catalogue --jobs 2` left its two workers (about 320 MB each)
    running for minutes. Now they go with it, at once."""
    process, out = start_catalogue(tmp_path)
    everyone = []
    try:
        assert wait_for(lambda: list(out.glob("*/variant.json")), 120), process.communicate()
        everyone = descendants(process.pid)
        workers = [p for p in everyone if "spawn_main" in " ".join(p.cmdline())]
        assert len(workers) == 2, [p.cmdline() for p in everyone]
        process.send_signal(signal_number)
        _, stderr = process.communicate(timeout=30)
        assert wait_for(lambda: not alive(everyone), 10), [p.cmdline() for p in alive(everyone)]
    finally:  # a failing run must not leave its workers behind either
        for p in alive(everyone + descendants(process.pid)):
            p.kill()
        if process.poll() is None:
            process.kill()
    if signal_number == signal.SIGTERM:  # SIGTERM unwinds: one line, nothing half-written
        assert process.returncode == 1
        assert [line for line in stderr.splitlines() if line.strip()] == ["sar: terminated"]
        assert not temp_files(out)
    # what was made stays made: a rerun skips it and makes the rest
    made = len(list(out.glob("*/variant.json")))
    rerun = sar("catalogue", COUCH, "--up", "y", "--unit", "cm", "-p", tmp_path / "s.json", "-o", out,
                "--formats", "obj,glb,3mf")
    assert rerun.returncode == 0, rerun.stderr
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["num_failed"] == 0 and manifest["num_skipped"] == made > 0
    assert not temp_files(out)


def test_a_killed_worker_ends_the_run_in_one_line_that_names_it(tmp_path):
    """A worker killed while the pool runs (the OOM killer, a user) ended the run with "internal
    error: BrokenProcessPool ...". Now one line says which worker, how it ended, the set it was
    making and what to do; the variants made stay made."""
    process, out = start_catalogue(tmp_path, count=24)
    everyone = []
    try:
        assert wait_for(lambda: list(out.glob("*/variant.json")), 120), process.communicate()
        everyone = descendants(process.pid)
        worker = [p for p in everyone if "spawn_main" in " ".join(p.cmdline())][0]
        worker.kill()
        _, stderr = process.communicate(timeout=60)
    finally:
        for p in alive(everyone + descendants(process.pid)):
            p.kill()
        if process.poll() is None:
            process.kill()
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert process.returncode == 1, stderr
    assert len(lines) == 1 and "internal error" not in lines[0], stderr
    made = len(list(out.glob("*/variant.json")))
    assert lines[0].startswith(f"sar catalogue: worker process {worker.pid} ended abruptly (killed by "
                               "SIGKILL) while making set 'w"), lines
    assert f"; {made} of 24 variant(s) were made and are kept: run again" in lines[0], lines
    assert not temp_files(out)


def test_workers_started_before_a_base_that_cannot_be_read_are_stopped(tmp_path):
    """--jobs 2 starts its workers while the base is read: a base that cannot be read is the
    usual one-line bad input, and the workers go at once."""
    broken = tmp_path / "broken.stl"
    broken.write_bytes(b"solid nothing\n  facet normal 0 0 1\n    outer loop\n")
    sets = write_sets(tmp_path / "s.json", {"a": {"width": 10}, "b": {"width": 20}})
    out = tmp_path / "out"
    run = sar("catalogue", broken, "-p", sets, "-o", out, "--formats", "stl", "--jobs", 2)
    one_line_error(run, 2)
    assert not out.exists() or not list(out.iterdir())
    from pipeline.catalogue import CatalogueError, run_catalogue
    from SARWorkbench.io import FileError

    with pytest.raises((CatalogueError, FileError)):
        run_catalogue(broken, {"a": {"width": 10}, "b": {"width": 20}}, out, formats="stl", jobs=2)
    def workers():  # multiprocessing's resource tracker stays for the life of this process
        out = []
        for p in alive(psutil.Process().children(recursive=True)):
            try:
                if "resource_tracker" not in " ".join(p.cmdline()):
                    out.append(p)
            except psutil.NoSuchProcess:
                pass
        return out

    assert wait_for(lambda: not workers(), 10), [p.cmdline() for p in workers()]


SLOW_WRITER = """
import os, sys, time
from SARWorkbench.io.atomic import make_temp
handle, name = make_temp(sys.argv[1])
os.write(handle, b"solid half-written")
print(name, flush=True)
time.sleep(600)
"""


def test_temporaries_of_killed_writers_are_removed_on_the_next_write(tmp_path):
    """A kill during a write left a hidden partial file (.k.stl.XXXX.tmp) for ever. The next
    write removes what the killed writer recorded in its marker, and nothing else: not a live
    writer's temporary, not files merely named like ours."""
    folder = tmp_path / "out"
    folder.mkdir()
    target = folder / "k.stl"
    writers = [subprocess.Popen([sys.executable, "-c", SLOW_WRITER, str(target)], stdout=subprocess.PIPE,
                                encoding="utf-8") for _ in range(2)]
    dead_temp, live_temp = (Path(w.stdout.readline().strip()) for w in writers)
    dead_marker = folder / f".sar-{dead_temp.name.split('.sar-')[1].rsplit('-', 1)[0]}.tmp"
    writers[0].kill()  # killed mid-write, as kill -9 would
    writers[0].wait()
    two_days_ago = time.time() - 2 * 86400
    unrecorded = [folder / ".k.stl.ab12cd34.tmp",                      # an earlier version's name
                  folder / f"{dead_temp.name[:-12]}ffffffff.tmp",       # our pattern, not recorded
                  folder / ".notes.tmp"]                               # someone's own file
    for path in unrecorded:
        path.write_bytes(b"keep me")
        os.utime(path, (two_days_ago,) * 2)
    assert dead_temp.exists() and live_temp.exists() and dead_marker.exists()
    try:
        box = tmp_path / "box.stl"
        trimesh.creation.box(extents=(100, 50, 30)).export(box)
        run = sar("resize", box, "-o", target, "--width", 150)
        assert run.returncode == 0, run.stderr
        assert target.is_file()
        assert not dead_temp.exists() and not dead_marker.exists()
        assert live_temp.exists() and all(p.read_bytes() == b"keep me" for p in unrecorded)
    finally:
        writers[1].kill()
        writers[1].wait()


def test_a_killed_writer_whose_parent_died_too_is_gone(tmp_path):
    """A catalogue killed with -9 leaves its killed workers as zombies where nothing reaps orphans
    (PID 1 of some containers): their markers were taken for a live writer's and stayed for ever."""
    folder = tmp_path / "out"
    folder.mkdir()
    target = folder / "k.stl"
    # the shell starts the writer and ends: the writer is an orphan, as a dead catalogue's worker
    shell = subprocess.run(["sh", "-c", f'"{sys.executable}" -c "$0" "$1" > "$2" 2>&1 & echo $!',
                            SLOW_WRITER, str(target), str(tmp_path / "name")],
                           capture_output=True, encoding="utf-8", check=True)
    writer = psutil.Process(int(shell.stdout))
    assert wait_for(lambda: (tmp_path / "name").read_text().strip(), 30)
    temp = Path((tmp_path / "name").read_text().strip())
    writer.kill()
    assert wait_for(lambda: not alive([writer]), 10)
    box = tmp_path / "box.stl"
    trimesh.creation.box(extents=(100, 50, 30)).export(box)
    run = sar("resize", box, "-o", target, "--width", 150)
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in folder.iterdir()) == ["k.stl"], temp


# ------------------------------------------------------------------ signals from the first instruction


def start_catalogue_in_a_terminal(tmp_path, jobs=2, count=16):
    """`sar catalogue` as a terminal runs it: its own process group (Ctrl-C signals the whole
    group), with a private TMPDIR to find leftovers in."""
    sets = write_sets(tmp_path / "s.json", {f"w{k}": {"width": 250 + k} for k in range(count)})
    out, scratch = tmp_path / "out", tmp_path / "tmpdir"
    scratch.mkdir(exist_ok=True)
    command = sar_command("catalogue", COUCH, "--up", "y", "--unit", "cm", "-p", sets, "-o", out,
                          "--formats", "obj,glb,3mf", "--jobs", jobs)
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, encoding="utf-8",
                               start_new_session=True, env=dict(os.environ, TMPDIR=str(scratch)))
    return process, out, scratch


@pytest.mark.parametrize("signal_number, delay", [(signal.SIGTERM, 0.5), (signal.SIGTERM, 2.0),
                                                  (signal.SIGINT, 0.5), (signal.SIGINT, 2.0)],
                         ids=["SIGTERM-0.5s", "SIGTERM-2s", "Ctrl-C-0.5s", "Ctrl-C-2s"])
def test_a_signal_in_the_first_seconds_ends_the_run_in_one_line(tmp_path, signal_number, delay):
    """SIGTERM in the first seconds of `--jobs 2` was ignored (the run completed), or ended in a
    segfault, an ImportError or a hang; Ctrl-C printed 19-35 lines of worker tracebacks. Now:
    one line, exit 1, every process gone, no temporary anywhere."""
    process, out, scratch = start_catalogue_in_a_terminal(tmp_path)
    everyone = []
    try:
        deadline = time.monotonic() + delay
        while time.monotonic() < deadline:  # who is there when the signal comes
            everyone += [p for p in descendants(process.pid) if p not in everyone]
            time.sleep(0.05)
        if signal_number == signal.SIGINT:  # Ctrl-C: the terminal signals the whole group
            os.killpg(process.pid, signal.SIGINT)
        else:
            process.send_signal(signal_number)
        _, stderr = process.communicate(timeout=60)
        everyone += descendants(process.pid)
        assert wait_for(lambda: not alive(everyone), 10), [p.cmdline() for p in alive(everyone)]
    finally:
        for p in alive(everyone + descendants(process.pid)):
            p.kill()
        if process.poll() is None:
            process.kill()
    lines = [line for line in stderr.splitlines() if line.strip() and not line.startswith("warning: ")]
    said = "sar: terminated" if signal_number == signal.SIGTERM else "sar: interrupted"
    assert process.returncode in (1, -signal_number) and "Traceback" not in stderr, stderr
    assert lines in ([said], []) if process.returncode < 0 else lines == [said], stderr
    assert not list(scratch.iterdir()), list(scratch.iterdir())
    assert not out.exists() or (not (out / ".sar-tmp").exists() and not temp_files(out))


def test_temporaries_of_a_killed_run_live_in_the_output_folder_and_go_with_the_next(tmp_path):
    """kill -9 of a catalogue left sar-bases-*, sar-variant-* and sar-3mf-* in $TMPDIR for ever.
    They are under the output's .sar-tmp/ now; the next run removes them."""
    process, out, scratch = start_catalogue_in_a_terminal(tmp_path, count=24)
    everyone = []
    try:
        assert wait_for(lambda: list(out.glob("*/variant.json")), 120), process.communicate()
        everyone = descendants(process.pid)
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
        assert wait_for(lambda: not alive(everyone), 10)
    finally:
        for p in alive(everyone + descendants(process.pid)):
            p.kill()
    assert not list(scratch.iterdir()), list(scratch.iterdir())
    left = list((out / ".sar-tmp").iterdir())
    assert [p.name for p in left] == [f"run-{p.name.split('-')[1]}-{process.pid}" for p in left]
    # the manifest was written after each variant: those made are there, the rest pending
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    made = {p.parent.name for p in out.glob("*/variant.json")}
    ok = {v["name"] for v in manifest["variants"] if v["status"] == "ok"}
    # the kill may fall between a variant's record and the manifest's rewrite: one at most
    assert ok <= made and len(made - ok) <= 1 and manifest["num_pending"] == 24 - len(ok)
    assert {v["name"] for v in manifest["variants"] if v["status"] == "pending"} == {f"w{k}" for k in range(24)} - ok
    rerun = sar("catalogue", COUCH, "--up", "y", "--unit", "cm", "-p", tmp_path / "s.json", "-o", out,
                "--formats", "obj,glb,3mf", env=dict(os.environ, TMPDIR=str(scratch)))
    assert rerun.returncode == 0, rerun.stderr
    assert not (out / ".sar-tmp").exists() and not list(scratch.iterdir()) and not temp_files(out)
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["num_pending"] == 0 and manifest["num_failed"] == 0 and manifest["num_skipped"] == len(made)


def test_a_rerun_marks_remade_variants_pending_at_once(tmp_path):
    """A rerun that remakes variants (new sizes under the same names) rewrites the manifest
    before the first: a kill then never leaves the old sizes listed as made."""
    from pipeline.catalogue import run_catalogue

    base = textured_box(tmp_path / "base")
    out = tmp_path / "out"
    run_catalogue(base, {"a": {"width": 150}, "b": {"width": 160}}, out, formats="stl")
    seen = []

    def progress(event, **data):
        if event == "variant":
            seen.append(json.loads((out / "manifest.json").read_text(encoding="utf-8")))

    run_catalogue(base, {"a": {"width": 170}, "b": {"width": 180}}, out, formats="stl", progress=progress)
    first, second = seen
    assert [v["status"] for v in first["variants"]] == ["ok", "pending"]
    assert first["variants"][0]["size"] == second["variants"][0]["size"] and first["variants"][1]["size"] is None
    assert abs(second["variants"][1]["size"][0] - 180) < 1e-3, second["variants"][1]["size"]


def test_sets_whose_names_share_a_folder_name_are_never_listed_under_each_other(tmp_path):
    """"y/1" and "y-1" make the same folder name: the first in the file gets it, the other one
    with "-2". Rerun with the sets the other way round (or one of them removed), a folder made
    for the other set, with the same sizes and so the same inputs, is made again for its own
    set and listed under its own name: never resumed under the other's."""
    from pipeline.catalogue import run_catalogue

    base = textured_box(tmp_path / "base")
    out = tmp_path / "out"

    def listed():
        manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
        made = {}
        for v in manifest["variants"]:
            folder = Path(v["files"]["stl"]).parts[0]
            record = json.loads((out / folder / "variant.json").read_text(encoding="utf-8"))
            made[v["name"]] = (folder, record["name"], v["status"])
        return made

    run_catalogue(base, {"y/1": {"width": 150}, "y-1": {"width": 150}}, out, formats="stl")
    assert listed() == {"y/1": ("y-1", "y/1", "ok"), "y-1": ("y-1-2", "y-1", "ok")}
    run_catalogue(base, {"y-1": {"width": 150}, "y/1": {"width": 150}}, out, formats="stl")
    assert listed() == {"y-1": ("y-1", "y-1", "ok"), "y/1": ("y-1-2", "y/1", "ok")}
    run_catalogue(base, {"y-1": {"width": 150}}, out, formats="stl")
    assert listed() == {"y-1": ("y-1", "y-1", "ok")}
    assert sorted(p.name for p in out.iterdir()) == ["index.html", "manifest.json", "y-1"]
