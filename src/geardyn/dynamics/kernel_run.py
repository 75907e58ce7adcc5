"""``run_kernel()``: the one call of the integrator (:func:`geardyn.dynamics._kernels.integrate`)
that ``simulate`` and the variational (Lyapunov) runs share: it allocates the kernel's
output arrays, passes the model's numbers, and returns them trimmed as a ``KernelRun``."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from geardyn.dynamics import _kernels as K
from geardyn.dynamics._jit import cached
from geardyn.dynamics.codes import Contact
from geardyn.dynamics.integration import Integration
from geardyn.dynamics.layout import (
    C_LOG,
    G_LOG_R11,
    G_LOG_R22,
    G_P11,
    G_P22,
    Y_X,
    run_settings,
)

if TYPE_CHECKING:
    from geardyn.dynamics.models import KernelArguments


@dataclass(frozen=True)
class KernelRun:
    """What one kernel run wrote: ``status``; the samples (``time``, ``y`` (n, 2), ``mode``,
    ``force`` (n, 2)); the state and mode at every period start (``poincare`` (periods + 1,
    2), ``poincare_mode``); the impact ``log`` rows (tau, kind, v_in, force, outcome) that
    fitted; ``counts`` (the kernel's C_* counters), ``events`` (E_*, sampled periods);
    with the tangent, ``growth`` (sampled periods, 2: ln R11, ln |R22|), ``tangents``
    (sampled periods, 4: the tangent matrix P at each period end before its QR, p11, p21,
    p12, p22; see :func:`monodromy`) and ``sums`` (S_TRACE, S_LOG_RESET)."""

    status: int
    time: np.ndarray
    y: np.ndarray
    mode: np.ndarray
    force: np.ndarray
    poincare: np.ndarray
    poincare_mode: np.ndarray
    log: np.ndarray
    counts: np.ndarray
    events: np.ndarray
    growth: np.ndarray
    tangents: np.ndarray
    sums: np.ndarray


def exponents(growth: np.ndarray, period: float) -> tuple[float, float]:
    """(lambda1, lambda2) per unit tau from a run's per-period ``growth`` (ln R11, ln |R22|)
    over mesh periods of ``period`` (NaN if no period was completed)."""
    if growth.shape[0] == 0:
        return math.nan, math.nan
    s = growth.sum(axis=0) / (growth.shape[0] * period)
    return float(s[G_LOG_R11]), float(s[G_LOG_R22])


def monodromy(tangents: np.ndarray) -> np.ndarray:
    """The Jacobian (2, 2) of the map over a run's sampled periods (saltation matrices at
    every impact included) from its ``tangents``: period k started from the Q of the QR of
    period k - 1 (the identity for the first), P_k = M_k Q_(k-1), so that M_k = P_k Q_(k-1)^T
    and the product is M_n ... M_1, with Q the kernel's own (:func:`geardyn.dynamics._kernels.qr`)."""
    m, q = np.eye(2), np.eye(2)
    for p11, p21, p12, p22 in tangents:
        p = np.array([[p11, p12], [p21, p22]])
        m = p @ q.T @ m
        _, _, q11, q21, q12, q22 = K.qr(p11, p21, p12, p22, math.hypot(p11, p21), False)
        q = np.array([[q11, q12], [q21, q22]])
    return m


def initial_mode(x: float, backlash: float) -> int:
    """The contact mode of a state at rest in time: surface beyond +D, back below -D, else
    disengaged (a plain int for the kernel)."""
    mode = Contact.SURFACE if x > backlash else (Contact.BACK if x < -backlash else Contact.DISENGAGED)
    return int(mode)


#: Called once, without arguments, just before the integrator's first run in this process
#: compiles it (a cold numba cache: about a minute); the command line sets it to say so.
on_compile: Callable[[], None] | None = None
_compiling_announced = False


def integrator_compiled() -> bool:
    """Whether the integrator's machine code is in numba's disk cache (else its first run
    compiles it, about a minute)."""
    return cached(K.integrate)


def _before_the_first_run() -> None:
    global _compiling_announced
    if on_compile is not None and not _compiling_announced and not integrator_compiled():
        _compiling_announced = True
        on_compile()


def run_kernel(args: KernelArguments, x0: tuple[float, float], periods: int, transient: int,
               integration: Integration, samples_per_period: int = 0, log_capacity: int = 0,
               restart: bool = False, tangent: bool = False) -> KernelRun:
    """Integrate ``transient`` + ``periods`` mesh periods of the model ``args`` from x0 at
    tau = 0 (validated inputs): ``samples_per_period`` samples per sampled period, at most
    ``log_capacity`` impacts logged, ``restart`` every sampled period at tau = 0, and the
    tangent matrix over the sampled periods when ``tangent``."""
    _before_the_first_run()
    total = transient + periods
    n = periods * samples_per_period
    out, work = K.buffers(n, total, log_capacity, periods if tangent else 0, args.pulses.shape[0])
    i = integration
    settings = run_settings(total, transient, samples_per_period, i.rtol, i.atol, i.max_steps, i.chatter_velocity,
                            i.fixed_steps, restart, tangent)
    x, v = x0
    status, samples, done = K.integrate(args.numbers, args.table, args.pulses, args.events,
                                        (x, v, initial_mode(x, args.backlash)), settings, out, work)
    out_t, out_y, out_mode, out_force, poincare, poincare_mode, log, counts, events, growth, sums = out
    logged = min(int(counts[C_LOG]), log_capacity)
    return KernelRun(status=int(status), time=out_t[:samples], y=out_y[:samples], mode=out_mode[:samples],
                     force=out_force[:samples], poincare=poincare, poincare_mode=poincare_mode, log=log[:logged],
                     counts=counts, events=events, growth=growth[:done, G_LOG_R11:G_LOG_R22 + 1],
                     tangents=growth[:done, G_P11:G_P22 + 1], sums=sums)


def advance(args: KernelArguments, states: np.ndarray, periods: int, integration: Integration) -> int:
    """Advance each state of ``states`` (n, 2) of the model ``args`` by ``periods`` mesh
    periods from tau = 0, in place (the kernel's batch map, one fresh run per state); the
    worst status of the runs."""
    modes = np.array([initial_mode(x, args.backlash) for x in states[:, Y_X]], dtype=np.int64)
    status = np.zeros(len(states), dtype=np.int64)
    i = integration
    K.advance(args.numbers, args.table, args.pulses, args.events, states, modes, periods, i.rtol, i.atol,
              i.max_steps, i.chatter_velocity, status)
    return int(status.max())
