"""Report sections of the paper's sections 4.5-4.8: bifurcation and top Lyapunov exponent
diagrams over meshing frequency, load, damping and transmission error (Tables 7-10),
with our critical values beside the paper's."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from geardyn.analysis.classify import CHAOS_THRESHOLD, chaotic
from geardyn.analysis.refine import adjacent_branches, by_continuation, locate
from geardyn.analysis.sweep import SweepResult, sweep, transitions
from geardyn.dynamics.readings import Reading
from geardyn.dynamics.simulate import simulate
from geardyn.dynamics.steady_state import detect_period
from geardyn.parameters.published import published
from geardyn.physics.gear import GearPair
from geardyn.plotting.figures import png_bytes
from geardyn.plotting.sweeps import bifurcation_figure
from geardyn.report.alignment import WINDOW, align, read
from geardyn.report.comparison import Check, Figure, Row, Section, Table
from geardyn.report.dynamics import SYSTEMS
from geardyn.report.settings import RESOLUTIONS

#: Section, swept parameter, range and fixed parameters of each table (paper 4.5-4.8).
STUDIES = {
    "table7": ("4.5", "omega", (0.5, 2.5), {"load": 0.1, "damping": 0.15, "error": 0.2, "omega": 1.2}),
    "table8": ("4.6", "load", (0.0, 0.2), {"load": 0.1, "damping": 0.5, "error": 0.1, "omega": 1.2}),
    "table9": ("4.7", "damping", (0.0, 1.0), {"load": 0.08, "damping": 0.5, "error": 0.2, "omega": 1.2}),
    "table10": ("4.8", "error", (0.0, 0.4), {"load": 0.1, "damping": 0.5, "error": 0.2, "omega": 1.2}),
}
#: The relative deviation from the paper's critical value judged within tolerance (the readings study's goal: 5 %),
#: and the width to which each matched transition is located (in the swept parameter).
TOLERANCE, REFINE = 0.05, 1e-4


def _chaotic(r: SweepResult) -> np.ndarray:
    return chaotic(r.period, r.tle)


def _strict_rows(key: str, vary: str, span: float, found: dict[str, list[dict]], located) -> tuple[list[Row], Table]:
    """The paper's rows of ``key`` aligned with our transitions of the same system
    (:mod:`geardyn.report.alignment`): one row each, ours the located value of its match
    (``located(system, transition)`` gives it and how it was located) or missing; then per
    system the count of our transitions that no paper row matched. Also the table of the
    matches: the paper's row, our transition and how it was located."""
    table = published()[key]
    paper = [read(v, t) for v, t in zip(table["values"], table["transitions"])]
    rows: dict[int, Row] = {}
    extra, listing = [], []
    for system, ours in found.items():
        indices = [i for i, p in enumerate(paper) if p.system == system]
        matches = align([paper[i] for i in indices], ours, span)
        for i, match in zip(indices, matches):
            p = paper[i]
            value, how = (math.nan, "") if match is None else located(system, ours[match])
            name = p.text if p.text.lower().startswith(f"{system} system") else f"{system} system: {p.text}"
            rows[i] = Row(f"Table {key[5:]}", name, value, vary, p.value, TOLERANCE)
            if match is not None:
                t = ours[match]
                listing.append([system, f"{p.value:g}", p.text, f"{value:.6g}", t["kind"], f"{t['from']} -> {t['to']}", how])
        unmatched = len(ours) - sum(m is not None for m in matches)
        extra.append(Row(f"Table {key[5:]}", f"{system} system: our transitions no paper row matches",
                         float(unmatched), "count"))
    matches = Table(f"Table {key[5:]}: each paper row and the transition of ours it was matched with",
                    ["system", "paper value", "paper's transition", "ours", "kind", "periods", "located by"], listing)
    return [rows[i] for i in sorted(rows)] + extra, matches


def _period_claim(model, base, transient: int, samples: int, reading: Reading) -> Check:
    """Table 8's row F1 about the impact-free system: period-8 at F = 0.0478 (one run from
    the sweeps' start with the sweeps' periods)."""
    t8 = published()["table8"]
    params = dataclasses.replace(base, load=t8["impact_free_period_load"])
    tr = simulate(model, params, periods=samples, transient=transient, x0=reading.start_state(model, params))
    period = detect_period(tr.poincare)
    return Check(f"Table 8: the impact-free system is period-{t8['impact_free_period']} at F = "
                 f"{t8['impact_free_period_load']:g}", period == t8["impact_free_period"],
                 f"period {period if period is not None else 'none'}", topic="period", system="impact-free")


def bifurcation_section(pair: GearPair, key: str, num: int, transient: int, samples: int, workers: int | None,
                        reading: Reading = Reading(), brief: bool = False,
                        systems: tuple[str, ...] = tuple(SYSTEMS)) -> tuple[Section, dict[str, SweepResult]]:
    """One of Tables 7-10 with the models ``systems`` of ``reading``: the sweeps, the strict
    rows (and for Table 8 with the impact-free model the claim of its row F1) and, unless
    ``brief``, the internal checks and the figure; with the sweeps by model."""
    number, vary, (lo, hi), fixed = STUDIES[key]
    base = reading.parameters(pair, **fixed)
    values = np.linspace(lo, hi, num)
    models = {name: m for name, m in reading.models(pair).items() if name in systems}
    runs = {name: sweep(m, base, vary, values, transient=transient, samples=samples, lyapunov=True, executor=workers,
                        x0=reading.start)[0] for name, m in models.items()}
    found = {name: transitions(r) for name, r in runs.items()}

    def located(system: str, transition: dict) -> tuple[float, str]:
        """The matched transition's value and how it was located: on a continued branch
        (not in the brief sections of the readings study, for their cost), else by bisection."""
        if not brief:
            found = by_continuation(runs[system], transition,
                                    adjacent_branches(models[system], base, runs[system], transition))
            if found is not None:
                return found.value, f"continuation, {found.kind}"
        return locate(models[system], base, runs[system], transition, transient, samples, tolerance=REFINE,
                      x0=reading.start).value, "bisection"

    rows, matches = _strict_rows(key, vary, hi - lo, found, located)
    text = (f"Sweep of {vary} over [{lo:g}, {hi:g}] with {num} values, fixed "
            + ", ".join(f"{k} = {v:g}" for k, v in fixed.items() if k != vary)
            + f", D = 1, e = {base.restitution:.4f}; {transient} transient + {samples} sampled mesh periods from "
            f"{reading.start.label} at every value, top Lyapunov exponent from the tangent of the same run. The "
            "comparison is strict: the paper's rows about each system and our transitions of that system are aligned "
            "in order of the swept value, one to one (dynamic programming: the most matches, then the least total "
            "distance), each match of a kind that fits the row's description and, for a change of period, with the "
            f"periods it names, at most {WINDOW:g} of the span away. A matched transition is located before its "
            "deviation is computed: where the periodic orbit of a window next to it, continued from the sweep, "
            "reaches a bifurcation of a fitting kind inside its grid bracket, at that bifurcation (to 1e-8; the "
            f"'continuation' of the list below), else by bisection between its two grid values to {REFINE:g}; a row "
            f"without a match is missing. Reading: {reading.label}. The table below lists the matches"
            f"{'' if matches.rows else ' (none)'}.")
    title = f"Effects of {vary} (section {number}, Table {key[5:]})"
    checks = [_period_claim(models["impact-free"], base, transient, samples, reading)] \
        if key == "table8" and "impact-free" in models else []
    if brief:
        return Section(key, title, text, rows, checks, tables=[matches]), runs
    for name, r in runs.items():
        periodic = r.period > 0
        ok = float(np.mean(r.tle[periodic] < CHAOS_THRESHOLD)) if periodic.any() else 1.0
        checks.append(Check(f"{name.capitalize()} system: the top Lyapunov exponent is not positive wherever a period is detected",
                            ok == 1.0, f"{100 * ok:.0f}% of {int(periodic.sum())} periodic values", claim=False))
    figure = Figure(f"Bifurcation (Poincare x) and top Lyapunov exponent diagrams over {vary}, both models",
                    png_bytes(bifurcation_figure({k: [v] for k, v in runs.items()}, vary, base=base)))
    return Section(key, title, text, rows, checks, [figure], [matches]), runs


def statement_checks(pair: GearPair, runs: dict[str, dict[str, SweepResult]], num: int, transient: int,
                     samples: int, workers: int, reading: Reading = Reading()) -> Section:
    """The paper's comparative statements of 4.5-4.8, each marked confirmed or not."""
    checks = []
    r8 = runs["table8"]
    for name, r in r8.items():
        chaotic = _chaotic(r)
        checks.append(Check(f"4.6: as the load grows the {name} system goes from chaotic to periodic motion",
                            bool(chaotic[: len(chaotic) // 3].any() and (r.period[-len(r.period) // 5:] > 0).all()),
                            f"chaotic at {int(chaotic.sum())} of {len(chaotic)} loads"))
    last = {name: (r.values[_chaotic(r)].max() if _chaotic(r).any() else r.values.min()) for name, r in r8.items()}
    checks.append(Check("4.6: the impact system leaves chaos at a higher load than the impact-free one",
                        last["impact"] > last["impact-free"],
                        f"last chaotic load {last['impact']:.4g} (impact) vs {last['impact-free']:.4g}"))
    r9 = runs["table9"]["impact"]
    checks.append(Check("4.7: at large damping the impact system is periodic", bool((r9.period[-len(r9.period) // 10:] > 0).all()),
                        f"periods at the largest damping values: {r9.period[-3:].tolist()}"))
    _, vary, (lo, hi), fixed = STUDIES["table7"]
    base = reading.parameters(pair, **{**fixed, "load": 0.3})
    heavy = sweep(reading.models(pair)["impact"], base, vary, np.linspace(lo, hi, num), transient=transient,
                  samples=samples, lyapunov=True, executor=workers, x0=reading.start)[0]
    light = runs["table7"]["impact"]
    checks.append(Check("4.5: with F = 0.3 the chaotic motion disappears", not _chaotic(heavy).any(),
                        f"chaotic at {int(_chaotic(heavy).sum())} of {num} frequencies (F = 0.1: {int(_chaotic(light).sum())})"))
    return Section("statements", "Comparative statements of sections 4.5-4.8",
                   "Each statement of the paper tested on our sweeps (the same sweeps as Tables 7-10; "
                   "F = 0.3 for the first).", [], checks, [])


def transitions_table(sections: list[Section]) -> tuple[Table, int, int]:
    """Per table of Tables 7-10 the paper's transitions our strict alignment puts within 5 %,
    outside it and missing, with the totals; and (within, all) over the four tables."""
    rows, within, total = [], 0, 0
    for s in sections:
        paper = [r for r in s.rows if r.compared and r.tolerance is not None]
        w, m = sum(r.within is True for r in paper), sum(r.missing for r in paper)
        rows.append([f"Table {s.key[5:]}", str(len(paper)), str(w), str(len(paper) - w - m), str(m)])
        within, total = within + w, total + len(paper)
    rows.append(["Tables 7-10", str(total), str(within), str(sum(int(r[3]) for r in rows)),
                 str(sum(int(r[4]) for r in rows))])
    return (Table("The paper's transitions of Tables 7-10 by the strict alignment: within 5 %, outside, missing",
                  ["table", "transitions", "within 5 %", "outside", "missing"], rows), within, total)


def bifurcation_sections(pair: GearPair, quick: bool, reading: Reading = Reading(), workers: int = 2) -> list[Section]:
    """Tables 7-10 (:func:`bifurcation_section`), then the comparative statements, which also
    count the paper's transitions that lie within 5 % (:func:`transitions_table`)."""
    num, transient, samples = RESOLUTIONS[quick].sweep
    sections, runs = [], {}
    for key in STUDIES:
        section, runs[key] = bifurcation_section(pair, key, num, transient, samples, workers, reading)
        sections.append(section)
    statements = statement_checks(pair, runs, num, transient, samples, workers, reading)
    table, within, total = transitions_table(sections)
    statements = dataclasses.replace(statements, text=statements.text + f" Of the paper's {total} transitions of Tables "
                                     f"7-10, {within} lie within 5 % by the strict alignment (the table below).",
                                     tables=[table])
    return sections + [statements]


