"""The readings study: every reading of a declared grid scored on every
result of the paper, and the default reading chosen by a stated protocol in two stages.

Stage 1 chooses the readings both models share (``readings.SHARED``: damping in the
backlash, the stiffness representation, friction) on the impact-free model's own claims
alone: its halves of Cases 1-4 (the motion, then the tooth back contact remarks), then its
rows of Tables 7-10 (Table 7's omega_1, Table 8's F_4) and Table 8's period-8 at F = 0.0478,
then the fewest changes from the default. Stage 2 fixes those and chooses the impact
model's own readings (damping rule, boundary law, boundary restitution, K, the pulses, the
peak) on the impact claims: Cases 1-4 (motions, then back contact), then Table 9, then
Table 2, then the fewest changes. Everything else is a prediction: scored, shown, never
used to choose.

Each reading is run through the report's own sections (brief: no figures, no internal
checks), one model at a time, so that a model the same in two readings is run once (a
task is a model and the part of the reading it sees, ``Reading.part``): every stage-2
reading shares stage 1's impact-free runs. The tasks run in parallel on the sweep
executor, each finished task written at once to a resumable record folder.

A group's score is (within tolerance, judged): numbers with the paper's value and a
tolerance, claims confirmed of claims.
"""

from __future__ import annotations

import dataclasses
import itertools
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

from geardyn.analysis.sweep import pool_of, run_tasks
from geardyn.dynamics.readings import SHARED, Reading
from geardyn.dynamics.steady_state import CONSECUTIVE
from geardyn.io.datasets import readings_dataset, write_dataset
from geardyn.io.outputs import Target
from geardyn.io.records import RecordFolder, key_of, remove_record_folder
from geardyn.parameters.paper import table1_pair
from geardyn.physics.errors import GeardynWarning, InvalidParameter
from geardyn.physics.gear import GearPair
from geardyn.report.bifurcation import STUDIES, bifurcation_section
from geardyn.report.comparison import Check, Figure, Section, Table
from geardyn.report.dynamics import SYSTEMS, cases_section, transient_rows, transient_runs
from geardyn.report.impacts import switching_section, table2_section
from geardyn.report.settings import RESOLUTIONS

#: The groups a reading is scored on, in the order of the report's table.
IMPACT_GROUPS = ("Table 2", "Tables 3-5")
DYNAMIC_GROUPS = ("Cases 1-4", "back contact", "4.4", "4.7", "Table 7", "Table 8", "Table 8 period", "Table 9",
                  "Table 10")
GROUPS = IMPACT_GROUPS + DYNAMIC_GROUPS
#: What each stage chooses on, most important first (stage 1: the impact-free model's
#: groups; stage 2: both models'), and what is then predicted.
STAGE1_SELECTION = ("Cases 1-4", "back contact", ("Table 7", "Table 8", "Table 8 period"))
SELECTION = ("Cases 1-4", "back contact", "Table 9", "Table 2")
PREDICTIONS = ("Table 7", "Table 8", "Table 10", "4.4", "4.7", "Tables 3-5")
#: The study's goal: every Cases 1-4 motion right and this share of Tables 7-10 within 5 %.
GOAL_SHARE = 0.7
TRANSITION_TABLES = ("Table 7", "Table 8", "Table 9", "Table 10")

#: Stage 1, the full factorial of the shared readings (impact-free model only).
STAGE1 = {"damping_in_backlash": (True, False), "stiffness": ("tvms", "square"), "friction": (True, False)}
#: Stage 2 on stage 1's choice: the full factorial of the four impact readings that change the
#: most (K with its calibration, the boundary law, the boundary restitution, the damping rule),
#: then one change at a time on the combination measured before the study (``MEASURED``: K pair, the
#: paper's law, uniform damping) and on the impact readings of the defaults before it
#: (``BEFORE``). The grid does not depend on the default: the default is what it chooses.
CORE = {"impact_stiffness": ("mesh", "pair"), "boundary_law": ("force", "paper", "rebound", "absorb"),
        "boundary_restitution": (None, 0.9, 1.0), "damping_rule": ("shared", "per-pair", "uniform")}
MEASURED = {"impact_stiffness": "pair", "boundary_law": "paper", "damping_rule": "uniform", "boundary_restitution": None}
BEFORE = {"impact_stiffness": "mesh", "boundary_law": "rebound", "damping_rule": "per-pair", "boundary_restitution": None}
VARIATIONS = ((MEASURED, ({"pulses": "model"}, {"pulses": "off"}, {"peak": "pulse"}, {"peak": "unshared"},
                          {"consecutive": "cycles"})),
              (BEFORE, ({"pulses": "model"}, {"pulses": "off"})))
#: The quick grid (``reproduce --quick``): stage 1 with and without damping in the backlash;
#: stage 2 the default impact readings, one change of each of K, boundary restitution (the
#: calibrated one), damping rule and boundary law, and ``BEFORE``.
QUICK1 = ({"damping_in_backlash": True}, {"damping_in_backlash": False})
QUICK2 = ({}, {"impact_stiffness": "mesh"}, {"boundary_restitution": None}, {"damping_rule": "per-pair"},
          {"boundary_law": "rebound"}, BEFORE)


def stage1_grid(quick: bool = False) -> list[Reading]:
    """The readings of stage 1 (the shared readings; the impact readings at their defaults)."""
    if quick:
        return list(dict.fromkeys(Reading(**changes) for changes in QUICK1))
    return [Reading(**dict(zip(STAGE1, values))) for values in itertools.product(*STAGE1.values())]


def stage2_grid(shared: Reading, quick: bool = False) -> list[Reading]:
    """The readings of stage 2 on the shared readings of ``shared`` (stage 1's choice)."""
    fixed = {name: getattr(shared, name) for name in SHARED}
    if quick:
        return list(dict.fromkeys(Reading(**fixed, **changes) for changes in QUICK2))
    core = [Reading(**fixed, **dict(zip(CORE, values))) for values in itertools.product(*CORE.values())]
    varied = [Reading(**fixed, **base, **change) for base, changes in VARIATIONS for change in changes]
    return list(dict.fromkeys(core + varied))


def declared_grid(quick: bool = False, shared: Reading | None = None) -> list[Reading]:
    """Every reading of the study: stage 1's and stage 2's on ``shared`` (default: the
    default reading's shared part, for counting before stage 1 has chosen)."""
    return stage1_grid(quick) + stage2_grid(Reading() if shared is None else shared, quick)


def _score(sections: list[Section], group: str) -> tuple[int, int]:
    """(within tolerance, judged) of the paper's numbers of ``group``, or for the claims of
    Cases 1-4 and Table 8's period (claims confirmed, claims)."""
    topic = {"Cases 1-4": "motion", "back contact": "back contact", "Table 8 period": "period"}.get(group)
    if topic is not None:
        claims = [c for s in sections for c in s.checks if c.claim and c.topic == topic]
        return sum(c.confirmed for c in claims), len(claims)
    tables = ("Table 3", "Table 4", "Table 5") if group == "Tables 3-5" else (group,)
    rows = [r for s in sections for r in s.rows if r.table in tables and r.compared and r.tolerance is not None]
    return sum(r.within is True for r in rows), len(rows)


def tasks_of(readings: list[Reading], systems: tuple[str, ...] = tuple(SYSTEMS)) -> list[tuple[str, Reading]]:
    """The distinct (model, part of the reading it sees) of ``readings``, in order: one task
    of the study each."""
    return list(dict.fromkeys((system, r.part(system)) for r in readings for system in systems))


def impact_scores(pair: GearPair, reading: Reading) -> dict[str, tuple[int, int]]:
    """Table 2 and Tables 3-5 of ``reading``."""
    sections = [table2_section(pair, reading, brief=True), switching_section(pair, reading, brief=True)]
    return {group: _score(sections, group) for group in IMPACT_GROUPS}


def dynamic_scores(system: str, reading: Reading, quick: bool) -> dict:
    """Cases 1-4, sections 4.4 and 4.7 (impact model) and Tables 7-10 of the model ``system``
    of ``reading`` (one task of the study, on the Table 1 pair): the scores (4.4 and 4.7 by
    each reading of the consecutive impacts), the motions of the cases and the seconds
    taken."""
    started = time.perf_counter()
    pair, res = table1_pair(), RESOLUTIONS[quick]
    num, transient, samples = res.sweep
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GeardynWarning)      # the pair's warnings are the report's, once
            cases = cases_section(pair, *res.cases, reading, brief=True, systems=(system,))
            sections = [cases] + [bifurcation_section(pair, key, num, transient, samples, None, reading, brief=True,
                                                      systems=(system,))[0] for key in STUDIES]
            runs = transient_runs(pair, res.transient, reading) if system == "impact" else None
    except InvalidParameter as exc:                              # a reading the model refuses is data
        return {"scores": {group: (0, 0) for group in DYNAMIC_GROUPS}, "counts": {}, "motions": [],
                "error": str(exc), "elapsed_s": time.perf_counter() - started}
    counts = {}
    for consecutive in CONSECUTIVE if runs is not None else ():
        rows, _ = transient_rows(pair, runs, consecutive)
        counts[consecutive] = {g: _score([Section("transient", "", "", rows)], g) for g in ("4.4", "4.7")}
    return {"scores": {group: _score(sections, group) for group in DYNAMIC_GROUPS}, "counts": counts,
            "motions": [c.evidence for c in cases.checks if c.topic == "motion"], "error": None,
            "elapsed_s": time.perf_counter() - started}


def open_store(path: str | Path, quick: bool) -> RecordFolder:
    """The record folder of a study at ``path`` (made, or reopened to resume): refused at once
    when it holds another study's records (the other mode, another version of geardyn)."""
    from geardyn import __version__

    return RecordFolder(path, {"study": "readings", "stages": 2, "quick": quick,
                               "resolution": dataclasses.asdict(RESOLUTIONS[quick]), "version": __version__})


def _record(pair: GearPair, reading: Reading, stage: int, done: dict, systems: tuple[str, ...]) -> dict:
    """The record of one reading from its tasks' records: per model and group the scores
    (4.4 and 4.7 by the reading's count of consecutive impacts), their sums over the models,
    and for stage 2 Table 2 and Tables 3-5."""
    by_system = {}
    for system in systems:
        task = done[(system, reading.part(system))]
        scores = {g: list(v) for g, v in task["scores"].items()}
        for group, value in task["counts"].get(reading.consecutive, {}).items():
            scores[group] = list(value)
        by_system[system] = scores
    scores = {g: [sum(by_system[s][g][k] for s in systems) for k in (0, 1)] for g in DYNAMIC_GROUPS}
    if stage == 2:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GeardynWarning)
            scores = {**{g: list(v) for g, v in impact_scores(pair, reading).items()}, **scores}
    tasks = [done[(system, reading.part(system))] for system in systems]
    return {"reading": reading.record(), "label": reading.label, "changes": reading.changes(), "stage": stage,
            "scores": scores, "by_system": by_system, "motions": [m for t in tasks for m in t["motions"]],
            "error": "; ".join(t["error"] for t in tasks if t["error"]) or None,
            "elapsed_s": sum(t["elapsed_s"] for t in tasks)}


def planned_tasks(quick: bool = False) -> int:
    """The number of tasks of a study before stage 1 has chosen: stage 1's impact-free tasks
    and stage 2's impact tasks (its impact-free task is one of stage 1's)."""
    return len(tasks_of(stage1_grid(quick), ("impact-free",))) + len(tasks_of(stage2_grid(Reading(), quick), ("impact",)))


def study(quick: bool = False, executor=2, store: str | Path | None = None,
          progress: Callable[[int, int], None] | None = None) -> list[dict]:
    """Score every reading of the declared grid (``quick`` or full) on the Table 1 pair, in
    two stages: stage 1's impact-free tasks, its choice (:func:`choose_stage1`), then stage
    2's impact tasks on it. The tasks run on ``executor`` (as for the sweeps); with
    ``store`` (a folder) every finished task is written there at once and a rerun resumes
    from it. ``progress(done, total)`` as tasks finish. One record per reading (stage 1's,
    then stage 2's): ``reading``, ``label``, ``changes`` (from the default), ``stage``,
    ``scores`` (group -> [within, judged], both models; stage 1: the impact-free model's),
    ``by_system`` (the same per model), ``motions`` (of Cases 1-4), ``error`` (None, or why
    a model refused the reading: then its dynamic scores are 0 of 0) and ``elapsed_s``
    (of its tasks)."""
    pair = table1_pair()
    folder = None if store is None else open_store(store, quick)
    done: dict[tuple[str, Reading], dict] = {}
    first = stage1_grid(quick)
    total = [planned_tasks(quick)]

    def finish(task: tuple[str, Reading], record: dict) -> None:
        done[task] = record
        if folder is not None:
            folder.put(key_of({"system": task[0], **task[1].record()}), record)
        if progress:
            progress(len(done), total[0])

    def run(tasks: list[tuple[str, Reading]], pool) -> None:
        for task in tasks:
            record = None if folder is None else folder.get(key_of({"system": task[0], **task[1].record()}))
            if record is not None:
                done[task] = record
        if progress:
            progress(len(done), total[0])
        run_tasks(pool, dynamic_scores, {t: (*t, quick) for t in tasks if t not in done}, finish)

    with pool_of(executor) as pool:
        run(tasks_of(first, ("impact-free",)), pool)
        records = [_record(pair, r, 1, done, ("impact-free",)) for r in first]
        shared = Reading(**{name: choose_stage1(records)["reading"][name] for name in SHARED})
        second = stage2_grid(shared, quick)
        extra = tasks_of(second)
        total[0] = len(done) + len([t for t in extra if t not in done])
        run(extra, pool)
    return records + [_record(pair, r, 2, done, tuple(SYSTEMS)) for r in second]


def stage1_key(record: dict) -> tuple:
    """What stage 1 maximises, on the impact-free model's scores: ``STAGE1_SELECTION`` in
    order (a tuple of groups counts together), then the fewest changes from the default."""
    scores = record["by_system"]["impact-free"]
    return (*(sum(scores[g][0] for g in (groups if isinstance(groups, tuple) else (groups,)))
              for groups in STAGE1_SELECTION), -len(record["changes"]))


def choose_stage1(records: list[dict]) -> dict:
    """Stage 1's choice among the stage-1 records (the first of equals in the grid's order)."""
    return max((r for r in records if r["stage"] == 1), key=stage1_key)


def protocol_key(record: dict) -> tuple:
    """What stage 2 maximises: the ``SELECTION`` groups' within-tolerance counts in order,
    then the fewest changes from the current default."""
    return (*(record["scores"][g][0] for g in SELECTION), -len(record["changes"]))


def choose(records: list[dict]) -> dict:
    """The reading the protocol chooses: stage 2's best (the first of equals in the grid's
    order)."""
    return max((r for r in records if r["stage"] == 2), key=protocol_key)


def transition_share(record: dict) -> float:
    """The share of the paper's Tables 7-10 transitions that this reading matches within 5 %."""
    within = sum(record["scores"][g][0] for g in TRANSITION_TABLES)
    judged = sum(record["scores"][g][1] for g in TRANSITION_TABLES)
    return within / judged if judged else 0.0


def meets_goal(record: dict) -> bool:
    """The study's goal: all Cases 1-4 motions right and at least ``GOAL_SHARE`` of Tables 7-10."""
    right, claims = record["scores"]["Cases 1-4"]
    return record["stage"] == 2 and right == claims and transition_share(record) >= GOAL_SHARE


def score_row(record: dict, groups: tuple[str, ...] = GROUPS) -> list[str]:
    """A reading's row of the study's table: its label, each group's within / judged ("-"
    where the stage does not score it) and, in stage 2, its share of the Tables 7-10
    transitions."""
    cells = [f"{record['scores'][g][0]}/{record['scores'][g][1]}" if g in record["scores"] else "-" for g in groups]
    return [record["label"], *cells, f"{100 * transition_share(record):.0f}%" if record["stage"] == 2 else "-"]


#: The groups of the stage-1 table: the impact-free model's (sections 4.4 and 4.7 are the impact model's).
STAGE1_GROUPS = tuple(g for g in DYNAMIC_GROUPS if g not in ("4.4", "4.7"))


def _figure(records: list[dict]):
    """The heat map of the share within tolerance of each group (NaN where none is judged),
    every stage-2 reading in the protocol's order."""
    from geardyn.plotting.readings import readings_figure

    order = sorted((r for r in records if r["stage"] == 2), key=protocol_key, reverse=True)
    shares = np.array([[r["scores"][g][0] / r["scores"][g][1] if r["scores"][g][1] else np.nan for g in GROUPS]
                       for r in order]).reshape(-1, len(GROUPS))
    return readings_figure([r["label"] for r in order], list(GROUPS), shares)


def _scores_text(record: dict, groups) -> str:
    return ", ".join(f"{g} {record['scores'][g][0]}/{record['scores'][g][1]}" for g in groups)


def readings_section(records: list[dict], quick: bool) -> Section:
    """The study in the report: both stages' choices, every reading's scores (a table per
    stage) and the share within tolerance of every group for every stage-2 reading (a
    figure)."""
    from geardyn.plotting.figures import png_bytes

    first, second = [r for r in records if r["stage"] == 1], [r for r in records if r["stage"] == 2]
    shared, chosen = choose_stage1(records), choose(records)
    best = max(second, key=lambda r: (r["scores"]["Cases 1-4"][0], transition_share(r)))
    tables = [Table("Stage 1: the shared readings on the impact-free model's scores (within tolerance / judged), "
                    "in stage 1's order", ["reading", *STAGE1_GROUPS],
                    [score_row(r, STAGE1_GROUPS)[:-1] for r in sorted(first, key=stage1_key, reverse=True)]),
              Table("Stage 2: the impact model's readings on stage 1's choice, both models' scores (within tolerance / "
                    "judged), in the protocol's order", ["reading", *GROUPS, "Tables 7-10 share"],
                    [score_row(r) for r in sorted(second, key=protocol_key, reverse=True)])]
    met = [r for r in second if meets_goal(r)]
    text = (f"{len(records)} readings ({'the quick grid' if quick else 'the declared grid'}, docs/model.md 9), each "
            "run through this report's own sections, one model at a time (a model that two readings share is run "
            f"once). Stage 1 ({len(first)} readings) chooses the readings both models share (damping in the backlash, "
            "stiffness, friction) on the impact-free model's claims alone: its Cases 1-4 motions, then its tooth back "
            "contact remarks, then its rows of Tables 7 and 8 and Table 8's period-8 at F = 0.0478. Chosen: "
            f"{shared['label']} ({_scores_text(shared, STAGE1_GROUPS[:5])}, impact-free model). Stage 2 "
            f"({len(second)} readings) fixes those and chooses the impact model's readings on the Cases 1-4 motions of "
            "both models, then the back contact remarks, then Table 9, then Table 2 (the fewest changes from the "
            f"default breaking ties), and reads the other results as predictions. Chosen: {chosen['label']} ("
            + ("the default, which the other sections of this report use" if not chosen["changes"] else
               "not the default that the other sections of this report use: the protocol would change it")
            + f"; {_scores_text(chosen, SELECTION)}). Its predictions: {_scores_text(chosen, PREDICTIONS)}; "
            f"{100 * transition_share(chosen):.0f} % of the Tables 7-10 transitions within 5 %. The study's goal (all "
            f"Cases 1-4 motions right for both models and at least {100 * GOAL_SHARE:.0f} % of the Tables 7-10 "
            f"transitions within 5 %) is met by {len(met)} reading(s)"
            + ("." if met else f"; the best found ({best['label']}) has {best['scores']['Cases 1-4'][0]} of "
                               f"{best['scores']['Cases 1-4'][1]} case motions right and "
                               f"{100 * transition_share(best):.0f} % of the transitions."))
    checks = [Check("A reading of the grid meets the study's goal", bool(met),
                    "; ".join(r["label"] for r in met) or "none", claim=False)]
    figure = Figure("Stage 2: share of each group's numbers within tolerance (claims confirmed for Cases 1-4), every "
                    "reading in the protocol's order", png_bytes(_figure(records)))
    return Section("readings", "The readings study", text, checks=checks, figures=[figure],
                   tables=tables)


def study_record(records: list[dict]) -> dict:
    """The outcome of a study: both stages' choices, the readings that meet the goal and
    every reading's record."""
    shared, chosen = choose_stage1(records), choose(records)
    return {"protocol": {"stage1": [g if isinstance(g, str) else list(g) for g in STAGE1_SELECTION],
                         "selection": list(SELECTION), "predictions": list(PREDICTIONS)},
            "stage1": {"label": shared["label"], "reading": shared["reading"], "scores": shared["scores"]},
            "chosen": {"label": chosen["label"], "reading": chosen["reading"], "scores": chosen["scores"]},
            "goal_met": [r["label"] for r in records if meets_goal(r)], "readings": records}


def readings_run(quick: bool = False, executor=2, out: Target | None = None, plot: Target | None = None,
                 progress: Callable[[int, int], None] | None = None) -> dict:
    """:func:`study` for the command line: with ``out`` (a claimed target) the finished
    tasks are kept beside it (``NAME.chunks``) until the Dataset
    (:func:`~geardyn.io.datasets.readings_dataset`) is written, so that the same call
    resumes; ``plot`` the figure of :func:`readings_section`. Returns
    :func:`study_record`."""
    records = study(quick, executor=executor, store=None if out is None else out.chunks, progress=progress)
    outcome = study_record(records)
    if out is not None:
        write_dataset(readings_dataset(records, list(GROUPS), table1_pair(), quick=quick, chosen=outcome["chosen"]["label"],
                                       protocol=outcome["protocol"]), out)
        remove_record_folder(out.chunks)
    if plot is not None:
        from geardyn.plotting.figures import save_figures

        save_figures([(plot.path, lambda: _figure(records))])
    return outcome
