"""The CF flag attributes of the integer codes (geardyn.dynamics.codes.flags).

Reference: the CF conventions, section 3.5 (Flags): ``flag_meanings`` is a blank-separated
list of words or phrases, one per value of ``flag_values``, the words of a phrase joined by
underscores; ``flags`` makes each code's label such a phrase (its words joined by single
underscores, nothing left over at either end). By hand from the labels: Outcome's "stick (chatter ended)" is the word
stick_chatter_ended, "enter meshing" enter_meshing; Contact's "tooth surface meshing"
tooth_surface_meshing; ImpactKind's "surface boundary" surface_boundary.
"""

from __future__ import annotations

import re

import pytest

from geardyn.dynamics.codes import Contact, ImpactKind, Outcome, Status, flags

EXPECTED = {
    Outcome: ([0, 1, 2, 3, 4], "rebound enter_meshing stick_chatter_ended pulse_in_contact pulse_while_disengaged"),
    Contact: ([0, 1, 2], "disengagement tooth_surface_meshing tooth_back_contact"),
    ImpactKind: ([0, 1, 2, 3, 4, 5],
                 "mesh_in double_to_single single_to_double mesh_out surface_boundary back_boundary"),
    Status: ([0, 1, 2, 3], "ok max_steps diverged step_underflow"),
}


@pytest.mark.parametrize("codes", list(EXPECTED), ids=lambda c: c.__name__)
def test_flag_meanings_are_one_cf_word_per_value(codes):
    values, meanings = EXPECTED[codes]
    attrs = flags(codes)
    assert attrs == {"flag_values": values, "flag_meanings": meanings}
    words = attrs["flag_meanings"].split(" ")
    assert len(words) == len(attrs["flag_values"])
    assert all(re.fullmatch(r"[0-9A-Za-z]+(_[0-9A-Za-z]+)*", w) for w in words), words
