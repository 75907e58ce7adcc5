"""Report sections of the paper's sections 4.3, 4.4 and 4.7: the four typical cases for
both models, the transient of Case 1, and consecutive boundary impacts versus damping."""

from __future__ import annotations

import dataclasses

import numpy as np

from geardyn.analysis.lyapunov import compare_lyapunov
from geardyn.analysis.summary import summarize
from geardyn.dynamics.models import ImpactFreeModel, ImpactModel
from geardyn.dynamics.simulate import simulate
from geardyn.dynamics.steady_state import MAX_PERIOD, detect_period, steady_state_cycles
from geardyn.parameters.calibration import calibrate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.published import published
from geardyn.physics.gear import GearPair
from geardyn.plotting.dynamics import phase_figure, poincare_history_figure
from geardyn.plotting.figures import png_bytes
from geardyn.report.comparison import Check, Figure, Row, Section


def _case_parameters(i: int, restitution: float) -> DimensionlessParameters:
    c = published()["cases"]
    return DimensionlessParameters(load=c["load"][i], omega=c["omega"][i], damping=c["damping"][i],
                                   error=c["error"][i], backlash=c["backlash"][i], restitution=restitution)


def cases_section(pair: GearPair, transient: int, periods: int) -> Section:
    cases = published()["cases"]
    e = calibrate(pair).restitution
    models = {"with impacts": ImpactModel(), "impact-free": ImpactFreeModel()}
    rows, checks, figures = [], [], []
    for i, name in enumerate(cases["names"]):
        params = _case_parameters(i, e)
        runs = {label: simulate(m, params, periods=periods, transient=transient) for label, m in models.items()}
        summaries = {label: summarize(models[label], tr) for label, tr in runs.items()}
        found = {label: summary.motion for label, summary in summaries.items()}
        paper = cases["motion"][i]
        for label, summary in summaries.items():
            rows.append(Row(name, f"{label}: detected period (paper: {paper})", float(summary.period or 0),
                            "mesh periods"))
            both = compare_lyapunov(models[label], params, periods=periods, transient=transient)
            rows.append(Row(name, f"{label}: top Lyapunov exponent, two trajectories", both.benettin, "1/tau"))
            rows.append(Row(name, f"{label}: top Lyapunov exponent, saltation matrices", both.saltation, "1/tau"))
            checks.append(Check(f"{name}, {label}: the two Lyapunov methods agree within 0.01",
                                abs(both.difference) < 0.01, f"difference {both.difference:.2e} per unit tau",
                                claim=False))
        agree = {label: (found[label].split(" ")[0] == paper.split(" ")[0]
                         or (paper == "chaos" and found[label].startswith("non-periodic"))) for label in runs}
        checks.append(Check(f"{name}: both systems show {paper}", all(agree.values()),
                            "; ".join(f"{label}: {found[label]}" for label in runs)))
        figures.append(Figure(f"{name} (F = {params.load:g}, omega = {params.omega:g}, xi = {params.damping:g}, "
                              f"eps = {params.error:g}, D = {params.backlash:g}): phase portraits with Poincare points",
                              png_bytes(phase_figure({f"{label} model: {found[label]}": tr for label, tr in runs.items()}))))
    text = (f"The dimensionless models of section 4.1 with the pair's potential-energy stiffness (mean 1), the paper's "
            f"load sharing, friction factors and switching pulses at 1000 r/min / 800 W, restitution e = {e:.4f} (the "
            f"Table 2 calibration); {transient} transient + {periods} sampled mesh periods from rest. A detected "
            f"period of 0 means none up to {MAX_PERIOD}; the top Lyapunov exponent, by two trajectories (Benettin) and by the "
            "variational equations with saltation matrices (Mueller 1995), tells chaos from long periods.")
    return Section("cases", "Typical operating conditions, Cases 1-4 (section 4.3)", text, rows, checks, figures)


def transient_section(pair: GearPair, periods: int) -> Section:
    pub = published()
    t, d = pub["transient"], pub["damping_impacts"]
    e = calibrate(pair).restitution
    params = _case_parameters(0, e)
    tr = simulate(ImpactModel(), params, periods=periods, transient=0)
    period = detect_period(tr.poincare[-min(periods // 2, 200):])
    steady = steady_state_cycles(tr.poincare, period, tol=1e-4)
    runs = summarize(ImpactModel(), tr).impacts.longest_run
    low = simulate(ImpactModel(), dataclasses.replace(params, damping=0.02), periods=periods, transient=0)
    low_runs = summarize(ImpactModel(), low).impacts.longest_run
    rows = [Row("4.4", "meshing cycles to the steady state (Case 1, impact system)", float(steady or 0), "cycles",
                float(t["steady_state_cycles"])),
            Row("4.4", "pinion rotations to the steady state", (steady or 0) / pair.pinion.teeth, "rotations",
                float(t["pinion_rotations"])),
            Row("4.4", "consecutive tooth surface boundary impacts in the transient", float(runs["surface"]), "impacts",
                float(t["consecutive_surface_impacts"])),
            Row("4.4", "the same with xi = 0.02", float(low_runs["surface"]), "impacts")]
    checks = [Check("Reducing the damping to xi = 0.02 increases the consecutive surface boundary impacts",
                    low_runs["surface"] > runs["surface"], f"{runs['surface']} at xi = 0.05, {low_runs['surface']} at 0.02")]
    counts = []
    base = DimensionlessParameters(load=0.08, omega=1.2, damping=0.1, error=0.2, restitution=e)
    for xi, paper in zip(d["damping"], d["consecutive_impacts"]):
        run = simulate(ImpactModel(), dataclasses.replace(base, damping=xi), periods=periods, transient=0)
        counts.append(summarize(ImpactModel(), run).impacts.longest_run["surface"])
        rows.append(Row("4.7", f"consecutive surface boundary impacts at xi = {xi:g}", float(counts[-1]), "impacts",
                        float(paper)))
    checks.append(Check("The number of consecutive surface boundary impacts falls as the damping grows (4.7)",
                        bool(np.all(np.diff(counts) <= 0)) and counts[0] > counts[-1],
                        ", ".join(str(c) for c in counts)))
    text = ("Case 1 parameters from rest (x = 0, v = 0), impact system; the steady state is the first cycle after "
            "which every Poincare point stays within 1e-4 of the final attractor; consecutive impacts are the "
            "longest run of boundary impacts before the teeth enter meshing. 4.7: F = 0.08, eps = 0.2, omega = 1.2.")
    return Section("transient", "Transient and consecutive boundary impacts (sections 4.4 and 4.7)", text, rows, checks,
                   [Figure("Case 1, impact system: Poincare points over the meshing cycles from rest",
                           png_bytes(poincare_history_figure(tr, steady)))])
