"""The JSON records of the physics results the command line prints: the mesh stiffness
(``MeshStiffness.record``), the friction coefficient (``FrictionProfile.record``) and the
meshing cycle (``MeshingCycle.record`` and its table rows ``stage_rows``).

References: every number of a record is the attribute it comes from, in the unit its key
names (us: 1e6 s); the Table 1 pair's mean mesh stiffness k_m 5.8425e8 N/m with the
coupling of adjacent teeth (tests/unit/parameters/test_at_operating_point.py); the coupling
leaves the single-zone stiffness unchanged (sources.md); mu vanishes at the pitch point
(no sliding); the seven stages of one engagement (paper Table 3) share 100 % of it, the
three meshing stages last (eps - 1) T + (2 - eps) T + (eps - 1) T = eps T with
T = 60 / (n z1); under the ``pulse`` reading the peak force is the impact's alone.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from geardyn.parameters.calibration import calibrate
from geardyn.physics.contact import ContactStiffness
from geardyn.physics.friction import friction_along_engagement
from geardyn.physics.mesh_stiffness import hertz_stiffness, mesh_stiffness
from geardyn.physics.operating import OperatingPoint
from geardyn.physics.switching import STAGES, SwitchingReading, switching_impacts

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

IMPACTS = ("mesh_in", "double_to_single", "single_to_double", "mesh_out")


# --- MeshStiffness.record -------------------------------------------------------------------


@pytest.fixture(scope="module")
def stiffness(pair):
    return {coupling: mesh_stiffness(pair, samples=40, coupling=coupling) for coupling in (True, False)}


def test_the_stiffness_record_holds_the_means_and_the_curve(pair, stiffness):
    ms = stiffness[True]
    record = ms.record()
    mean, double, single = ms.means
    assert record["coupling"] is True
    assert (record["mean_N_per_m"], record["double_zone_mean_N_per_m"], record["single_zone_mean_N_per_m"]) == (
        mean, double, single)
    assert record["double_zone_fraction"] == ms.double_zone_fraction
    assert record["hertz_N_per_m"] == ms.hertz == hertz_stiffness(pair)
    assert record["phase"] == ms.phase.tolist() and record["k_N_per_m"] == ms.total.tolist()
    assert len(record["phase"]) == 40
    assert record["min_N_per_m"] == min(record["k_N_per_m"]) and record["max_N_per_m"] == max(record["k_N_per_m"])
    assert json.loads(json.dumps(record)) == record


def test_the_stiffness_record_in_numbers(pair, stiffness):
    coupled, free = stiffness[True].record(), stiffness[False].record()
    assert coupled["mean_N_per_m"] == pytest.approx(5.8425e8, rel=1e-4)
    # two pairs are stiffer than one; the sampled curve lies between its extremes
    for r in (coupled, free):
        assert r["min_N_per_m"] <= r["single_zone_mean_N_per_m"] < r["mean_N_per_m"] < r["double_zone_mean_N_per_m"] <= r[
            "max_N_per_m"]
        eps1 = r["double_zone_fraction"]
        assert r["mean_N_per_m"] == pytest.approx(
            eps1 * r["double_zone_mean_N_per_m"] + (1 - eps1) * r["single_zone_mean_N_per_m"], rel=1e-9)
    # the coupling softens the double zone only
    assert free["coupling"] is False
    assert coupled["double_zone_mean_N_per_m"] < free["double_zone_mean_N_per_m"]
    assert coupled["single_zone_mean_N_per_m"] == pytest.approx(free["single_zone_mean_N_per_m"], rel=1e-12)


# --- FrictionProfile.record -----------------------------------------------------------------


@pytest.fixture(scope="module")
def friction(pair):
    return friction_along_engagement(pair, samples=21)


def test_the_friction_record_is_the_profile(friction):
    record = friction.record()
    assert set(record) == {"mu_mesh_in", "mu_mesh_out", "mu_pitch", "mu_max", "phase", "mu"}
    assert record["mu_mesh_in"] == friction.mu_mesh_in == float(friction.mu[friction.index_of("Mi")])
    assert record["mu_mesh_out"] == friction.mu_mesh_out == float(friction.mu[friction.index_of("Mo")])
    assert record["mu_pitch"] == 0.0                      # no sliding at the pitch point
    assert record["phase"] == friction.phase.tolist() and record["mu"] == friction.mu.tolist()
    assert record["mu_max"] == max(record["mu"]) > 0.0
    assert record["phase"][0] == 0.0 and record["phase"][-1] == 1.0       # Mi to Mo
    assert json.loads(json.dumps(record)) == record


def test_the_friction_record_follows_the_speed(pair, friction):
    """The coefficient depends on the entraining velocity: another speed, another record."""
    faster = friction_along_engagement(pair, speed_rpm=4000.0, samples=21).record()
    assert faster["mu_mesh_in"] != friction.record()["mu_mesh_in"] and faster["mu_pitch"] == 0.0


# --- MeshingCycle.record and stage_rows -----------------------------------------------------


@pytest.fixture(scope="module")
def cycle(pair):
    return switching_impacts(pair, OperatingPoint(1000.0, 800.0), calibrate(pair, stiffness=ContactStiffness.MESH)
                             .restitution)


def test_the_cycle_record_holds_the_operating_point_and_the_law(cycle):
    record = cycle.record()
    assert (record["speed_rpm"], record["power_W"]) == (1000.0, 800.0)
    law = cycle.impacts["mesh_in"].contact
    assert record["restitution"] == law.restitution == pytest.approx(0.55499, abs=1e-5)
    assert record["law"] == "lankarani-nikravesh" and record["reading"] == "coupled"
    assert json.loads(json.dumps(record)) == record


def test_the_stages_are_the_seven_of_table3_and_share_the_whole_cycle(pair, cycle):
    stages = cycle.record()["stages"]
    assert [s["name"] for s in stages] == list(STAGES)
    assert sum(s["percent"] for s in stages) == pytest.approx(100.0, rel=1e-12)
    total = sum(cycle.stage_durations.values())
    for s in stages:
        assert s["duration_us"] == pytest.approx(cycle.stage_durations[s["name"]] * 1e6, rel=1e-15)
        assert s["percent"] == pytest.approx(100.0 * cycle.stage_durations[s["name"]] / total, rel=1e-12)
    by_name = {s["name"]: s["duration_us"] for s in stages}
    period_us = 60.0 / (1000.0 * pair.pinion.teeth) * 1e6
    eps = pair.contact_ratio
    assert by_name["double_mesh_in"] == by_name["double_mesh_out"] == pytest.approx((eps - 1) * period_us, rel=1e-12)
    assert by_name["single_mesh"] == pytest.approx((2 - eps) * period_us, rel=1e-12)
    assert by_name["double_mesh_in"] + by_name["single_mesh"] + by_name["double_mesh_out"] == pytest.approx(
        eps * period_us, rel=1e-12)
    assert by_name["double_mesh_in"] == pytest.approx(1700.0, abs=0.5)           # Table 3, 1000 r/min


def test_the_impact_numbers_are_each_impacts_own(cycle):
    record = cycle.record()
    for key in ("peak_force_N", "impact_force_N", "force_mutation_N", "approach_velocity_m_per_s",
                "impact_duration_us"):
        assert list(record[key]) == list(IMPACTS)
    stages = {s["name"]: s["duration_us"] for s in record["stages"]}
    for name in IMPACTS:
        impact = cycle.impacts[name]
        assert record["peak_force_N"][name] == impact.peak_force
        assert record["impact_force_N"][name] == impact.impact.peak_force
        assert record["force_mutation_N"][name] == impact.mutation == abs(impact.force_after - impact.force_before)
        assert record["approach_velocity_m_per_s"][name] == impact.impact.velocity_in
        assert record["impact_duration_us"][name] == pytest.approx(impact.impact.duration * 1e6, rel=1e-15)
        assert record["impact_duration_us"][name] == stages[f"{name}_impact"]
        # the coupled reading adds the impact to the larger of the pair's forces around the switch
        assert record["peak_force_N"][name] == pytest.approx(
            max(impact.force_before, impact.force_after) + record["impact_force_N"][name], rel=1e-14)
    # paper 3.5: double-to-single is the strongest, mesh-out the weakest
    peaks = record["peak_force_N"]
    assert peaks["double_to_single"] > peaks["single_to_double"] > peaks["mesh_in"] > peaks["mesh_out"]


def test_the_record_says_the_reading_of_the_peaks(pair):
    pulse = switching_impacts(pair, OperatingPoint(1000.0, 800.0), 0.555, reading=SwitchingReading.PULSE).record()
    assert pulse["reading"] == "pulse"
    assert pulse["peak_force_N"] == pulse["impact_force_N"]            # the impact alone


def test_each_stage_row_carries_its_impacts_numbers_or_nothing(cycle):
    record, rows = cycle.record(), cycle.stage_rows()
    keys = ["peak_force_N", "impact_force_N", "force_mutation_N", "approach_velocity_m_per_s", "impact_duration_us"]
    assert [row["stage"] for row in rows] == list(STAGES)
    for row, stage in zip(rows, record["stages"]):
        assert list(row) == ["stage", "duration_us", "percent", *keys]
        assert (row["duration_us"], row["percent"]) == (stage["duration_us"], stage["percent"])
        impact = row["stage"].removesuffix("_impact")
        if impact in IMPACTS:
            assert [row[k] for k in keys] == [record[k][impact] for k in keys]
        else:
            assert [row[k] for k in keys] == [""] * len(keys)
    assert sum(1 for row in rows if row["peak_force_N"] != "") == 4
    assert np.isclose(sum(row["percent"] for row in rows), 100.0)
