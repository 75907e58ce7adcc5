"""The Dataset of a sweep (geardyn.io.datasets.sweep_dataset: a bifurcation sweep or a
frequency response): dims direction, the varied parameter and sample, every direction's
values in ascending order, the response statistics (units "1", CF 1.10 section 3.1) and at
an operating point their SI values and the pinion speed.

The SI scales are those of geardyn.analysis.physical (length b_c, force k_m b_c, the
dynamic factor over the static load F): with the operating point OP below, whose half
backlash is 50 um and whose force unit is 1000 N, a DTE of x b_c is 50 x um, a force f is
1000 f N and the dynamic factor is force_max / F = force_max / 0.08; its omega 1.2 is
6000 r/min, so that omega is 5000 omega r/min.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import xarray as xr

import geardyn
from geardyn.analysis.summary import RESPONSE_FIELDS
from geardyn.analysis.sweep import sweep
from geardyn.dynamics.codes import Contact
from geardyn.io.datasets import sweep_dataset, write_netcdf
from geardyn.parameters.dimensionless import Scales
from geardyn.parameters.operating_point import AtOperatingPoint, OperatingPointSI

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

P = geardyn.DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12)
OMEGAS = (1.4, 0.8, 1.1)
#: k_m 2e7 N/m over b_c 50 um: a force unit of 1000 N (the mass does not enter).
OP = AtOperatingPoint(OperatingPointSI(speed_rpm=6000.0, backlash_um=100.0, power_W=1.0), P,
                      Scales(half_backlash=50e-6, mean_stiffness=2e7, mass=1e-3))
SI = {"dte_mean_um": ("x_mean", "um", 50.0), "dte_rms_um": ("x_rms", "um", 50.0), "dte_pp_um": ("x_pp", "um", 50.0),
      "dte_mesh_harmonic_um": ("x_mesh_harmonic", "um", 50.0), "mesh_force_mean_N": ("force_mean", "N", 1000.0),
      "mesh_force_max_N": ("force_max", "N", 1000.0), "dynamic_factor": ("force_max", "1", 1.0 / 0.08)}


def assert_described(ds: xr.Dataset) -> None:
    """Every data variable has ``units`` and a ``long_name``, or for a code its CF
    ``flag_values`` / ``flag_meanings``."""
    for name, var in ds.data_vars.items():
        assert isinstance(var.attrs.get("units"), str) and var.attrs["units"], name
        assert var.attrs.get("long_name") or ("flag_values" in var.attrs and var.attrs.get("flag_meanings")), name


@pytest.fixture(scope="module")
def runs():
    """Up and down over three values given out of order (the down run holds them in
    descending order)."""
    model = geardyn.ImpactFreeModel()
    up, down = sweep(model, P, "omega", OMEGAS, transient=10, samples=4, continuation="both")
    return model, up, down


@pytest.fixture(scope="module")
def plain(runs):
    model, up, down = runs
    return sweep_dataset([up, down], model, P, samples=4)


@pytest.fixture(scope="module")
def physical(runs):
    model, up, down = runs
    return sweep_dataset([up, down], model, P, title="frequency response", operating_point=OP)


def test_sweep_dataset_variables_and_dims(plain):
    ds = plain
    per_value = ("period", "tle", "status", "impacts_per_period", "double_zone_share", *RESPONSE_FIELDS)
    assert set(ds.data_vars) == {"poincare_x", "poincare_v", "state_fraction", *per_value}
    for name in per_value:
        assert ds[name].dims == ("direction", "omega"), name
    assert ds["poincare_x"].dims == ds["poincare_v"].dims == ("direction", "omega", "sample")
    assert ds["state_fraction"].dims == ("direction", "omega", "state")
    assert ds.sizes == {"direction": 2, "omega": 3, "sample": 4, "state": 3}
    assert list(ds["direction"].values) == ["up", "down"]
    np.testing.assert_array_equal(ds["omega"].values, [0.8, 1.1, 1.4])
    assert list(ds["state"].values) == [c.label for c in Contact]
    assert "speed_rpm" not in ds.coords and "dte_rms_um" not in ds          # no operating point


def test_sweep_dataset_puts_every_direction_in_ascending_order(runs, plain):
    """The down run went 1.4, 1.1, 0.8: its first row is omega 1.4, which the file holds
    last."""
    _, up, down = runs
    np.testing.assert_array_equal(down.values, [1.4, 1.1, 0.8])
    d = plain.sel(direction="down")
    np.testing.assert_array_equal(d["poincare_x"].sel(omega=1.4).values, down.poincare[0, :, 0])
    np.testing.assert_array_equal(d["poincare_v"].sel(omega=1.4).values, down.poincare[0, :, 1])
    np.testing.assert_array_equal(d["poincare_v"].values, down.poincare[::-1, :, 1])
    np.testing.assert_array_equal(d["impacts_per_period"].values, down.impacts_per_period[::-1])
    np.testing.assert_array_equal(d["state_fraction"].values, down.state_fractions[::-1])
    np.testing.assert_array_equal(d["x_rms"].values, down.response[::-1, RESPONSE_FIELDS.index("x_rms")])
    np.testing.assert_array_equal(plain["poincare_v"].sel(direction="up").values, up.poincare[:, :, 1])
    np.testing.assert_allclose(plain["state_fraction"].sum("state").values, 1.0, rtol=0, atol=1e-12)


def test_sweep_dataset_attributes(plain):
    ds = plain
    assert_described(ds)
    for name in ("poincare_x", "poincare_v", "period", "impacts_per_period", "state_fraction", *RESPONSE_FIELDS):
        assert ds[name].attrs["units"] == "1", name                 # dimensionless (CF: "1")
    assert ds["tle"].attrs["units"] == "1/tau"
    assert json.loads(ds.attrs["fixed_parameters"]) == dataclasses.asdict(P)
    assert ds.attrs["parameter_omega"] == 1.2
    assert ds.attrs["title"] == "geardyn bifurcation sweep over omega, impact-free model"
    assert json.loads(ds.attrs["options"]) == {"samples": 4}


def test_sweep_dataset_at_an_operating_point_in_si(runs, physical):
    _, up, down = runs
    ds = physical
    assert ds.attrs["title"] == "geardyn frequency response over omega, impact-free model"
    assert json.loads(ds.attrs["operating_point"]) == OP.record()
    for key, (field, units, scale) in SI.items():
        assert ds[key].attrs["units"] == units, key
        assert ds[key].dims == ("direction", "omega"), key
        np.testing.assert_allclose(ds[key].sel(direction="up").values,
                                   up.response[:, RESPONSE_FIELDS.index(field)] * scale, rtol=1e-12, err_msg=key)
        np.testing.assert_allclose(ds[key].sel(direction="down").values,
                                   down.response[::-1, RESPONSE_FIELDS.index(field)] * scale, rtol=1e-12, err_msg=key)
    assert ds["dte_rms_um"].sel(direction="up").min() > 0 and ds["dynamic_factor"].sel(direction="up").min() > 1
    for name in RESPONSE_FIELDS:                                      # the dimensionless ones stay beside them
        assert ds[name].attrs["units"] == "1", name
    np.testing.assert_allclose(ds["speed_rpm"].values, [4000.0, 5500.0, 7000.0], rtol=1e-12)
    assert ds["speed_rpm"].attrs["units"] == "1/min" and ds["speed_rpm"].dims == ("omega",)
    assert_described(ds)


def test_sweep_netcdf_round_trip_at_an_operating_point(tmp_path, physical):
    ds = physical
    with xr.open_dataset(write_netcdf(ds, tmp_path / "response.nc")) as back:
        back = back.load()
    for name in ds.data_vars:
        np.testing.assert_array_equal(back[name].values, ds[name].values)
        assert back[name].attrs["units"] == ds[name].attrs["units"], name
    np.testing.assert_array_equal(back.swap_dims(omega="speed_rpm")["speed_rpm"].values, [4000.0, 5500.0, 7000.0])
