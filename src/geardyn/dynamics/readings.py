"""A reading of the paper: one choice for each of its ambiguous parts that shape the
results of sections 3 and 4 (docs/model.md, readings 10 and 13-20), as one value.

A :class:`Reading` names the contact coefficient K of the impacts (which sets the Table 2
calibration of the restitution and the switching pulses' durations), the peak of the
coupled switching force (Table 5 only: the dynamic models add the impact force to the
pair's elastic force, whatever the peak reading), the boundary law and the restitution
of the boundary impacts, the damping rule, the switching pulses (their time base, or
none), friction, the stiffness representation and where a run starts. It builds the two
models and the calibration that every report section and the readings study use, so that
a section computed with a reading is the section of that reading and nothing else.
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass
from functools import cache

from geardyn.dynamics.codes import (
    BoundaryLaw,
    DampingRule,
    Pulses,
    StartState,
    label_of,
)
from geardyn.dynamics.models import (
    ImpactFreeModel,
    ImpactModel,
    MeshExcitation,
    StiffnessModel,
    check_flag,
    start_point,
)
from geardyn.dynamics.steady_state import CONSECUTIVE
from geardyn.parameters.calibration import Calibration, calibrate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.contact import CONTACT_RANGES, ContactStiffness
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.gear import GearPair
from geardyn.physics.switching import SwitchingReading

#: The model whose options are the default reading's (one place for the defaults).
_DEFAULT = ImpactModel()
#: Its switching pulses, as a reading.
_DEFAULT_PULSES = Pulses(_DEFAULT.pulse_time.label)


@dataclass(frozen=True)
class Reading:
    """One combination of readings (the defaults: the default options of ``ImpactModel``,
    the readings the report uses).

    ``impact_stiffness``: K of the impacts, ``mesh`` or ``pair`` (reading 17);
    ``peak``: the peak of the coupled switching force, a ``SwitchingReading`` (reading 10);
    ``boundary_law`` and ``boundary_restitution`` (None: the calibrated restitution) of the
    boundary impacts (readings 14, 15, 19); ``damping_rule`` (reading 18);
    ``damping_in_backlash``: whether xi x' acts in the backlash, both models (reading 16);
    ``pulses``: ``reference`` or ``model`` time base of the switching pulses, or ``off`` (``codes.Pulses``)
    (reading 20); ``friction`` factors on or off (both models: the impact-free model's
    h(tau, x)); ``stiffness``: ``square`` or ``tvms``; ``start``: rest or static contact;
    ``consecutive``: what the paper's "consecutive boundary impacts" count, ``chatter`` or
    ``cycles`` (reading 22, sections 4.4 and 4.7 only)."""

    impact_stiffness: ContactStiffness = _DEFAULT.impact_stiffness
    peak: SwitchingReading = SwitchingReading.COUPLED
    boundary_law: BoundaryLaw = _DEFAULT.boundary_law
    boundary_restitution: float | None = _DEFAULT.boundary_restitution
    damping_rule: DampingRule = _DEFAULT.damping_rule
    damping_in_backlash: bool = _DEFAULT.damping_in_backlash
    pulses: Pulses = _DEFAULT_PULSES
    friction: bool = _DEFAULT.excitation.friction
    stiffness: StiffnessModel = _DEFAULT.excitation.stiffness
    start: StartState = StartState.REST
    consecutive: str = CONSECUTIVE[0]

    def __post_init__(self) -> None:
        for name, kind in (("impact_stiffness", ContactStiffness), ("peak", SwitchingReading),
                           ("stiffness", StiffnessModel)):
            self._member(name, kind)
        if self.impact_stiffness is ContactStiffness.PALMGREN:
            raise InvalidParameter("impact_stiffness", "a reading calibrates K as a mesh stiffness: mesh or pair")
        for name, codes in (("boundary_law", BoundaryLaw), ("damping_rule", DampingRule), ("start", StartState)):
            object.__setattr__(self, name, codes.parse(getattr(self, name), name))
        if self.consecutive not in CONSECUTIVE:
            raise InvalidParameter("consecutive", f"must be one of {', '.join(CONSECUTIVE)}, got {self.consecutive!r}")
        self._member("pulses", Pulses)
        for name in ("friction", "damping_in_backlash"):
            check_flag(name, getattr(self, name))
        if self.boundary_restitution is not None:
            object.__setattr__(self, "boundary_restitution",
                               CONTACT_RANGES["restitution"].check("boundary_restitution", self.boundary_restitution))

    def _member(self, name: str, kind: type[enum.Enum]) -> None:
        """The reading ``name`` as the member of ``kind`` whose value it is, else ``InvalidParameter``."""
        try:
            object.__setattr__(self, name, kind(getattr(self, name)))
        except ValueError:
            raise InvalidParameter(name, f"must be one of {', '.join(m.value for m in kind)}, "
                                         f"got {getattr(self, name)!r}") from None

    def changes(self) -> dict:
        """The readings that differ from the defaults, as labels (name -> label)."""
        default = Reading()
        return {f.name: label_of(getattr(self, f.name)) for f in dataclasses.fields(self)
                if getattr(self, f.name) != getattr(default, f.name)}

    @property
    def label(self) -> str:
        """A short name: the changes from the default reading, or ``default``."""
        return ", ".join(f"{name.replace('_', ' ')} {'calibrated' if value is None else value}"
                         for name, value in self.changes().items()) or "default"

    def record(self) -> dict:
        """Every reading by name, as labels."""
        return {f.name: label_of(getattr(self, f.name)) for f in dataclasses.fields(self)}

    def part(self, system: str) -> Reading:
        """The part of this reading that the model ``system`` ("impact" or "impact-free") sees,
        every other reading at its default: the impact-free model sees the stiffness, friction,
        damping in the backlash and start (``SHARED`` and the start), the impact model all but
        the peak of Table 5 and the count of consecutive impacts."""
        kept = SHARED + ("start",) if system == "impact-free" else \
            tuple(f.name for f in dataclasses.fields(self) if f.name not in ("peak", "consecutive"))
        return Reading(**{name: getattr(self, name) for name in kept})

    def calibration(self, pair: GearPair) -> Calibration:
        """The Table 2 calibration with this reading's K."""
        return calibrate(pair, stiffness=self.impact_stiffness)

    def restitution(self, pair: GearPair) -> float:
        """The calibrated restitution (the switching impacts', and the boundary impacts'
        unless ``boundary_restitution`` is given)."""
        return self.calibration(pair).restitution

    def models(self, pair: GearPair) -> dict[str, ImpactModel | ImpactFreeModel]:
        """The impact model and the impact-free model of this reading on ``pair``."""
        return _models(self, pair)

    def parameters(self, pair: GearPair, **values) -> DimensionlessParameters:
        """Dimensionless parameters ``values`` with D = 1 (unless given) and the calibrated
        restitution."""
        return DimensionlessParameters(**{"backlash": 1.0, **values, "restitution": self.restitution(pair)})

    def start_state(self, model, params: DimensionlessParameters) -> tuple[float, float]:
        """The initial state of a run of ``model`` at ``params``."""
        return start_point(model, params, self.start)


#: The readings both models share (stage 1 of the readings study, docs/model.md 9).
SHARED = ("damping_in_backlash", "stiffness", "friction")

#: The readings docs/model.md 7.3 argues for, the defaults until the first readings study chose
#: others (section 9): the force law and the shared damping, with K the mesh stiffness, the
#: calibrated boundary restitution, damping in the backlash and the potential-energy
#: stiffness; kept to compare with earlier results, and the reading the kernel's tests of
#: entries and rebounds are written on.
ARGUED = Reading(impact_stiffness="mesh", boundary_law=BoundaryLaw.FORCE, boundary_restitution=None,
                 damping_rule=DampingRule.SHARED, damping_in_backlash=True, stiffness="tvms")
#: The first readings study's choice, the defaults until the two-stage study: the rebound law
#: and the per-pair damping, otherwise as ``ARGUED``; the numerics tests that were measured on
#: them keep them.
ISSUE12 = dataclasses.replace(ARGUED, boundary_law=BoundaryLaw.REBOUND, damping_rule=DampingRule.PER_PAIR)


@cache
def _models(reading: Reading, pair: GearPair) -> dict[str, ImpactModel | ImpactFreeModel]:
    excitation = MeshExcitation(pair=pair, stiffness=reading.stiffness, friction=reading.friction)
    pulses = {"switching": False} if reading.pulses is Pulses.OFF else {"pulse_time": reading.pulses.pulse_time}
    impact = ImpactModel(excitation, impact_stiffness=reading.impact_stiffness, boundary_law=reading.boundary_law,
                         boundary_restitution=reading.boundary_restitution, damping_rule=reading.damping_rule,
                         damping_in_backlash=reading.damping_in_backlash, **pulses)
    return {"impact": impact, "impact-free": ImpactFreeModel(excitation, damping_in_backlash=reading.damping_in_backlash)}
