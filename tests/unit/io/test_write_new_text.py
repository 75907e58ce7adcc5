"""A new text file only (geardyn.io.files.write_new_text): never over one of the user's, and
never into something that is not a folder; refusals are ``InvalidParameter`` of the
caller's option.

Reference: its contract (the file is UTF-8, created exclusively; an existing file is left
byte for byte as it was).
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from geardyn.io.files import write_new_text
from geardyn.physics.errors import InvalidParameter

TEXT = "speed 1000 r/min\nmu \u03bc = 0.034, 54.39 N \u2248 Table 2\n"


def test_a_new_file_is_written_in_utf8(tmp_path):
    path = tmp_path / "table.csv"
    assert write_new_text(path, TEXT) == path
    assert path.read_bytes() == TEXT.encode("utf-8")
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]          # nothing beside it


def test_the_file_is_utf8_whatever_the_locale(tmp_path):
    """Under an ASCII locale (C, without Python's UTF-8 mode or locale coercion) too."""
    path = tmp_path / "ascii_locale.txt"
    env = os.environ | {"LC_ALL": "C", "PYTHONCOERCECLOCALE": "0", "PYTHONUTF8": "0"}
    code = f"from pathlib import Path; from geardyn.io.files import write_new_text; write_new_text(Path({str(path)!a}), {TEXT!a})"
    subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True)
    assert path.read_bytes() == TEXT.encode("utf-8")


def test_an_empty_text_makes_an_empty_file(tmp_path):
    write_new_text(tmp_path / "empty.txt", "")
    assert (tmp_path / "empty.txt").read_bytes() == b""


def test_an_existing_file_is_refused_and_left_untouched(tmp_path):
    path = tmp_path / "mine.csv"
    path.write_bytes(b"the user's own data\n")
    os.utime(path, (1_000_000_000, 1_000_000_000))
    with pytest.raises(InvalidParameter) as info:
        write_new_text(path, TEXT, option="stages")
    assert info.value.field == "stages"
    assert "exists" in str(info.value) and str(path) in str(info.value)
    assert path.read_bytes() == b"the user's own data\n"
    assert path.stat().st_mtime == 1_000_000_000
    assert [p.name for p in tmp_path.iterdir()] == ["mine.csv"]


def test_an_existing_folder_of_that_name_is_refused(tmp_path):
    (tmp_path / "out.csv").mkdir()
    with pytest.raises(InvalidParameter):
        write_new_text(tmp_path / "out.csv", TEXT)
    assert list((tmp_path / "out.csv").iterdir()) == []


def test_a_name_the_system_refuses_is_not_said_to_exist(tmp_path):
    path = tmp_path / ("n" * 300 + ".csv")                 # longer than a file name may be
    with pytest.raises(Exception) as info:
        write_new_text(path, TEXT)
    assert "exists" not in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_the_option_named_by_default_is_path(tmp_path):
    path = tmp_path / "a.txt"
    write_new_text(path, "first")
    with pytest.raises(InvalidParameter) as info:
        write_new_text(path, "second")
    assert info.value.field == "path" and path.read_text() == "first"


@pytest.mark.parametrize("parent", ["missing", "a_file"])
def test_a_parent_that_is_not_a_folder_is_refused(tmp_path, parent):
    (tmp_path / "a_file").write_text("not a folder")
    path = tmp_path / parent / "table.csv"
    with pytest.raises(InvalidParameter) as info:
        write_new_text(path, TEXT, option="out")
    assert info.value.field == "out"
    assert "is not a folder" in str(info.value) and str(path.parent) in str(info.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]
    assert (tmp_path / "a_file").read_text() == "not a folder"
