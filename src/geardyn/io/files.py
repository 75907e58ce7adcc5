"""Writing files: atomically (a file appears under its name only once it is complete), or
as a new file only (never over one of the user's)."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from geardyn.physics.errors import InvalidParameter


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path: str | Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``.

    A crash or an exception inside ``write`` leaves no partial file under ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    os.chmod(tmp, 0o666 & ~_umask())
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from exc
    finally:
        tmp.unlink(missing_ok=True)
    return path


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) atomically."""
    return write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def write_new_text(path: Path, text: str, option: str = "path") -> Path:
    """Write ``text`` (UTF-8) to ``path``, which must not exist: a file that exists, or a
    parent that is not a folder, is ``InvalidParameter(option)``."""
    if not path.parent.is_dir():
        raise InvalidParameter(option, f"{path.parent} is not a folder")
    try:
        with path.open("x", encoding="utf-8") as f:
            f.write(text)
    except FileExistsError:
        raise InvalidParameter(option, f"{path} exists: geardyn writes a new file only, never over one (choose another name)") from None
    return path


def write_zarr(ds, path: str | Path) -> Path:
    """Write an xarray Dataset to a zarr directory (format 2: every dtype of ours has a
    specification there) atomically: into a temporary directory beside it, renamed into
    place; an older result there is moved aside first and removed once the new one is in
    place (a kill in between leaves only ``.part`` directories, which the next claim of
    the path removes)."""
    import shutil

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent))
    old = None
    try:
        ds.to_zarr(tmp, mode="w", zarr_format=2, consolidated=True)
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent))
            os.replace(path, old / path.name)
        try:
            os.replace(tmp, path)
        except OSError:
            if old is not None:
                os.replace(old / path.name, path)
            raise
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from exc
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    return path
