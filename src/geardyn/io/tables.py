"""Tables of numbers as CSV (``--out FILE.csv`` of the commands that print tables).

The first line is a comment that marks the file as geardyn's (``# geardyn_kind=table``,
read back by :func:`geardyn.io.outputs.kind_of`, so that ``--overwrite`` replaces only
geardyn's tables), then a header of column names with their units as suffixes (as the
JSON keys have them), then one line per row. ``pandas.read_csv(path, comment="#")`` or
``numpy.genfromtxt(path, delimiter=",", names=True, skip_header=1)`` read it.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from geardyn.io.files import write_text_atomic
from geardyn.io.outputs import TABLE_MARK


def write_csv(path: str | Path, rows: list[dict]) -> Path:
    """Write ``rows`` (dicts with the same keys, in the order of the first) atomically."""
    buf = io.StringIO()
    buf.write(f"# {TABLE_MARK}\n")
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]) if rows else [], lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return write_text_atomic(path, buf.getvalue())
