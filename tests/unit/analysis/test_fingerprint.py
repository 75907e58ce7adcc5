"""The fingerprint of a piece of work (``analysis.fingerprint``), shared by the sweep store
and the record folder.

Known answers: the fingerprint is a function of the description's content only (not of key
order); it is the sha256 of the sorted JSON, pinned to a value computed by hand with
hashlib, so that stores written before stay resumable; a marker gives its fingerprint back
only from a real folder whose file holds a string under the keys asked for."""

from __future__ import annotations

import json

from geardyn.analysis.fingerprint import fingerprint, marked_fingerprint

DESCRIPTION = {"model": "impact", "vary": "omega", "values": [1.0, 1.1, 1.2, 1.3], "periods": [10, 5]}


def test_fingerprint_depends_on_content_not_on_key_order():
    reordered = dict(reversed(list(DESCRIPTION.items())))
    assert fingerprint(reordered) == fingerprint(DESCRIPTION)
    assert fingerprint({**DESCRIPTION, "values": [1.0, 1.1, 1.2, 1.31]}) != fingerprint(DESCRIPTION)
    assert len(fingerprint(DESCRIPTION)) == 64                     # sha256, hex


def test_fingerprint_is_the_sha256_of_the_sorted_json():
    """hashlib.sha256(b'{"quick": true, "study": "readings"}').hexdigest(), by hand."""
    assert fingerprint({"study": "readings", "quick": True}) == \
        "2641321ea9bec09edd52de4f09c1db40fff8109462b0a0c41bbdbf5c204f7fea"


def test_a_marker_gives_its_fingerprint_only_from_a_real_folder(tmp_path):
    folder = tmp_path / "store"
    folder.mkdir()
    assert marked_fingerprint(folder, "m.json", "fingerprint") is None                  # no marker
    (folder / "m.json").write_text(json.dumps({"attributes": {"fingerprint": "abc"}}))
    assert marked_fingerprint(folder, "m.json", "attributes", "fingerprint") == "abc"
    assert marked_fingerprint(folder, "m.json", "fingerprint") is None                  # not at the top
    assert marked_fingerprint(folder, "m.json", "attributes", "fingerprint", "more") is None
    link = tmp_path / "link"
    link.symlink_to(folder, target_is_directory=True)
    assert marked_fingerprint(link, "m.json", "attributes", "fingerprint") is None
