"""The seam between Python and the numba kernel (:mod:`geardyn.dynamics._kernels`), named:
the index of every entry of the packed model numbers, of a pulse row, of the run settings
and of the counters the kernel writes, and the two builders that pack the numbers and the
settings in that order. Plain ints, so that the kernel reads them as compile-time
constants; nothing outside this module indexes the kernel's tuples with a bare number."""

from __future__ import annotations

#: The packed model numbers: the model kind, F, omega, xi, eps, D, the restitution and the
#: hysteresis factor of the boundary impacts, the boundary law.
M_KIND, M_LOAD, M_OMEGA, M_XI, M_ERROR, M_BACKLASH, M_RESTITUTION, M_HYSTERESIS, M_LAW = range(9)
#: The columns of a pulse row (``geardyn.dynamics.models.PULSE_COLUMNS``).
P_A, P_B, P_ORIGIN, P_WIDTH, P_PEAK, P_PAIR, P_KIND, P_STARTS = range(8)
#: The run settings: mesh periods in all, transient periods, samples per sampled period,
#: rtol, atol, the step budget, the chatter velocity, fixed RK4 steps per period (0: the
#: adaptive method), restart every sampled period at tau = 0, the tangent matrix.
(R_PERIODS, R_TRANSIENT, R_SAMPLES, R_RTOL, R_ATOL, R_MAX_STEPS, R_CHATTER_VELOCITY, R_FIXED_STEPS, R_RESTART,
 R_TANGENT) = range(10)
#: The counters of a run (steps, rejected steps, impacts, the longest run of consecutive
#: boundary impacts, chatter sticks, right-hand side evaluations).
C_STEPS, C_REJECTED, C_LOG, C_MAX_RUN, C_STICKS, C_EVALS = range(6)
N_COUNTS = 6
#: The state events of the sampled periods (rebounds, entries into contact, sticks, kinks,
#: exits from contact, grazings).
E_REBOUNDS, E_ENTRIES, E_STICKS, E_KINKS, E_LEAVES, E_GRAZING = range(6)
N_EVENTS = 6
#: The sums of a tangent run: the integral of trace J, the sum of ln |r| at the resets.
S_TRACE, S_LOG_RESET = range(2)


def model_numbers(kind: int, load: float, omega: float, damping: float, error: float, backlash: float,
                  restitution: float, hysteresis: float, law: int) -> tuple:
    """The packed model numbers, in the order of the M_* indices."""
    return (int(kind), load, omega, damping, error, backlash, restitution, hysteresis, int(law))


def run_settings(periods: int, transient: int, samples_per_period: int, rtol: float, atol: float, max_steps: int,
                 chatter_velocity: float, fixed_steps: int, restart: bool, tangent: bool) -> tuple:
    """The run settings, in the order of the R_* indices."""
    return (periods, transient, samples_per_period, rtol, atol, max_steps, chatter_velocity, fixed_steps,
            bool(restart), bool(tangent))
