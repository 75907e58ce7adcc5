"""How a 2-D map's points came out (geardyn.analysis.sweep.MapResult.tally): periodic
(a period found), chaotic (no period and a top Lyapunov exponent above
``CHAOS_THRESHOLD`` = 1e-3, strictly), failed (status not ok) and the largest finite
exponent.

Reference: the small grids below, counted by hand.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import geardyn
from geardyn.analysis.classify import CHAOS_THRESHOLD
from geardyn.analysis.sweep import MapResult, parameter_map

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

NAN = float("nan")


def _map(period, tle, status) -> MapResult:
    period, tle, status = (np.asarray(a) for a in (period, tle, status))
    return MapResult(axes=(("omega", np.arange(period.shape[0], dtype=float)),
                           ("load", np.arange(period.shape[1], dtype=float))),
                     period=period, tle=tle, status=status, impacts_per_period=np.zeros(period.shape),
                     state_fractions=np.zeros((*period.shape, 3)))


def test_the_tally_counts_each_kind_of_point():
    # row 0: period-1, period-2, chaotic (0.05), quasi-periodic (exponent 0)
    # row 1: failed (no period, status 1), long-period (negative exponent), chaotic (0.2), period-4 with a
    #        positive exponent (periodic, not chaotic)
    result = _map(period=[[1, 2, -1, -1], [-1, -1, -1, 4]],
                  tle=[[-0.1, -0.05, 0.05, 0.0], [NAN, -0.01, 0.2, 0.3]],
                  status=[[0, 0, 0, 0], [1, 0, 0, 0]])
    assert result.tally() == {"periodic": 3, "chaotic": 2, "failed": 1, "largest_tle": 0.3}


def test_chaos_needs_an_exponent_strictly_above_the_threshold():
    assert CHAOS_THRESHOLD == 1e-3
    result = _map(period=[[-1, -1, -1]], tle=[[CHAOS_THRESHOLD, 2e-3, NAN]], status=[[0, 0, 0]])
    assert result.tally()["chaotic"] == 1 and result.tally()["periodic"] == 0


def test_the_largest_exponent_skips_the_points_without_one():
    tally = _map(period=[[1, -1]], tle=[[NAN, -0.4]], status=[[0, 2]]).tally()
    assert tally == {"periodic": 1, "chaotic": 0, "failed": 1, "largest_tle": -0.4}
    assert isinstance(tally["largest_tle"], float)


def test_without_any_exponent_the_largest_is_none_and_the_tally_is_json():
    tally = _map(period=[[1, 1], [2, -1]], tle=np.full((2, 2), NAN), status=[[0, 0], [0, 3]]).tally()
    assert tally == {"periodic": 3, "chaotic": 0, "failed": 1, "largest_tle": None}
    assert json.loads(json.dumps(tally)) == tally
    assert all(type(tally[k]) is int for k in ("periodic", "chaotic", "failed"))


def test_the_tally_of_a_computed_map_agrees_with_its_record():
    p = geardyn.DimensionlessParameters(load=0.08, omega=1.2, damping=0.5, error=0.12)
    result = parameter_map(geardyn.ImpactFreeModel(), p, ("omega", [1.0, 1.2]), ("load", [0.06, 0.1]),
                           transient=10, samples=4, lyapunov=True)
    tally, record = result.tally(), result.record()
    periods = [q for row in record["period"] for q in row]
    exponents = [t for row in record["tle"] for t in row if t is not None]
    assert tally["periodic"] == sum(q is not None for q in periods)
    assert tally["failed"] == sum(s != 0 for row in record["status"] for s in row)
    assert tally["largest_tle"] == max(exponents)
    assert tally["periodic"] + tally["chaotic"] <= 4
