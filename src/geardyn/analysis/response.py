"""Frequency response: the response statistics of a sweep over omega followed
up and down (each value seeded with the previous value's attractor,
:func:`~geardyn.analysis.sweep.sweep` with ``continuation``), its jumps, and the ranges
where the two directions settle on different attractors (hysteresis).

The statistics are :func:`~geardyn.analysis.summary.response_statistics` (dimensionless;
:mod:`geardyn.analysis.physical` gives them in SI). For a backlash oscillator the curve
bends to lower frequencies (softening, Kahraman & Singh 1990, J. Sound Vib. 142(1)
49-75, Figs. 4-6): going up, the response follows the resonant branch past the linear
resonance and drops; going down it stays on the non-resonant branch and jumps up.
"""

from __future__ import annotations

import numpy as np

from geardyn.analysis.summary import RESPONSE_FIELDS

#: A jump: the change between adjacent values is more than this share of the curve's
#: range, and more than :data:`JUMP_CONTRAST` times the changes on either side of it (a
#: continuous steep flank changes as much on its neighbouring intervals).
JUMP_SHARE = 0.1
JUMP_CONTRAST = 3.0
#: Up and down differ where their responses part by more than this share of the range.
HYSTERESIS_SHARE = 0.02


def jumps(result, quantity: str = "x_rms") -> list[dict]:
    """The jumps of one direction of a continuation ``result`` (a
    :class:`~geardyn.analysis.sweep.SweepResult`) in its order of travel: the midpoint
    ``value`` of the interval, the ``quantity`` before and after."""
    y = result.response[:, RESPONSE_FIELDS.index(quantity)]
    span = float(np.nanmax(y) - np.nanmin(y)) if np.any(np.isfinite(y)) else 0.0
    change = np.abs(np.diff(y))
    padded = np.concatenate([[0.0], change, [0.0]])
    out = []
    for i in np.flatnonzero(np.isfinite(change)):
        neighbours = np.nan_to_num(max(padded[i], padded[i + 2]))
        if span > 0.0 and change[i] > JUMP_SHARE * span and change[i] > JUMP_CONTRAST * neighbours:
            out.append({"value": float(0.5 * (result.values[i] + result.values[i + 1])), "direction": result.direction.value,
                        "before": float(y[i]), "after": float(y[i + 1])})
    return out


def hysteresis(up, down, quantity: str = "x_rms") -> list[tuple[float, float]]:
    """The ranges (first, last value) where the up and down sweeps of the same values
    settle on different responses (by more than :data:`HYSTERESIS_SHARE` of the range)."""
    order_up, order_down = np.argsort(up.values), np.argsort(down.values)
    values = up.values[order_up]
    column = RESPONSE_FIELDS.index(quantity)
    a, b = up.response[order_up, column], down.response[order_down, column]
    span = float(np.nanmax(np.concatenate([a, b])) - np.nanmin(np.concatenate([a, b])))
    apart = np.abs(a - b) > HYSTERESIS_SHARE * span
    ranges, start = [], None
    for i, flag in enumerate(apart):
        if flag and start is None:
            start = i
        if start is not None and (not flag or i == len(apart) - 1):
            end = i if flag else i - 1
            ranges.append((float(values[start]), float(values[end])))
            start = None
    return ranges
