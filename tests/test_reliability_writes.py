"""Writes lose nothing of the user's: the sweep of killed writers' temporaries removes only what
this tool recorded, and an output of several files is written whole or not at all."""

import os
import time

import pytest

from .hostile import one_line_error, sar, snapshot, temp_files, textured_box

#: Hidden files of a user's that end in .tmp, as a sweep by name pattern deleted them.
USER_HIDDEN_TMP = (".notes.draft_v2.tmp", ".db.20241224.tmp", ".report.final_v3.tmp", ".x.abcdefgh.tmp",
                   ".sar-0123abcd-1.tmp")


def test_the_sweep_never_removes_a_users_hidden_files(tmp_path):
    """Files named like temporaries, two days old, in the output folder: all stay."""
    source = textured_box(tmp_path / "in")
    out = tmp_path / "out"
    out.mkdir()
    two_days_ago = time.time() - 2 * 86400
    for name in USER_HIDDEN_TMP:
        (out / name).write_bytes(b"the user's own " + name.encode())
        os.utime(out / name, (two_days_ago,) * 2)
    before = snapshot(out)
    for output in ("x.stl", "x.obj"):
        run = sar("resize", source, "-o", out / output, "--width", 150)
        assert run.returncode == 0, run.stderr
    after = snapshot(out)
    assert {k: after[k] for k in before} == before
    assert sorted(after) == sorted([*before, "x.stl", "x.obj", "x.mtl", "x_wood.png"])


@pytest.mark.parametrize("clash", ["mtl is a folder", "texture is a folder"])
def test_a_multi_file_write_that_fails_changes_nothing(tmp_path, clash):
    """The output's MTL (or texture) name is a folder: exit 2, and the user's file that the
    texture (or MTL) would have replaced is still theirs."""
    source = textured_box(tmp_path / "in")
    out = tmp_path / "out"
    out.mkdir()
    (out / "wide_wood.png").write_bytes(b"the user's picture")
    (out / "wide.mtl").write_bytes(b"the user's materials")
    blocked = out / ("wide.mtl" if clash == "mtl is a folder" else "wide_wood.png")
    blocked.unlink()
    blocked.mkdir()
    (blocked / "inside.txt").write_text("keep")
    before = snapshot(out)
    run = sar("resize", source, "-o", out / "wide.obj", "--width", 150)
    message = one_line_error(run, 2)
    assert blocked.name in message and "folder" in message, message
    assert snapshot(out) == before and not temp_files(out)


def test_a_rename_that_fails_midway_puts_the_replaced_files_back(tmp_path, monkeypatch):
    """The last rename fails (after the first succeeded): the first file is as it was."""
    from SARWorkbench.io import FileError, atomic
    from SARWorkbench.io.atomic import atomic_write_all

    first, second = tmp_path / "a.png", tmp_path / "a.obj"
    first.write_bytes(b"old picture")
    real_replace = os.replace

    def replace(source, target):
        if str(target) == str(second):
            raise PermissionError(13, "Permission denied")
        real_replace(source, target)

    monkeypatch.setattr(atomic.os, "replace", replace)
    with pytest.raises(FileError, match="cannot write .*a.obj: Permission denied"):
        atomic_write_all({first: b"new picture", second: b"new model"})
    assert first.read_bytes() == b"old picture" and not second.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]


def test_two_files_of_one_output_that_are_one_file_are_refused(tmp_path):
    from SARWorkbench.io import FileError
    from SARWorkbench.io.atomic import atomic_write_all

    (tmp_path / "a.mtl").write_bytes(b"mine")
    (tmp_path / "b.png").symlink_to("a.mtl")
    with pytest.raises(FileError, match="same file as"):
        atomic_write_all({tmp_path / "a.mtl": b"x", tmp_path / "b.png": b"y"})
    assert (tmp_path / "a.mtl").read_bytes() == b"mine"


def test_an_output_name_too_long_for_a_file_system_is_bad_input(tmp_path):
    source = textured_box(tmp_path / "in")
    out = tmp_path / "out"
    out.mkdir()
    for name in ("n" * 252 + ".stl", "é" * 130 + ".stl", "n" * 250 + ".obj"):
        run = sar("resize", source, "-o", out / name, "--width", 150)
        assert "longer than 255 bytes" in one_line_error(run, 2), name
        assert not list(out.iterdir())
