"""Boundary impact analysis (paper 4.2, Table 6): collision force and maximum impact force
at the tooth surface (x = +D) and tooth back (x = -D) boundaries.

Our reading of the paper's two quantities (docs/model.md 7.3 for the impact rule):

* the **boundary collision force** is the approach velocity v_in of each boundary impact
  in the dimensionless model, i.e. the collision's momentum m v_in with unit mass (the
  dimensionless model has unit mass; the paper gives no formula for the "collision
  force", and this is the only impact quantity of the model that does not involve the
  contact law). We use |v_in|: surface impacts arrive with v_in > 0, back impacts with
  v_in < 0.
* the **boundary maximum impact force** is F_max of the impact log, the energy method
  with n = 1, unit mass and the contact stiffness k_c = kbar sum_c h_c L_c of that instant:
  F_max = |v_in| sqrt(k_c 3 / (3 + 2 chi(e))).

Both are read from the kernel's impact log (rows time, kind, v_in, force, outcome; kinds
4 surface boundary, 5 back boundary) over the sampled periods, i.e. for impacts at
tau >= ``transient`` mesh periods. A boundary without impacts has count 0 and mean / max
0 (no impact, no force).

Functions: :func:`boundary_impact_statistics` (one trajectory), :func:`boundary_sweep`
(over one field of ``DimensionlessParameters``, serial), :func:`collision_force_correlation`
(Pearson r between collision and maximum impact force over all impacts of a sweep, Table 6
row 4) and :func:`suppression_threshold` (the swept value from which on no boundary impacts
occur, Table 6 row 2).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from geardyn.dynamics.codes import ImpactKind, Status
from geardyn.dynamics.models import ImpactFreeModel, ImpactModel
from geardyn.dynamics.simulate import (
    Integration,
    Trajectory,
    check_count,
    check_state,
    simulate,
)
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import GeardynWarning, InvalidParameter

#: The two boundaries and their impact-log kinds.
BOUNDARIES = {"surface": ImpactKind.SURFACE_BOUNDARY, "back": ImpactKind.BACK_BOUNDARY}
#: The scalar statistics of one boundary (keys of the per-boundary dicts).
STATISTICS = ("count", "per_period", "collision_mean", "collision_max", "force_mean", "force_max")
SWEEPABLE = tuple(f.name for f in dataclasses.fields(DimensionlessParameters))
#: Default tolerances: one run (as ``simulate``) and a sweep (as ``geardyn.analysis.sweep``).
RUN_INTEGRATION = Integration()
SWEEP_INTEGRATION = Integration(rtol=1e-9, atol=1e-11)


def _check_model(model) -> None:
    if not isinstance(model, (ImpactModel, ImpactFreeModel)):
        raise InvalidParameter("model", f"must be an ImpactModel or an ImpactFreeModel, got {type(model).__name__}")


def _check_params(params) -> None:
    if not isinstance(params, DimensionlessParameters):
        raise InvalidParameter("params", f"must be DimensionlessParameters, got {type(params).__name__}")


def _boundary(name) -> str:
    if name not in BOUNDARIES:
        raise InvalidParameter("boundary", f"must be one of {', '.join(BOUNDARIES)}, got {name!r}")
    return name


def trajectory_statistics(tr: Trajectory) -> dict:
    """The boundary impact statistics of a simulated trajectory over its sampled periods
    (see :func:`boundary_impact_statistics` for the keys)."""
    if tr.counts["impacts"] > tr.counts["impacts_logged"]:
        warnings.warn(f"the impact log overflowed ({tr.counts['impacts']} impacts, {tr.counts['impacts_logged']} "
                      "logged): the boundary statistics miss the last impacts; raise Integration.log_capacity",
                      GeardynWarning, stacklevel=2)
    imp = tr.impacts
    sampled = imp["time"] >= tr.transient * tr.params.period
    out: dict = {"periods": tr.periods, "transient": tr.transient, "status": Status(tr.status)}
    for name, kind in BOUNDARIES.items():
        mask = sampled & (imp["kind"] == kind)
        collision = np.abs(imp["velocity"][mask])
        force = imp["force"][mask].copy()
        n = int(mask.sum())
        out[name] = {
            "count": n,
            "per_period": n / tr.periods,
            "collision_mean": float(collision.mean()) if n else 0.0,
            "collision_max": float(collision.max()) if n else 0.0,
            "force_mean": float(force.mean()) if n else 0.0,
            "force_max": float(force.max()) if n else 0.0,
            "time": imp["time"][mask].copy(),
            "collision": collision,
            "force": force,
            "outcome": imp["outcome"][mask].copy(),
        }
    return out


def boundary_impact_statistics(model: ImpactModel, params: DimensionlessParameters, periods: int = 100,
                               transient: int = 300, x0: tuple[float, float] = (0.0, 0.0),
                               integration: Integration = RUN_INTEGRATION) -> dict:
    """Boundary impact statistics of ``model`` at ``params`` over ``periods`` sampled mesh
    periods after ``transient`` periods from x0 (paper 4.2, Table 6).

    The boundary collision force is our reading of the paper: the approach velocity
    |v_in| of each boundary impact, i.e. the collision's momentum with the unit mass of the
    dimensionless model; the boundary maximum impact force is the impact log's F_max
    (energy method, F_max = |v_in| sqrt(k_c 3 / (3 + 2 chi))).

    Returns a dict with ``"surface"`` and ``"back"``, each a dict of ``count`` (impacts in
    the sampled periods), ``per_period`` (count / periods), ``collision_mean``,
    ``collision_max`` (mean and max |v_in|), ``force_mean``, ``force_max`` (mean and max
    F_max; all four 0 without impacts) and the per-impact arrays ``time``, ``collision``,
    ``force``, ``outcome``; plus ``periods``, ``transient`` and the kernel ``status``.
    """
    _check_model(model)
    _check_params(params)
    periods = check_count("periods", periods, 1)
    transient = check_count("transient", transient, 0)
    x0 = check_state(x0)
    if not isinstance(integration, Integration):
        raise InvalidParameter("integration", f"must be an Integration, got {type(integration).__name__}")
    tr = simulate(model, params, periods=periods, transient=transient, x0=x0, integration=integration)
    return trajectory_statistics(tr)


@dataclass(frozen=True)
class BoundarySweep:
    """Boundary impact statistics over a sweep of one parameter.

    ``values`` (n,) the swept values in the order given; ``status`` (n,) the kernel status;
    ``stats[boundary][statistic]`` (n,) arrays of :data:`STATISTICS` per value;
    ``impacts[boundary]`` a dict of the per-impact arrays over the whole sweep: ``index``
    (position of the value in ``values``), ``collision`` (|v_in|) and ``force`` (F_max).
    """

    vary: str
    values: np.ndarray
    status: np.ndarray
    stats: dict[str, dict[str, np.ndarray]]
    impacts: dict[str, dict[str, np.ndarray]]
    periods: int
    transient: int

    def __getitem__(self, boundary: str) -> dict[str, np.ndarray]:
        return self.stats[_boundary(boundary)]


def boundary_sweep(model: ImpactModel, base: DimensionlessParameters, vary: str, values: Sequence[float],
                   periods: int = 100, transient: int = 300, x0: tuple[float, float] = (0.0, 0.0),
                   integration: Integration = SWEEP_INTEGRATION) -> BoundarySweep:
    """:func:`boundary_impact_statistics` at every value of ``vary`` (a field of
    ``DimensionlessParameters``) with the other parameters of ``base``, each run from x0
    (serial). Every value is validated before any work."""
    _check_model(model)
    _check_params(base)
    if vary not in SWEEPABLE:
        raise InvalidParameter("vary", f"must be one of {', '.join(SWEEPABLE)}, got {vary!r}")
    try:
        values = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter("values", f"must be a list of numbers, got {values!r}") from None
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
        raise InvalidParameter("values", f"{vary}: must be a non-empty list of finite numbers")
    points = [dataclasses.replace(base, **{vary: float(v)}) for v in values]     # validates every value
    periods = check_count("periods", periods, 1)
    transient = check_count("transient", transient, 0)
    x0 = check_state(x0)
    runs = [boundary_impact_statistics(model, p, periods, transient, x0, integration) for p in points]
    stats = {b: {s: np.array([r[b][s] for r in runs], dtype=np.int64 if s == "count" else float)
                 for s in STATISTICS} for b in BOUNDARIES}
    impacts = {b: {"index": np.concatenate([np.full(r[b]["count"], i, dtype=np.int64) for i, r in enumerate(runs)]),
                   "collision": np.concatenate([r[b]["collision"] for r in runs]),
                   "force": np.concatenate([r[b]["force"] for r in runs])} for b in BOUNDARIES}
    return BoundarySweep(vary=vary, values=values, status=np.array([int(r["status"]) for r in runs], dtype=np.int64),
                         stats=stats, impacts=impacts, periods=periods, transient=transient)


def pearson(a, b) -> float:
    """Pearson correlation coefficient of two equal-length samples; NaN when fewer than
    two pairs or either sample is constant."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1:
        raise InvalidParameter("samples", f"must be two 1-D arrays of one length, got {a.shape} and {b.shape}")
    if a.size < 2:
        return math.nan
    da, db = a - a.mean(), b - b.mean()
    sa, sb = math.sqrt(float(da @ da)), math.sqrt(float(db @ db))
    scale = max(1.0, float(np.max(np.abs(a))), float(np.max(np.abs(b))))
    if sa <= 1e-14 * scale * math.sqrt(a.size) or sb <= 1e-14 * scale * math.sqrt(a.size):
        return math.nan
    return float(np.clip((da @ db) / (sa * sb), -1.0, 1.0))


def collision_force_correlation(result: BoundarySweep, boundary: str | None = None) -> float:
    """Pearson r between the collision force |v_in| and the maximum impact force F_max over
    all impacts of ``result`` at ``boundary`` ("surface", "back", or None: both pooled);
    NaN with fewer than two impacts (Table 6, row 4)."""
    names = list(BOUNDARIES) if boundary is None else [_boundary(boundary)]
    collision = np.concatenate([result.impacts[b]["collision"] for b in names])
    force = np.concatenate([result.impacts[b]["force"] for b in names])
    return pearson(collision, force)


def suppression_threshold(result: BoundarySweep, boundary: str | None = None) -> tuple[float, float] | None:
    """The bracket (a, b) of the critical value of the swept parameter above which no
    boundary impacts occur at ``boundary`` (None: at either) in the sampled periods:
    b is the smallest swept value from which on (in increasing order) every value is
    impact-free, a the largest value below it with impacts (Table 6, row 2).

    None when the largest value still has impacts (not suppressed in the range);
    (nan, values.min()) when no value has any.
    """
    names = list(BOUNDARIES) if boundary is None else [_boundary(boundary)]
    order = np.argsort(result.values, kind="stable")
    vals = result.values[order]
    counts = sum(result.stats[b]["count"][order] for b in names)
    if counts[-1] > 0:
        return None
    with_impacts = np.flatnonzero(counts > 0)
    if with_impacts.size == 0:
        return math.nan, float(vals[0])
    last = int(with_impacts[-1])
    return float(vals[last]), float(vals[last + 1])
