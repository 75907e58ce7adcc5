"""Atomic zarr writing (geardyn.io.files.write_zarr): a format-2 store, an earlier result
moved aside only under a name the next claim recognises as a leftover, and kept when the
new result cannot be renamed into place."""

from __future__ import annotations

import os
import shutil

import numpy as np
import pytest
import xarray as xr

from geardyn.io.files import write_zarr
from geardyn.io.outputs import Target, claim


def _dataset(fill: float = 0.0) -> xr.Dataset:
    return xr.Dataset({"a": ("x", np.full(3, fill))}, coords={"x": [0, 1, 2], "name": ("x", ["p", "q", "r"])},
                      attrs={"geardyn_kind": "sweep"})


def _a(path) -> np.ndarray:
    with xr.open_zarr(path) as ds:
        return ds["a"].values


def test_the_store_is_zarr_format_2_consolidated(tmp_path):
    import zarr

    path = write_zarr(_dataset(), tmp_path / "s.zarr")
    # format 2 (the docstring: every dtype of ours, text coordinates too, has a specification
    # there): .zgroup / .zattrs / .zmetadata, not format 3's zarr.json
    assert zarr.open_group(path, mode="r").metadata.zarr_format == 2
    assert (path / ".zgroup").is_file() and (path / ".zmetadata").is_file()
    assert not (path / "zarr.json").exists()
    with xr.open_zarr(path) as ds:
        assert list(ds["name"].values) == ["p", "q", "r"] and ds.attrs["geardyn_kind"] == "sweep"


def test_a_kill_before_the_old_result_is_removed_leaves_only_what_the_next_claim_removes(tmp_path, monkeypatch):
    path = write_zarr(_dataset(), tmp_path / "s.zarr")
    with monkeypatch.context() as m:
        m.setattr(shutil, "rmtree", lambda *a, **k: None)   # the process dies before its clean-up
        write_zarr(_dataset(1.0), path)
    np.testing.assert_array_equal(_a(path), 1.0)
    assert len(list(tmp_path.iterdir())) == 2               # the new result and the old one set aside
    with claim(Target(path, "sweep"), overwrite=True):      # the next run: leftovers are ours, removed
        pass
    assert [p.name for p in tmp_path.iterdir()] == ["s.zarr"]


def _failing_final_rename(monkeypatch, path):
    """os.replace fails when the new store is renamed to ``path`` (a full disk, a lost mount)."""
    real = os.replace

    def replace(src, dst):
        if str(dst) == str(path) and str(src).endswith(".part"):
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", replace)


def test_a_failed_rename_keeps_the_earlier_result(tmp_path, monkeypatch):
    path = write_zarr(_dataset(), tmp_path / "s.zarr")
    _failing_final_rename(monkeypatch, path)
    with pytest.raises(OSError) as info:
        write_zarr(_dataset(1.0), path)
    assert info.value.filename == str(path) and info.value.errno == 28
    monkeypatch.undo()
    np.testing.assert_array_equal(_a(path), 0.0)            # the earlier result is back, whole
    assert [p.name for p in tmp_path.iterdir()] == ["s.zarr"]


def test_a_failed_rename_without_an_earlier_result_leaves_nothing(tmp_path, monkeypatch):
    path = tmp_path / "s.zarr"
    _failing_final_rename(monkeypatch, path)
    with pytest.raises(OSError) as info:
        write_zarr(_dataset(), path)
    assert info.value.filename == str(path)
    assert list(tmp_path.iterdir()) == []
