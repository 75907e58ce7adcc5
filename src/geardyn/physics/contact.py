"""Contact laws of a tooth meshing impact (paper 3.2).

The impact force is the Hertz-type law with hysteresis damping

    F = K delta^n (1 + chi delta_dot / v0),      lambda = chi K / v0,

(the paper's F = k(t) delta^n + lambda delta^n delta_dot), with v0 the approach velocity
and the hysteresis factor chi set by the coefficient of restitution e. The paper's
lambda = 3 (1 - e^2) k / (2 e v0) is printed garbled (reading 8 of docs/model.md); we offer
the four published laws as named options:

    Lankarani & Nikravesh (1990)  chi = 3 (1 - e^2) / 4
    Hunt & Crossley (1975)        chi = 3 (1 - e) / 2
    Flores et al. (2011)          chi = 8 (1 - e) / (5 e)
    Gonthier et al. (2004)        chi = (1 - e^2) / e

Exponent n: 10/9 for line contact (Palmgren), 3/2 for Hertz point contact, 1 linear.

Contact coefficient K (N/m^n). Reading of the paper: it writes k(t), the mesh stiffness,
so ``ContactStiffness.MESH`` takes the mesh stiffness (N/m) as the numerical value of K
in SI units, as the paper does: for Table 2 the single-tooth-zone mean, for a switching
impact the mesh stiffness just after the switch. ``ContactStiffness.PAIR`` takes the
stiffness of the impacting tooth pair alone at the instant of the impact (for Table 2:
the entering pair at mesh-in; reading 17 of docs/model.md). ``ContactStiffness.PALMGREN`` is the physical coefficient
of Palmgren's line contact, delta = 3.84e-5 Q^0.9 / l^0.8 (mm, N, mm) for steel, i.e.
Q = 8.06e4 l^(8/9) delta^(10/9), scaled by E* / E*_steel.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from geardyn.physics.errors import InvalidParameter
from geardyn.physics.gear import GearPair
from geardyn.physics.ranges import Range

#: E* of a steel-steel contact (E = 206 GPa, nu = 0.3), the basis of Palmgren's formula.
E_STAR_STEEL = 206e9 / (2.0 * (1.0 - 0.3**2))


class HysteresisLaw(str, enum.Enum):
    """Hysteresis factor chi(e) of F = K delta^n (1 + chi delta_dot / v0)."""

    LANKARANI_NIKRAVESH = "lankarani-nikravesh"
    HUNT_CROSSLEY = "hunt-crossley"
    FLORES = "flores"
    GONTHIER = "gonthier"

    def factor(self, e: float) -> float:
        """chi (dimensionless) for the coefficient of restitution e in (0, 1]."""
        if self is HysteresisLaw.LANKARANI_NIKRAVESH:
            return 3.0 * (1.0 - e**2) / 4.0
        if self is HysteresisLaw.HUNT_CROSSLEY:
            return 1.5 * (1.0 - e)
        if self is HysteresisLaw.FLORES:
            return 8.0 * (1.0 - e) / (5.0 * e)
        return (1.0 - e**2) / e


class ContactStiffness(str, enum.Enum):
    """Where the contact coefficient K comes from (see the module docstring)."""

    MESH = "mesh"
    PAIR = "pair"
    PALMGREN = "palmgren"


#: Named exponents n of the contact law.
EXPONENTS = {"line": 10.0 / 9.0, "point": 1.5, "linear": 1.0}

#: Ranges of a contact law. K (N/m^n) is wide: it must pass the mesh stiffness of every
#: allowed pair, which the Sainsot foundation fit, extrapolated to a bore far smaller than
#: the root circle, makes as small as 1e-19 N/m; within it, the equivalent masses and the
#: approach velocities of :mod:`~geardyn.physics.impact`, m v^2 / K and every impact
#: quantity stay finite. n from linear to beyond Hertz point contact; e from the
#: calibration's search floor 1e-6 (where the Flores and Gonthier factors chi ~ 1/e stay
#: finite) to 1 (elastic).
CONTACT_RANGES = {"stiffness": Range(1e-30, 1e30, "N/m^n"), "exponent": Range(1.0, 2.0),
                  "restitution": Range(1e-6, 1.0)}


def check_restitution(e: float) -> float:
    """``e`` as a float if it lies in its ``CONTACT_RANGES`` entry, else
    ``InvalidParameter("restitution")``."""
    return CONTACT_RANGES["restitution"].check("restitution", e)


@dataclass(frozen=True)
class ContactLaw:
    """F = K delta^n (1 + chi delta_dot / v0): K in N/m^n, n, restitution e, law."""

    stiffness: float
    exponent: float = EXPONENTS["line"]
    restitution: float = 1.0
    law: HysteresisLaw = HysteresisLaw.LANKARANI_NIKRAVESH

    def __post_init__(self) -> None:
        for name in ("stiffness", "exponent", "restitution"):
            CONTACT_RANGES[name].check(name, getattr(self, name))
        object.__setattr__(self, "law", HysteresisLaw(self.law))

    @property
    def hysteresis(self) -> float:
        """chi of the chosen law at the coefficient of restitution."""
        return self.law.factor(self.restitution)

    def force(self, delta, delta_dot, v0: float):
        """Contact force (N) at deformation delta (m) and rate delta_dot (m/s); 0 for delta <= 0."""
        d = np.maximum(delta, 0.0)
        return self.stiffness * d**self.exponent * (1.0 + self.hysteresis * delta_dot / v0)


def palmgren_coefficient(pair: GearPair, exponent: float = EXPONENTS["line"]) -> float:
    """Palmgren's line-contact coefficient K (N/m^(10/9)) over the contact width,
    scaled by the pair's E* against steel-steel."""
    if exponent != EXPONENTS["line"]:
        raise InvalidParameter("exponent", "Palmgren's coefficient is defined for n = 10/9 only")
    length_mm = pair.contact_width * 1e3
    k_mm = 8.06e4 * length_mm ** (8.0 / 9.0)            # N / mm^(10/9)
    return k_mm * 1e3 ** (10.0 / 9.0) * pair.effective_modulus / E_STAR_STEEL
