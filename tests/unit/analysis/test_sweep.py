"""Bifurcation sweeps (geardyn.analysis.sweep: sweep, transitions, SweepResult).

References:
- The contract of the module docstring of geardyn.analysis.sweep: the result does not
  depend on the executor (None, an int of local processes, or any
  concurrent.futures.Executor such as a Dask ``Client.get_executor()``), values are
  handled in chunks of ``chunk_size``; with ``continuation`` each value is seeded with
  the previous value's final state, "up" in increasing, "down" in decreasing order, "both"
  as two chains; every value is validated before any work.
- ``transitions`` (its docstring): a period change from p to 2p is a period-doubling, to
  -1 (no period found) "to non-periodic", from -1 "to periodic"; at an unchanged period
  p > 0 a "jump" is reported when the nearest Poincare x of the first p points moves by
  more than ``jump * (1 + max |x|)``; each change is placed at the midpoint of the two
  values. The names follow the paper's Table 7 (src/geardyn/parameters/published.toml
  [table7]: "period-doubling 1 -> 2", "jump in bifurcation curve and TLE", ...).
- Dask: distributed.Client.get_executor returns a concurrent.futures.Executor
  (https://distributed.dask.org/en/stable/api.html#distributed.Client.get_executor).

The sweep of the tests: impact model, F 0.1, xi 0.15, eps 0.2 (the CLI's defaults, the
paper's Table 7 sweep), omega 0.8 ... 1.6, 60 transient and 24 sampled periods; the impact
model of readings.ARGUED at the restitution used before issue 23 (0.55499), as written.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import math

import numpy as np
import pytest

import geardyn.analysis.sweep as sweep_module
from geardyn.analysis.summary import response_statistics
from geardyn.analysis.store import chunk_folder, is_chunk_store
from geardyn.analysis.sweep import STATE_SAMPLES, Direction, SweepResult, sweep, transitions
from geardyn.dynamics.codes import Contact
from geardyn.dynamics.models import ImpactFreeModel, MeshExcitation
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter

from geardyn.dynamics.readings import ARGUED, ISSUE12
from geardyn.parameters.paper import table1_pair

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

#: The force law and shared damping (``readings.ARGUED``) that these tests were written on.
ARGUED_IMPACT = ARGUED.models(table1_pair())["impact"]

MODEL = ARGUED_IMPACT
#: At the calibrated restitution of the defaults before issue 23 (K mesh, 0.55499), the one the sweep was written on.
BASE = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, backlash=1.0,
                               restitution=ARGUED.restitution(table1_pair()))
VALUES = np.linspace(0.8, 1.6, 12)
RUN = {"transient": 60, "samples": 24}
FIELDS = ("values", "poincare", "period", "tle", "status", "impacts_per_period")


@pytest.fixture(scope="module")
def serial() -> SweepResult:
    (result,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, **RUN)
    return result


def _assert_same(a: SweepResult, b: SweepResult) -> None:
    assert a.direction == b.direction and a.vary == b.vary
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), name   # NaN tle when not computed


def test_serial_result_shapes(serial):
    n = VALUES.size
    assert serial.direction == "fixed" and serial.vary == "omega"
    assert np.array_equal(serial.values, VALUES)
    assert serial.poincare.shape == (n, RUN["samples"], 2)
    assert serial.period.shape == serial.tle.shape == serial.status.shape == (n,)
    assert serial.period.dtype == np.int64 and serial.status.dtype == np.int64
    assert np.all(serial.status == 0)
    assert np.all(np.isfinite(serial.tle))                 # lyapunov=True: computed at every value
    assert np.all(np.isfinite(serial.poincare))
    # the sweep is not trivial: more than one kind of motion along it
    assert len(set(serial.period.tolist())) > 1


def test_without_lyapunov_the_exponent_is_nan():
    (result,) = sweep(MODEL, BASE, "omega", VALUES[:2], transient=10, samples=4)
    assert np.all(np.isnan(result.tle))


def test_result_does_not_depend_on_the_executor(serial):
    (chunked,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, executor=None, chunk_size=3, **RUN)
    (processes,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, executor=2, chunk_size=3, **RUN)
    (one_worker,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, executor=1, chunk_size=5, **RUN)
    for other in (chunked, processes, one_worker):
        _assert_same(serial, other)


def test_continuation_both_orders_and_seeds(serial):
    shuffled = VALUES[[5, 0, 11, 3, 8, 1]]
    up, down = sweep(MODEL, BASE, "omega", shuffled, continuation="both", **RUN)
    assert (up.direction, down.direction) == (Direction.UP, Direction.DOWN)
    assert [type(r.record()["direction"]) for r in (up, down)] == [str, str]
    assert np.array_equal(up.values, np.sort(shuffled))
    assert np.array_equal(down.values, np.sort(shuffled)[::-1])
    # the first value of each chain starts from x0 like the fixed run
    for chain, index in ((up, 0), (down, 11)):
        assert chain.values[0] == VALUES[index]
        assert np.array_equal(chain.poincare[0], serial.poincare[index])
        assert chain.period[0] == serial.period[index]
        assert chain.status[0] == serial.status[index]
    # the second value of "up" starts from the first value's final state
    (seeded,) = sweep(MODEL, BASE, "omega", up.values[1:2], x0=tuple(up.poincare[0, -1]), **RUN)
    assert np.array_equal(up.poincare[1], seeded.poincare[0])
    (single,) = sweep(MODEL, BASE, "omega", shuffled, continuation=Direction.DOWN, **RUN)
    _assert_same(down, single)


def _synthetic(values, periods, x=None, samples=4) -> SweepResult:
    values = np.asarray(values, dtype=float)
    n = values.size
    poincare = np.zeros((n, samples, 2))
    if x is not None:
        poincare[:, :, 0] = np.asarray(x, dtype=float)[:, None]
    return SweepResult(vary="omega", values=values, poincare=poincare, period=np.asarray(periods, dtype=np.int64),
                       tle=np.full(n, math.nan), status=np.zeros(n, dtype=np.int64),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, math.nan),
                       state_fractions=np.zeros((n, 3)), response=np.zeros((n, 6)), direction="fixed")


def test_transitions_period_changes():
    values = np.arange(8.0)
    found = transitions(_synthetic(values, [1, 1, 2, 2, 4, -1, -1, 2]))
    assert found == [
        {"value": 1.5, "kind": "period-doubling", "from": "period-1", "to": "period-2"},
        {"value": 3.5, "kind": "period-doubling", "from": "period-2", "to": "period-4"},
        {"value": 4.5, "kind": "to non-periodic", "from": "period-4", "to": "non-periodic"},
        {"value": 6.5, "kind": "to periodic", "from": "non-periodic", "to": "period-2"},
    ]
    # the values are read in increasing order whatever the order of the result
    reverse = _synthetic(values[::-1], [2, -1, -1, 4, 2, 2, 1, 1])
    assert transitions(reverse) == found
    other = transitions(_synthetic([0.0, 1.0, 2.0], [4, 2, 3]))
    assert [t["kind"] for t in other] == ["inverse period-doubling", "period change"]


def test_transitions_jump_at_equal_period():
    # threshold jump * (1 + max |x|) with the default jump 0.05
    jumped = transitions(_synthetic([1.0, 2.0], [1, 1], x=[0.0, 0.06]))      # 0.06 > 0.05 * 1.06
    assert jumped == [{"value": 1.5, "kind": "jump", "from": "period-1", "to": "period-1"}]
    assert transitions(_synthetic([1.0, 2.0], [1, 1], x=[0.0, 0.05])) == []  # 0.05 < 0.05 * 1.05
    assert transitions(_synthetic([1.0, 2.0], [1, 1], x=[0.0, 0.05]), jump=0.01)[0]["kind"] == "jump"
    # no jump test without a period
    assert transitions(_synthetic([1.0, 2.0], [-1, -1], x=[0.0, 5.0])) == []


def _no_work(*args, **kwargs):
    raise AssertionError("the sweep started integrating before validating its input")


@pytest.mark.parametrize("vary, values, kwargs", [
    ("speed", [1.0, 1.1], {}),
    ("omega", [], {}),
    ("omega", [1.0, math.nan], {}),
    ("omega", [1.0, math.inf], {}),
    ("omega", [1.0, 1.1, -1.0], {}),           # the last value is invalid for DimensionlessParameters
    ("damping", [0.1, -0.2], {}),
    ("omega", [1.0, 1.1], {"continuation": "sideways"}),
    ("omega", [1.0, 1.1], {"executor": 0}),
    ("omega", [1.0, 1.1], {"executor": -2}),
], ids=["vary-speed", "empty", "nan", "inf", "omega-negative", "damping-negative", "continuation", "workers0",
        "workers-2"])
def test_invalid_input_raises_before_any_work(monkeypatch, vary, values, kwargs):
    monkeypatch.setattr(sweep_module, "simulate", _no_work)
    with pytest.raises(InvalidParameter):
        sweep(MODEL, BASE, vary, values, transient=5, samples=5, **kwargs)


def test_a_value_the_model_refuses_stops_the_sweep_before_any_work(monkeypatch):
    """Switching pulses in the model's own time last duration omega_n omega / (2 pi)
    periods, about 1.6 at omega 1.2 and more than the model's 4 at omega 3.5: a sweep up to
    3.5 is refused before its first value runs, naming the option; up to 2.5 it is not.
    Measured on the defaults before issue 23 (readings.ISSUE12: K mesh, at its restitution
    0.55499 in ``BASE``)."""
    monkeypatch.setattr(sweep_module, "simulate", _no_work)
    model = dataclasses.replace(ISSUE12, pulses="model").models(table1_pair())["impact"]
    with pytest.raises(InvalidParameter) as info:
        sweep(model, BASE, "omega", [1.0, 2.0, 3.5], transient=5, samples=5)
    assert info.value.field == "pulse_time"
    with pytest.raises(AssertionError, match="before validating"):      # valid: the work starts
        sweep(model, BASE, "omega", [1.0, 2.5], transient=5, samples=5)


def test_dask_executor_gives_the_serial_result(serial):
    distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed "
                                      "(pip install 'dask[distributed]')")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        (result,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, executor=client.get_executor(),
                          chunk_size=3, **RUN)
    _assert_same(serial, result)                          # about 4 s with the cluster's start-up (not slow)


def test_transitions_report_impacts_per_cycle_and_the_impact_zone():
    """Table 10's kind of transition ("two boundary impacts per cycle -> one") and Table 7's
    ("boundary impact region from the double- to the single-tooth zone")."""
    r = _synthetic([0.1, 0.2, 0.3, 0.4], [1, 1, 1, 1], x=[1.0, 1.0, 1.0, 1.0])
    r = dataclasses.replace(r, impacts_per_period=np.array([2.0, 2.0, 1.0, 1.0]),
                            double_zone_share=np.array([1.0, 1.0, 1.0, 0.0]))
    found = transitions(r)
    kinds = [(t["kind"], round(t["value"], 10)) for t in found]
    assert ("boundary impacts per cycle", 0.25) in kinds
    assert ("boundary impact zone", 0.35) in kinds
    zone = next(t for t in found if t["kind"] == "boundary impact zone")
    assert (zone["from"], zone["to"]) == ("double-tooth zone", "single-tooth zone")
    both = dataclasses.replace(r, double_zone_share=np.array([1.0, 0.5, 0.5, np.nan]))
    zones = [(t["from"], t["to"]) for t in transitions(both) if t["kind"] == "boundary impact zone"]
    assert zones == [("double-tooth zone", "both zones")]          # none (NaN: no impacts) is no change


def test_meshing_state_fractions_sum_to_one_and_see_the_contact():
    """Maps and sweeps give the fractions of time in surface meshing, disengagement and
    back contact: they sum to 1; a heavy load keeps the teeth in surface contact. On the
    impact-free model before issue 23 (potential-energy stiffness, no friction factor, damping
    in the backlash), the one it was written on."""
    base = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, restitution=0.555)
    model = ImpactFreeModel(MeshExcitation(stiffness="tvms", friction=False), damping_in_backlash=True)
    r = sweep(model, base, "load", [0.05, 5.0], transient=100, samples=20)[0]
    np.testing.assert_allclose(r.state_fractions.sum(axis=1), 1.0, rtol=1e-12)
    assert r.state_fractions[1, Contact.SURFACE] == 1.0          # load 5: always tooth surface meshing
    assert r.state_fractions[0, Contact.DISENGAGED] > 0.0        # load 0.05: some disengagement


@pytest.mark.parametrize("load, error, damping, back", [(0.1, 0.2, 0.15, False), (0.06, 0.3, 0.1, True)],
                         ids=["surface-only", "both-boundaries"])
def test_a_sweep_row_is_what_its_simulation_gives(load, error, damping, back):
    """Each row of a sweep, recomputed here from the raw simulation of that value: the
    Poincare points of the sampled periods, the boundary impacts of the sampled periods per
    period, the share of them whose mesh phase tau / T mod 1 lies in the double-tooth zone
    [0, eps_alpha - 1), the meshing-state fractions of the samples, and the top Lyapunov
    exponent of the tangent carried over the sampled periods (simulate(lyapunov=True)),
    within 1e-3 of top_lyapunov's two trajectories from the first sampled state. At two
    operating points, the second with tooth-back impacts as well. (It was F = 0.05 until the
    switching impacts' K was taken at the exact instants of the switches, issue 12: there the
    orbit now chatters, 27 consecutive impacts, and the two methods part over 24 periods,
    0.212 against 0.179, and over 100, 0.193 against -0.157; docs/model.md 8 says so.)"""
    from geardyn.analysis.lyapunov import top_lyapunov
    from geardyn.dynamics import _kernels as K
    from geardyn.dynamics.simulate import Integration, simulate

    model = ARGUED_IMPACT
    base = DimensionlessParameters(load=load, omega=1.2, damping=damping, error=error, restitution=0.555)
    transient, samples = 80, 24
    row = sweep(model, base, "omega", [1.2], transient=transient, samples=samples, lyapunov=True)[0]
    settings = Integration(rtol=1e-9, atol=1e-11)                     # the sweep's default
    tr = simulate(model, base, periods=samples, transient=transient,
                  integration=dataclasses.replace(settings, samples_per_period=STATE_SAMPLES))
    np.testing.assert_array_equal(row.poincare[0], tr.poincare[transient + 1:])
    times, kinds = tr.impacts["time"], tr.impacts["kind"]
    boundary = np.isin(kinds, (K.SURFACE_BOUNDARY, K.BACK_BOUNDARY)) & (times >= transient * base.period)
    assert boundary.sum() >= samples // 2                             # boundary impacts in most periods
    assert (kinds[boundary] == K.BACK_BOUNDARY).any() == back
    assert row.impacts_per_period[0] == boundary.sum() / samples
    phase = np.mod(times[boundary] / base.period, 1.0)
    share = np.mean(phase < model.excitation.double_zone_fraction)
    assert 0 < share < 1                                              # both zones occur at this value
    assert row.double_zone_share[0] == share
    modes = [np.mean(tr.contact == c) for c in Contact]
    np.testing.assert_array_equal(row.state_fractions[0], modes)
    np.testing.assert_array_equal(row.response[0], response_statistics(tr))
    # the exponent: the tangent of the same kernel run, on the same trajectory bit for bit
    carried = simulate(model, base, periods=samples, transient=transient, lyapunov=True,
                       integration=dataclasses.replace(settings, samples_per_period=STATE_SAMPLES))
    np.testing.assert_array_equal(carried.poincare, tr.poincare)
    assert row.tle[0] == carried.exponents[0]
    # ... which the two-trajectory method confirms (measured over these 24 periods: 5e-5 relative
    # on the chaotic first value, 3e-8 on the contracting second)
    tle, _ = top_lyapunov(model, base, periods=samples, transient=0, x0=tuple(tr.poincare[transient]),
                          integration=settings)
    assert row.tle[0] == pytest.approx(tle, rel=1e-3)


def test_axis_is_num_evenly_spaced_values_checked():
    np.testing.assert_array_equal(sweep_module.axis(0.5, 2.5, 5), [0.5, 1.0, 1.5, 2.0, 2.5])
    for args, field in (((0.0, 1.0, 1), "num"), ((0.0, 1.0, 10**6 + 1), "num"), ((math.nan, 1.0, 3), "start"),
                        ((0.0, math.inf, 3), "stop"), ((True, 1.0, 3), "start"), (("0", 1.0, 3), "start")):
        with pytest.raises(InvalidParameter) as info:
            sweep_module.axis(*args)
        assert info.value.field == field


def test_a_map_cell_is_the_sweep_row_of_its_two_values():
    """parameter_map on a 2 x 3 grid: cell (i, j) is the sweep row of (first[i], second[j])."""
    loads, omegas = np.array([0.08, 0.12]), np.array([1.0, 1.2, 1.4])
    run = {"transient": 20, "samples": 8}
    m = sweep_module.parameter_map(MODEL, BASE, ("load", loads), ("omega", omegas), lyapunov=True, chunk_size=4, **run)
    assert [name for name, _ in m.axes] == ["load", "omega"]
    assert m.period.shape == m.tle.shape == m.status.shape == m.impacts_per_period.shape == (2, 3)
    assert m.state_fractions.shape == (2, 3, 3)
    for i, load in enumerate(loads):
        (row,) = sweep(MODEL, dataclasses.replace(BASE, load=float(load)), "omega", omegas, lyapunov=True, **run)
        np.testing.assert_array_equal(m.period[i], row.period)
        np.testing.assert_array_equal(m.tle[i], row.tle)
        np.testing.assert_array_equal(m.status[i], row.status)
        np.testing.assert_array_equal(m.impacts_per_period[i], row.impacts_per_period)
        np.testing.assert_array_equal(m.state_fractions[i], row.state_fractions)
    with pytest.raises(InvalidParameter, match="two different parameters"):
        sweep_module.parameter_map(MODEL, BASE, ("load", loads), ("load", loads), **run)


def test_a_worker_ends_when_its_parent_is_gone(tmp_path):
    """_end_with_parent in a forked child of a short-lived parent: the child, which would
    sleep for a minute, is gone (or a zombie awaiting its reaper) within 5 s of the
    parent's exit."""
    import os
    import subprocess
    import sys
    import time
    from pathlib import Path

    code = ("import os, time\nfrom geardyn.analysis.sweep import _end_with_parent\npid = os.fork()\n"
            "if pid == 0:\n    _end_with_parent()\n    time.sleep(60)\n    os._exit(0)\nprint(pid, flush=True)\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}          # this test's geardyn
    child = int(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                               check=True, env=env).stdout)
    stat = Path(f"/proc/{child}/stat")
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline:
        try:
            if stat.read_text().rsplit(")", 1)[1].split()[0] == "Z":
                break
        except (FileNotFoundError, ProcessLookupError):
            break
        time.sleep(0.1)
    else:
        pytest.fail(f"the child {child} outlived its parent by 5 s")


class _Recording(concurrent.futures.ThreadPoolExecutor):
    """An executor that counts the tasks sent to it."""

    def __init__(self):
        super().__init__(max_workers=2)
        self.submitted = 0

    def submit(self, *args, **kwargs):
        self.submitted += 1
        return super().submit(*args, **kwargs)


def test_tasks_go_to_the_executor_and_progress_counts_every_value(serial):
    done = []
    with _Recording() as pool:
        (result,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, executor=pool, chunk_size=5,
                          progress=done.append, **RUN)
    assert pool.submitted == 3                                       # 12 values in chunks of 5
    assert sorted(done) == [2, 5, 5]
    _assert_same(serial, result)


def test_local_workers_are_a_process_pool_that_ends_with_its_parent():
    with sweep_module.pool_of(2) as pool:
        assert isinstance(pool, concurrent.futures.ProcessPoolExecutor)
        assert pool._initializer is sweep_module._end_with_parent
        assert pool.submit(abs, -3).result() == 3
    with pytest.raises(RuntimeError):                   # shut down when the block ends
        pool.submit(abs, -3)
    for executor in (1, None):
        with sweep_module.pool_of(executor) as pool:
            assert pool is None
    given = concurrent.futures.ThreadPoolExecutor(1)
    with sweep_module.pool_of(given) as pool:
        assert pool is given
    assert given.submit(abs, -4).result() == 4          # the caller's executor stays open
    given.shutdown()
    with pytest.raises(InvalidParameter) as info:
        with sweep_module.pool_of(sweep_module.MAX_WORKERS + 1):
            pass
    assert info.value.field == "workers"


def test_a_stored_sweep_resumes_without_recomputing(monkeypatch, tmp_path, serial):
    """With a store, a second run of the same sweep reads every chunk back (no integration)
    and gives the same result; another sweep (other x0) is refused there."""
    store = tmp_path / "sweep.zarr"
    (first,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, chunk_size=5, store=store, **RUN)
    _assert_same(serial, first)
    assert is_chunk_store(chunk_folder(store) / MODEL.name) and not store.exists()   # beside the result, by model
    monkeypatch.setattr(sweep_module, "simulate", _no_work)
    done = []
    (again,) = sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, chunk_size=5, store=store, progress=done.append,
                     **RUN)
    _assert_same(serial, again)
    assert sorted(done) == [2, 5, 5]
    with pytest.raises(InvalidParameter, match="different sweep"):
        sweep(MODEL, BASE, "omega", VALUES, lyapunov=True, chunk_size=5, store=store, x0=(0.1, 0.0), **RUN)
    with pytest.raises(InvalidParameter, match="different sweep"):
        sweep(MODEL, dataclasses.replace(BASE, load=0.11), "omega", VALUES, lyapunov=True, chunk_size=5,
              store=store, **RUN)


def test_a_continuation_both_ways_counts_twice_against_the_budget(monkeypatch):
    monkeypatch.setattr(sweep_module, "simulate", _no_work)
    monkeypatch.setattr(sweep_module, "MAX_POINTS", 2 * 12 * 24 - 1)
    sweep_module._validate(MODEL, BASE, {"omega": VALUES}, 60, 24, (0.0, 0.0))   # 12 x 24 fits
    with pytest.raises(InvalidParameter, match="Poincare points"):
        sweep(MODEL, BASE, "omega", VALUES, continuation="both", **RUN)        # 2 x 12 x 24 does not
