"""The options of the command line that name a choice or a model option, each defined
once: choice types built from the codes' labels (so that ``--help`` lists them), the
model options that every dynamic command takes, the decorator that declares such shared
options once for many commands (:func:`shared_options`), and the one function that builds
the models from them (:func:`build_models`)."""

from __future__ import annotations

import dataclasses
import enum
import functools
import inspect
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Annotated

import typer

from geardyn.analysis.sweep import SWEEPABLE
from geardyn.dynamics.codes import (
    BoundaryLaw,
    Coded,
    DampingRule,
    PulseTime,
    StartState,
)
from geardyn.dynamics.models import (
    ImpactFreeModel,
    ImpactModel,
    MeshExcitation,
    StiffnessModel,
)
from geardyn.dynamics.simulate import Model, check_state
from geardyn.physics.contact import ContactStiffness, HysteresisLaw
from geardyn.physics.errors import InvalidParameter
from geardyn.physics.gear import GearPair


def choices(name: str, labels: Iterable[str]) -> type[enum.Enum]:
    """A str Enum whose values are ``labels``: a typer option of this type accepts exactly
    these words and lists them in ``--help``."""
    return enum.Enum(name, [(label.upper().replace("-", "_").replace(",", "_"), label) for label in labels], type=str)


def coded_choices(codes: type[Coded]) -> type[enum.Enum]:
    """The choice type of the labels of an integer code (``codes.BoundaryLaw`` ...)."""
    return choices(f"{codes.__name__}Choice", codes.labels())


#: The model of ``simulate`` and ``map``; ``bifurcation`` may also run both.
ModelChoice = choices("ModelChoice", ("impact", "impact-free"))
ModelsChoice = choices("ModelsChoice", ("impact", "impact-free", "both"))
VaryChoice = choices("VaryChoice", SWEEPABLE)
#: ``bifurcation`` may also sweep the pinion speed (r/min) of an operating point.
SweepChoice = choices("SweepChoice", (*SWEEPABLE, "speed"))
ContinuationChoice = choices("ContinuationChoice", ("up", "down", "both"))
BoundaryLawChoice = coded_choices(BoundaryLaw)
DampingRuleChoice = coded_choices(DampingRule)
PulseTimeChoice = coded_choices(PulseTime)
StartStateChoice = coded_choices(StartState)

IMPACT_ONLY_HELP = "impact model only"

StiffnessOpt = Annotated[StiffnessModel | None, typer.Option(
    "--stiffness", help="mesh stiffness: tvms (the pair's potential-energy stiffness), square (the default) or harmonic")]
StiffnessRatioOpt = Annotated[float | None, typer.Option(
    "--stiffness-ratio", help="double/single (square) or max/min (harmonic) stiffness ratio (default: 1.7)")]
FrictionOpt = Annotated[bool | None, typer.Option(
    "--friction/--no-friction", help="friction factors of the mesh forces, both models (default: on)")]
SwitchingOpt = Annotated[bool | None, typer.Option(
    "--switching/--no-switching", help=f"tooth switching impact pulses (default: on); {IMPACT_ONLY_HELP}")]
PulseTimeOpt = Annotated[PulseTimeChoice | None, typer.Option(
    "--pulse-time", help="time base of the switching pulses' width: reference (the reference operating point, "
                         f"the default) or model (the model's own time scale); {IMPACT_ONLY_HELP}")]
BoundaryLawOpt = Annotated[BoundaryLawChoice | None, typer.Option(
    "--boundary-law", help=f"what happens at x = +-D reached from the backlash (default: paper); {IMPACT_ONLY_HELP}")]
BoundaryRestitutionOpt = Annotated[float | None, typer.Option(
    "--boundary-restitution", help="restitution of the boundary impacts in (0, 1] (default: 0.9); "
                                   f"{IMPACT_ONLY_HELP}")]
DampingRuleOpt = Annotated[DampingRuleChoice | None, typer.Option(
    "--damping-rule", help=f"damping term of the impact model (default: shared); {IMPACT_ONLY_HELP}")]
DampingInBacklashOpt = Annotated[bool | None, typer.Option(
    "--damping-in-backlash/--no-damping-in-backlash", help="damping xi x' also in the backlash, both models (default: off, "
                                                           "only while the teeth touch)")]
LawOpt = Annotated[HysteresisLaw | None, typer.Option(
    "--law", help="hysteresis damping law of the impact forces (default: lankarani-nikravesh; the default "
                  f"restitution is calibrated for it); simulate, bifurcation, map: {IMPACT_ONLY_HELP}")]
ImpactStiffnessChoice = choices("ImpactStiffnessChoice", (ContactStiffness.MESH.value, ContactStiffness.PAIR.value))
ImpactStiffnessOpt = Annotated[ImpactStiffnessChoice | None, typer.Option(
    "--impact-stiffness", help="contact coefficient K of the switching impacts: mesh (the mesh stiffness) or pair "
                               "(the switching pair's own stiffness, the default); the default restitution is "
                               f"calibrated with it; {IMPACT_ONLY_HELP}")]
StartStateOpt = Annotated[StartStateChoice | None, typer.Option(
    "--start-state", help="initial state: rest (x = 0, v = 0 in the backlash, the default) or contact (static "
                          "tooth surface contact, taken at each value of a sweep); not with --x0")]
X0Opt = Annotated[tuple[float, float] | None, typer.Option(
    "--x0", help="initial displacement and velocity (instead of --start-state)")]
RtolOpt = Annotated[float, typer.Option("--rtol", help="relative tolerance of the integrator (atol: rtol / 100)")]

#: The model options, by the name of the command's argument (the fields of :class:`ModelOptions`).
MODEL_OPTIONS = {"stiffness": StiffnessOpt, "stiffness_ratio": StiffnessRatioOpt, "friction": FrictionOpt,
                 "switching": SwitchingOpt, "pulse_time": PulseTimeOpt, "impact_stiffness": ImpactStiffnessOpt,
                 "boundary_law": BoundaryLawOpt, "boundary_restitution": BoundaryRestitutionOpt,
                 "damping_rule": DampingRuleOpt, "damping_in_backlash": DampingInBacklashOpt, "law": LawOpt}


def shared_options(options: dict):
    """A decorator that puts the ``options`` (argument name -> typer annotation, each with
    the default None) into a command's signature in place of its parameter ``shared``, and
    calls the command with their values as the dict ``shared``: options that several
    commands take are declared once (typer reads the signature)."""
    def decorate(command):
        signature = inspect.signature(command, eval_str=True)
        own = list(signature.parameters.values())
        at = [p.name for p in own].index("shared")
        added = [inspect.Parameter(name, own[at].kind, default=None, annotation=annotation)
                 for name, annotation in options.items()]

        @functools.wraps(command)
        def wrapper(*args, **kwargs):
            return command(*args, shared={name: kwargs.pop(name) for name in options}, **kwargs)

        wrapper.__signature__ = signature.replace(parameters=own[:at] + added + own[at + 1:])
        return wrapper

    return decorate


def typed_options(options: dict):
    """A decorator that gives a command's keyword-only parameters named in ``options``
    (argument name -> (typer annotation, default)) their annotation and default: options
    that several commands take with the same defaults are declared once (typer reads the
    signature), and the command names them after its ``*``."""
    def decorate(command):
        signature = inspect.signature(command, eval_str=True)
        missing = sorted(set(options) - set(signature.parameters))
        if missing:
            raise TypeError(f"{command.__name__} does not name the options {missing}")
        command.__signature__ = signature.replace(parameters=[
            p.replace(annotation=options[p.name][0], default=options[p.name][1]) if p.name in options else p
            for p in signature.parameters.values()])
        return command

    return decorate


#: The options that shape the mesh excitation, and those of the impact model alone (by the
#: name of the command's argument; ``law`` is the model's ``hysteresis``).
EXCITATION = ("stiffness", "stiffness_ratio", "friction")
BOTH_MODELS = ("damping_in_backlash",)
IMPACT_ONLY = ("switching", "pulse_time", "impact_stiffness", "boundary_law", "boundary_restitution",
               "damping_rule", "law")


@dataclass(frozen=True)
class ModelOptions:
    """The model options of a dynamic command as given; None: not given (the model's
    default). Choices are kept as their labels."""

    stiffness: str | None = None
    stiffness_ratio: float | None = None
    friction: bool | None = None
    switching: bool | None = None
    pulse_time: str | None = None
    impact_stiffness: str | None = None
    boundary_law: str | None = None
    boundary_restitution: float | None = None
    damping_rule: str | None = None
    damping_in_backlash: bool | None = None
    law: str | None = None

    @classmethod
    def of(cls, arguments: dict) -> ModelOptions:
        """The options among a command's shared option values ``arguments`` (name -> value)."""
        return cls(**{f.name: _label(arguments[f.name]) for f in dataclasses.fields(cls)})

    def given(self) -> dict:
        return {name: value for name, value in dataclasses.asdict(self).items() if value is not None}


def _label(value):
    return value.value if isinstance(value, enum.Enum) else value


def build_models(kind: str, options: ModelOptions, pair: GearPair) -> dict[str, Model]:
    """The models of ``kind`` ("impact", "impact-free" or "both"), by name, with the given
    ``options`` on ``pair``; options of the impact model alone are refused for
    ``impact-free`` (with ``both`` they shape its impact model)."""
    given = options.given()
    if kind == "impact-free":
        for name in IMPACT_ONLY:
            if name in given:
                raise InvalidParameter(name.replace("_", "-"), "applies to the impact model only, not with "
                                                               "--model impact-free")
    excitation = MeshExcitation(pair=pair, **{name: given[name] for name in EXCITATION if name in given})
    impact = {("hysteresis" if name == "law" else name): given[name] for name in IMPACT_ONLY if name in given}
    shared = {name: given[name] for name in BOTH_MODELS if name in given}
    names = ("impact", "impact-free") if kind == "both" else (kind,)
    return {name: ImpactModel(excitation, **impact, **shared) if name == "impact" else ImpactFreeModel(excitation, **shared)
            for name in names}


def initial_state(x0: tuple[float, float] | None, start_state) -> tuple[float, float] | StartState:
    """The initial state of a dynamic command: ``--x0`` when given, else the
    ``--start-state`` (default: rest); refused together."""
    if x0 is not None and start_state is not None:
        raise InvalidParameter("start-state", "give --start-state or --x0, not both")
    return check_state(x0) if x0 is not None else StartState.parse(_label(start_state) or StartState.REST, "start-state")
