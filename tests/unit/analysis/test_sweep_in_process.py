"""The record and the summary line of a sweep's result (geardyn.analysis.sweep.SweepResult),
built in this process (in a sweep with local worker processes ``record`` runs in the parent,
``_periods`` and ``_exponents`` nowhere else).

Reference (by hand, from the docstrings: null for no period and for no exponent; the motion
is ``classify``'s; ``transitions`` read in increasing order): a sweep of omega at 0.75, 1.0,
1.25, 1.5 with periods 1, 2, none, none, exponents -0.1, -0.05, 0.02, not computed, and the
last run failed (status 2, diverged). Its motions are period-1, period-2, chaotic (no period,
exponent 0.02 above the threshold 1e-3) and non-periodic (no period, no exponent); its
transitions a period-doubling at 0.875 (1 -> 2) and one to non-periodic at 1.125; two values
are periodic and one failed.
"""

from __future__ import annotations

import json
import math

import numpy as np

from geardyn.analysis.summary import RESPONSE_FIELDS
from geardyn.analysis.sweep import SweepResult

VALUES = [0.75, 1.0, 1.25, 1.5]


def _result() -> SweepResult:
    n = len(VALUES)
    response = np.arange(n * len(RESPONSE_FIELDS), dtype=float).reshape(n, len(RESPONSE_FIELDS))
    fractions = np.array([[0.0, 1.0, 0.0], [0.25, 0.75, 0.0], [0.5, 0.25, 0.25], [0.0, 0.0, 0.0]])
    return SweepResult(vary="omega", values=np.asarray(VALUES), poincare=np.zeros((n, 4, 2)),
                       period=np.array([1, 2, -1, -1], dtype=np.int64), tle=np.array([-0.1, -0.05, 0.02, math.nan]),
                       status=np.array([0, 0, 0, 2], dtype=np.int64), impacts_per_period=np.zeros(n),
                       double_zone_share=np.full(n, math.nan), state_fractions=fractions, response=response,
                       direction="up")


def test_the_record_of_a_sweep():
    record = _result().record()
    assert record == {
        "direction": "up", "values": VALUES, "period": [1, 2, None, None], "tle": [-0.1, -0.05, 0.02, None],
        "motion": ["period-1", "period-2", "chaotic", "non-periodic"],
        "state_fractions": [[0.0, 1.0, 0.0], [0.25, 0.75, 0.0], [0.5, 0.25, 0.25], [0.0, 0.0, 0.0]],
        "status": [0, 0, 0, 2],
        "response": {name: [float(i + len(RESPONSE_FIELDS) * row) for row in range(len(VALUES))]
                     for i, name in enumerate(RESPONSE_FIELDS)},
        "transitions": [{"value": 0.875, "kind": "period-doubling", "from": "period-1", "to": "period-2"},
                        {"value": 1.125, "kind": "to non-periodic", "from": "period-2", "to": "non-periodic"}]}
    again = json.loads(json.dumps(record, allow_nan=False))      # JSON as it is: no NaN, nulls for the gaps
    assert again == record


def test_the_summary_line_of_a_sweep():
    assert repr(_result()) == "SweepResult(omega from 0.75 to 1.5, 4 values, up; 2 periodic, 1 failed, 2 transitions)"
