"""The impacts of a pair at the calibrated contact law (geardyn.parameters.impacts):
``impact_table`` (Table 2, by the energy or the impulse method) and ``switching_cycle``
(Tables 3-5).

References: the paper's Table 2 (src/geardyn/parameters/published.toml): its first row, the
energy method's 54.39 N and the impulse method's 11.84 us at 1 m/s, are what the
calibration fits, so any law and reading of K calibrated on it gives them back; the other
rows are predictions (tests/unit/parameters/test_calibration.py: energy forces within
0.01 %, impulse durations within 0.08 %). The energy method's closed form: the peak grows
as v^(2n/(n+1)) at a given law, and the teeth leave at v+ = e v-; the impulse method's
Hertz contact is elastic (v+ = v-). The calibrated restitutions of Table 1
(test_calibration.py): 0.95498 (LN, K of the pair), 0.95599 (HC, pair), 0.55499 (LN, mesh);
the impulse coefficient 1.4848e9 N/m^1.5. Table 3: the double-tooth stage lasts 1700 us at
1000 r/min.
"""

from __future__ import annotations

import json

import pytest

from geardyn.parameters.calibration import calibrate, table2_contact_stiffness
from geardyn.parameters.impacts import impact_table, switching_cycle
from geardyn.parameters.published import published
from geardyn.physics.contact import (
    EXPONENTS,
    ContactStiffness,
    HysteresisLaw,
    palmgren_coefficient,
)
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.impact import energy_impact
from geardyn.physics.operating import OperatingPoint
from geardyn.physics.switching import SwitchingReading, switching_impacts

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

TABLE2 = published()["table2"]
VELOCITIES = TABLE2["velocity_m_per_s"]            # 1, 2, 3, 4 m/s


# --- the energy method ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def energy(pair):
    return impact_table(pair, "energy", VELOCITIES)


def test_the_energy_method_gives_table2s_calibrated_row_and_predicts_the_others(energy):
    forces = [r.peak_force for r in energy.results]
    assert forces[0] == pytest.approx(54.39, rel=1e-9)                 # the calibration target
    assert forces[1:] == pytest.approx(TABLE2["energy_peak_force_N"][1:], rel=2e-4)


def test_the_energy_peak_grows_as_v_to_2n_over_n_plus_1_and_the_teeth_leave_at_e_v(energy):
    n = energy.settings["exponent"]
    assert n == EXPONENTS["line"] == pytest.approx(10.0 / 9.0)
    first = energy.results[0]
    for v, r in zip(VELOCITIES, energy.results):
        assert r.velocity_in == v
        assert r.peak_force == pytest.approx(first.peak_force * v ** (2 * n / (n + 1)), rel=1e-12)
        assert r.velocity_out == pytest.approx(energy.settings["restitution"] * v, rel=1e-12)


def test_the_energy_settings_say_the_law_and_where_k_came_from(pair, energy):
    assert energy.method == "energy" and energy.histories == {}
    assert energy.settings == {"method": "energy", "restitution": pytest.approx(0.95498, abs=1e-5),
                               "law": "lankarani-nikravesh", "exponent": EXPONENTS["line"],
                               "contact_stiffness": table2_contact_stiffness(pair, ContactStiffness.PAIR),
                               "contact_stiffness_source": "pair", "integrated": False}
    assert energy.mass == pair.equivalent_mass


def test_the_record_has_one_row_per_velocity_and_one_rows_numbers_on_top(energy, pair):
    record = energy.record()
    assert record["rows"] == [r.record() for r in energy.results]
    assert record["equivalent_mass_kg"] == pair.equivalent_mass
    assert "peak_force_N" not in record                   # several rows: none on top
    assert json.loads(json.dumps(record)) == record
    (row,) = (single := impact_table(pair, "energy", [1.0]).record())["rows"]
    assert {k: single[k] for k in row} == row and single["peak_force_N"] == pytest.approx(54.39, rel=1e-9)
    assert single["method"] == "energy" and single["contact_stiffness_source"] == "pair"


@pytest.mark.parametrize("law, stiffness, e", [
    (HysteresisLaw.HUNT_CROSSLEY, None, 0.95599),
    (None, ContactStiffness.MESH, 0.55499),
])
def test_any_law_and_reading_calibrated_on_table2_gives_its_first_row_back(pair, law, stiffness, e):
    table = impact_table(pair, "energy", [1.0], law=law, stiffness=stiffness)
    assert table.settings["restitution"] == pytest.approx(e, abs=1e-5)
    assert table.settings["law"] == (law or HysteresisLaw.LANKARANI_NIKRAVESH).value
    assert table.settings["contact_stiffness_source"] == (stiffness or ContactStiffness.PAIR).value
    assert table.results[0].peak_force == pytest.approx(54.39, rel=1e-9)


def test_palmgrens_coefficient_uses_the_restitution_calibrated_with_the_mesh_reading(pair):
    table = impact_table(pair, "energy", [1.0], stiffness=ContactStiffness.PALMGREN)
    n = EXPONENTS["line"]
    assert table.settings["contact_stiffness"] == palmgren_coefficient(pair, n)
    assert table.settings["restitution"] == calibrate(pair, stiffness=ContactStiffness.MESH).restitution
    assert table.settings["contact_stiffness_source"] == "palmgren"
    # Palmgren's coefficient is one of line contact: not for the point-contact exponent
    with pytest.raises(InvalidParameter) as info:
        impact_table(pair, "energy", [1.0], stiffness=ContactStiffness.PALMGREN, exponent="point")
    assert info.value.field == "exponent"


def test_a_given_restitution_and_exponent_are_used(pair):
    table = impact_table(pair, "energy", [2.0], restitution=0.7, exponent="point")
    assert table.settings["restitution"] == 0.7 and table.settings["exponent"] == 1.5
    assert table.results[0].velocity_out == pytest.approx(1.4, rel=1e-12)
    with pytest.raises(InvalidParameter):
        impact_table(pair, "energy", [1.0], restitution=1.5)


def test_integrating_the_law_keeps_the_histories_and_agrees_with_the_closed_form(pair, energy):
    table = impact_table(pair, "energy", [1.0, 2.0], integrate=True)
    assert list(table.histories) == ["1 m/s", "2 m/s"]
    assert table.settings["integrated"] is True
    assert table.results == [h.result for h in table.histories.values()]
    for r, closed in zip(table.results, energy.results):
        assert r.peak_force == pytest.approx(closed.peak_force, rel=5e-3)
    # the histories alone, the closed form's results
    kept = impact_table(pair, "energy", [1.0], histories=True)
    assert list(kept.histories) == ["1 m/s"] and kept.settings["integrated"] is False
    law = calibrate(pair).energy_law()
    assert kept.results[0] == energy_impact(law, pair.equivalent_mass, 1.0)


# --- the impulse method ---------------------------------------------------------------------


def test_the_impulse_method_gives_table2s_calibrated_duration_and_predicts_the_others(pair):
    table = impact_table(pair, "impulse", VELOCITIES)
    durations = [r.duration for r in table.results]
    assert durations[0] == pytest.approx(11.84e-6, rel=1e-9)          # the calibration target
    assert [d * 1e6 for d in durations[1:]] == pytest.approx(TABLE2["impulse_duration_us"][1:], rel=1e-3)
    assert table.settings == {"method": "impulse", "contact_stiffness": pytest.approx(1.4848e9, rel=1e-4),
                              "exponent": 1.5}
    assert table.settings["contact_stiffness"] == calibrate(pair).impulse_stiffness
    for v, r in zip(VELOCITIES, table.results):
        assert r.velocity_out == r.velocity_in == v                  # elastic Hertz contact
    assert table.histories == {} and table.mass == pair.equivalent_mass


def test_the_impulse_histories_are_those_of_its_elastic_hertz_contact(pair):
    table = impact_table(pair, "impulse", [1.0], histories=True)
    ((label, history),) = table.histories.items()
    assert label == "1 m/s (elastic Hertz contact of the impulse method)"
    # the integrated elastic contact lasts what the closed form says
    assert history.result.duration == pytest.approx(table.results[0].duration, rel=1e-3)
    assert history.result.velocity_out == pytest.approx(1.0, rel=1e-6)


# --- switching_cycle ------------------------------------------------------------------------


OP = OperatingPoint(1000.0, 800.0)


def test_the_switching_cycle_is_switching_impacts_at_the_calibrated_restitution(pair):
    cycle = switching_cycle(pair, OP)
    e = calibrate(pair, stiffness=ContactStiffness.MESH).restitution
    assert cycle.record()["restitution"] == e == pytest.approx(0.55499, abs=1e-5)
    assert cycle.record() == switching_impacts(pair, OP, e).record()
    stages = {s["name"]: s["duration_us"] for s in cycle.record()["stages"]}
    assert stages["double_mesh_in"] == pytest.approx(1700.0, abs=0.5)          # Table 3


def test_the_switching_cycle_passes_on_the_law_the_reading_of_k_and_of_the_peaks(pair):
    hc = switching_cycle(pair, OP, law=HysteresisLaw.HUNT_CROSSLEY)
    e_hc = calibrate(pair, HysteresisLaw.HUNT_CROSSLEY, ContactStiffness.MESH).restitution
    assert hc.record()["law"] == "hunt-crossley" and hc.record()["restitution"] == e_hc
    by_pair = switching_cycle(pair, OP, stiffness=ContactStiffness.PAIR)
    assert by_pair.record()["restitution"] == pytest.approx(0.95498, abs=1e-5)
    assert by_pair.record() == switching_impacts(pair, OP, by_pair.record()["restitution"],
                                                 stiffness=ContactStiffness.PAIR).record()
    pulse = switching_cycle(pair, OP, reading=SwitchingReading.PULSE, restitution=0.6)
    assert pulse.record()["reading"] == "pulse" and pulse.record()["restitution"] == 0.6
    assert pulse.record()["peak_force_N"] == pulse.record()["impact_force_N"]


def test_the_switching_forces_fall_as_one_over_the_speed_at_constant_power(pair):
    """Paper 3.5: at 800 W, four times the speed gives a quarter of the forces (within 1 %)."""
    slow = switching_cycle(pair, OP).record()["peak_force_N"]
    fast = switching_cycle(pair, OperatingPoint(4000.0, 800.0)).record()["peak_force_N"]
    for name in slow:
        assert fast[name] * 4.0 == pytest.approx(slow[name], rel=1e-2)
