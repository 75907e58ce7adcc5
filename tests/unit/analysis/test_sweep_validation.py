"""The inputs of a sweep, its start states and its store both ways (geardyn.analysis.sweep).

References:
- ``_validate`` (its docstring and body): ``samples`` must be an integer from 1 to 10^5,
  checked before anything else of the sweep is looked at (a typo must not start a run of
  millions of periods).
- ``sweep``'s docstring: every value starts from ``x0``, (x, x') or a ``StartState`` taken
  at that value; ``codes.StartState``: REST is x = 0, x' = 0, CONTACT is static tooth
  surface contact x = D + F / k_c(0), x' = 0.
- k_c(0) by hand for the impact-free model with the square wave stiffness and no friction
  factor (docs/model.md 3; MeshExcitation): kbar is R ks in the double-tooth zone
  [0, f) and ks in the single-tooth zone with mean f R ks + (1 - f) ks = 1, so at phase 0
  k_c = R / (1 + f (R - 1)); R = 1.7 and f = eps - 1 of the Table 1 pair (21 / 26 teeth,
  module 5 mm, 20 degrees).
- ``sweep`` with ``store``: every finished chunk is written to the zarr store and a rerun
  of the same sweep reads it back; a continuation "both" runs the values twice (two
  chains, up and down), so the store holds twice as many rows as values.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import geardyn.analysis.sweep as sweep_module
from geardyn.analysis.sweep import sweep
from geardyn.dynamics.codes import StartState
from geardyn.dynamics.models import ImpactFreeModel, MeshExcitation
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

#: The impact-free model on the square wave without friction factors: k_c(0) is known by hand.
MODEL = ImpactFreeModel(MeshExcitation(stiffness="square", friction=False))
BASE = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, backlash=1.0, restitution=0.555)
RUN = {"transient": 5, "samples": 4}


def _no_work(*args, **kwargs):
    raise AssertionError("the sweep started integrating before validating its input")


def test_samples_are_refused_above_ten_to_the_five_before_anything_else(monkeypatch):
    """10^5 samples pass the check of the samples (the next error is the unknown parameter),
    10^5 + 1 are refused as samples."""
    monkeypatch.setattr(sweep_module, "simulate", _no_work)
    with pytest.raises(InvalidParameter) as info:
        sweep(MODEL, BASE, "no-such-parameter", [1.0], transient=5, samples=10**5)
    assert info.value.field == "vary"
    with pytest.raises(InvalidParameter) as info:
        sweep(MODEL, BASE, "no-such-parameter", [1.0], transient=5, samples=10**5 + 1)
    assert info.value.field == "samples"


def _same_runs(a, b, rtol=0.0) -> None:
    np.testing.assert_allclose(a.poincare, b.poincare, rtol=rtol, atol=0.0)
    np.testing.assert_array_equal(a.period, b.period)
    np.testing.assert_array_equal(a.status, b.status)


def test_a_rest_start_state_is_the_origin():
    (rest,) = sweep(MODEL, BASE, "omega", [1.0, 1.2], x0=StartState.REST, **RUN)
    (origin,) = sweep(MODEL, BASE, "omega", [1.0, 1.2], x0=(0.0, 0.0), **RUN)
    _same_runs(rest, origin)


def test_a_contact_start_state_is_static_contact_at_each_value():
    """At loads 0.1 and 0.3 every value starts at D + F / k_c(0) with k_c(0) by hand
    (module docstring), not at one common state."""
    r, f = MODEL.excitation.stiffness_ratio, table1_pair().contact_ratio - 1.0
    k0 = r / (1.0 + f * (r - 1.0))
    loads = [0.1, 0.3]
    (contact,) = sweep(MODEL, BASE, "load", loads, x0=StartState.CONTACT, **RUN)
    for i, load in enumerate(loads):
        base = dataclasses.replace(BASE, load=load)
        (alone,) = sweep(MODEL, base, "load", [load], x0=(BASE.backlash + load / k0, 0.0), **RUN)
        np.testing.assert_allclose(contact.poincare[i], alone.poincare[0], rtol=1e-9, atol=1e-12)
    (rest,) = sweep(MODEL, BASE, "load", loads, x0=StartState.REST, **RUN)
    assert not np.allclose(contact.poincare[:, 0], rest.poincare[:, 0])     # it is another start


def test_a_stored_continuation_both_ways_resumes(monkeypatch, tmp_path):
    """Three values both ways (six rows) with a store: the result is the one without a
    store, and a rerun reads all six rows back without integrating."""
    values = [1.0, 1.2, 1.4]
    plain = sweep(MODEL, BASE, "omega", values, continuation="both", **RUN)
    store = tmp_path / "sweep.zarr"
    stored = sweep(MODEL, BASE, "omega", values, continuation="both", store=store, **RUN)
    monkeypatch.setattr(sweep_module, "simulate", _no_work)
    done = []
    again = sweep(MODEL, BASE, "omega", values, continuation="both", store=store, progress=done.append, **RUN)
    assert done == [3, 3]                                          # two chains of three, read back
    for results in (stored, again):
        assert [r.direction for r in results] == ["up", "down"]
        for a, b in zip(plain, results):
            np.testing.assert_array_equal(a.values, b.values)
            _same_runs(a, b)
