"""One trajectory and one periodic orbit with what is reported of them
(geardyn.io.runs.trajectory_run / TrajectoryReport, orbit_run / OrbitReport): the spectrum
of x and its mesh harmonics, the SI results at a physical operating point only, the unit of
lengths (um there, else the half backlash b_c), the mesh frequency and the pinion speed.

References: the Table 1 pair at 5e5 r/min, 100 N m, 100 um of backlash (b_c = 50 um),
10 um of transmission error: omega 0.282450 (tests/unit/parameters/test_at_operating_point.py),
a period-1 response in permanent tooth surface contact (measured); the mesh frequency
f_m = n z1 / 60 = 5e5 x 21 / 60 = 175 000 Hz; the static mesh force T1 / r_b1
= 100 / 0.0493339 = 2027 N, which the mean dynamic mesh force of a steady response equals
(within 1 %, measured 2041 N: the mean of m x'' over a period vanishes, friction shifts it a
little); a run that failed (a step budget of 10) has no steady response, so no spectrum.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import geardyn
from geardyn.analysis.physical import SI_QUANTITIES, si_results
from geardyn.analysis.spectrum import mesh_harmonics, spectrum
from geardyn.dynamics.codes import StartState, Status
from geardyn.dynamics.models import MeshExcitation, start_point
from geardyn.dynamics.simulate import Integration
from geardyn.io.outputs import Target, claim
from geardyn.io.runs import orbit_run, trajectory_run
from geardyn.parameters.dimensionless import pinion_speed_rpm
from geardyn.parameters.operating_point import OperatingPointSI, at_operating_point

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

MODEL = geardyn.ImpactModel()
POINT = OperatingPointSI(speed_rpm=5e5, torque_Nm=100.0, backlash_um=100.0, error_um=10.0)
#: Short runs: a period-1 response settles within 20 mesh periods here.
RUN = {"periods": 8, "transient": 20, "integration": Integration()}


@pytest.fixture(scope="module")
def at(pair):
    return at_operating_point(pair, POINT)


@pytest.fixture(scope="module")
def physical(at):
    """A run at the operating point."""
    return trajectory_run(MODEL, at.params, x0=(0.0, 0.0), operating_point=at, **RUN)


@pytest.fixture(scope="module")
def dimensionless(at):
    """The same parameters without the operating point."""
    return trajectory_run(MODEL, at.params, x0=(0.0, 0.0), **RUN)


# --- trajectory_run -------------------------------------------------------------------------


def test_the_report_holds_the_run_its_summary_and_its_spectrum(physical, at):
    tr = physical.trajectory
    assert tr.status is Status.OK and tr.params == at.params and tr.periods == 8
    assert physical.summary.period == 1 and physical.summary.model == MODEL.name
    assert physical.operating_point is at and physical.model is MODEL
    orders, amplitude = spectrum(tr)
    np.testing.assert_array_equal(physical.orders, orders)
    np.testing.assert_array_equal(physical.amplitude, amplitude)
    assert physical.orders[0] == pytest.approx(1.0 / 8)       # one bin is 1 / periods of the mesh order


def test_at_an_operating_point_lengths_are_um_and_the_mesh_frequency_is_n_z1_over_60(physical, dimensionless, pair):
    assert physical.length == (pytest.approx(50.0, rel=1e-12), "um")
    assert physical.mesh_frequency_hz == pytest.approx(5e5 * pair.pinion.teeth / 60.0, rel=1e-14)
    assert physical.mesh_frequency_hz == pytest.approx(175_000.0, rel=1e-14)
    assert dimensionless.length == (1.0, "b_c") and dimensionless.mesh_frequency_hz is None


def test_the_mesh_harmonics_are_those_of_the_spectrum_in_the_unit_of_lengths(physical, dimensionless):
    record, plain = physical.record(), dimensionless.record()
    in_bc = mesh_harmonics(physical.orders, physical.amplitude)
    assert len(in_bc) == 5
    assert record["spectrum"] == {"unit": "um", "mesh_harmonics": pytest.approx([a * 50.0 for a in in_bc], rel=1e-12)}
    assert plain["spectrum"] == {"unit": "b_c", "mesh_harmonics": pytest.approx(in_bc, rel=1e-6)}
    # the first harmonic of the spectrum is the response's amplitude at the mesh frequency
    assert in_bc[0] == pytest.approx(physical.summary.record()["response"]["x_mesh_harmonic"], rel=1e-6)


def test_si_results_only_at_an_operating_point(physical, dimensionless, at):
    assert dimensionless.si is None and "si" not in dimensionless.record()
    assert "operating_point" not in dimensionless.record()
    si = physical.si
    assert si == si_results(physical.trajectory, at.half_backlash_m, at.force_unit_N)
    assert set(si) == set(SI_QUANTITIES) | {"boundary_impact_force_max_N"}
    assert physical.record()["si"] == si and physical.record()["operating_point"] == at.record()
    response = physical.summary.record()["response"]
    assert si["dte_rms_um"] == pytest.approx(response["x_rms"] * 50.0, rel=1e-12)
    assert si["mesh_force_max_N"] == pytest.approx(response["force_max"] * at.force_unit_N, rel=1e-12)
    assert si["dynamic_factor"] == pytest.approx(response["force_max"] / at.params.load, rel=1e-12)


def test_the_mean_mesh_force_is_the_static_load(physical, pair):
    static = POINT.torque_Nm / pair.tooth(pair.pinion).base_radius
    assert static == pytest.approx(2027.0, abs=1.0)
    assert physical.si["mesh_force_mean_N"] == pytest.approx(static, rel=1e-2)
    assert physical.si["mesh_force_max_N"] > physical.si["mesh_force_mean_N"]


def test_the_record_gives_the_pinion_speed_of_the_runs_omega(physical, dimensionless, at):
    record = physical.record()
    assert record["pinion_speed_rpm"] == pytest.approx(5e5, rel=1e-12)       # back to the point's speed
    assert dimensionless.record()["pinion_speed_rpm"] == pinion_speed_rpm(MODEL.excitation.pair, at.params.omega,
                                                                          MODEL.excitation.coupling)
    assert {k: record[k] for k in physical.summary.record()} == physical.summary.record()
    json.dumps(record)


def test_the_pinion_speed_is_that_of_the_models_own_stiffness(pair):
    """Without the coupling of adjacent teeth k_m is higher, so one omega is another speed:
    the record reads the speed with the model's coupling (omega 0.257918 at 5e5 r/min)."""
    uncoupled = at_operating_point(pair, POINT, coupling=False)
    model = geardyn.ImpactModel(MeshExcitation(coupling=False))
    run = trajectory_run(model, uncoupled.params, x0=(0.0, 0.0), periods=2, transient=0, integration=Integration())
    assert uncoupled.params.omega == pytest.approx(0.257918, abs=5e-7)
    assert run.record()["pinion_speed_rpm"] == pytest.approx(5e5, rel=1e-12)


def test_a_failed_run_has_an_empty_spectrum_and_no_mesh_harmonics(at):
    failed = trajectory_run(MODEL, at.params, x0=(0.0, 0.0), periods=8, transient=20,
                            integration=Integration(max_steps=10), operating_point=at)
    assert failed.trajectory.status is not Status.OK
    assert failed.orders.size == 0 and failed.amplitude.size == 0
    record = failed.record()
    assert record["spectrum"] == {"unit": "um", "mesh_harmonics": None}
    assert record["status"] == failed.trajectory.status.label


def test_a_start_state_starts_the_run_at_its_point(at, tmp_path):
    target = Target(tmp_path / "contact.nc", "trajectory")
    with claim(target):
        run = trajectory_run(MODEL, at.params, x0=StartState.CONTACT, out=target, periods=2, transient=0,
                             integration=Integration())
    start = start_point(MODEL, at.params, StartState.CONTACT)
    assert start[0] > at.params.backlash and start[1] == 0.0                 # in static tooth contact
    same = trajectory_run(MODEL, at.params, x0=start, periods=2, transient=0, integration=Integration())
    np.testing.assert_array_equal(run.trajectory.x, same.trajectory.x)
    with xr.open_dataset(target.path) as ds:
        assert json.loads(ds.attrs["options"])["x0"] == list(start)


# --- orbit_run ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def orbit(at):
    return orbit_run(MODEL, at.params, 1, StartState.REST, transient=50, operating_point=at)


def test_the_orbit_from_the_settled_state_converges_onto_the_trajectorys_attractor(orbit, physical):
    assert orbit.orbit.converged and orbit.orbit.period == 1 and orbit.orbit.stable
    assert orbit.orbit.point == pytest.approx(tuple(physical.trajectory.poincare[-1]), abs=1e-7)
    # the SI results over one traversal are those of the settled trajectory
    for key in ("dte_mean_um", "dte_rms_um", "mesh_force_mean_N", "mesh_force_max_N"):
        assert orbit.si[key] == pytest.approx(physical.si[key], rel=1e-6)


def test_the_orbit_record_has_the_orbit_the_point_the_speed_and_the_si_results(orbit, at):
    record = orbit.record()
    assert {k: record[k] for k in orbit.orbit.record()} == orbit.orbit.record()
    assert record["operating_point"] == at.record() and record["si"] == orbit.si
    assert record["pinion_speed_rpm"] == pytest.approx(5e5, rel=1e-12)
    json.dumps(record)


def test_no_si_results_without_an_operating_point_or_when_shooting_fails(at):
    plain = orbit_run(MODEL, at.params, 1, StartState.REST, transient=50)
    assert plain.orbit.converged and plain.si is None
    assert "si" not in plain.record() and "operating_point" not in plain.record()
    assert plain.record()["pinion_speed_rpm"] == pytest.approx(5e5, rel=1e-12)
    # from rest itself (a guess in the backlash) Newton does not reach the orbit here
    lost = orbit_run(MODEL, at.params, 1, (0.0, 0.0), operating_point=at)
    assert not lost.orbit.converged and lost.si is None and "si" not in lost.record()
    assert lost.record()["operating_point"] == at.record()


def test_an_orbit_from_a_guess_and_from_a_start_state_agree(orbit, at):
    guess = orbit_run(MODEL, at.params, 1, tuple(orbit.orbit.point), operating_point=at)
    assert guess.orbit.converged and guess.orbit.point == pytest.approx(orbit.orbit.point, abs=1e-9)
    # with no transient, the start state's own point is the guess: from static contact Newton
    # reaches the orbit (from rest it does not, above)
    contact = orbit_run(MODEL, at.params, 1, StartState.CONTACT, transient=0)
    assert contact.orbit.converged and contact.orbit.point == pytest.approx(orbit.orbit.point, abs=1e-9)
    assert guess.si is not None and contact.si is None
