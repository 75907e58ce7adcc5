"""Report section of the paper's section 4.2: the boundary impact characteristics of
Table 6 at the tooth surface and tooth back boundaries, each statement tested on the
impact model of the report's reading (:class:`~geardyn.dynamics.readings.Reading`).

Collision force = |v_in| of each boundary impact (the dimensionless momentum, our reading),
maximum impact force = F_max of the impact log (see :mod:`geardyn.analysis.boundary`).
"""

from __future__ import annotations

import math

import numpy as np

from geardyn.analysis.boundary import (
    BOUNDARIES,
    BoundarySweep,
    boundary_impact_statistics,
    boundary_sweep,
    collision_force_correlation,
    suppression_threshold,
)
from geardyn.dynamics.readings import Reading
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.published import published
from geardyn.physics.gear import GearPair
from geardyn.plotting.figures import new_figure, png_bytes
from geardyn.report.comparison import Check, Figure, Row, Section

TABLE = "Table 6"
#: Operating points of row 1 (damping 0.1, error 0.2): (load, omega).
LIGHT_FAST, HEAVY_SLOW = (0.02, 2.0), (0.3, 0.8)
LIGHT_SLOW, HEAVY_FAST = (0.02, 0.8), (0.3, 2.0)
#: A "significant" increase: at least this factor on the largest F_max.
SIGNIFICANT = 1.5
#: Sweeps: row 2 load at omega 1.2 (xi 0.1, eps 0.3, where both boundaries are struck at
#: light load); row 3 error at F 0.1, omega 1.2, xi 0.1; row 4 omega over Table 7's range
#: (F 0.1, xi 0.15, eps 0.2) and the load sweep of row 2.
LOAD_BASE = {"load": 0.1, "omega": 1.2, "damping": 0.1, "error": 0.3}
LOAD_RANGE = (0.0, 2.5)
ERROR_BASE = {"load": 0.1, "omega": 1.2, "damping": 0.1, "error": 0.2}
ERROR_RANGE = (0.0, 0.4)
OMEGA_BASE = {"load": 0.1, "omega": 1.2, "damping": 0.15, "error": 0.2}
OMEGA_RANGE = (0.5, 2.5)
NAMES = {"surface": "tooth surface", "back": "tooth back"}


def _fmt(x: float) -> str:
    return f"{x:.4g}" if math.isfinite(x) else ("infinite" if x > 0 else "nan")


def _figure(load: BoundarySweep, error: BoundarySweep, thresholds: dict) -> bytes:
    """Collision force |v_in| and F_max of every sampled impact versus load (top) and
    transmission error (bottom), tooth surface (left) and tooth back (right)."""
    fig, axes = new_figure(2, 2, width=11, height=7.5, squeeze=False)
    for row, (result, label) in enumerate(((load, "load F"), (error, "transmission error eps"))):
        for col, b in enumerate(BOUNDARIES):
            ax = axes[row, col]
            imp = result.impacts[b]
            x = result.values[imp["index"]]
            ax.plot(x, imp["collision"], "o", ms=2.5, mfc="none", color="C0", alpha=0.6,
                    label="collision force |v_in| (each impact)")
            ax.plot(x, imp["force"], ".", ms=2.5, color="C3", alpha=0.6, label="maximum impact force F_max (each impact)")
            order = np.argsort(result.values)
            ax.plot(result.values[order], result[b]["force_max"][order], "-", lw=0.8, color="C3", label="largest F_max")
            if row == 0 and thresholds[b] is not None and math.isfinite(thresholds[b][0]):
                ax.axvline(thresholds[b][1], color="0.4", ls="--", lw=0.8, label="critical load (no impacts above)")
            ax.set_xlabel(label)
            ax.set_ylabel("dimensionless force")
            ax.set_title(f"{NAMES[b]} boundary", fontsize=9)
            if not imp["force"].size:
                ax.text(0.5, 0.5, "no impacts", transform=ax.transAxes, ha="center", color="0.5")
            if row == 0 and col == 1:
                ax.legend(fontsize=7, loc="upper right")
    return png_bytes(fig)


def boundary_section(pair: GearPair, quick: bool, reading: Reading = Reading()) -> Section:
    """The four statements of Table 6, each for the tooth surface and the tooth back, with
    the impact model of ``reading`` (every run from rest)."""
    t6 = published()["table6"]
    e = reading.restitution(pair)
    model = reading.models(pair)["impact"]
    transient, periods = (300, 100) if quick else (500, 200)
    n_load, n_error, n_omega = (26, 21, 21) if quick else (101, 81, 81)
    run = {"periods": periods, "transient": transient}

    def params(**kw) -> DimensionlessParameters:
        return reading.parameters(pair, **kw)

    rows: list[Row] = []
    checks: list[Check] = []

    # (1) light load and high speed
    points = {(f, w): boundary_impact_statistics(model, params(load=f, omega=w, damping=0.1, error=0.2), **run)
              for f, w in (LIGHT_FAST, HEAVY_SLOW, LIGHT_SLOW, HEAVY_FAST)}
    for b in BOUNDARIES:
        for (f, w), s in points.items():
            rows.append(Row(TABLE, f"{NAMES[b]}: largest F_max at F = {f:g}, omega = {w:g} (xi 0.1, eps 0.2)",
                            s[b]["force_max"], "1"))
            rows.append(Row(TABLE, f"{NAMES[b]}: impacts per period at F = {f:g}, omega = {w:g}",
                            s[b]["per_period"], "1/period"))
        hi, lo = points[LIGHT_FAST][b], points[HEAVY_SLOW][b]
        ratio = hi["force_max"] / lo["force_max"] if lo["force_max"] > 0 else math.inf
        checks.append(Check(
            f"Table 6, {NAMES[b]}: {t6['conditions'][0]} -> {t6[f'tooth_{b}'][0]}",
            hi["count"] > 0 and ratio >= SIGNIFICANT,
            f"largest F_max {_fmt(hi['force_max'])} (mean {_fmt(hi['force_mean'])}, {hi['count']} impacts) at "
            f"F = {LIGHT_FAST[0]:g}, omega = {LIGHT_FAST[1]:g} vs {_fmt(lo['force_max'])} (mean {_fmt(lo['force_mean'])}, "
            f"{lo['count']} impacts) at F = {HEAVY_SLOW[0]:g}, omega = {HEAVY_SLOW[1]:g}: ratio {_fmt(ratio)} "
            f"(significant: >= {SIGNIFICANT:g}); light load alone (omega {LIGHT_SLOW[1]:g}): "
            f"{_fmt(points[LIGHT_SLOW][b]['force_max'])}, high speed alone (F {HEAVY_FAST[0]:g}): "
            f"{_fmt(points[HEAVY_FAST][b]['force_max'])}"))

    # (2) fixed meshing frequency, load above a critical value
    load = boundary_sweep(model, params(**LOAD_BASE), "load", np.linspace(*LOAD_RANGE, n_load), **run)
    thresholds = {b: suppression_threshold(load, b) for b in BOUNDARIES}
    for b in BOUNDARIES:
        th = thresholds[b]
        critical = math.nan if th is None or not math.isfinite(th[0]) else th[1]
        rows.append(Row(TABLE, f"{NAMES[b]}: critical load above which no boundary impacts occur (omega 1.2, "
                               f"xi 0.1, eps 0.3; first impact-free load of the sweep)", critical, "F"))
        struck = int((load[b]["count"] > 0).sum())
        if th is None:
            evidence = f"impacts up to the largest load {LOAD_RANGE[1]:g}"
        elif not math.isfinite(th[0]):
            evidence = "no impacts at any load of the sweep"
        else:
            evidence = (f"impacts at {struck} of {load.values.size} loads, none from F = {th[1]:.4g} to "
                        f"{LOAD_RANGE[1]:g}; critical load in ({th[0]:.4g}, {th[1]:.4g}]")
        checks.append(Check(f"Table 6, {NAMES[b]}: {t6['conditions'][1]} -> {t6[f'tooth_{b}'][1]}",
                            th is not None and math.isfinite(th[0]), evidence))

    # (3) small transmission error
    error = boundary_sweep(model, params(**ERROR_BASE), "error", np.linspace(*ERROR_RANGE, n_error), **run)
    span = ERROR_RANGE[1] - ERROR_RANGE[0]
    small = error.values <= ERROR_RANGE[0] + span / 4 + 1e-12
    large = error.values >= ERROR_RANGE[1] - span / 4 - 1e-12
    f_small = float(error["surface"]["force_max"][small].max())
    f_large = float(error["surface"]["force_max"][large].max())
    rows += [Row(TABLE, f"tooth surface: largest F_max at eps <= {ERROR_RANGE[0] + span / 4:g} "
                        "(F 0.1, omega 1.2, xi 0.1)", f_small, "1"),
             Row(TABLE, f"tooth surface: largest F_max at eps >= {ERROR_RANGE[1] - span / 4:g}", f_large, "1")]
    checks.append(Check(f"Table 6, tooth surface: {t6['conditions'][2]} -> {t6['tooth_surface'][2]}",
                        f_large > 0 and f_small <= 0.5 * f_large,
                        f"largest F_max {_fmt(f_small)} at small errors vs {_fmt(f_large)} at large ones "
                        f"(small: at most half)"))
    back = error["back"]["per_period"]
    struck = error.values[back > 0]
    first = float(struck.min()) if struck.size else math.nan
    rows += [Row(TABLE, "tooth back: smallest transmission error with back impacts (F 0.1, omega 1.2, xi 0.1)",
                 first, "eps"),
             Row(TABLE, f"tooth back: impacts per period at eps >= {ERROR_RANGE[1] - span / 4:g} (mean)",
                 float(back[large].mean()), "1/period")]
    checks.append(Check(f"Table 6, tooth back: {t6['conditions'][2]} -> {t6['tooth_back'][2]}",
                        bool(np.all(back[small] == 0) and np.any(back[large] > 0)),
                        f"back impacts per period {_fmt(float(back[small].max()))} (largest) at eps <= "
                        f"{ERROR_RANGE[0] + span / 4:g}, {_fmt(float(back[large].mean()))} (mean) at eps >= "
                        f"{ERROR_RANGE[1] - span / 4:g}; first back impacts at eps = {_fmt(first)}"))

    # (4) damping and transmission error constant: correlation of collision and F_max
    omega = boundary_sweep(model, params(**OMEGA_BASE), "omega", np.linspace(*OMEGA_RANGE, n_omega), **run)
    sweeps = {"load sweep (omega 1.2, xi 0.1, eps 0.3)": load, "omega sweep (F 0.1, xi 0.15, eps 0.2)": omega}
    for b in BOUNDARIES:
        found = {}
        for label, result in sweeps.items():
            r = collision_force_correlation(result, b)
            n = result.impacts[b]["force"].size
            found[label] = (r, n, int((result[b]["count"] > 0).sum()))
            rows.append(Row(TABLE, f"{NAMES[b]}: Pearson r of collision force and F_max over the {label}, "
                                   f"{n} impacts", r, "1"))
        checks.append(Check(f"Table 6, {NAMES[b]}: {t6['conditions'][3]} -> {t6[f'tooth_{b}'][3]}",
                            all(math.isfinite(r) and r > 0 for r, _, _ in found.values()),
                            "; ".join(f"r = {_fmt(r)} over {n} impacts at {k} values of the {label}"
                                      for label, (r, n, k) in found.items())))

    text = (f"Impact model with the pair's TVMS, load sharing, friction and switching pulses, restitution e = {e:.4f} "
            f"(Table 2 calibration), D = 1, {transient} transient + {periods} sampled mesh periods from rest at every "
            "point. Our reading of the paper's two forces: the boundary collision force is the approach velocity "
            "|v_in| of each boundary impact (the collision's momentum in the dimensionless model, unit mass); the "
            "boundary maximum impact force is the energy-method F_max = |v_in| sqrt(k_c 3 / (3 + 2 chi)) of the "
            "impact rule, k_c = kbar sum h L at the impact instant, so the two are proportional up to the phase "
            "dependence of k_c and row 4 tests that the phase does not break the correlation. Statistics are over "
            "the impacts of the sampled periods. Row 1: the largest F_max at F 0.02, omega 2.0 against F 0.3, "
            f"omega 0.8 (xi 0.1, eps 0.2), 'significant' meaning at least {SIGNIFICANT:g} times; row 2: load swept "
            f"over [{LOAD_RANGE[0]:g}, {LOAD_RANGE[1]:g}] ({n_load} values) at omega 1.2, xi 0.1, eps 0.3; row 3: "
            f"error swept over [{ERROR_RANGE[0]:g}, {ERROR_RANGE[1]:g}] ({n_error} values) at F 0.1, omega 1.2, "
            "xi 0.1, 'small' the lowest quarter of the range against the highest; row 4: Pearson r over every "
            f"impact of the load sweep and of an omega sweep over [{OMEGA_RANGE[0]:g}, {OMEGA_RANGE[1]:g}] "
            f"({n_omega} values, F 0.1, xi 0.15, eps 0.2). The paper gives no numbers for Table 6. Reading: {reading.label}.")
    figure = Figure("Collision force |v_in| and maximum impact force F_max of every sampled boundary impact versus "
                    "load (omega 1.2, xi 0.1, eps 0.3; top) and transmission error (F 0.1, omega 1.2, xi 0.1; bottom), "
                    "tooth surface (left) and tooth back (right)", _figure(load, error, thresholds))
    return Section("table6", "Boundary impact characteristics (section 4.2, Table 6)", text, rows, checks, [figure])
