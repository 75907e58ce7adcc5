"""The Datasets of a trajectory, a 2-D map, the readings study and the friction profile
(geardyn.io.datasets): the variables, dims and coordinates a user reads from the files,
their CF attributes (``units`` "1" for a dimensionless number, a ``long_name`` or the
``flag_meanings`` of a code), the provenance, and the values in the right place after a
netCDF round trip. The sweep Datasets are in test_datasets_sweeps.py.

References: the CF conventions 1.10 (section 3.1: units "1" for a dimensionless quantity;
3.2 long_name; 3.5 flag_values / flag_meanings), the layout of docs/guide.md and the
docstrings of the result classes (Trajectory, MapResult, the readings study's records).
"""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest
import xarray as xr

import geardyn
from geardyn.analysis.sweep import parameter_map
from geardyn.dynamics.codes import Contact, ImpactKind, Outcome, Status
from geardyn.dynamics.readings import Reading
from geardyn.io.datasets import friction_dataset, map_dataset, readings_dataset, trajectory_dataset, write_netcdf
from geardyn.physics.friction import friction_along_engagement

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

P = geardyn.DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12)
LOADS, OMEGAS = (0.05, 0.1), (1.0, 1.2, 1.4)

#: Proper names in geardyn's long names: written capitalised wherever they occur.
PROPER_NAMES = ("Lyapunov", "Hertzian", "Poincare")
#: The abbreviations a long name may write in capitals.
ABBREVIATIONS = {"RMS", "DTE", "NaN"}


def long_name_problems(ds: xr.Dataset) -> list[str]:
    """The long names of ``ds`` that are not plain sentence-case English: every word in
    lower case, capitalised (a proper name, a sentence start, "Cases") or one of
    ABBREVIATIONS, and a proper name always capitalised. Axis labels and ncdump show them
    to the user as they are."""
    bad = []
    for name, var in ds.variables.items():
        text = var.attrs.get("long_name")
        if text is None:
            continue
        words = re.findall(r"[A-Za-z]+", text)
        if not all(w.islower() or w in ABBREVIATIONS or (w[0].isupper() and (len(w) == 1 or w[1:].islower()))
                   for w in words) or text == text.upper():
            bad.append(f"{name}: {text!r}")
        bad += [f"{name}: {text!r} ({p})" for p in PROPER_NAMES if p.lower() in text.lower() and p not in text]
    return bad


def assert_described(ds: xr.Dataset, textual: tuple[str, ...] = ()) -> None:
    """Every data variable has ``units`` (but text, which has none) and a ``long_name``, or
    for a code its CF ``flag_values`` / ``flag_meanings``."""
    for name, var in ds.data_vars.items():
        if name not in textual:
            assert isinstance(var.attrs.get("units"), str) and var.attrs["units"], name
        assert var.attrs.get("long_name") or ("flag_values" in var.attrs and var.attrs.get("flag_meanings")), name


def round_trip(ds: xr.Dataset, tmp_path, name: str) -> xr.Dataset:
    with xr.open_dataset(write_netcdf(ds, tmp_path / name)) as back:
        return back.load()


# --- trajectory ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def trajectory():
    model = geardyn.ImpactModel()
    tr = geardyn.simulate(model, P, periods=4, transient=10)
    return tr, trajectory_dataset(tr, model, x0=(0.0, 0.0))


TRAJECTORY_VARIABLES = {
    "tau": ("x", "v", "contact", "pairs"), "cycle": ("poincare_x", "poincare_v", "poincare_contact"),
    "impact": ("impact_time", "impact_kind", "impact_velocity", "impact_force", "impact_outcome")}


def test_trajectory_dataset_variables_and_dims(trajectory):
    tr, ds = trajectory
    expected = {v for names in TRAJECTORY_VARIABLES.values() for v in names} | {"force"}
    assert set(ds.data_vars) == expected
    for dim, names in TRAJECTORY_VARIABLES.items():
        for name in names:
            assert ds[name].dims == (dim,), name
    assert ds["force"].dims == ("tau", "pair")
    # 4 sampled periods; one Poincare point at each of the 10 + 4 period starts and the end
    assert ds.sizes == {"tau": tr.time.size, "pair": 2, "cycle": 10 + 4 + 1, "impact": tr.impacts["time"].size}
    assert tr.impacts["time"].size > 0                       # the run has impacts to store
    assert set(ds.coords) == {"tau", "cycle", "pair"}
    np.testing.assert_array_equal(ds["cycle"].values, np.arange(15))


def test_trajectory_force_columns_are_the_entering_and_leaving_pair(trajectory):
    """Trajectory.force (n, 2) holds the entering then the leaving pair's force; the file
    names the columns, and the two differ in this run."""
    tr, ds = trajectory
    assert list(ds["pair"].values) == ["entering", "leaving"]
    np.testing.assert_array_equal(ds["force"].sel(pair="entering").values, tr.force[:, 0])
    np.testing.assert_array_equal(ds["force"].sel(pair="leaving").values, tr.force[:, 1])
    assert np.abs(tr.force[:, 0] - tr.force[:, 1]).max() > 0.1
    np.testing.assert_array_equal(ds["v"].values, tr.v)
    np.testing.assert_array_equal(ds["v"]["tau"].values, tr.time)


def test_trajectory_every_variable_is_described(trajectory):
    _, ds = trajectory
    assert_described(ds)
    assert all(ds[name].attrs["units"] == "1" for name in ds.data_vars)       # all dimensionless
    assert ds["tau"].attrs["units"] == "1"
    assert long_name_problems(ds) == []


def test_trajectory_impact_log_round_trip_decodes_by_its_flags(tmp_path, trajectory):
    """The impact log read back from netCDF: the kind and outcome codes decode through
    their own flag_values / flag_meanings to the codes' labels; times, approach velocities
    and forces stay in the same rows."""
    tr, ds = trajectory
    back = round_trip(ds, tmp_path, "tr.nc")
    for name, codes, field in (("impact_kind", ImpactKind, "kind"), ("impact_outcome", Outcome, "outcome"),
                               ("poincare_contact", Contact, None)):
        attrs = back[name].attrs
        meaning = dict(zip(np.atleast_1d(attrs["flag_values"]).tolist(), attrs["flag_meanings"].split()))
        values = tr.impacts[field] if field else tr.poincare_contact
        # a CF flag meaning is one word: the code's label, "_" for each run of other characters
        words = [re.sub("[^0-9A-Za-z]+", "_", codes(int(c)).label).strip("_") for c in values]
        assert [meaning[int(c)] for c in back[name].values] == words
    for field in ("time", "velocity", "force"):
        np.testing.assert_array_equal(back[f"impact_{field}"].values, tr.impacts[field])
    assert back["impact_velocity"].dims == ("impact",)
    assert back.attrs["status"] == "OK" and json.loads(back.attrs["parameters"])["load"] == 0.08


# --- map -------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def pmap():
    model = geardyn.ImpactModel()
    result = parameter_map(model, P, ("load", LOADS), ("omega", OMEGAS), transient=10, samples=4, lyapunov=False)
    return result, map_dataset(result, model, P, transient=10, samples=4)


def test_map_dataset_variables_dims_and_values(pmap):
    result, ds = pmap
    assert set(ds.data_vars) == {"period", "tle", "status", "impacts_per_period", "state_fraction"}
    for name in ("period", "tle", "status", "impacts_per_period"):
        assert ds[name].dims == ("load", "omega"), name
    assert ds["state_fraction"].dims == ("load", "omega", "state")
    assert ds.sizes == {"load": 2, "omega": 3, "state": 3}
    assert list(ds["state"].values) == [c.label for c in Contact]
    np.testing.assert_array_equal(ds["load"].values, LOADS)
    np.testing.assert_array_equal(ds["omega"].values, OMEGAS)
    # the grid is (first axis, second axis): load 0.1, omega 1.4 is result[1, 2]
    cell = ds.sel(load=0.1, omega=1.4)
    assert cell["impacts_per_period"].item() == result.impacts_per_period[1, 2]
    np.testing.assert_array_equal(cell["state_fraction"].values, result.state_fractions[1, 2])
    # the sampled time is spent in one of the three modes
    np.testing.assert_allclose(ds["state_fraction"].sum("state").values, 1.0, rtol=0, atol=1e-12)
    assert set(np.unique(ds["status"].values)) <= {int(s) for s in Status}


def test_map_dataset_attributes(pmap):
    _, ds = pmap
    assert_described(ds)
    assert ds["tle"].attrs["units"] == "1/tau"
    assert ds["period"].attrs["units"] == "1"
    assert ds["status"].attrs["flag_values"] == [int(s) for s in Status]
    assert long_name_problems(ds) == []
    assert ds.attrs["title"] == "geardyn map over load and omega, impact model"
    assert json.loads(ds.attrs["fixed_parameters"]) == dataclasses.asdict(P)
    assert ds.attrs["parameter_load"] == 0.08 and ds.attrs["parameter_omega"] == 1.2
    assert ds.attrs["geardyn_version"] == geardyn.__version__
    assert json.loads(ds.attrs["model_options"])["model"] == "impact"
    assert json.loads(ds.attrs["options"]) == {"transient": 10, "samples": 4}


def test_map_netcdf_round_trip(tmp_path, pmap):
    result, ds = pmap
    back = round_trip(ds, tmp_path, "map.nc")
    np.testing.assert_array_equal(back["period"].values, result.period)
    np.testing.assert_array_equal(back["state_fraction"].values, result.state_fractions)
    assert back.attrs["fixed_parameters"] == ds.attrs["fixed_parameters"]


# --- readings study --------------------------------------------------------------------------

GROUPS = ["Table 2", "Cases 1-4"]


@pytest.fixture(scope="module")
def readings(pair):
    """Two records as the study makes them: stage 1 scores only the dynamic groups (no
    Table 2), stage 2 every group; the second reading leaves the boundary restitution to
    its calibration (None)."""
    first, second = Reading(), Reading(boundary_restitution=None)
    records = [{"reading": first.record(), "label": first.label, "stage": 1, "scores": {"Cases 1-4": (3, 4)}},
               {"reading": second.record(), "label": second.label, "stage": 2,
                "scores": {"Table 2": (1, 2), "Cases 1-4": (4, 4)}}]
    return records, readings_dataset(records, GROUPS, pair, quick=True)


def test_readings_dataset_scores_by_reading_and_group(readings):
    records, ds = readings
    labels = ["stage 1: default", "stage 2: boundary restitution calibrated"]
    assert [r["label"] for r in records] == ["default", "boundary restitution calibrated"]
    assert list(ds["reading"].values) == labels and list(ds["group"].values) == GROUPS
    assert ds["within"].dims == ds["judged"].dims == ("reading", "group")
    one = ds.sel(reading=labels[0])
    assert (one["within"].sel(group="Table 2").item(), one["judged"].sel(group="Table 2").item()) == (0, 0)
    assert (one["within"].sel(group="Cases 1-4").item(), one["judged"].sel(group="Cases 1-4").item()) == (3, 4)
    np.testing.assert_array_equal(ds["within"].sel(reading=labels[1]).values, [1, 4])
    np.testing.assert_array_equal(ds["judged"].sel(reading=labels[1]).values, [2, 4])
    np.testing.assert_array_equal(ds["stage"].values, [1, 2])
    assert ds["stage"].dims == ("reading",)


def test_readings_dataset_choices_as_text(readings):
    """Every choice of a reading is a text variable; a calibrated restitution (None) is
    written "none"."""
    records, ds = readings
    names = list(records[0]["reading"])
    assert set(ds.data_vars) == {"within", "judged", "stage", *names}
    assert list(ds["boundary_restitution"].values) == ["0.9", "none"]
    assert list(ds["boundary_law"].values) == ["paper", "paper"]
    assert ds["boundary_restitution"].attrs["long_name"] == "reading: boundary restitution"
    assert ds["damping_in_backlash"].attrs["long_name"] == "reading: damping in backlash"


def test_readings_dataset_attributes(readings):
    records, ds = readings
    assert_described(ds, textual=tuple(records[0]["reading"]))
    for name in ("within", "judged", "stage"):
        assert ds[name].attrs["units"] == "1", name
    assert long_name_problems(ds) == []
    assert ds.attrs["title"] == "geardyn readings study" and json.loads(ds.attrs["options"]) == {"quick": True}


def test_readings_netcdf_round_trip(tmp_path, readings):
    _, ds = readings
    back = round_trip(ds, tmp_path, "study.nc")
    assert list(back["reading"].values) == list(ds["reading"].values)
    assert list(back["boundary_restitution"].values) == ["0.9", "none"]
    np.testing.assert_array_equal(back["judged"].values, [[0, 4], [2, 4]])
    assert back["stage"].attrs["units"] == "1"


def test_readings_dataset_of_no_records(pair):
    ds = readings_dataset([], GROUPS, pair)
    assert ds.sizes == {"reading": 0, "group": 2} and set(ds.data_vars) == {"within", "judged", "stage"}


# --- friction and the long-name check itself ---------------------------------------------------


def test_friction_long_names(pair):
    fp = friction_along_engagement(pair, speed_rpm=1000.0, power_W=800.0, samples=16)
    ds = friction_dataset(fp, pair)
    assert long_name_problems(ds) == []
    assert "Hertzian" in ds["pressure_Pa"].attrs["long_name"]


def test_long_name_check_finds_shouting_and_lower_case_proper_names():
    ds = xr.Dataset({"a": ("t", [0.0], {"long_name": "MAXIMUM PRESSURE"}),
                     "b": ("t", [0.0], {"long_name": "top lyapunov exponent"}),
                     "c": ("t", [0.0], {"long_name": "XXapproach velocityXX"}),
                     "d": ("t", [0.0], {"long_name": "RMS of the DTE about its mean (NaN: none), Poincare section"})})
    assert [p.split(":")[0] for p in long_name_problems(ds)] == ["a", "b", "c"]
