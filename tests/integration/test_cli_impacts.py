"""``geardyn impact`` and ``geardyn switching`` (paper section 3, Tables 2-5).

Contract as for every command: ``--json`` on stdout, exit 0, exit 2 with one line on bad
input. Reference values: the paper's Table 2 (energy method 54.39 N at 1 m/s is the
calibration target; the rest are predictions) and Tables 3-5.
"""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from tests.integration.test_cli import PNG_MAGIC, assert_user_error, ok_json, run

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

IMPACT_KEYS = {"peak_force_N", "duration_us", "compression_us", "restitution_us", "max_deformation_m"}


@pytest.fixture(scope="module")
def runner():
    return CliRunner()


def test_impact_energy_single_velocity(runner):
    data = ok_json(runner, "impact", "--method", "energy", "--velocity", "1")
    assert IMPACT_KEYS <= data.keys()
    assert data["peak_force_N"] == pytest.approx(54.39, rel=1e-9)   # the calibration target
    assert data["duration_us"] == pytest.approx(data["compression_us"] + data["restitution_us"], rel=1e-12)
    assert 0 < data["restitution"] < 1


def test_impact_velocity_list_gives_one_row_each(runner):
    data = ok_json(runner, "impact", "--velocity", "1,2,3", "--velocity", "4")
    assert [r["velocity_m_per_s"] for r in data["rows"]] == [1, 2, 3, 4]
    for r in data["rows"]:
        assert IMPACT_KEYS <= r.keys()
    forces = [r["peak_force_N"] for r in data["rows"]]
    # Table 2 energy method: 112.81 N at 2 m/s, predicted from the 1 m/s calibration (5%)
    assert forces[1] == pytest.approx(112.81, rel=0.05)
    assert forces == sorted(forces)


def test_impact_impulse_method(runner):
    data = ok_json(runner, "impact", "--method", "impulse", "--velocity", "1,2,3,4")
    durations = [r["duration_us"] for r in data["rows"]]
    assert durations[0] == pytest.approx(11.84, rel=1e-9)           # calibration target
    for ours, paper in zip(durations[1:], (10.3, 9.5, 8.97)):       # Table 2, predictions
        assert ours == pytest.approx(paper, rel=0.01)


def test_impact_integrated_and_plot(runner, tmp_path):
    png = tmp_path / "impact.png"
    data = ok_json(runner, "impact", "--velocity", "2", "--integrate", "--plot", png)
    assert data["integrated"] is True
    assert 0 < data["velocity_out_m_per_s"] < 2
    assert png.read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("args,mention", [
    (("--velocity", "0"), "velocity"),
    (("--velocity", "-1"), "velocity"),
    (("--velocity", "abc"), "velocity"),
    (("--velocity", "nan"), "velocity"),
    (("--restitution", "0"), "restitution"),
    (("--restitution", "1.5"), "restitution"),
    (("--method", "magic"), "method"),
    (("--law", "nope"), "law"),
    (("--exponent", "cubic"), "exponent"),
    (("--stiffness", "rubber"), "stiffness"),
])
def test_impact_bad_input(runner, args, mention):
    assert_user_error(run(runner, "impact", *args, "--json"), mention)


def test_switching_json(runner):
    data = ok_json(runner, "switching", "--speed", "1000")
    names = [s["name"] for s in data["stages"]]
    assert names == ["mesh_in_impact", "double_mesh_in", "double_to_single_impact", "single_mesh",
                     "single_to_double_impact", "double_mesh_out", "mesh_out_impact"]
    assert sum(s["percent"] for s in data["stages"]) == pytest.approx(100.0, rel=1e-12)
    by_name = {s["name"]: s for s in data["stages"]}
    assert by_name["double_mesh_in"]["duration_us"] == pytest.approx(1700, rel=0.01)   # Table 3
    assert by_name["single_mesh"]["duration_us"] == pytest.approx(1157, rel=0.01)      # Table 3
    peaks = data["peak_force_N"]
    assert set(peaks) == {"mesh_in", "double_to_single", "single_to_double", "mesh_out"}
    # conclusion (2) of the paper: the ranking of the four peak forces
    assert peaks["double_to_single"] > peaks["single_to_double"] > peaks["mesh_in"] > peaks["mesh_out"]


def test_switching_speed_scaling(runner):
    """Section 3.4: at constant power the forces fall to 1/h when the speed grows by h."""
    slow = ok_json(runner, "switching", "--speed", "1000")["peak_force_N"]
    fast = ok_json(runner, "switching", "--speed", "4000")["peak_force_N"]
    for k in slow:
        assert fast[k] * 4 == pytest.approx(slow[k], rel=0.02)


def test_switching_pulse_reading_and_plot(runner, tmp_path):
    png = tmp_path / "cycle.png"
    coupled = ok_json(runner, "switching")
    pulse = ok_json(runner, "switching", "--reading", "pulse", "--plot", png)
    for k, v in pulse["peak_force_N"].items():
        assert v == pytest.approx(pulse["impact_force_N"][k], rel=1e-12)
        assert v < coupled["peak_force_N"][k]
    assert png.read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("args,mention", [
    (("--speed", "0"), "speed"),
    (("--speed", "inf"), "speed"),
    (("--power", "-800"), "power"),
    (("--restitution", "0"), "restitution"),
    (("--reading", "both"), "reading"),
    (("--plot", "cycle.jpg"), "plot"),
])
def test_switching_bad_input(runner, args, mention):
    assert_user_error(run(runner, "switching", *args, "--json"), mention)


def test_impact_json_is_strict_and_scales_as_hertz(runner):
    """Energy method, Hertz law F = K d^n with n = 10/9 (paper 3.2): the peak force grows
    as v^(2n/(n+1)) = v^(20/19) and the duration as v^((1-n)/(1+n)) = v^(-1/19)
    (Johnson, Contact Mechanics, 1985, section 11.4, for the elastic case; the hysteresis
    factor does not depend on v)."""
    result = run(runner, "impact", "--velocity", "1,2", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
    slow, fast = data["rows"]
    assert (slow["velocity_m_per_s"], fast["velocity_m_per_s"]) == (1.0, 2.0)
    assert fast["peak_force_N"] / slow["peak_force_N"] == pytest.approx(2 ** (20 / 19), rel=1e-9)
    assert fast["duration_us"] / slow["duration_us"] == pytest.approx(2 ** (-1 / 19), rel=1e-9)


def test_tables_go_to_csv_with_units_in_the_header(runner, tmp_path):
    """impact --out FILE.csv: Table 2's rows as the JSON gives them; switching --out: one
    row per stage, the impact quantities beside the impact stages; both marked as
    geardyn's (an --overwrite replaces them, a user's CSV is never written over)."""
    import csv

    from geardyn.io.outputs import kind_of

    path = tmp_path / "t2.csv"
    data = ok_json(runner, "impact", "--velocity", "1,2", "--out", path)
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "# geardyn_kind=table" and kind_of(path) == "table"
    rows = list(csv.DictReader(lines[1:]))
    assert [float(r["peak_force_N"]) for r in rows] == [r["peak_force_N"] for r in data["rows"]]
    assert set(rows[0]) == set(data["rows"][0])
    cycle = tmp_path / "cycle.csv"
    data = ok_json(runner, "switching", "--out", cycle)
    stages = list(csv.DictReader(cycle.read_text(encoding="utf-8").splitlines()[1:]))
    assert [s["stage"] for s in stages] == [s["name"] for s in data["stages"]]
    by_stage = {s["stage"]: s for s in stages}
    assert float(by_stage["mesh_in_impact"]["peak_force_N"]) == data["peak_force_N"]["mesh_in"]
    assert by_stage["single_mesh"]["peak_force_N"] == ""
    assert_user_error(run(runner, "impact", "--out", path, "--json"), "overwrite")
    ok_json(runner, "impact", "--out", path, "--overwrite")
    mine = tmp_path / "mine.csv"
    mine.write_text("a,b\n1,2\n", encoding="utf-8")
    assert_user_error(run(runner, "impact", "--out", mine, "--overwrite", "--json"), "not a geardyn")
    assert mine.read_text(encoding="utf-8") == "a,b\n1,2\n"


def test_switching_says_how_long_its_impacts_last(runner):
    # Table 1's pair: k_m 5.8425e8 N/m and m_e 3.86e-5 kg give omega_n 3.893e6 rad/s, a
    # natural period of 1.614 us; the impacts last 2.07-2.36 us (Table 3's rows), 1.28-1.46
    # natural periods, and the mesh period at 1000 r/min is 60 / (1000 x 21) = 2857 us
    ts = ok_json(runner, "switching")["timescales"]
    assert ts["natural_period_us"] == pytest.approx(1.614, rel=1e-3)
    assert ts["mesh_period_us"] == pytest.approx(60e6 / 21000, rel=1e-12)
    assert min(ts["over_natural_period"].values()) == pytest.approx(1.280, abs=1e-3)
    assert max(ts["over_natural_period"].values()) == pytest.approx(1.460, abs=1e-3)
    assert ts["impulsive"] is False and ts["impulsive_limit"] == 0.025
    # printed: the two periods, and a warning on stderr that these are not impacts
    result = run(runner, "switching", "--config", "steel_1to1", "--speed", "3000", "--power", "62832")
    assert result.exit_code == 0
    assert "137 us" in result.stdout and "1.06 to 1.21" in result.stdout
    assert "warning:" in result.stderr and "not impacts" in result.stderr
