"""Where Table 7 lies: at which damping does the paper's Table 7 sequence (section 4.5,
the sweep of omega over [0.5, 2.5] at F = 0.1, eps = 0.2, D = 1, printed with xi = 0.15)
appear in our impact model?

A finding about the paper, never used to choose a default or a reading. For a reading and
for the same reading with the other damping placement (reading 16: xi x' acting in the
backlash or not, ``Reading.damping_in_backlash``), Table 7's sweep is run at every damping
of a declared grid (:data:`DAMPINGS`, fixed before the first run and always holding the
printed 0.15) with the impact model of the reading, at the report's sweep resolution. At
each damping the paper's impact-system rows of Table 7 are aligned with our transitions
by the strict alignment of the report (:func:`geardyn.report.alignment.align`) and those
within 5 % (:data:`geardyn.report.bifurcation.TOLERANCE`) counted, each with the grid
value of its matched transition (the middle of its two grid values: no refinement, unlike
the Table 7 section). Per placement the damping with the most rows within 5 % (ties: the
smaller damping) is the finding; where no damping has any, the sequence lies nowhere on
the grid.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from geardyn.analysis.sweep import pool_of, sweep, transitions
from geardyn.dynamics.readings import Reading
from geardyn.parameters.published import published
from geardyn.physics.gear import GearPair
from geardyn.plotting.figures import png_bytes
from geardyn.plotting.table7_map import table7_map_figure
from geardyn.report.alignment import PaperTransition, align, read
from geardyn.report.bifurcation import STUDIES, TOLERANCE
from geardyn.report.comparison import Figure, Row, Section, Table
from geardyn.report.settings import RESOLUTIONS

#: The declared damping grids (quick, full): 0.05 to 0.80 in steps of 0.05 for the full
#: report (16 sweeps per placement, about 3 s each at the full sweep resolution on 2 workers),
#: five values for the quick one; both hold the printed 0.15.
DAMPINGS = {True: (0.1, 0.15, 0.2, 0.4, 0.6), False: tuple(round(0.05 * k, 2) for k in range(1, 17))}
#: The table name of the section's rows.
TABLE = "Table 7"


@dataclass(frozen=True)
class PlacementMap:
    """Table 7's sweep at every damping of ``dampings`` for one placement of the damping:
    ``period`` and ``tle`` (len(dampings), len(omegas)); per damping the number of the
    paper's impact-system rows matched by the strict alignment (``matched``) and of those
    within 5 % at the matched transition's grid value (``within``), of ``rows`` rows."""

    reading: Reading
    dampings: np.ndarray
    omegas: np.ndarray
    period: np.ndarray
    tle: np.ndarray
    matched: np.ndarray
    within: np.ndarray
    rows: int

    @property
    def best(self) -> tuple[float, int] | None:
        """(damping, rows within 5 %) with the most rows within 5 % (:func:`best_damping`)."""
        return best_damping(self.dampings, self.within)

    def at(self, damping: float) -> int:
        """The rows within 5 % at ``damping`` (a value of the grid)."""
        (i,) = np.flatnonzero(np.isclose(self.dampings, damping))
        return int(self.within[i])


def impact_rows() -> list[tuple[int, PaperTransition]]:
    """Table 7's rows about the impact system, each with its row number k (1-based, in the
    order of the paper's table)."""
    table = published()["table7"]
    rows = [read(v, t) for v, t in zip(table["values"], table["transitions"])]
    return [(k, p) for k, p in enumerate(rows, 1) if p.system == "impact"]


def count_within(paper: Sequence[PaperTransition], found: list[dict], span: float) -> tuple[int, int]:
    """(matched, within 5 %): the paper rows ``paper`` aligned with our transitions
    ``found`` by the strict alignment over ``span``; a match within 5 % when its grid value
    deviates from the paper's by at most :data:`TOLERANCE` (relative)."""
    matches = align(list(paper), found, span)
    hits = [(p, found[m]["value"]) for p, m in zip(paper, matches) if m is not None]
    return len(hits), sum(abs(value - p.value) <= TOLERANCE * abs(p.value) for p, value in hits)


def best_damping(dampings: Sequence[float], counts: Sequence[int]) -> tuple[float, int] | None:
    """(damping, count) of the damping with the most rows within 5 % (``counts[i]`` at
    ``dampings[i]``), the smaller damping on a tie; None when every count is 0 (the
    sequence lies nowhere on the grid)."""
    if len(dampings) != len(counts):
        raise ValueError("one count per damping")
    pairs = sorted(zip((float(d) for d in dampings), (int(c) for c in counts)))
    if not pairs or max(c for _, c in pairs) == 0:
        return None
    top = max(c for _, c in pairs)
    return next(p for p in pairs if p[1] == top)


def placement_map(pair: GearPair, reading: Reading, dampings: Sequence[float], num: int, transient: int,
                  samples: int, executor=None) -> PlacementMap:
    """Table 7's sweep of omega (``num`` values over [0.5, 2.5], F 0.1, eps 0.2, D 1) with
    the impact model of ``reading`` at every damping of ``dampings``, and the counts of the
    paper's impact-system rows matched and within 5 % at each."""
    _, vary, (lo, hi), fixed = STUDIES["table7"]
    model = reading.models(pair)["impact"]
    paper = [p for _, p in impact_rows()]
    omegas = np.linspace(lo, hi, num)
    period, tle, matched, within = [], [], [], []
    for xi in dampings:
        base = reading.parameters(pair, **{**fixed, "damping": float(xi)})
        result = sweep(model, base, vary, omegas, transient=transient, samples=samples, lyapunov=True,
                       executor=executor, x0=reading.start)[0]
        order = np.argsort(result.values)
        period.append(result.period[order])
        tle.append(result.tle[order])
        m, w = count_within(paper, transitions(result), hi - lo)
        matched.append(m)
        within.append(w)
    return PlacementMap(reading, np.asarray(dampings, float), omegas, np.array(period), np.array(tle),
                        np.array(matched), np.array(within), len(paper))


def placement_label(reading: Reading) -> str:
    """Where the damping acts in ``reading`` (reading 16), in words."""
    return "damping in the backlash" if reading.damping_in_backlash else "no damping in the backlash"


def _finding(name: str, m: PlacementMap, printed: float) -> str:
    best = m.best
    at_printed = f"at the printed xi = {printed:g}: {m.at(printed)} of {m.rows}"
    if best is None:
        return (f"{name}: the sequence lies nowhere on the grid (no row within 5 % at any damping; "
                f"{at_printed})")
    ties = [f"{d:g}" for d, c in zip(m.dampings, m.within) if c == best[1] and d != best[0]]
    also = f", as many at xi = {', '.join(ties)}" if ties else ""
    return f"{name}: best at xi = {best[0]:g} with {best[1]} of {m.rows} rows within 5 %{also} ({at_printed})"


def table7_map_section(pair: GearPair, quick: bool, reading: Reading, workers) -> Section:
    """The section "Where Table 7 lies" (paper section 4.5, Table 7): for ``reading`` and
    for it with the other damping placement, Table 7's sweep at every damping of
    ``DAMPINGS[quick]`` at the report's sweep resolution (``RESOLUTIONS[quick].sweep``),
    on ``workers`` (None, an int or an Executor, shared by all the sweeps); per placement
    the damping with the most impact-system rows within 5 %, as a table and as rows
    without a paper value (findings, not comparisons), a table of the counts per damping,
    and the period maps with Table 7's values drawn over them."""
    num, transient, samples = RESOLUTIONS[quick].sweep
    _, vary, (lo, hi), fixed = STUDIES["table7"]
    printed = float(fixed["damping"])
    dampings = tuple(sorted(set(DAMPINGS[quick]) | {printed}))
    other = dataclasses.replace(reading, damping_in_backlash=not reading.damping_in_backlash)
    placements = {f"{placement_label(reading)} (the reading's)": reading,
                  f"{placement_label(other)} (the other)": other}
    with pool_of(workers) as pool:
        maps = {name: placement_map(pair, r, dampings, num, transient, samples, pool) for name, r in placements.items()}

    rows, finding, counts = [], [], []
    for name, m in maps.items():
        best = m.best
        rows += [Row(TABLE, f"{name}: damping with the most impact-system rows within 5 %",
                     float("nan") if best is None else best[0], "damping"),
                 Row(TABLE, f"{name}: impact-system rows within 5 % at that damping",
                     0.0 if best is None else float(best[1]), "count"),
                 Row(TABLE, f"{name}: impact-system rows within 5 % at the printed xi = {printed:g}",
                     float(m.at(printed)), "count")]
        finding.append([name, "nowhere" if best is None else f"{best[0]:g}",
                        "0" if best is None else f"{best[1]} of {m.rows}", f"{m.at(printed)} of {m.rows}"])
    for i, xi in enumerate(dampings):
        counts.append([f"{xi:g}", *[f"{m.within[i]} ({m.matched[i]} matched)" for m in maps.values()]])
    tables = [Table("Where Table 7 lies: per damping placement, the damping with the most of the paper's "
                    "impact-system rows within 5 % (ties: the smaller damping)",
                    ["placement", "best xi", "rows within 5 % there", f"rows within 5 % at xi = {printed:g}"], finding),
              Table("Impact-system rows of Table 7 within 5 % (and matched) at each damping of the grid",
                    ["xi", *maps], counts)]

    lines = [(k, p.value) for k, p in impact_rows()]
    first = next(iter(maps.values()))
    base = reading.parameters(pair, **fixed)
    figure = table7_map_figure(first.omegas, first.dampings, {n: m.period for n, m in maps.items()},
                               {n: m.tle for n, m in maps.items()}, lines, printed,
                               title=f"Table 7's sweep over damping, impact model, reading: {reading.label}; F = "
                                     f"{fixed['load']:g}, eps = {fixed['error']:g}, D = 1, e = {base.restitution:.4f}")
    figures = [Figure("Detected period over (omega, damping) for each damping placement, with Table 7's "
                      "impact-system transitions (omega_k: the k-th row of Table 7) and the printed xi = "
                      f"{printed:g}", png_bytes(figure))]
    m0 = first
    text = (f"A finding about the paper, not a comparison and not used to choose any default: at which damping "
            f"does the sequence of Table 7 (section 4.5) lie in our impact model? Table 7's sweep of {vary} over "
            f"[{lo:g}, {hi:g}] with {num} values at F = {fixed['load']:g}, eps = {fixed['error']:g}, D = 1, "
            f"e = {base.restitution:.4f} ({transient} transient + {samples} sampled mesh periods from "
            f"{reading.start.label} at every value, top Lyapunov exponent from the tangent of the same run) is "
            f"repeated at every damping of the declared grid xi = {', '.join(f'{d:g}' for d in dampings)} "
            f"(the paper prints xi = {printed:g}), for the reading ({reading.label}) and for it with the other "
            f"damping placement (reading 16: whether xi x' acts in the backlash). At each damping the paper's "
            f"{m0.rows} impact-system rows of Table 7 are aligned with our transitions by the strict alignment of "
            f"the Table 7 section and those within {100 * TOLERANCE:g} % counted, each at the grid value of its "
            f"matched transition (the middle of its two grid values; unlike the Table 7 section, no matched "
            f"transition is refined here, so a count can differ from that section's by a row near 5 %). "
            f"Finding: " + "; ".join(_finding(n, m, printed) for n, m in maps.items()) + ".")
    return Section("table7map", "Where Table 7 lies: its sequence over damping (section 4.5, Table 7)", text, rows,
                   [], figures, tables)
