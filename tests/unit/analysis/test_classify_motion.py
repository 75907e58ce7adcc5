"""``motion``'s defaults: a label names disengagement and tooth back contact only when the
caller says the sampled motion showed them (paper 4.3: "period-1" for a motion in
permanent surface contact)."""

from __future__ import annotations

from geardyn.analysis.classify import motion
from geardyn.dynamics.codes import Status


def test_no_flags_given_means_neither_disengagement_nor_back_contact():
    assert motion(Status.OK, 1) == "period-1"
    assert motion(Status.OK, None, 0.5) == "chaotic"
    assert motion(Status.OK, 2, None, True) == "period-2 with disengagement"
