"""``run_kernel``'s entry and ``simulate``'s use of it: the compilation notice (``on_compile``, which the command line
sets to say that the first run compiles the integrator, about a minute) and the kernel's
event counters.

References:
- ``kernel_run.on_compile``: called once, without arguments, before the first run of the
  process when numba's cache holds no machine code of the integrator; never when it does
  or when no hook is set.
- ``KernelRun.events``: the number of rebounds, entries, ... of the sampled periods
  (``_kernels.E_*``), integers as the step counters ``counts``; every rebound and entry
  is also a row of the impact log (outcome ``Outcome.REBOUND`` / ``Outcome.ENTER``), so
  with a log large enough and no transient the two agree.
- ``simulate``: ``Trajectory.exponents`` only "when asked for" (``lyapunov=True``), None
  otherwise; the trajectory is the same bit for bit either way.
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.dynamics import _kernels as K
from geardyn.dynamics import kernel_run as kr
from geardyn.dynamics.codes import Outcome, Status
from geardyn.dynamics.readings import ARGUED
from geardyn.dynamics.simulate import Integration, simulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

#: Section 4.5's point: rebounds and entries into meshing in every period.
SECTION_45 = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, backlash=1.0, restitution=0.555)


@pytest.fixture
def fresh_process(monkeypatch):
    """A process that has not announced a compilation yet; returns the hook's calls."""
    calls = []
    monkeypatch.setattr(kr, "_compiling_announced", False)
    monkeypatch.setattr(kr, "on_compile", lambda: calls.append("compiling"))
    return calls


def test_a_cold_cache_is_announced_once(fresh_process, monkeypatch):
    monkeypatch.setattr(kr, "integrator_compiled", lambda: False)
    kr._before_the_first_run()
    kr._before_the_first_run()
    assert fresh_process == ["compiling"]


def test_a_warm_cache_is_not_announced(fresh_process, monkeypatch):
    monkeypatch.setattr(kr, "integrator_compiled", lambda: True)
    kr._before_the_first_run()
    assert fresh_process == []


def test_no_hook_set_is_no_error_on_a_cold_cache(monkeypatch):
    """Library use (no command line): nothing to call, the run just compiles."""
    monkeypatch.setattr(kr, "_compiling_announced", False)
    monkeypatch.setattr(kr, "on_compile", None)
    monkeypatch.setattr(kr, "integrator_compiled", lambda: False)
    kr._before_the_first_run()
    assert kr._compiling_announced is False


@pytest.fixture(scope="module")
def model():
    return ARGUED.models(table1_pair())["impact"]


@pytest.fixture(scope="module")
def run(model):
    return kr.run_kernel(model.kernel_arguments(SECTION_45), (0.0, 0.0), 20, 0, Integration(),
                         samples_per_period=0, log_capacity=1000)


def test_event_counters_are_integer_counts_that_match_the_log(run):
    assert run.status == Status.OK
    assert run.events.shape == (K.N_EVENTS,)
    assert np.issubdtype(run.events.dtype, np.integer)          # counts, as run.counts
    assert run.log.shape[0] < 1000                               # nothing left out of the log
    outcome = run.log[:, 4]
    assert run.events[K.E_REBOUNDS] == np.count_nonzero(outcome == Outcome.REBOUND) > 0
    assert run.events[K.E_ENTRIES] == np.count_nonzero(outcome == Outcome.ENTER) > 0


def test_simulate_carries_the_exponents_only_when_asked(model):
    plain = simulate(model, SECTION_45, periods=3, transient=0)
    assert plain.exponents is None
    with_tangent = simulate(model, SECTION_45, periods=3, transient=0, lyapunov=True)
    assert len(with_tangent.exponents) == 2 and all(np.isfinite(with_tangent.exponents))
    np.testing.assert_array_equal(with_tangent.x, plain.x)
