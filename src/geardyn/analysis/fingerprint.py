"""The fingerprint of a piece of work, and where a resumable store keeps it.

A resumable store (the sweep store, :mod:`geardyn.analysis.store`; the record folder,
:mod:`geardyn.io.records`) marks itself with the fingerprint of the work it holds, so that
it resumes that work and refuses any other. The fingerprint is the sha256 of a JSON-able
description of the work (keys sorted, a value JSON cannot hold by its ``str``): a function
of the description's content only, the same in every process and for every key order.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path


def fingerprint(description: dict) -> str:
    """The sha256 (64 hex digits) of a JSON-able description of a piece of work."""
    return hashlib.sha256(json.dumps(description, sort_keys=True, default=str).encode()).hexdigest()


def marked_fingerprint(folder: str | Path, marker: str, *keys: str) -> str | None:
    """The fingerprint that the JSON file ``marker`` of ``folder`` holds under the nested
    ``keys``, or None when ``folder`` is a symbolic link, has no such file, or the file does
    not hold a string there: then the folder is not a store made here and is never touched."""
    file = Path(folder) / marker
    if Path(folder).is_symlink() or not file.is_file():
        return None
    try:
        value = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    for key in keys:
        if not isinstance(value, dict):
            return None
        value = value.get(key)
    return value if isinstance(value, str) else None
