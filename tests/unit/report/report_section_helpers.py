"""Shared references of the tests of the report's section builders (``geardyn.report.*``) on the built-in pair: each row
holds the number it names, beside the paper number of the row it names, with the stated
tolerance; each check says what its evidence shows (issue 10: these were reached only by
the reproduce run).

References:
- Involute geometry of Table 1 (m = 5 mm, alpha = 20 deg, z = 21 / 26, full-depth teeth,
  standard centre distance), from the textbook closed forms (e.g. Litvin & Fuentes,
  Gear Geometry and Applied Theory, 2004, ch. 10): r = m z / 2, r_b = r cos alpha,
  r_a = r + m; contact ratio (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin alpha) /
  (pi m cos alpha); along the line of action from the pinion's base tangent point:
  Mo = sqrt(ra1^2 - rb1^2), Mi = a sin alpha - sqrt(ra2^2 - rb2^2), P = r1 sin alpha,
  A = Mo - p_b, C = Mi + p_b (p_b = pi m cos alpha); equivalent mass
  I1 I2 / (I1 rb2^2 + I2 rb1^2); double- and single-tooth durations per mesh period
  (eps - 1) T and (2 - eps) T with T = 60 / (n z1) (paper 3.5).
- Hertz impact without damping (the impulse method, n = 3/2; Johnson, Contact Mechanics,
  1985, 11.4): peak force ~ v^(6/5), duration ~ v^(-1/5), exactly.
- The seven stages of a meshing cycle make the whole cycle: Table 4 = 100 x Table 3 / sum;
  its meshing stages are the zones (eps - 1) T, (2 - eps) T, (eps - 1) T.
- At constant power the load, and with it every switching force, scales as 1 / n (paper 3.5).
- The paper's numbers: ``geardyn.parameters.published`` (the one data file).
"""

from __future__ import annotations

import math
import re

import numpy as np

from geardyn.analysis.sweep import SweepResult
from geardyn.parameters.published import published

PUB = published()
M, ALPHA, Z1, Z2 = 5e-3, math.radians(20.0), 21, 26
R1, R2 = M * Z1 / 2, M * Z2 / 2
RB1, RB2 = R1 * math.cos(ALPHA), R2 * math.cos(ALPHA)
PB = math.pi * M * math.cos(ALPHA)
EPS = (math.sqrt((R1 + M) ** 2 - RB1**2) + math.sqrt((R2 + M) ** 2 - RB2**2) - (R1 + R2) * math.sin(ALPHA)) / PB


def by_quantity(section) -> dict:
    """The rows of a section by their label (labels are unique within a table)."""
    rows = {r.quantity: r for r in section.rows}
    assert len(rows) == len(section.rows), "two rows of a section share a label"
    return rows


def checks_of(section) -> dict:
    """statement -> confirmed."""
    return {c.statement: c.confirmed for c in section.checks}



#: The units a report row may state (SI and the dimensionless model's).
UNITS = {"1", "mm", "kg", "us", "N", "N/m", "%", "N/(mm um)", "1/tau", "mesh periods", "cycles", "rotations",
         "impacts", "count", "1/period", "F", "eps", "omega", "load", "damping", "error"}
TABLES = re.compile(r"(Table \d+( ratios)?|geometry|stiffness|load sharing|friction|Case [1-4]|4\.[47])")
PNG = b"\x89PNG\r\n\x1a\n"


def _sentence(text, what: str) -> None:
    """A sentence of the report: a non-empty string that starts with a capital or a section
    number and is not shouted."""
    assert isinstance(text, str) and text, what
    assert text[0].isupper() or text[0].isdigit(), f"{what} starts in lower case: {text!r}"
    assert not text.isupper() and "XX" not in text, f"{what}: {text!r}"


def assert_presentable(section) -> None:
    """The report's style: titles, texts, statements and captions as sentences, every row
    in a known table with a known unit, every figure a PNG."""
    for text, what in ((section.title, "title"), (section.text, "text")):
        _sentence(text, what)
    for r in section.rows:
        assert TABLES.fullmatch(r.table), r.table
        assert r.unit in UNITS, (r.quantity, r.unit)
        assert isinstance(r.quantity, str) and r.quantity and not r.quantity.isupper() and "XX" not in r.quantity
    for c in section.checks:
        _sentence(c.statement, "statement")
        assert isinstance(c.evidence, str) and c.evidence and not c.evidence.isupper() and "XX" not in c.evidence
    for f in section.figures:
        _sentence(f.caption, "caption")
        assert f.png.startswith(PNG)


def sweep_result(vary, values, period, tle) -> SweepResult:
    """A stand-in sweep of ``vary`` over ``values`` with the given periods and exponents
    (every run ok, no impacts, zero responses)."""
    n = len(values)
    return SweepResult(vary=vary, values=np.asarray(values, float), poincare=np.zeros((n, 4, 2)),
                       period=np.asarray(period), tle=np.asarray(tle, float), status=np.zeros(n, int),
                       impacts_per_period=np.zeros(n), double_zone_share=np.full(n, np.nan),
                       state_fractions=np.zeros((n, 3)), response=np.zeros((n, 6)), direction="fixed")
