"""The resumable record folder of the readings study (geardyn.io.records): finished records
come back after a restart, a folder of another study or of the user's is refused and never
touched, a damaged record is one clear error, and only record folders are removed."""

from __future__ import annotations

import json

import pytest

from geardyn.io.records import (
    MARKER,
    RecordFolder,
    is_record_folder,
    key_of,
    remove_record_folder,
)
from geardyn.physics.errors import InvalidParameter


def test_records_survive_a_restart_with_the_same_study(tmp_path):
    folder = RecordFolder(tmp_path / "s.chunks", {"study": "readings", "quick": True})
    key = key_of({"boundary_law": "rebound"})
    assert folder.get(key) is None
    folder.put(key, {"scores": {"Table 9": [1, 4]}})
    again = RecordFolder(tmp_path / "s.chunks", {"quick": True, "study": "readings"})      # order-free
    assert again.get(key) == {"scores": {"Table 9": [1, 4]}}
    assert key_of({"a": 1, "b": None}) == key_of({"b": None, "a": 1}) != key_of({"a": 2, "b": None})


def test_another_study_or_a_foreign_folder_is_refused_and_left_alone(tmp_path):
    RecordFolder(tmp_path / "s.chunks", {"quick": True})
    with pytest.raises(InvalidParameter, match="different study"):
        RecordFolder(tmp_path / "s.chunks", {"quick": False})
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(InvalidParameter, match="not a folder of geardyn's records"):
        RecordFolder(mine, {"quick": True})
    remove_record_folder(mine)
    assert (mine / "notes.txt").read_text() == "keep" and not is_record_folder(mine)
    remove_record_folder(tmp_path / "s.chunks")
    assert not (tmp_path / "s.chunks").exists()


def test_a_damaged_record_or_marker_is_one_clear_error(tmp_path):
    folder = RecordFolder(tmp_path / "s.chunks", {"quick": True})
    (tmp_path / "s.chunks" / "abc.json").write_text("{truncated")
    with pytest.raises(InvalidParameter, match="cannot be read.*remove"):
        folder.get("abc")
    (tmp_path / "s.chunks" / MARKER).write_text("garbage")
    assert not is_record_folder(tmp_path / "s.chunks")


def test_keys_and_the_folder_fingerprint_are_the_leading_digits_of_the_sha256(tmp_path):
    """The sha256 of the sorted JSON (test_fingerprint.py), its first 20 hex digits, so that
    record folders written before stay resumable."""
    assert key_of({"study": "readings", "quick": True}) == "2641321ea9bec09edd52"
    RecordFolder(tmp_path / "s.chunks", {"study": "readings", "quick": True})
    assert json.loads((tmp_path / "s.chunks" / MARKER).read_text())["fingerprint"] == "2641321ea9bec09edd52"
