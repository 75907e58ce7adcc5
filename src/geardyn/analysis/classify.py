"""The kind of a steady state from its period on the Poincare section and its top
Lyapunov exponent (paper 4.5-4.8), and the motion label of a trajectory (paper 4.3: the
kind, with disengagement and tooth back contact when they occur). The one classifier of
geardyn: the CLI, the report and the sweeps all read it."""

from __future__ import annotations

import math

import numpy as np

from geardyn.dynamics.codes import Status

#: The top Lyapunov exponent (per unit tau) above which a motion without a period is chaos.
CHAOS_THRESHOLD = 1e-3


def chaotic(period, tle) -> np.ndarray:
    """Elementwise: no period found (period < 0) and an exponent above ``CHAOS_THRESHOLD``."""
    return (np.asarray(period) < 0) & (np.asarray(tle) > CHAOS_THRESHOLD)


def classify(period: int | None, tle: float | None = None, tol: float = CHAOS_THRESHOLD) -> str:
    """"period-k" when a period was detected; otherwise "chaotic" when the top Lyapunov
    exponent exceeds ``tol`` (per unit tau), "quasi-periodic" when it lies within
    +-``tol``, "long-period" when it is negative (no period up to the detection limit,
    yet contracting), "non-periodic" when no exponent is known."""
    if period is not None and period > 0:
        return f"period-{period}"
    if tle is None or not math.isfinite(tle):
        return "non-periodic"
    if tle > tol:
        return "chaotic"
    if tle >= -tol:
        return "quasi-periodic"
    return "long-period"


def motion(status: Status, period: int | None, tle: float | None = None, disengaged: bool = False,
           back: bool = False) -> str:
    """A label like the paper's: the :func:`classify` kind, "with disengagement" and / or
    "tooth back contact" when the sampled motion shows them (e.g. "period-2 with
    disengagement"); a run that did not end ok is "failed (<status>)"."""
    if status != Status.OK:
        return f"failed ({Status(status).label})"
    extras = [text for flag, text in ((disengaged, "disengagement"), (back, "tooth back contact")) if flag]
    return classify(period, tle) + (" with " + " and ".join(extras) if extras else "")
