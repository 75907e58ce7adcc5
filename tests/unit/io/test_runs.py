"""The dynamic runs of the commands (geardyn.io.runs), called in-process: what each returns,
and what its output file holds when given one: the result itself, where the pair came from,
the run's options and, for a sweep of several models, one ``model`` dimension."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

import geardyn
from geardyn.analysis.store import chunk_folder, is_chunk_folder
from geardyn.dynamics.simulate import Integration, Trajectory
from geardyn.io.outputs import Target, claim, kind_of
from geardyn.io.runs import bifurcation_run, map_run, trajectory_run
from geardyn.parameters.dimensionless import Scales
from geardyn.parameters.operating_point import AtOperatingPoint, OperatingPointSI
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

P = geardyn.DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12)
#: An operating point recorded with the run: 1500 r/min, force unit k_m b_c = 2e7 x 50e-6 = 1000 N.
POINT = AtOperatingPoint(OperatingPointSI(speed_rpm=1500.0, backlash_um=100.0, power_W=800.0), P,
                         Scales(half_backlash=50e-6, mean_stiffness=2e7, mass=1e-3))
#: Short runs: the tests are about what is returned and written, not about the dynamics.
SHORT = {"transient": 10, "samples": 4}
OMEGAS = [1.0, 1.2, 1.4]


def _open(path):
    return xr.open_zarr(path) if path.suffix == ".zarr" else xr.open_dataset(path)


# --- trajectory_run ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory):
    """One trajectory with its top Lyapunov exponent, written to a netCDF file."""
    model = geardyn.ImpactModel()
    target = Target(tmp_path_factory.mktemp("trajectory") / "t.nc", "trajectory")
    with claim(target):
        run = trajectory_run(model, P, periods=4, transient=10, x0=(0.0, 0.0), integration=Integration(),
                             lyapunov=True, out=target, pair_source="paper Table 1", operating_point=POINT)
    return model, run.trajectory, run.summary, target.path


def test_trajectory_run_returns_the_run_and_its_summary_with_the_exponent_of_the_same_run(trajectory):
    model, tr, summary, _ = trajectory
    assert isinstance(tr, Trajectory) and tr.params == P and tr.periods == 4 and tr.transient == 10
    # lyapunov=True: the summary carries the top exponent of this very kernel run (the
    # tangent over its sampled periods), a finite number, not None as without it
    assert summary.tle is not None and math.isfinite(summary.tle)
    assert summary.tle == pytest.approx(tr.exponents[0])
    assert summary.model == model.name and summary.params == P


def test_trajectory_run_without_lyapunov_has_no_exponent_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = trajectory_run(geardyn.ImpactModel(), P, periods=4, transient=10, x0=(0.0, 0.0),
                         integration=Integration())
    assert run.trajectory.x.size > 0 and run.summary.tle is None
    assert list(tmp_path.iterdir()) == []


def test_trajectory_run_writes_the_trajectory_with_its_provenance(trajectory):
    _, tr, _, path = trajectory
    assert kind_of(path) == "trajectory"
    with xr.open_dataset(path) as ds:
        np.testing.assert_array_equal(ds["x"].values, tr.x)
        np.testing.assert_array_equal(ds["tau"].values, tr.time)
        assert ds.attrs["gear_pair_source"] == "paper Table 1"
        point = json.loads(ds.attrs["operating_point"])
        assert point == POINT.record() and point["speed_rpm"] == 1500.0 and point["force_unit_N"] == 1000.0
        options = json.loads(ds.attrs["options"])
        assert options["lyapunov"] is True and options["x0"] == [0.0, 0.0]
        assert options["integration"]["rtol"] == Integration().rtol
        assert json.loads(ds.attrs["model_options"])["model"] == "impact"


def test_to_xarray_of_a_trajectory_without_its_model_says_what_is_needed(trajectory):
    _, tr, _, _ = trajectory
    with pytest.raises(InvalidParameter) as info:
        geardyn.to_xarray(tr)
    # the error names the argument and what it stands for, as for a sweep or a stiffness
    assert info.value.field == "model"
    assert "the model the trajectory was run with" in str(info.value)


# --- bifurcation_run ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def bifurcation(tmp_path_factory):
    """A sweep of both models over omega into one netCDF file; ``seen`` records, each time a
    chunk finishes, whether the finished chunks are kept beside the output."""
    models = {"impact": geardyn.ImpactModel(), "impact-free": geardyn.ImpactFreeModel()}
    target = Target(tmp_path_factory.mktemp("bifurcation") / "b.nc", "sweep")
    seen = []
    with claim(target):
        results = bifurcation_run(models, P, "omega", OMEGAS, out=target, pair_source="paper Table 1",
                                  progress=lambda n: seen.append(is_chunk_folder(chunk_folder(target.path))),
                                  **SHORT)
    return models, results, target.path, seen


def test_bifurcation_run_without_out_returns_each_models_sweep(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    results = bifurcation_run({"impact-free": geardyn.ImpactFreeModel()}, P, "omega", OMEGAS, **SHORT)
    ((name, (run,)),) = results.items()
    assert name == "impact-free" and run.vary == "omega" and run.direction == "fixed"
    np.testing.assert_array_equal(np.sort(run.values), OMEGAS)
    assert list(tmp_path.iterdir()) == []                 # no file, no chunks


def test_bifurcation_run_keeps_its_chunks_beside_the_output_until_it_is_written(bifurcation):
    _, _, path, seen = bifurcation
    # one chunk per model (3 values < the chunk size): the store is there as each one finishes
    assert seen == [True, True]
    assert not chunk_folder(path).exists()                # removed once the result is written


def test_bifurcation_run_writes_one_file_with_a_model_dimension(bifurcation):
    models, results, path, _ = bifurcation
    assert kind_of(path) == "sweep"
    with xr.open_dataset(path) as ds:
        assert list(ds["model"].values) == ["impact", "impact-free"]
        assert ds["period"].dims == ("model", "direction", "omega")
        np.testing.assert_array_equal(ds["omega"].values, OMEGAS)
        for name, (run,) in results.items():
            np.testing.assert_array_equal(ds["period"].sel(model=name, direction="fixed").values, run.period)
        assert ds.attrs["title"] == "geardyn bifurcation sweep over omega, impact and impact-free models"
        options = json.loads(ds.attrs["model_options"])
        assert {name: o["model"] for name, o in options.items()} == {"impact": "impact", "impact-free": "impact-free"}
        assert ds.attrs["gear_pair_source"] == "paper Table 1"


# --- map_run -----------------------------------------------------------------------------


def test_map_run_maps_both_axes_and_writes_the_map(tmp_path):
    target = Target(tmp_path / "m.zarr", "map")
    with claim(target):
        result = map_run(geardyn.ImpactFreeModel(), P, ("omega", [1.0, 1.2]), ("load", [0.06, 0.08, 0.1]),
                         out=target, pair_source="my_pair.toml:\n[pinion]\n", lyapunov=False, **SHORT)
    (n1, v1), (n2, v2) = result.axes
    assert (n1, n2) == ("omega", "load") and result.period.shape == (2, 3)
    np.testing.assert_array_equal(v1, [1.0, 1.2])
    np.testing.assert_array_equal(v2, [0.06, 0.08, 0.1])
    assert kind_of(target.path) == "map"
    with xr.open_zarr(target.path) as ds:
        assert ds["period"].dims == ("omega", "load")
        np.testing.assert_array_equal(ds["period"].values, result.period)
        np.testing.assert_array_equal(ds["load"].values, [0.06, 0.08, 0.1])
        assert ds.attrs["gear_pair_source"] == "my_pair.toml:\n[pinion]\n"
        assert json.loads(ds.attrs["options"]) == {"transient": 10, "samples": 4, "lyapunov": False}
