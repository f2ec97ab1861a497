"""What the command-line and reliability tests share: running `sar` as users do (in a child, or
in this process), waiting for what a run does, measuring its peak memory, and proving a folder
came out of a run byte-identical."""

import hashlib
import os
import stat
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np

#: Runs `sar` in a child and writes the child's peak resident memory (KiB, as getrusage gives it)
#: to the file named first: the wrapper's only child is the command, so the figure is its own.
PEAK_WRAPPER = (
    "import resource, subprocess, sys\n"
    "run = subprocess.run(sys.argv[2:])\n"
    "open(sys.argv[1], 'w').write(str(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss))\n"
    "sys.exit(run.returncode)\n"
)


def run_here(capsys, *args):
    """The CLI in this process (fast): exit code, stdout, stderr."""
    from SARWorkbench.cli import main

    try:
        code = main([str(a) for a in args])
    except SystemExit as exit:  # argparse's own errors
        code = exit.code
    out, err = capsys.readouterr()
    return code, out, err


def wait_for(condition, timeout, step=0.05):
    """Poll condition() until it holds or timeout seconds pass; its last answer."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(step)
    return condition()


def sar_command(*args):
    return [sys.executable, "-m", "SARWorkbench", *map(str, args)]


def sar(*args, cwd=None, timeout=180, env=None):
    """Run `sar` in a child process; a hang fails the test instead of hanging it."""
    return subprocess.run(sar_command(*args), capture_output=True, encoding="utf-8", timeout=timeout, cwd=cwd,
                          env=env)


def sar_with_peak_memory(tmp_path, *args, timeout=180):
    """Run `sar` and return (CompletedProcess, its peak resident memory in MiB)."""
    report = tmp_path / "peak-kib.txt"
    run = subprocess.run([sys.executable, "-c", PEAK_WRAPPER, str(report), *sar_command(*args)],
                         capture_output=True, encoding="utf-8", timeout=timeout)
    return run, int(report.read_text(encoding="utf-8")) / 1024


def one_line_error(run, code):
    """The one line a failed run printed, after checking its exit code and that it is alone."""
    assert run.returncode == code, (run.returncode, run.stdout, run.stderr)
    assert "Traceback" not in run.stderr and "Warning:" not in run.stderr, run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, run.stderr
    return lines[0]


def warnings_of(run):
    return [line for line in run.stderr.splitlines() if line.startswith("warning: ")]


#: Files up to this size are compared by the hash of their content.
HASHED_BYTES = 64 << 20


def snapshot(folder):
    """Every entry under a folder (hidden ones too): a regular file by its content's hash, a link
    by where it points, anything else by its kind. Two equal snapshots: a byte-identical folder."""
    folder = Path(folder)
    out = {}
    for root, dirs, files in os.walk(folder, followlinks=False):
        for name in dirs + files:
            path = Path(root) / name
            info = path.lstat()
            key = str(path.relative_to(folder))
            if stat.S_ISLNK(info.st_mode):
                out[key] = ("link", os.readlink(path))
            elif stat.S_ISREG(info.st_mode) and info.st_size > HASHED_BYTES:
                # the huge sparse files of the memory tests: any write changes size, time or inode
                with open(path, "rb") as stream:
                    head = hashlib.sha256(stream.read(1 << 20)).hexdigest()
                out[key] = ("large file", head, info.st_size, info.st_mtime_ns, info.st_ino)
            elif stat.S_ISREG(info.st_mode):
                with open(path, "rb") as stream:
                    out[key] = ("file", hashlib.sha256(stream.read()).hexdigest(), info.st_size)
            elif stat.S_ISDIR(info.st_mode):
                out[key] = ("dir",)
            else:
                out[key] = ("special", stat.S_IFMT(info.st_mode))
    return out


def temp_files(folder):
    """Temporary files of an atomic write left anywhere under a folder."""
    return sorted(str(p) for p in Path(folder).rglob(".*.tmp"))


def textured_box(folder, obj="a.obj", mtl="m.mtl", texture="tex.png", mtl_line=None, texture_line=None):
    """A 100 x 50 x 30 box OBJ with an MTL and a PNG texture in ``folder``; returns the OBJ."""
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    if texture:
        checker = (np.indices((8, 8)).sum(0) % 2 * 255).astype(np.uint8)
        Image.fromarray(checker).convert("RGB").save(folder / texture)
    corners = [(x, y, z) for x in (0, 100) for y in (0, 50) for z in (0, 30)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    lines = [mtl_line or f"mtllib {mtl}", "o box", "usemtl wood"]
    lines += [f"v {x} {y} {z}" for x, y, z in corners]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    for a, b, c, d in quads:
        lines += [f"f {a + 1}/1 {b + 1}/2 {c + 1}/3", f"f {a + 1}/1 {c + 1}/3 {d + 1}/4"]
    (folder / obj).write_text("\n".join(lines) + "\n")
    if mtl:
        (folder / mtl).write_text(f"newmtl wood\nKd 1 1 1\n{texture_line or f'map_Kd {texture}'}\n")
    return folder / obj


def deflate_zeros(size, chunk=1 << 24):
    """A raw deflate stream of ``size`` zero bytes, built in a second: deflate restarts after a
    full flush, so each flushed block of zeros compresses to the same bytes and is repeated."""
    assert size % chunk == 0
    compressor = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = compressor.compress(bytes(chunk)) + compressor.flush(zlib.Z_FULL_FLUSH)
    return block * (size // chunk) + compressor.flush()


def zip_bytes(members):
    """A zip archive of (name, deflated data, size, crc) written by hand (as a bomb builder would,
    without unpacking anything)."""
    local, central, offset = [], [], 0
    for name, data, size, crc in members:
        name = name.encode()
        header = struct.pack("<IHHHHHIIIHH", 0x04034B50, 20, 0, 8, 0, 0, crc, len(data), size, len(name), 0)
        local.append(header + name + data)
        central.append(struct.pack("<IHHHHHHIIIHHHHHII", 0x02014B50, 20, 20, 0, 8, 0, 0, crc, len(data),
                                   size, len(name), 0, 0, 0, 0, 0, offset) + name)
        offset += len(header) + len(name) + len(data)
    directory = b"".join(central)
    end = struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, len(members), len(members), len(directory), offset, 0)
    return b"".join(local) + directory + end


def zeros_crc(size, chunk=1 << 24):
    crc, block = 0, bytes(chunk)
    for _ in range(size // chunk):
        crc = zlib.crc32(block, crc)
    return crc


RELS = (b'<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/'
        b'package/2006/relationships"><Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://'
        b'schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')


def zip_bomb_3mf(size):
    """A 3MF-shaped zip whose model part unpacks to ``size`` zero bytes (a multiple of 16 MiB),
    about size / 1000 bytes long."""
    rels = zlib.compressobj(9, zlib.DEFLATED, -15)
    rels = rels.compress(RELS) + rels.flush()
    return zip_bytes([("_rels/.rels", rels, len(RELS), zlib.crc32(RELS)),
                      ("3D/3dmodel.model", deflate_zeros(size), size, zeros_crc(size))])



#: Each hostile case must hold within this address space (the issue's bar: 2 GiB and 60 s). The
#: time is measured by `make bench` (scripts/bench_reliability.py), not asserted here: a test
#: waits CASE_SECONDS only so that a hang fails it (these run in some 5-20 s on an idle machine).
CASE_ADDRESS_SPACE = 2 << 30
CASE_SECONDS = 600

#: Runs `sar` in a child under an address-space limit (bytes, first argument) and writes the
#: child's peak resident memory (KiB) to the file named second.
LIMITED_WRAPPER = (
    "import resource, subprocess, sys\n"
    "limit = int(sys.argv[1])\n"
    "def cap():\n"
    "    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))\n"
    "run = subprocess.run(sys.argv[3:], preexec_fn=cap)\n"
    "open(sys.argv[2], 'w').write(str(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss))\n"
    "sys.exit(run.returncode)\n"
)


def sar_bounded(tmp_path, *args, limit=CASE_ADDRESS_SPACE, timeout=CASE_SECONDS, cwd=None):
    """Run `sar` under the hostile cases' address-space bound (2 GiB: a run past it fails with
    a MemoryError), a hang failing the test; returns (CompletedProcess, peak resident MiB)."""
    report = tmp_path / "peak-kib.txt"
    run = subprocess.run([sys.executable, "-c", LIMITED_WRAPPER, str(int(limit)), str(report), *sar_command(*args)],
                         capture_output=True, encoding="utf-8", timeout=timeout, cwd=cwd)
    return run, int(report.read_text(encoding="utf-8")) / 1024


def cube_grid(count, size=10.0, gap=20.0):
    """(count, 12, 3, 3) float: the triangles of ``count`` disjoint cubes in a grid."""
    corners = np.array([(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)], float) * size
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    side = int(np.ceil(count ** (1 / 3)))
    place = np.indices((side,) * 3).reshape(3, -1).T[:count] * (size + gap)
    return corners[faces][None] + place[:, None, None, :]


def many_cubes_stl(path, count):
    """A binary STL of ``count`` disjoint cubes (50 bytes a triangle: 5 000 cubes are 3 MB)."""
    triangles = cube_grid(count).reshape(-1, 3, 3)
    record = np.zeros(len(triangles), [("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
    record["corners"] = triangles
    Path(path).write_bytes(b"many cubes".ljust(80) + np.uint32(len(triangles)).tobytes() + record.tobytes())
    return Path(path)


def many_usemtl_obj(path, count):
    """An OBJ of ``count`` cubes, each after a ``usemtl`` line of its own (and no MTL)."""
    triangles = cube_grid(count)
    lines = []
    for k, cube in enumerate(triangles):
        lines.append(f"usemtl m{k}")
        lines += [f"v {x:g} {y:g} {z:g}" for x, y, z in cube.reshape(-1, 3)]
        base = 36 * k
        lines += [f"f {base + 3 * t + 1} {base + 3 * t + 2} {base + 3 * t + 3}" for t in range(12)]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def many_items_3mf(path, count):
    """A 3MF of one cube object placed by ``count`` build items (tens of bytes each, zipped)."""
    cube = cube_grid(1)[0].reshape(-1, 3)
    points, faces = np.unique(cube, axis=0, return_inverse=True)
    faces = np.asarray(faces).reshape(-1, 3)
    vertices = "".join(f'<vertex x="{x:g}" y="{y:g}" z="{z:g}"/>' for x, y, z in points)
    triangles = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in faces)
    place = cube_grid(count)[:, 0, 0, :]
    items = "".join(f'<item objectid="1" transform="1 0 0 0 1 0 0 0 1 {x:g} {y:g} {z:g}"/>' for x, y, z in place)
    model = ('<?xml version="1.0" encoding="UTF-8"?><model unit="millimeter" xmlns="http://schemas.microsoft.com/'
             '3dmanufacturing/core/2015/02"><resources><object id="1" type="model"><mesh><vertices>'
             f'{vertices}</vertices><triangles>{triangles}</triangles></mesh></object></resources>'
             f'<build>{items}</build></model>').encode()
    import zipfile
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("_rels/.rels", RELS)
        archive.writestr("3D/3dmodel.model", model)
    return Path(path)


def many_primitives_glb(path, count):
    """A GLB of one mesh with ``count`` primitives, each a cube of its own accessors."""
    from SARWorkbench.io.glb import write_glb

    triangles = cube_grid(count).astype("<f4")
    binary = triangles.tobytes()
    per = 36 * 12
    tree = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "buffers": [{"byteLength": len(binary)}],
            "bufferViews": [{"buffer": 0, "byteOffset": k * per, "byteLength": per} for k in range(count)],
            "accessors": [{"bufferView": k, "componentType": 5126, "count": 36, "type": "VEC3",
                           "min": triangles[k].reshape(-1, 3).min(0).tolist(),
                           "max": triangles[k].reshape(-1, 3).max(0).tolist()} for k in range(count)],
            "meshes": [{"primitives": [{"attributes": {"POSITION": k}} for k in range(count)]}]}
    Path(path).write_bytes(write_glb(tree, binary))
    return Path(path)


def zeros_png(width, height):
    """PNG bytes of a black RGB image, compressed a row at a time (16000 x 11000 pixels: some
    530 KB that decode to 528 MB and more), never held whole."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    compressor = zlib.compressobj(9)
    row = bytes(1 + 3 * width)
    idat = b"".join(compressor.compress(row) for _ in range(height)) + compressor.flush()
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")
