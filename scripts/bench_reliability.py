"""`make bench`, reliability: what hostile input costs before it is refused, and what a model too
large for the memory it may use gets.

Each case runs the real `sar` in a child process and reads its peak resident memory from
getrusage. The 20M-triangle STL (1 GB, generated here, never kept) runs under address-space
limits (RLIMIT_AS), so that it meets a real MemoryError wherever it happens, without taking the
machine's memory: each run must end with exit code 1 and one line saying "out of memory", and
leave no output and no temporary file.

    python -m scripts.bench_reliability [--triangles N] [--limits-gib 2 4 8] [--keep]
"""

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

#: Each hostile case runs under this address-space limit; it must end within CASE_SECONDS.
CASE_ADDRESS_SPACE = 2 << 30
CASE_SECONDS = 60
OUT = ROOT / "out" / "evaluation"


def write_grid_box_stl(path, triangles):
    """A closed box (1000 x 600 x 400 mm) whose faces are fine grids, as a binary STL of about
    ``triangles`` triangles, written in slices so this script stays small in memory."""
    n = max(2, int(round((triangles / 12) ** 0.5)))
    size = np.array([1000.0, 600.0, 400.0])
    faces_written = 0
    with open(path, "wb") as stream:
        stream.write(b"SARWorkbench reliability bench: a box of grids".ljust(80, b" "))
        stream.write(np.uint32(12 * n * n).tobytes())
        record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
        u = np.linspace(0.0, 1.0, n + 1)
        for axis in range(3):
            a, b = [k for k in range(3) if k != axis]
            for side in (0.0, 1.0):
                for row in range(n):
                    # one strip of 2n triangles: corners (i, row), (i+1, row), (i, row+1), (i+1, row+1)
                    p = np.zeros((n + 1, 2, 3))
                    p[:, :, axis] = side * size[axis]
                    p[:, 0, a] = u * size[a]
                    p[:, 1, a] = u * size[a]
                    p[:, 0, b] = u[row] * size[b]
                    p[:, 1, b] = u[row + 1] * size[b]
                    lo0, lo1, hi0, hi1 = p[:-1, 0], p[1:, 0], p[:-1, 1], p[1:, 1]
                    first = np.stack([lo0, lo1, hi1], axis=1)
                    second = np.stack([lo0, hi1, hi0], axis=1)
                    tris = np.concatenate([first, second])
                    if (side == 0.0) != (axis == 1):  # outward normals: flip half the sides
                        tris = tris[:, ::-1]
                    out = np.zeros(len(tris), record)
                    out["corners"] = tris
                    stream.write(out.tobytes())
                    faces_written += len(tris)
    return faces_written


def run_limited(args, limit_bytes, timeout=1800):
    """Run `sar` with an address-space limit; returns (code, stderr, seconds, peak MiB)."""
    wrapper = (
        "import resource, subprocess, sys\n"
        "limit = int(sys.argv[1])\n"
        "def cap():\n"
        "    if limit: resource.setrlimit(resource.RLIMIT_AS, (limit, limit))\n"
        "run = subprocess.run(sys.argv[2:], preexec_fn=cap, capture_output=True, encoding='utf-8')\n"
        "sys.stderr.write(run.stderr)\n"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
        "sys.exit(run.returncode)\n"
    )
    start = time.perf_counter()
    run = subprocess.run([sys.executable, "-c", wrapper, str(int(limit_bytes)), sys.executable, "-m",
                          "SARWorkbench", *map(str, args)], capture_output=True, encoding="utf-8", timeout=timeout)
    seconds = time.perf_counter() - start
    peak = int(run.stdout.strip().splitlines()[-1]) / 1024 if run.stdout.strip() else float("nan")
    return run.returncode, run.stderr, seconds, peak


def leftovers(folder):
    return sorted(p.name for p in Path(folder).iterdir() if p.name.startswith("."))


def issue_28_cases(scratch):
    """The second round of hostile files (tests/test_reliability_bounds.py and _step.py), each
    as (case, sar arguments, what it cost before it was bounded)."""
    from tests.hostile import (many_cubes_stl, many_items_3mf, many_primitives_glb, many_usemtl_obj,
                               textured_box, zeros_png)

    cases = [
        ("STL of 5 000 disjoint cubes (3 MB)", ["analyze", many_cubes_stl(scratch / "cubes.stl", 5000)], "3.2 GB"),
        ("STL of 100 000 disjoint cubes (60 MB)", ["analyze", many_cubes_stl(scratch / "cubes100k.stl", 100_000)],
         "over 6 GB"),
        ("3MF of 20 000 build items", ["analyze", many_items_3mf(scratch / "items.3mf", 20_000)], "5.96 GiB asked"),
        ("GLB of 20 000 primitives", ["analyze", many_primitives_glb(scratch / "prims.glb", 20_000)],
         "5.96 GiB asked"),
        ("OBJ of 20 000 usemtl parts", ["analyze", many_usemtl_obj(scratch / "parts.obj", 20_000)],
         "5.96 GiB asked"),
    ]
    png = textured_box(scratch / "png", texture=None, texture_line="map_Kd big.png")
    (scratch / "png" / "big.png").write_bytes(zeros_png(16000, 11000))
    cases.append(("texture PNG of 16000 x 11000 (0.5 MB)", ["resize", png, "-o", scratch / "png.glb", "--width", 150],
                  "5.3 GB"))
    mtl = textured_box(scratch / "mtl")
    mtl.write_text(mtl.read_text().replace("mtllib m.mtl", "\n".join(["mtllib m.mtl"] * 100)))
    with open(scratch / "mtl" / "m.mtl", "r+b") as stream:
        stream.seek(0, 2)
        stream.write(b"\n")
        stream.truncate(60 << 20)
    cases.append(("100 mtllib lines, one 60 MiB MTL", ["resize", mtl, "-o", scratch / "mtl.obj", "--width", 150],
                  "76 s"))
    maps = textured_box(scratch / "maps", texture=None)
    (scratch / "maps" / "m.mtl").write_text("newmtl wood\n" + "".join(f"map_Kd g{k % 1000}.png\n"
                                                                    for k in range(200_000)))
    cases.append(("MTL of 200 000 map_Kd lines", ["resize", maps, "-o", scratch / "maps.obj", "--width", 150],
                  "73 s, 200 000 warnings"))
    try:
        import cadquery as cq
    except ImportError:
        return cases
    box = scratch / "box.step"
    cq.exporters.export(cq.Workplane().box(100, 50, 30), str(box))
    text = box.read_text()
    point = "#23 = CARTESIAN_POINT('',(-50.,-25.,-15.));"
    for name, new, before in (
            ("STEP with a NAN coordinate", point.replace("-50.", "NAN"), "killed at 900 s"),
            ("STEP of 200 000 nested parentheses",
             "#23 = CARTESIAN_POINT('',(" + "(" * 200_000 + "0." + ")" * 200_000 + "));", "segfault, exit 139"),
            ("STEP point without coordinates (OCC segfaults)", "#23 = CARTESIAN_POINT('',());", "segfault")):
        path = scratch / f"{len(cases)}.step"
        path.write_text(text.replace(point, new, 1))
        cases.append((name, ["resize", path, "-o", scratch / "s.stl", "--width", 150], before))
    return cases


def hostile_rows(scratch):
    """Peak memory of the hostile files the tests refuse (bounded now)."""
    sys.path.insert(0, str(ROOT))
    from tests.hostile import textured_box, zip_bomb_3mf

    rows = []
    bomb = scratch / "bomb.3mf"
    bomb.write_bytes(zip_bomb_3mf(2 << 30))
    junk = scratch / "junk.step"
    with open(junk, "wb") as stream:
        stream.write(b"not a step file\n")
        stream.truncate(257_000_000)
    zero = textured_box(scratch / "zero", mtl=None, texture=None, mtl_line="mtllib /dev/zero")
    cases = [
        ("3MF zip bomb: 2 MiB file, a 2 GiB member", ["check", bomb], "4.3 GB, exit 0"),
        ("257 MB junk named .step", ["resize", junk, "-o", scratch / "j.stl", "--width", 10], "3.9 GB, 50 s"),
        ("OBJ with mtllib /dev/zero", ["resize", zero, "-o", scratch / "z.stl", "--width", 150],
         "2.75 GB, then MemoryError, exit 1"),
    ]
    cases += issue_28_cases(scratch)
    for name, args, before in cases:
        code, stderr, seconds, peak = run_limited(args, CASE_ADDRESS_SPACE)
        line = next((x for x in stderr.splitlines() if not x.startswith("warning: ")), "") or \
            next(iter(stderr.splitlines()), "")
        bounded = "yes" if seconds < CASE_SECONDS and code in (0, 2) else "NO"
        rows.append((name, code, f"{peak:.0f}", f"{seconds:.1f}", bounded, before, line[:110]))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=int, default=20_000_000)
    parser.add_argument("--limits-gib", type=float, nargs="*", default=[2.0, 4.0, 8.0],
                        help="address-space limits to run the large model under")
    parser.add_argument("--keep", action="store_true", help="keep the generated files")
    args = parser.parse_args(argv)
    scratch = Path(tempfile.mkdtemp(prefix="sar-reliability-"))
    results = {"hostile": [], "large": []}
    try:
        print(f"### Hostile files under {CASE_ADDRESS_SPACE >> 30} GiB of address space: exit, peak memory, time\n")
        print(f"| case | exit | peak MiB | seconds | within {CASE_SECONDS} s, exit 0 or 2 | before the fix | message |")
        print("|---|---|---|---|---|---|---|")
        for row in hostile_rows(scratch):
            results["hostile"].append(dict(zip(("case", "exit", "peak_mib", "seconds", "bounded", "before",
                                                "message"), row)))
            print("| " + " | ".join(str(c).replace("|", "/") for c in row) + " |")
        big = scratch / "big.stl"
        count = write_grid_box_stl(big, args.triangles)
        print(f"\n### A {count / 1e6:.1f}M-triangle STL ({big.stat().st_size / 1e9:.2f} GB) under memory limits\n")
        print("| address-space limit | exit | seconds | peak MiB | output left | temporaries left | message |")
        print("|---|---|---|---|---|---|---|")
        for gib in args.limits_gib:
            out = scratch / "out"
            shutil.rmtree(out, ignore_errors=True)
            out.mkdir()
            code, stderr, seconds, peak = run_limited(
                ["resize", big, "-o", out / "wide.stl", "--width", 1500], gib * 2**30)
            lines = [x for x in stderr.splitlines() if x.strip() and not x.startswith("warning: ")]
            message = lines[0] if lines else ""
            left = (out / "wide.stl").exists()
            results["large"].append({"limit_gib": gib, "exit": code, "seconds": round(seconds, 1),
                                     "peak_mib": round(peak), "output_left": left,
                                     "temporaries": leftovers(out), "message": message,
                                     "lines": len(lines)})
            print(f"| {gib:g} GiB | {code} | {seconds:.0f} | {peak:.0f} | {'yes' if left else 'no'} | "
                  f"{len(leftovers(out))} | {message[:120]} |")
        ok = all(r["bounded"] == "yes" for r in results["hostile"]) and \
            all(r["exit"] in (0, 1) and r["lines"] <= 1 and not r["temporaries"]
                 and (r["exit"] == 0 or ("out of memory" in r["message"] and not r["output_left"]))
                 for r in results["large"])
        print(f"\nEvery hostile case ended within {CASE_SECONDS} s with exit 0 or 2, and every limited run with "
              f"exit 1 and one \"out of memory\" line, or succeeded: {'yes' if ok else 'NO'}.")
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / "reliability.json").write_text(json.dumps(results, indent=2))
        return 0 if ok else 1
    finally:
        if not args.keep:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
