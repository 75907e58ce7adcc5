"""The pair's geometry as JSON (geardyn.physics.meshing.pair_record) and where its gears lie on
the Sainsot fillet-foundation fit (geardyn.physics.foundation.sainsot_fit,
outside_sainsot_range).

References: the paper's Table 1 pair (contact ratio 1.595011 and the positions on the line of
action of /work/shared/reference/sources.md, equivalent mass 3.86e-5 kg, centre distance
r1 + r2 = 52.5 + 65 mm); the mesh period T = 60 / (n z1) with z1 = 21, the double- and
single-tooth zones (eps - 1) T and (2 - eps) T (paper Table 3: 1700 and 1157 us at
1000 r/min); the Sainsot fit's stated range h_f 1.4-7, theta_f 0.01-0.12 (sources.md:
the Table 1 pinion's theta_f lies above it, the gear's inside).
"""

from __future__ import annotations

import json
import math

import pytest

from geardyn.physics.foundation import SAINSOT_RANGE, outside_sainsot_range, sainsot_fit
from geardyn.physics.meshing import MeshGeometry, pair_record

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

MM = 1e-3


@pytest.fixture(scope="module")
def record(pair):
    return pair_record(pair)


def test_the_table1_pair_in_numbers(pair, record):
    assert record["contact_ratio"] == pytest.approx(1.595011, abs=1e-6)
    assert record["double_zone_fraction"] == pytest.approx(0.595011, abs=1e-6)
    assert record["equivalent_mass_kg"] == pytest.approx(3.86e-5, abs=0.005e-5)
    assert record["centre_distance_m"] == pytest.approx((52.5 + 65.0) * MM, rel=1e-12)
    # one base pitch is the base circle over the teeth; the line of action N1N2 is a sin(alpha)
    radii = record["radii_m"]
    assert record["base_pitch_m"] == pytest.approx(2.0 * math.pi * radii["pinion"]["base"] / pair.pinion.teeth,
                                                   rel=1e-12)
    assert record["line_of_action_length_m"] == pytest.approx(
        record["centre_distance_m"] * math.sin(pair.pressure_angle), rel=1e-12)
    # sources.md, mm from N1
    for name, mm in (("Mi", 5.9933), ("A", 14.7761), ("P", 17.9561), ("C", 20.7540), ("Mo", 29.5368)):
        assert record["line_of_action_m"][name] == pytest.approx(mm * MM, abs=1e-4 * MM)


def test_the_radii_are_those_of_each_gear(pair, record):
    for name, gear in (("pinion", pair.pinion), ("gear", pair.gear)):
        tooth = pair.tooth(gear)
        assert record["radii_m"][name] == {"pitch": tooth.pitch_radius, "base": tooth.base_radius,
                                           "tip": tooth.tip_radius, "root": tooth.root_radius}
        r = record["radii_m"][name]
        assert r["root"] < r["base"] < r["pitch"] < r["tip"]
    assert record["radii_m"]["pinion"]["pitch"] == pytest.approx(52.5 * MM, rel=1e-12)
    assert record["radii_m"]["gear"]["pitch"] == pytest.approx(65.0 * MM, rel=1e-12)


def test_without_a_speed_there_is_no_timing_and_the_record_is_json(record):
    assert not {"speed_rpm", "mesh_period_s", "double_tooth_s", "single_tooth_s"} & set(record)
    assert json.loads(json.dumps(record)) == record


@pytest.mark.parametrize("rpm, double_us, single_us", [(1000.0, 1700, 1157), (4000.0, 425, 289)])
def test_at_a_speed_the_mesh_period_and_its_zones(pair, rpm, double_us, single_us):
    record = pair_record(pair, rpm)
    period = 60.0 / (rpm * 21)
    assert record["speed_rpm"] == rpm
    assert record["mesh_period_s"] == pytest.approx(period, rel=1e-14)
    eps = record["contact_ratio"]
    assert record["double_tooth_s"] == pytest.approx((eps - 1.0) * period, rel=1e-14)
    assert record["single_tooth_s"] == pytest.approx((2.0 - eps) * period, rel=1e-14)
    assert record["double_tooth_s"] + record["single_tooth_s"] == pytest.approx(period, rel=1e-14)
    # Table 3, rounded to 1 us
    assert record["double_tooth_s"] == pytest.approx(double_us * 1e-6, abs=0.5e-6)
    assert record["single_tooth_s"] == pytest.approx(single_us * 1e-6, abs=0.5e-6)


def test_the_record_keeps_the_geometry_it_comes_from(pair, record):
    geom = MeshGeometry(pair)
    assert record["line_of_action_m"] == geom.positions
    assert record["double_zone_fraction"] == geom.double_zone_fraction
    assert record["base_pitch_m"] == pair.base_pitch and record["equivalent_mass_kg"] == pair.equivalent_mass


# --- the Sainsot fit ------------------------------------------------------------------------


def test_the_table1_pinion_lies_outside_the_fit_and_the_gear_inside(pair):
    fits = sainsot_fit(pair)
    assert set(fits) == {"pinion", "gear"}
    for name, gear in (("pinion", pair.pinion), ("gear", pair.gear)):
        tooth = pair.tooth(gear)
        assert fits[name]["h_f"] == tooth.root_radius / gear.bore_radius
        assert fits[name]["theta_f"] == tooth.fillet_root_angle
    pinion, gear = fits["pinion"], fits["gear"]
    assert pinion["theta_f"] > 0.12 and not pinion["inside"]
    assert pinion["outside"] == [("theta_f", pinion["theta_f"], 0.01, 0.12)]
    assert 0.01 <= gear["theta_f"] <= 0.12 and 1.4 <= gear["h_f"] <= 7.0
    assert gear["inside"] and gear["outside"] == []


def test_the_pair_record_says_where_each_gear_lies_on_the_fit(pair, record):
    fits = sainsot_fit(pair)
    assert record["sainsot_fit"] == {name: {k: fit[k] for k in ("h_f", "theta_f", "inside")}
                                     for name, fit in fits.items()}
    assert record["sainsot_fit"]["pinion"]["inside"] is False and record["sainsot_fit"]["gear"]["inside"] is True


def test_the_fit_range_is_the_stated_one_and_closed():
    assert SAINSOT_RANGE == {"h_f": (1.4, 7.0), "theta_f": (0.01, 0.12)}
    assert outside_sainsot_range(3.0, 0.05) == []
    # the ends belong to the range
    for h_f in (1.4, 7.0):
        for theta_f in (0.01, 0.12):
            assert outside_sainsot_range(h_f, theta_f) == []


@pytest.mark.parametrize("h_f, theta_f, expected", [
    (1.0, 0.05, [("h_f", 1.0, 1.4, 7.0)]),
    (8.0, 0.05, [("h_f", 8.0, 1.4, 7.0)]),
    (3.0, 0.005, [("theta_f", 0.005, 0.01, 0.12)]),
    (3.0, 0.135, [("theta_f", 0.135, 0.01, 0.12)]),
    (7.5, 0.2, [("h_f", 7.5, 1.4, 7.0), ("theta_f", 0.2, 0.01, 0.12)]),
])
def test_each_value_outside_the_range_is_named_with_its_bounds(h_f, theta_f, expected):
    assert outside_sainsot_range(h_f, theta_f) == expected


def test_a_value_that_is_not_a_number_is_outside():
    (entry,) = outside_sainsot_range(float("nan"), 0.05)
    assert entry[0] == "h_f" and math.isnan(entry[1])
