"""What geardyn's written files say when read back: the JSON text of the results
(geardyn.io.json_text) and the marker of a record folder (geardyn.io.records)."""

from __future__ import annotations

import json
import math

import numpy as np

from geardyn.io.json_text import dumps
from geardyn.io.outputs import KIND_KEY, kind_of
from geardyn.io.records import MARKER, RecordFolder, is_record_folder


def test_json_text_is_indented_two_spaces_unless_asked_otherwise():
    payload = {"period": np.int64(2), "tle": [np.float64(-0.5), math.nan]}
    # one key or item per line, two spaces deep per level; NaN as null (strict JSON)
    assert dumps(payload) == '{\n  "period": 2,\n  "tle": [\n    -0.5,\n    null\n  ]\n}'
    assert dumps(payload, indent=None) == '{"period": 2, "tle": [-0.5, null]}'
    assert dumps(payload, indent=4).startswith('{\n    "period": 2,')


def test_report_data_written_as_json_text_is_known_again(tmp_path):
    path = tmp_path / "results.json"
    path.write_text(dumps({KIND_KEY: "report data", "meta": {"quick": True}}), encoding="utf-8")
    assert kind_of(path) == "report data"


def test_a_record_folder_marker_holds_the_studys_fingerprint_and_description(tmp_path):
    description = {"study": "readings", "quick": True, "groups": ["Table 9"]}
    RecordFolder(tmp_path / "s.chunks", description)
    marker = json.loads((tmp_path / "s.chunks" / MARKER).read_text(encoding="utf-8"))
    # the description says, to whoever opens the folder, which study its records belong to
    assert marker["description"] == description
    assert isinstance(marker["fingerprint"], str) and is_record_folder(tmp_path / "s.chunks")
