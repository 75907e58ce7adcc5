"""The strict comparison of the paper's transitions (Tables 7-10) with ours.

Each paper row is read as (value, system, the kinds of our transitions that can stand for
it, and the periods before and after where the text names them). The paper's rows and our
transitions of the same system are aligned in order of the swept value by dynamic
programming: a monotone one-to-one alignment, so that a paper row matches at most one of
our transitions and each of ours at most one row. It matches as many rows as possible
with compatible transitions within ``WINDOW`` of the sweep's span, and of those it takes
the alignment with the least total distance. Rows left unmatched are missing; our
transitions left unmatched are extra.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from geardyn.analysis.sweep import PERIOD_KINDS, TRANSITION_KINDS

#: The farthest a match may lie from its paper value, as a fraction of the sweep's span.
WINDOW = 0.2


@dataclass(frozen=True)
class PaperTransition:
    """One row of Tables 7-10: its value, the system it is about, the kinds of our
    transitions that can stand for it, and the motion before and after it when the text
    names them ("period-2", "non-periodic"; None: not named)."""

    value: float
    text: str
    system: str
    kinds: frozenset[str]
    before: str | None
    after: str | None


def _motion(word: str) -> str:
    word = word.strip().lower()
    if word.startswith("chaos"):
        return "non-periodic"
    number = re.search(r"\d+", word)
    return f"period-{number.group()}" if number else word


def read(value: float, text: str) -> PaperTransition:
    """A paper row read as a :class:`PaperTransition`."""
    low = text.lower()
    system = "impact-free" if low.startswith("impact-free system") else "impact"
    kinds = set()
    if any(w in low for w in ("period", "chaos", "saddle-node")):
        kinds |= PERIOD_KINDS
    if "jump" in low:
        kinds |= {"jump"} | PERIOD_KINDS
    if "region" in low or "zone" in low:
        kinds.add("boundary impact zone")
    if "per cycle" in low:
        kinds.add("boundary impacts per cycle")
    before = after = None
    arrow = re.search(r"(period-\d+|chaos|\d+)\s*->\s*(period-\d+|chaos|\d+)", low)
    if arrow and (kinds & PERIOD_KINDS) and "per cycle" not in low:
        before, after = _motion(arrow.group(1)), _motion(arrow.group(2))
    elif re.search(r"\bto chaos\b", low):
        after = "non-periodic"
    elif re.search(r"\bto period-\d+", low):
        after = _motion(re.search(r"\bto (period-\d+)", low).group(1))
    return PaperTransition(float(value), text, system, frozenset(kinds or TRANSITION_KINDS), before, after)


def compatible(paper: PaperTransition, ours: dict) -> bool:
    """Whether one of our transitions (a dict of ``analysis.sweep.transitions``) can stand
    for the paper's row: a fitting kind and, for a change of period, the motion the text
    names before and after."""
    if ours["kind"] not in paper.kinds:
        return False
    if ours["kind"] in PERIOD_KINDS:
        if paper.before is not None and ours["from"] != paper.before:
            return False
        if paper.after is not None and ours["to"] != paper.after:
            return False
    return True


def align(paper: list[PaperTransition], ours: list[dict], span: float) -> list[int | None]:
    """For each paper row (in order of value) the index into ``ours`` (in order of value) of
    its match, or None: the monotone one-to-one alignment with the most matches, of
    compatible pairs at most ``WINDOW * span`` apart, and of those the least total distance."""
    n, m = len(paper), len(ours)
    # best[i][j]: (matches, -distance) of the first i rows and the first j of ours
    best = [[(0, 0.0)] * (m + 1) for _ in range(n + 1)]
    step = [[""] * (m + 1) for _ in range(n + 1)]
    for i in range(n + 1):
        for j in range(m + 1):
            if i == 0 and j == 0:
                continue
            options = []
            if i > 0:
                options.append((best[i - 1][j], "row"))
            if j > 0:
                options.append((best[i][j - 1], "ours"))
            if i > 0 and j > 0:
                distance = abs(ours[j - 1]["value"] - paper[i - 1].value)
                if distance <= WINDOW * span and compatible(paper[i - 1], ours[j - 1]):
                    count, negative = best[i - 1][j - 1]
                    options.append(((count + 1, negative - distance), "match"))
            best[i][j], step[i][j] = max(options, key=lambda o: o[0])
    matches: list[int | None] = [None] * n
    i, j = n, m
    while i > 0 and j > 0:
        if step[i][j] == "match":
            matches[i - 1] = j - 1
            i, j = i - 1, j - 1
        elif step[i][j] == "row":
            i -= 1
        else:
            j -= 1
    return matches
