"""The same files for the same resizes: a fingerprint of what a fixed set of `sar` runs writes.

A change meant to keep behaviour (a refactoring) must leave every written file the same. This
runs a fixed set of commands over corpus models, a parametric family and the test data, and
records the SHA-256 of each file they write (STEP files without their header's time stamp; 3MF
files without trimesh's random UUIDs), and each run's exit code and stderr.

    python -m scripts.golden --write out/golden.json      # on the commit before the change
    python -m scripts.golden --check out/golden.json      # after it: lists what differs
"""

import argparse
import hashlib
import json
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT.parent / "shared" / "corpus" / "sh3d-cc0" / "blendswap-cc-0"

#: Corpus models (sofas, beds, tables, cabinets, chairs; textured and not) resized by each run.
MODELS = ("couch2/couch2.obj", "bed1/bed1.obj", "bedsideTable2/bedsideTable2.obj", "armchair/armchair.obj",
          "desk/desk.obj", "L_shaped_sofa/L_shaped_sofa.obj", "bookcase/bookcase.obj", "oakTable/oakTable.obj",
          "bedWithTexture/bedWithTexture.obj")

#: Per model: (output extension, extra arguments).
RUNS = (("obj", ["--width", "1.3x"]), ("glb", ["--height", "0.9x"]), ("stl", ["--depth", "1.2x", "--width", "0.85x"]))


def _models():
    found = []
    for name in MODELS:
        path = CORPUS / name
        if path.exists():
            found.append(path)
    return found


def _digest(path):
    data = path.read_bytes()
    suffix = path.suffix.lower()
    if suffix in (".step", ".stp"):  # FILE_NAME carries the time of writing
        data = re.sub(rb"FILE_NAME\([^;]*;", b"FILE_NAME();", data)
    if suffix == ".3mf":
        with zipfile.ZipFile(path) as archive:
            parts = []
            for info in sorted(archive.infolist(), key=lambda i: i.filename):
                body = archive.read(info)
                body = re.sub(rb'UUID="[^"]*"', b'UUID=""', body)
                parts.append(info.filename.encode() + b"\0" + body)
            data = b"\0\0".join(parts)
    return hashlib.sha256(data).hexdigest()


def _sar(*args, cwd):
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", *map(str, args)], cwd=cwd,
                         capture_output=True, text=True)
    return {"code": run.returncode, "stderr": run.stderr.strip()}


def _sizes(path, extra):
    """'1.3x' -> 1.3 times the model's own extent along that size (from `sar analyze --json`)."""
    if not any(a.endswith("x") and a[:-1].replace(".", "").isdigit() for a in extra):
        return extra
    report = json.loads(subprocess.run(
        [sys.executable, "-m", "SARWorkbench", "analyze", str(path), "--up", "y", "--json"],
        capture_output=True, text=True, check=True).stdout)
    axes = dict(report["sizes"])
    out = list(extra)
    for k in range(0, len(out), 2):
        name, value = out[k].lstrip("-"), out[k + 1]
        if value.endswith("x"):
            extent = report["extents"]["xyz".index(axes[name])]
            out[k + 1] = f"{float(value[:-1]) * extent:.6f}"
    return out


def fingerprint():
    """{run name: {"code", "stderr", "files": {relative name: sha256}}}."""
    result = {}
    with tempfile.TemporaryDirectory(prefix="sar-golden-") as scratch:
        scratch = Path(scratch)
        runs = []
        for model in _models():
            for ext, extra in RUNS:
                name = f"{model.stem}-{'-'.join(a.lstrip('-') for a in extra)}.{ext}"
                runs.append((name, ["resize", model, "-o", scratch / name, "--up", "y", "--unit", "cm",
                                    *_sizes(model, extra)]))
            runs.append((f"{model.stem}.glb-runtime", ["export-runtime", model, "-o",
                                                       scratch / f"{model.stem}-runtime.glb", "--up", "y"]))
        sofa = scratch / "sofa.step"
        runs.append(("sofa.step", ["generate", "sofa", "-D", "width=2100", "-o", sofa]))
        runs.append(("sofa-2600.step", ["resize", sofa, "-o", scratch / "sofa-2600.step", "--width", "2600",
                                        "--anchor", "center"]))
        runs.append(("sofa-2600.stl", ["resize", sofa, "-o", scratch / "sofa-2600.stl", "--width", "2600"]))
        runs.append(("sofa-too-narrow", ["resize", sofa, "-o", scratch / "narrow.stl", "--width", "100"]))
        runs.append(("cabinet-parts", ["parts", ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj",
                                       "-o", scratch / "parts", "--up", "y", "--unit", "cm", "--width", "250"]))
        for name, args in runs:
            before = {p for p in scratch.rglob("*") if p.is_file()}
            entry = _sar(*args, cwd=ROOT)
            after = {p for p in scratch.rglob("*") if p.is_file()}
            entry["files"] = {str(p.relative_to(scratch)): _digest(p) for p in sorted(after - before)}
            result[name] = entry
            print(f"{name}: exit {entry['code']}, {len(entry['files'])} file(s)", file=sys.stderr)
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", type=Path, metavar="JSON")
    group.add_argument("--check", type=Path, metavar="JSON")
    args = parser.parse_args(argv)
    now = fingerprint()
    if args.write:
        args.write.parent.mkdir(parents=True, exist_ok=True)
        args.write.write_text(json.dumps(now, indent=1, sort_keys=True))
        return 0
    before = json.loads(args.check.read_text())
    differ = 0
    for name in sorted(set(before) | set(now)):
        a, b = before.get(name), now.get(name)
        if a != b:
            differ += 1
            print(f"DIFFERS {name}:\n  before {a}\n  now    {b}")
    print(f"{len(now) - differ} of {len(now)} runs the same")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
