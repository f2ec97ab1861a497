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

