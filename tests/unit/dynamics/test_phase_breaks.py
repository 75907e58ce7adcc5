"""The pieces of one mesh period (geardyn.dynamics.models.phase_breaks).

Reference (docs/model.md 3; geardyn.physics.meshing.MeshGeometry): the entering pair meshes in
at Mi at phase 0 and moves one base pitch p_b per period, the leaving pair one base pitch
ahead, so the entering pair passes the pitch point P at phase (P - Mi) / p_b and the leaving
pair at (P - Mi) / p_b - 1; the breaks are the phases of one period, 0, eps - 1, the
passages that fall inside (0, 1), and 1. By hand, with r = m z / 2, r_b = r cos a,
r_a = r + h_a m, P - Mi = sqrt(r_a2^2 - r_b2^2) - r_2 sin a (the gear's path of approach)
and p_b = pi m cos a.

- Table 1 (21 / 26 teeth, module 5 mm, 20 degrees, h_a = 1): P - Mi = 0.81 p_b, so the
  entering pair passes P inside the period, the leaving pair does not.
- The same pinion with a 100-tooth gear of addendum 1.2 m: the path of approach is
  1.099 p_b, longer than a base pitch: P lies in the upper double-tooth zone and only the
  leaving pair passes it inside the period, at 0.099.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from geardyn.dynamics.models import MeshExcitation, phase_breaks

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")


def _approach_over_pitch(pair) -> float:
    a, m = pair.pressure_angle, pair.module
    r2 = m * pair.gear.teeth / 2
    ra2, rb2 = r2 + pair.gear.addendum_factor * m, r2 * math.cos(a)
    return (math.sqrt(ra2**2 - rb2**2) - r2 * math.sin(a)) / (math.pi * m * math.cos(a))


def test_table1_breaks_hold_the_entering_pairs_pitch_passage(pair):
    pitch = _approach_over_pitch(pair)
    assert pitch == pytest.approx(0.8104, abs=1e-4)
    breaks = phase_breaks(MeshExcitation(pair=pair))
    assert breaks == pytest.approx([0.0, pair.contact_ratio - 1.0, pitch, 1.0], abs=1e-12)


def test_a_pitch_point_beyond_one_base_pitch_breaks_at_the_leaving_pairs_passage(pair):
    big = dataclasses.replace(pair, gear=dataclasses.replace(pair.gear, teeth=100, addendum_factor=1.2))
    pitch = _approach_over_pitch(big)
    assert pitch == pytest.approx(1.0986, abs=1e-4)
    breaks = phase_breaks(MeshExcitation(pair=big))
    assert breaks == pytest.approx([0.0, pitch - 1.0, big.contact_ratio - 1.0, 1.0], abs=1e-12)
    assert all(0.0 <= b <= 1.0 for b in breaks)                    # phases of one period
