"""The words of the mesh-stiffness Dataset (geardyn.io.datasets.stiffness_dataset) that a
user reads in ncdump, in xarray's repr and on plot axes: its ``title`` and the
``long_name`` of every variable.

References: the CF conventions 1.10 (section 2.6.2 title, 3.2 long_name: a descriptive
name, shown as it is written); docs/model.md 2 ("Positions s on the line of action are
measured from N1": the point N1, written with a capital N); the title of every Dataset of
geardyn begins with the package's name as it is spelled, "geardyn" (the friction profile's:
"geardyn time-varying friction coefficient"). A long name is sentence-case English: no
word shouted in capitals but the abbreviations below, the names of points and NaN written
as the docs write them.
"""

from __future__ import annotations

import re

import pytest

from geardyn.io.datasets import friction_dataset, stiffness_dataset
from geardyn.physics.friction import friction_along_engagement
from geardyn.physics.mesh_stiffness import mesh_stiffness

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

SAMPLES = 16
#: Words a long name may write in capitals (abbreviations); NaN in its usual mixed case.
ABBREVIATIONS = {"NaN"}
#: Names written in a fixed case wherever they occur: the points of the line of action
#: (docs/model.md 2) and "not a number".
FIXED_CASE = ("N1", "N2", "NaN")


@pytest.fixture(scope="module")
def ds(pair):
    return stiffness_dataset(mesh_stiffness(pair, samples=SAMPLES), pair, samples=SAMPLES)


def _problems(text: str) -> list[str]:
    """What is wrong with one long name: a shouted word (two or more capitals, not an
    abbreviation), or a fixed-case name written in another case."""
    bad = [w for w in re.findall(r"[A-Za-z]+", text) if len(w) > 1 and not w[1:].islower() and w not in ABBREVIATIONS]
    bad += [f"{word!r} as {m!r}" for word in FIXED_CASE
            for m in re.findall(rf"\b{word}\b", text, flags=re.IGNORECASE) if m != word]
    return bad


def test_the_check_finds_shouted_words_and_lower_case_names():
    assert _problems("contact position on the line of action from N1 (NaN out of contact)") == []
    assert _problems("SERIES STIFFNESS OF EACH TOOTH PAIR") != []
    assert _problems("contact position from n1 (nan out of contact)") == ["'N1' as 'n1'", "'NaN' as 'nan'"]


@pytest.mark.parametrize("name", ["k", "pair_stiffness", "component_stiffness", "load_share", "cross_compliance",
                                  "position", "phase"])
def test_every_long_name_is_sentence_case(ds, name):
    text = ds[name].attrs["long_name"]
    assert text and _problems(text) == [], f"{name}: {text!r}"


def test_the_position_is_measured_from_the_point_n1_and_is_nan_out_of_contact(ds):
    """The long name says where positions start (N1, docs/model.md 2) and what a pair out of
    contact holds (NaN), in the case the docs write them."""
    text = ds["position"].attrs["long_name"]
    assert "from N1" in text and "NaN out of contact" in text
    assert ds["position"].attrs["units"] == "m"


def test_the_title_names_the_package_and_the_quantity(ds, pair):
    """'geardyn' as the package is spelled, then a lower-case description of the quantity,
    in the same form as the friction profile's title."""
    title = ds.attrs["title"]
    assert title.startswith("geardyn ") and "mesh stiffness" in title
    assert title == title.lower()
    friction = friction_dataset(friction_along_engagement(pair, samples=SAMPLES), pair).attrs["title"]
    assert friction.split()[:2] == title.split()[:2] == ["geardyn", "time-varying"]
