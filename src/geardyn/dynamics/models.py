"""The two dimensionless models of paper 4.1, as kernel arguments.

Impact-free model (Kahraman & Singh 1990):

    x'' + xi x' + kbar(tau) f(x) = F + eps omega^2 cos(omega tau),
    f(x) = x - D (x > D),  0 (|x| <= D),  x + D (x < -D).

Model with tooth meshing impacts (our reading of the paper's F_c1, F_c2; docs/model.md):

    x'' + sum_c h_c(tau) L_c(tau) [kbar(tau) f(x) + xi x'] + sum_p P_p(tau) = F + eps omega^2 cos(omega tau)

in tooth surface or tooth back contact, with the load shares L_c and friction factors h_c
of the two pairs, and the tooth switching impact pulses P_p (half-sines at mesh-in, A, C
and mesh-out whose peak, relative to F, and width, relative to the mesh period, come
from the energy method of section 3 at a reference operating point; + on the tooth
surface, - on the tooth back). In disengagement x'' + xi x' = F + eps omega^2 cos(omega tau)
(the paper's F_c keep the term xi x' where f(x) = 0; ``damping_in_backlash=False`` drops it). At x = +D reached from disengagement the
boundary impact rule applies: the boundary maximum impact force F_max (energy method
with the contact stiffness sum_c h_c L_c kbar, n = 1, the hysteresis factor chi(e)),
F_max = v sqrt(k_c 3 / (3 + 2 chi)), is compared with the force that presses the teeth
together, F_d = F + eps omega^2 cos(omega tau): F_max > F_d rebounds (x' -> -e x', stays
disengaged), otherwise the teeth enter meshing with x' -> e x'. At x = -D the mirror rule
with F_k = -F_d (``BoundaryRule.SYMMETRIC``), or the paper's printed inequality
(rebound when F_kmax < F_k, ``BoundaryRule.PAPER``).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field, fields
from functools import cache

import numpy as np

from geardyn.dynamics.tables import PhaseTables, tabulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import PAPER_POWER_W, PAPER_SPEEDS_RPM, table1_pair
from geardyn.physics.contact import CONTACT_RANGES, HysteresisLaw
from geardyn.dynamics.codes import BoundaryLaw, DampingRule, ImpactKind, ModelKind, PulseTime, StartState
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.friction import contact_conditions
from geardyn.physics.gear import GearPair
from geardyn.physics.load_sharing import paper_share
from geardyn.physics.mesh_stiffness import mesh_stiffness, stiffness_at
from geardyn.physics.meshing import MeshGeometry
from geardyn.physics.operating import OperatingPoint
from geardyn.physics.switching import SWITCHES, SwitchingReading, switching_impacts



class StiffnessModel(str, enum.Enum):
    """Representation of kbar over a mesh period."""

    TVMS = "tvms"          # the potential-energy mesh stiffness of the pair, mean 1
    SQUARE = "square"      # double / single-tooth values with a given ratio, mean 1
    HARMONIC = "harmonic"  # 1 + a cos(2 pi (phase - centre of the double zone))


@dataclass(frozen=True)
class MeshExcitation:
    """The gear pair's periodic excitation in dimensionless form.

    ``stiffness_ratio`` (double / single for ``square``; max / min for ``harmonic``) is
    ignored by ``tvms``. ``reference`` is the operating point at which the friction
    coefficient and the switching impacts are evaluated.
    """

    pair: GearPair = field(default_factory=table1_pair)
    stiffness: StiffnessModel = StiffnessModel.TVMS
    stiffness_ratio: float = 1.7
    coupling: bool = True
    friction: bool = True
    reference: OperatingPoint = field(default_factory=lambda: OperatingPoint(PAPER_SPEEDS_RPM[0], PAPER_POWER_W))

    def __post_init__(self) -> None:
        object.__setattr__(self, "stiffness", StiffnessModel(self.stiffness))
        r = self.stiffness_ratio
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not (math.isfinite(r) and r >= 1.0):
            raise InvalidParameter("stiffness_ratio", f"must be a finite number >= 1, got {r!r}")

    @property
    def double_zone_fraction(self) -> float:
        return MeshGeometry(self.pair).double_zone_fraction


def _kbar(ex: MeshExcitation, phase: np.ndarray) -> np.ndarray:
    f = ex.double_zone_fraction
    if ex.stiffness is StiffnessModel.TVMS:
        return stiffness_at(ex.pair, phase, ex.coupling) / mesh_stiffness(ex.pair, coupling=ex.coupling).zone_means()[0]
    r = ex.stiffness_ratio
    if ex.stiffness is StiffnessModel.SQUARE:
        single = 1.0 / (f * r + 1.0 - f)
        return np.where(phase < f, r * single, single)
    a = (r - 1.0) / (r + 1.0)
    return 1.0 + a * np.cos(2.0 * np.pi * (phase - f / 2.0))


def _friction_factor(ex: MeshExcitation, s: np.ndarray, share: np.ndarray) -> np.ndarray:
    """h = 1 + lambda mu g with g = (I_g R_bp rho1 + I_p R_bg rho2) / (I_g R_bp^2 + I_p R_bg^2)."""
    pair = ex.pair
    if not ex.friction:
        return np.ones_like(s)
    geom = MeshGeometry(pair)
    inside = share > 0
    s_in = np.where(inside, s, geom.positions["P"])
    mu = contact_conditions(pair, s_in, ex.reference.speed_rpm, ex.reference.power_W).mu
    rb1, rb2 = pair.tooth(pair.pinion).base_radius, pair.tooth(pair.gear).base_radius
    i_p, i_g = pair.pinion.inertia, pair.gear.inertia
    rho1, rho2 = geom.curvature_radii(s_in)
    g = (i_g * rb1 * rho1 + i_p * rb2 * rho2) / (i_g * rb1**2 + i_p * rb2**2)
    return np.where(inside, 1.0 + np.sign(s_in - geom.positions["P"]) * mu * g, 1.0)


@cache
def phase_tables(ex: MeshExcitation) -> PhaseTables:
    """The five periodic functions of ``ex`` as Chebyshev segments (cached)."""
    geom = MeshGeometry(ex.pair)
    pos, pb, f = geom.positions, ex.pair.base_pitch, geom.double_zone_fraction
    pitch = (pos["P"] - pos["Mi"]) / pb
    breaks = sorted({0.0, f, 1.0} | {p for p in (pitch, pitch - 1.0) if 0.0 < p < 1.0 and abs(p - f) > 1e-9})

    def functions(phase: np.ndarray) -> np.ndarray:
        s_e, s_l = geom.pair_positions(phase)
        share_e = paper_share(s_e, pos)
        share_l = np.where(np.isfinite(s_l), paper_share(np.nan_to_num(s_l, nan=pos["Mo"]), pos), 0.0)
        return np.vstack([_kbar(ex, phase), share_e, share_l,
                          _friction_factor(ex, s_e, share_e), _friction_factor(ex, np.nan_to_num(s_l, nan=pos["P"]), share_l)])

    return tabulate(breaks, functions, degree=24)


@cache
def switching_pulses(ex: MeshExcitation, restitution: float, law: HysteresisLaw) -> np.ndarray:
    """Rows (phase start, phase width, peak / F, pair 0 entering or 1 leaving, kind) of the
    four switching impact pulses of one mesh period, from the energy method at
    ``ex.reference`` (the impact force alone, relative to the normal load)."""
    pair, op = ex.pair, ex.reference
    cycle = switching_impacts(pair, op, restitution, law, reading=SwitchingReading.PULSE)
    period = MeshGeometry(pair).mesh_period(op.speed_rpm)
    load = op.normal_load(pair)
    f = MeshGeometry(pair).double_zone_fraction
    # mesh-in of the entering pair and single-to-double of the leaving pair at phase 0,
    # double-to-single of the entering pair and mesh-out of the leaving pair at eps - 1
    where = {"mesh_in": (0.0, 0), "single_to_double": (0.0, 1), "double_to_single": (f, 0), "mesh_out": (f, 1)}
    rows = []
    for name, _ in SWITCHES:
        imp = cycle.impacts[name]
        start, pair_index = where[name]
        rows.append((start, imp.impact.duration / period, imp.impact.peak_force / load, pair_index,
                     ImpactKind[name.upper()]))
    return np.array(rows, dtype=float)


@dataclass(frozen=True)
class KernelArguments:
    """Everything the kernel needs, as numbers and arrays."""

    model: int
    load: float
    omega: float
    damping: float
    error: float
    backlash: float
    restitution: float
    hysteresis: float
    boundary_rule: int
    damping_in_backlash: bool
    breaks: np.ndarray
    coef: np.ndarray
    length: np.ndarray
    pulses: np.ndarray

    def model_numbers(self) -> tuple:
        """The fields in the order of the kernels' first arguments (``integrate``, ``advance``)."""
        return tuple(getattr(self, f.name) for f in fields(self))


@dataclass(frozen=True)
class ImpactFreeModel:
    """The impact-free model (paper 4.1, last equation)."""

    excitation: MeshExcitation = field(default_factory=MeshExcitation)
    name: str = field(default="impact-free", init=False)

    def kernel_arguments(self, p: DimensionlessParameters) -> KernelArguments:
        t = phase_tables(self.excitation)
        return KernelArguments(int(ModelKind.IMPACT_FREE), p.load, p.omega, p.damping, p.error, p.backlash, p.restitution,
                               0.0, 0, True, t.breaks, t.coef, t.length, np.zeros((0, 5)))


@dataclass(frozen=True)
class ImpactModel:
    """The model with tooth switching and boundary impacts (paper 4.1), with every reading
    of section 4.1 as an option (docs/model.md 7.3): the switching pulses on or off and
    the time base of their width, the boundary law, the restitution of the boundary
    impacts (None: the parameters' restitution, which the switching pulses use), the
    hysteresis law of the impact force, the damping rule and whether damping acts in the
    backlash."""

    excitation: MeshExcitation = field(default_factory=MeshExcitation)
    switching: bool = True
    pulse_time: PulseTime = PulseTime.REFERENCE
    boundary_law: BoundaryLaw = BoundaryLaw.FORCE
    boundary_restitution: float | None = None
    hysteresis: HysteresisLaw = HysteresisLaw.LANKARANI_NIKRAVESH
    damping_rule: DampingRule = DampingRule.SHARED
    damping_in_backlash: bool = True
    name: str = field(default="impact", init=False)

    def __post_init__(self) -> None:
        for name, codes in (("pulse_time", PulseTime), ("boundary_law", BoundaryLaw), ("damping_rule", DampingRule)):
            object.__setattr__(self, name, codes.parse(getattr(self, name), name))
        object.__setattr__(self, "hysteresis", HysteresisLaw(self.hysteresis))
        for name in ("switching", "damping_in_backlash"):
            if not isinstance(getattr(self, name), bool):
                raise InvalidParameter(name, f"must be true or false, got {getattr(self, name)!r}")
        if self.boundary_restitution is not None:
            object.__setattr__(self, "boundary_restitution",
                               CONTACT_RANGES["restitution"].check("boundary_restitution", self.boundary_restitution))

    def kernel_arguments(self, p: DimensionlessParameters) -> KernelArguments:
        t = phase_tables(self.excitation)
        pulses = (switching_pulses(self.excitation, p.restitution, self.hysteresis) if self.switching
                  else np.zeros((0, 5)))
        return KernelArguments(int(ModelKind.IMPACT), p.load, p.omega, p.damping, p.error, p.backlash, p.restitution,
                               self.hysteresis.factor(p.restitution),
                               int(self.boundary_law),
                               self.damping_in_backlash, t.breaks, t.coef, t.length, pulses)


def contact_stiffness(model: ImpactFreeModel | ImpactModel, phase: float) -> float:
    """k_c at a mesh phase: kbar for the impact-free model, kbar sum_c h_c L_c for the impact
    model (the stiffness that the boundary impact force and the static contact see)."""
    kbar, share_e, share_l, friction_e, friction_l = phase_tables(model.excitation)(phase)[:, 0]
    if isinstance(model, ImpactFreeModel):
        return float(kbar)
    return float(kbar * (friction_e * share_e + friction_l * share_l))


def start_point(model: ImpactFreeModel | ImpactModel, params: DimensionlessParameters,
                start: StartState | str = StartState.REST) -> tuple[float, float]:
    """The state (x, x') at tau = 0 of a :class:`~geardyn.dynamics.codes.StartState`: at
    rest in the backlash (0, 0), or in static tooth surface contact (D + F / k_c(0), 0)."""
    if StartState.parse(start, "start_state") is StartState.REST:
        return 0.0, 0.0
    return params.backlash + params.load / contact_stiffness(model, 0.0), 0.0
