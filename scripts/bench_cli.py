"""`make bench`, the command line at scale: `sar resize` end to end against the IO floor
(trimesh's load and save of the same file, in a process of its own, imports included), start-up,
the distortion figures against the analysis, and time and peak memory from 10k to 20M triangles.

Every `sar` and floor run is a child process; its wall time is measured here and its peak
resident memory read from the kernel (``os.wait4``). Runs of the things compared are interleaved
(one of each in turn, repeated), so a load on the machine falls on all alike; figures are medians
with min-max. Input files are generated in a temporary folder and removed (the 20M-triangle STL
is 1 GB: never kept).

    python -m scripts.bench_cli [--rounds 5] [--max-triangles 20000000] [--only "obj textured"]
"""

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "evaluation"

#: Triangle counts of the scale series (grid boxes, binary STL).
SCALE = (10_000, 100_000, 1_000_000, 4_000_000, 20_000_000)

#: Above this many triangles the series runs each case fewer times (a 20M run takes a minute).
FEW_ROUNDS_FROM = 2_000_000

#: trimesh needs about 1.2 kB a triangle to load and save an STL: the floor is measured up to here.
FLOOR_UP_TO = 4_000_000

FLOOR = "import sys, trimesh; trimesh.load(sys.argv[1]).export(sys.argv[2])"


#: Runs a command and writes its wall time and peak resident memory (KiB) to a file. A child
#: forked from this (large) process would carry its memory into ru_maxrss; one forked from this
#: small wrapper does not.
WRAPPER = (
    "import os, subprocess, sys, time\n"
    "start = time.perf_counter()\n"
    "process = subprocess.Popen(sys.argv[2:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)\n"
    "error = process.stderr.read()\n"
    "_, status, usage = os.wait4(process.pid, 0)\n"
    "seconds = time.perf_counter() - start\n"
    "open(sys.argv[1], 'w').write(f'{seconds} {usage.ru_maxrss}')\n"
    "sys.stderr.buffer.write(error[-500:])\n"
    "sys.exit(os.waitstatus_to_exitcode(status))\n"
)


def child(command, cwd=None):
    """Run a command; (wall seconds, peak resident MiB, exit code), both measured around the
    command alone."""
    with tempfile.NamedTemporaryFile("r", suffix=".txt") as report:
        run = subprocess.run([sys.executable, "-c", WRAPPER, report.name, *map(str, command)], cwd=cwd,
                             capture_output=True, encoding="utf-8")
        if run.returncode:
            raise RuntimeError(f"{' '.join(map(str, command[:6]))} ... exit {run.returncode}: {run.stderr[-500:]}")
        seconds, kib = report.read().split()
    return float(seconds), int(kib) / 1024, run.returncode


def sar(*args):
    return [sys.executable, "-m", "SARWorkbench", *args]


def interleaved_children(commands, rounds, warm_up=True):
    """{name: (sorted seconds, sorted peak MiB)} of commands run in turns, after one warm-up each
    (the file cache and Python's compiled modules)."""
    for command in commands.values() if warm_up else ():
        child(command)
    times = {name: ([], []) for name in commands}
    for _ in range(rounds):
        for name, command in commands.items():
            seconds, peak, _ = child(command)
            times[name][0].append(seconds)
            times[name][1].append(peak)
    return {name: (sorted(t), sorted(m)) for name, (t, m) in times.items()}


def _med(values):
    return float(np.median(values))


def _spread(values, scale=1.0, digits=3):
    return f"{_med(values) * scale:.{digits}g} ({min(values) * scale:.{digits}g}-{max(values) * scale:.{digits}g})"


# ------------------------------------------------------------------ the files

#: The rows of the end-to-end table: name, the file's extension, what the table calls it.
END_TO_END = (("glb", "glb", "GLB"), ("stl", "stl", "STL"), ("obj", "obj", "OBJ"),
              ("obj textured", "obj", "OBJ with a material and texture"))


def million_files(folder):
    """The bench of scripts/bench.py (about a million triangles) as GLB, STL and OBJ, and as an
    OBJ with one textured material (its MTL and PNG beside it), written by trimesh (not by us),
    and a 1,280-triangle ball in the first three formats."""
    import trimesh

    from scripts.bench import million_triangle_bench

    mesh = million_triangle_bench()
    big = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    small = trimesh.creation.icosphere(subdivisions=3, radius=100.0)
    files = {}
    for fmt in ("glb", "stl", "obj"):
        files["1M", fmt] = folder / f"bench.{fmt}"
        big.export(files["1M", fmt])
        files["1k", fmt] = folder / f"ball.{fmt}"
        small.export(files["1k", fmt])
    files["1M", "obj textured"] = textured_obj(mesh, folder / "textured")
    return files, mesh.num_faces


def textured_obj(mesh, folder):
    """The mesh as trimesh writes an OBJ with UVs (projected on its xy box) and one material
    whose map_Kd is a 256 x 256 PNG (seeded noise), in a folder of its own; its path."""
    import trimesh
    from PIL import Image

    folder.mkdir(exist_ok=True)
    low, high = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    uv = (mesh.vertices[:, :2] - low[:2]) / (high - low)[:2]
    pixels = (np.random.default_rng(15).random((256, 256, 3)) * 255).astype(np.uint8)
    material = trimesh.visual.material.SimpleMaterial(name="wood", image=Image.fromarray(pixels))
    textured = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False,
                               visual=trimesh.visual.TextureVisuals(uv=uv, material=material))
    textured.export(folder / "bench.obj")
    return folder / "bench.obj"


# ------------------------------------------------------------------ the measurements

def report_against_analysis(rounds):
    """The figures `sar resize` prints (resize_normal_change) and the full distortion report,
    against the analysis, on the million-triangle bench and on the soft sofa (where triangles
    turn), in this process."""
    from scripts.bench import interleaved, million_triangle_bench
    from SARWorkbench.core import analyze, distortion_report, face_normals, resize
    from SARWorkbench.core.metrics import resize_normal_change

    sys.path.insert(0, str(ROOT))
    from tests.shapes import soft_sofa

    rows = []
    for label, mesh in (("bench", million_triangle_bench()), ("soft sofa", soft_sofa()[0])):
        an = analyze(mesh)
        sizes = {"width": (an.extents[0] * 1.3, None, None), "three": tuple(an.extents * (1.3, 0.9, 1.1))}
        width, three = (resize(mesh, an, size) for size in sizes.values())
        # what the figures would cost if the analysis kept its normals and areas (it does not yet)
        kept = copy.copy(an)
        kept.normals, kept.areas = face_normals(mesh.vertices, mesh.faces)
        times = interleaved({
            "analysis": lambda: analyze(mesh),
            "figures, width": lambda: resize_normal_change(mesh, width, an, sizes["width"]),
            "figures, three axes": lambda: resize_normal_change(mesh, three, an, sizes["three"]),
            "full report, width": lambda: distortion_report(mesh, width),
            "figures, three axes, normals kept": lambda: resize_normal_change(mesh, three, kept, sizes["three"]),
        }, rounds)
        same = max(abs(resize_normal_change(mesh, out, an, size)["normal_change_deg"]
                       - distortion_report(mesh, out)["normal_change_deg"])
                   for out, size in zip((width, three), sizes.values()))
        for name in ("figures, width", "figures, three axes", "figures, three axes, normals kept",
                     "full report, width"):
            rows.append({"what": name, "mesh": f"{label}, {mesh.num_faces:,} triangles",
                         "seconds": times[name], "analysis": times["analysis"],
                         "ratio": _med(times[name]) / _med(times["analysis"]),
                         "target": 0.2 if name.startswith("figures") else None,
                         "largest_difference_deg": same})
    return rows


def start_up(files, rounds, folder):
    commands = {
        "sar --help": sar("--help"),
        "import trimesh": [sys.executable, "-c", "import trimesh"],
    }
    for fmt in ("stl", "glb", "obj"):
        commands[f"resize 1k {fmt}"] = sar("resize", files["1k", fmt], "-o", folder / f"small-out.{fmt}",
                                           "--width", "250")
    return interleaved_children(commands, rounds)


def end_to_end(files, rounds, folder, triangles, rows=None):
    """`sar resize` and the floor of each row of :data:`END_TO_END` (or of ``rows``, names)."""
    chosen = [(name, ext) for name, ext, _ in END_TO_END if rows is None or name in rows]
    commands = {}
    for name, ext in chosen:
        source, out = files["1M", name], name.replace(" ", "-")
        commands[f"floor {name}"] = [sys.executable, "-c", FLOOR, source, folder / f"floor-{out}.{ext}"]
        commands[f"sar {name}"] = sar("resize", source, "-o", folder / f"out-{out}.{ext}", "--width", "1500")
    runs = interleaved_children(commands, rounds)
    return {name: {"floor": runs[f"floor {name}"], "sar": runs[f"sar {name}"], "triangles": triangles}
            for name, _ in chosen}


def scale_series(counts, rounds, folder):
    """Grid boxes as binary STL, resized wider: time and peak memory, with trimesh's floor where
    it fits in memory."""
    from scripts.bench_reliability import write_grid_box_stl

    series = []
    for count in counts:
        source = folder / f"grid-{count}.stl"
        made = write_grid_box_stl(source, count)
        commands = {"sar": sar("resize", source, "-o", folder / "grid-out.stl", "--width", "1300")}
        if made <= FLOOR_UP_TO:
            commands["floor"] = [sys.executable, "-c", FLOOR, source, folder / "grid-floor.stl"]
        # a large file is its own warm-up: the first of its runs reads it into the file cache
        runs = interleaved_children(commands, rounds if made < FEW_ROUNDS_FROM else
                                    3 if made <= FLOOR_UP_TO else 1, warm_up=made < FEW_ROUNDS_FROM)
        series.append({"triangles": made, "bytes": source.stat().st_size,
                       "sar": runs["sar"], "floor": runs.get("floor")})
        source.unlink()
        for name in ("grid-out.stl", "grid-floor.stl"):
            (folder / name).unlink(missing_ok=True)
        print(f"  scale {made:,} triangles done", file=sys.stderr, flush=True)
    return series


# ------------------------------------------------------------------ the tables

def tables(data):
    lines = [f"Measured {data['date']} on {os.cpu_count()} cores; every run a process of its own, "
             f"medians of {data['rounds']} interleaved runs (min-max), peak memory from the kernel "
             "(getrusage of the child).", ""]
    lines += ["### `sar resize` on 1M triangles against the IO floor", "",
              "The floor: `trimesh.load(file).export(out)` of the same file in a process of its own "
              "(imports included), the files written by trimesh.", "",
              "| format | `sar resize` s | floor s | ratio | bar | peak MB | bytes per triangle | bar |",
              "|---|---:|---:|---:|---:|---:|---:|---:|"]
    lines += end_to_end_rows(data["end_to_end"])
    s = data["start_up"]
    trimesh_import = _med(s["import trimesh"][0])
    lines += ["", "### Start-up", "", "| what | s | peak MB | bar |", "|---|---:|---:|---|",
              f"| `sar --help` | {_spread(s['sar --help'][0])} | {_med(s['sar --help'][1]):.0f} | <= 0.3 s |",
              f"| `python -c 'import trimesh'` | {_spread(s['import trimesh'][0])} | "
              f"{_med(s['import trimesh'][1]):.0f} | |"]
    for fmt in ("stl", "glb", "obj"):
        t, m = s[f"resize 1k {fmt}"]
        lines.append(f"| `sar resize` of a 1,280-triangle {fmt.upper()} | {_spread(t)} | {_med(m):.0f} | "
                     f"<= import trimesh + 0.4 s: {_med(t) - trimesh_import:+.2f} s |")
    lines += ["", "### The figures `sar resize` prints, against the analysis", "",
              "| what | on | ms | analysis ms | ratio | bar | largest difference from the full report |",
              "|---|---|---:|---:|---:|---:|---:|"]
    for r in data["report"]:
        lines.append(f"| {r['what']} | {r['mesh']} | {_spread(r['seconds'], 1e3)} | {_spread(r['analysis'], 1e3)} | "
                     f"{r['ratio']:.2f}x | {'<= 0.2x' if r['target'] else ''} | {r['largest_difference_deg']:.1e} deg |")
    lines += ["", scale_table(data["scale"], data["rounds"])]
    return "\n".join(lines)


def end_to_end_rows(end_to_end):
    """The end-to-end table's rows, one per measured row of :data:`END_TO_END`."""
    labels = {name: label for name, _, label in END_TO_END}
    lines = []
    for name, row in end_to_end.items():
        (t, m), (f, _) = row["sar"], row["floor"]
        per = _med(m) * 2**20 / row["triangles"]
        lines.append(f"| {labels.get(name, name.upper())} | {_spread(t)} | {_spread(f)} | {_med(t) / _med(f):.2f}x | "
                     f"<= 1.3x | {_med(m):.0f} | {per:.0f} | <= 300 |")
    return lines


def scale_table(series, rounds):
    lines = ["### Speed at scale: binary STL grid boxes, `sar resize --width`", "",
             f"Medians of {rounds} runs (min-max) after a warm-up below {FEW_ROUNDS_FROM / 1e6:g}M triangles; "
             "above, fewer runs and no warm-up (the runs column); the floor is trimesh's load and save, "
             f"measured up to {FLOOR_UP_TO / 1e6:g}M triangles (it needs some 600 bytes a triangle). "
             "Bytes per triangle include the interpreter's 30-40 MB.", "",
             "| triangles | file MB | `sar resize` s | runs | peak MB | bytes per triangle | floor s | floor peak MB | ratio |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for row in series:
        t, m = row["sar"]
        floor = row["floor"]
        ft = f"{_spread(floor[0])}" if floor else "not run"
        fm = f"{_med(floor[1]):.0f}" if floor else ""
        ratio = f"{_med(t) / _med(floor[0]):.2f}x" if floor else ""
        lines.append(f"| {row['triangles']:,} | {row['bytes'] / 1e6:.0f} | {_spread(t)} | {len(t)} | {_med(m):.0f} | "
                     f"{_med(m) * 2**20 / row['triangles']:.0f} | {ft} | {fm} | {ratio} |")
    return "\n".join(lines)


def plot(data, path):
    """Time and peak memory against triangle count, ours and the floor, log-log."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series = data["scale"]
    n = np.array([r["triangles"] for r in series])
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for key, label, style in (("sar", "sar resize", "o-"), ("floor", "trimesh load + save", "s--")):
        rows = [(r["triangles"], r[key]) for r in series if r.get(key)]
        if not rows:
            continue
        x = [c for c, _ in rows]
        left.plot(x, [_med(v[0]) for _, v in rows], style, label=label)
        right.plot(x, [_med(v[1]) / 1024 for _, v in rows], style, label=label)
    right.plot(n, n * 300 / 2**30, ":", color="grey", label="300 bytes per triangle")
    left.set_ylabel("seconds, end to end")
    right.set_ylabel("peak resident memory (GiB)")
    for ax in (left, right):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("triangles (binary STL)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("sar resize --width on grid boxes, one process per run")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--max-triangles", type=int, default=SCALE[-1])
    parser.add_argument("--only", choices=[name for name, _, _ in END_TO_END], action="append",
                        help="measure only these end-to-end rows (and write no results file)")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="sar-bench-cli-") as scratch:
        folder = Path(scratch)
        files, triangles = million_files(folder)
        if args.only:
            rows = end_to_end(files, args.rounds, folder, triangles, rows=args.only)
            print("\n".join(end_to_end_rows(rows)))
            return 0
        print("[cli] start-up", file=sys.stderr, flush=True)
        data = {"date": time.strftime("%Y-%m-%d"), "rounds": args.rounds,
                "start_up": start_up(files, args.rounds, folder)}
        print("[cli] end to end on 1M triangles", file=sys.stderr, flush=True)
        data["end_to_end"] = end_to_end(files, args.rounds, folder, triangles)
        print("[cli] figures against the analysis", file=sys.stderr, flush=True)
        data["report"] = report_against_analysis(args.rounds)
        print("[cli] scale series", file=sys.stderr, flush=True)
        data["scale"] = scale_series([c for c in SCALE if c <= args.max_triangles], args.rounds, folder)
    (OUT / "bench_cli.json").write_text(json.dumps(data, indent=1))
    plot(data, OUT / "cli_scale.png")
    print(tables(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
