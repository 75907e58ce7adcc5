"""The kernel's named seam (geardyn.dynamics.layout) against what packs and reads it.

References:
- ``layout``: the indices of the table columns are those of ``tables.COLUMNS`` (the first
  ``tables.HOT`` the hot ones), those of a pulse row ``models.PULSE_COLUMNS``; the packed
  model numbers and run settings are built in the order of their M_* / R_* indices.
- ``layout.Segment``: the segment context of a time-event interval holds the table piece
  that contains the interval, so that a phase in it is located on the sub-segment that
  ``tables.PhaseTable.locate`` finds (u to round-off), and the model's packed inputs.
- ``kernel_run.run_kernel``: the output arrays have the widths N_LOG, N_GROWTH, N_SUMS, and
  the growth and tangents it returns are the G_* columns of the kernel's growth rows.
"""

from __future__ import annotations

import numpy as np
import pytest

from geardyn.dynamics import _kernels as K
from geardyn.dynamics import layout as L
from geardyn.dynamics.integration import Integration
from geardyn.dynamics.kernel_run import run_kernel
from geardyn.dynamics.models import PULSE_COLUMNS, phase_table
from geardyn.dynamics.readings import ARGUED
from geardyn.dynamics.tables import COLUMNS, HOT
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

CASE1 = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, backlash=1.0)


@pytest.fixture(scope="module")
def model():
    return ARGUED.models(table1_pair())["impact"]


def test_table_and_pulse_columns_are_named_in_their_builders_order():
    assert [COLUMNS.index(c) for c in ("contact_stiffness", "contact_damping", "free_damping", "cos",
                                       "entering_stiffness", "entering_damping")] == \
        [L.COL_K_C, L.COL_W_C, L.COL_W_F, L.COL_COS, L.COL_K_ENTERING, L.COL_W_ENTERING]
    assert HOT == L.COL_COS + 1 and max(L.COL_K_C, L.COL_W_C, L.COL_W_F) < HOT
    assert [PULSE_COLUMNS.index(c) for c in ("a", "b", "origin", "width", "peak", "pair", "kind", "starts")] == \
        [L.P_A, L.P_B, L.P_ORIGIN, L.P_WIDTH, L.P_PEAK, L.P_PAIR, L.P_KIND, L.P_STARTS]


def test_packed_numbers_and_settings_are_read_by_their_names(model):
    numbers = model.kernel_arguments(CASE1).numbers
    assert (numbers[L.M_LOAD], numbers[L.M_OMEGA], numbers[L.M_XI], numbers[L.M_ERROR], numbers[L.M_BACKLASH]) == \
        (CASE1.load, CASE1.omega, CASE1.damping, CASE1.error, CASE1.backlash)
    run = L.run_settings(7, 3, 5, 1e-9, 1e-11, 1000, 1e-8, 0, True, False)
    assert (run[L.R_PERIODS], run[L.R_TRANSIENT], run[L.R_SAMPLES], run[L.R_RTOL], run[L.R_ATOL],
            run[L.R_MAX_STEPS], run[L.R_CHATTER_VELOCITY], run[L.R_FIXED_STEPS], run[L.R_RESTART],
            run[L.R_TANGENT]) == (7, 3, 5, 1e-9, 1e-11, 1000, 1e-8, 0, True, False)


def test_the_segment_of_an_interval_locates_its_phases_as_the_table_does(model):
    args = model.kernel_arguments(CASE1)
    table = phase_table(model)
    active = np.zeros(args.pulses.shape[0], dtype=np.bool_)
    t_start, period = 3 * CASE1.period, CASE1.period
    checked = 0
    for j in range(args.events.size - 1):
        a, b = args.events[j], args.events[j + 1]
        if b - a <= 1e-12:
            continue
        seg = K._segment(args.numbers, args.table, args.pulses, active, args.events, j, t_start, period)
        assert isinstance(seg, L.Segment)
        assert (seg.t_start, seg.period, seg.model) == (t_start, period, args.numbers)
        assert np.array_equal(seg.table[L.T_BREAKS], args.table[L.T_BREAKS]) and np.array_equal(seg.pulses, args.pulses)
        phases = np.linspace(a, b, 7)[1:-1]
        sub, u = table.locate(phases)
        for phase, s, w in zip(phases, sub, u):
            assert K._phase(t_start + phase * period, seg) == pytest.approx(phase, abs=1e-13)
            found, v = K._locate(phase, seg)
            assert found == s and v == pytest.approx(w, abs=1e-9)
        checked += 1
    assert checked >= 3


def test_run_outputs_have_the_layouts_widths(model):
    run = run_kernel(model.kernel_arguments(CASE1), (0.0, 0.0), 4, 2, Integration(), samples_per_period=8,
                     log_capacity=50, tangent=True)
    assert run.log.shape[1] == L.N_LOG and run.sums.shape == (L.N_SUMS,)
    assert run.growth.shape == (4, L.G_LOG_R22 - L.G_LOG_R11 + 1)
    assert run.tangents.shape == (4, L.G_P22 - L.G_P11 + 1) and L.G_P22 + 1 == L.N_GROWTH
    assert run.y.shape == (32, 2) and run.force.shape == (32, 2)
