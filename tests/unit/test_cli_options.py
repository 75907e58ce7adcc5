"""The model options of the dynamic commands (``geardyn.cli.options``): the choice types
list exactly the codes' labels, every flag reaches its field of the model built by
``build_models``, options of the impact model alone are refused for the impact-free
model, ``--x0`` and ``--start-state`` exclude each other."""

from __future__ import annotations

import dataclasses

import pytest

from geardyn.cli.options import (
    IMPACT_ONLY,
    BoundaryLawChoice,
    DampingRuleChoice,
    ModelOptions,
    PulseTimeChoice,
    StartStateChoice,
    build_models,
    coded_choices,
    initial_state,
)
from geardyn.dynamics.codes import BoundaryLaw, DampingRule, PulseTime, StartState
from geardyn.dynamics.models import ImpactFreeModel, ImpactModel, MeshExcitation, StiffnessModel
from geardyn.parameters.paper import table1_pair
from geardyn.physics.contact import ContactStiffness, HysteresisLaw
from geardyn.physics.errors import InvalidParameter

PAIR = table1_pair()
#: A value other than the default for every option.
CHANGED = ModelOptions(stiffness="square", stiffness_ratio=1.5, friction=False, switching=False, pulse_time="model",
                       impact_stiffness="pair", boundary_law="rebound", boundary_restitution=0.7, damping_rule="per-pair",
                       damping_in_backlash=False, law="hunt-crossley")


@pytest.mark.parametrize("choice, codes", [(BoundaryLawChoice, BoundaryLaw), (DampingRuleChoice, DampingRule),
                                           (PulseTimeChoice, PulseTime), (StartStateChoice, StartState)])
def test_choices_are_the_labels_of_the_codes(choice, codes):
    assert [c.value for c in choice] == codes.labels()
    assert [codes.parse(c.value) for c in choice] == list(codes)


def test_boundary_law_choices_as_typed():
    assert [c.value for c in coded_choices(BoundaryLaw)] == ["force", "paper", "rebound", "absorb"]


def test_every_flag_reaches_its_field_of_the_impact_model():
    model = build_models("impact", CHANGED, PAIR)["impact"]
    assert model.excitation == MeshExcitation(pair=PAIR, stiffness=StiffnessModel.SQUARE, stiffness_ratio=1.5,
                                              friction=False)
    assert (model.switching, model.pulse_time, model.impact_stiffness, model.boundary_law,
            model.boundary_restitution) == (False, PulseTime.MODEL, ContactStiffness.PAIR, BoundaryLaw.REBOUND, 0.7)
    assert (model.damping_rule, model.damping_in_backlash, model.hysteresis) == (
        DampingRule.PER_PAIR, False, HysteresisLaw.HUNT_CROSSLEY)


def test_options_not_given_leave_the_model_defaults():
    assert build_models("impact", ModelOptions(), PAIR) == {"impact": ImpactModel(MeshExcitation(pair=PAIR))}
    assert build_models("impact-free", ModelOptions(), PAIR) == {
        "impact-free": ImpactFreeModel(MeshExcitation(pair=PAIR))}


def test_both_models_share_the_excitation_and_only_the_impact_model_takes_its_options():
    models = build_models("both", CHANGED, PAIR)
    assert list(models) == ["impact", "impact-free"]
    assert models["impact-free"] == ImpactFreeModel(models["impact"].excitation, damping_in_backlash=False)
    assert models["impact"].boundary_law is BoundaryLaw.REBOUND


def test_the_damping_placement_applies_to_both_models():
    """--no-damping-in-backlash is a reading of both models (docs/model.md 7.2, reading 16)."""
    only = ModelOptions(damping_in_backlash=False)
    assert build_models("impact-free", only, PAIR)["impact-free"].damping_in_backlash is False
    assert all(m.damping_in_backlash is False for m in build_models("both", only, PAIR).values())
    assert "damping_in_backlash" not in IMPACT_ONLY


@pytest.mark.parametrize("name", IMPACT_ONLY)
def test_an_option_of_the_impact_model_alone_is_refused_for_the_impact_free_model(name):
    only = ModelOptions(**{name: getattr(CHANGED, name)})
    with pytest.raises(InvalidParameter, match="impact model only") as info:
        build_models("impact-free", only, PAIR)
    assert info.value.field == name.replace("_", "-")


def test_the_excitation_options_apply_to_the_impact_free_model():
    only = ModelOptions(stiffness="harmonic", stiffness_ratio=2.0, friction=False)
    (model,) = build_models("impact-free", only, PAIR).values()
    assert model.excitation.stiffness is StiffnessModel.HARMONIC and model.excitation.stiffness_ratio == 2.0


def test_a_bad_value_names_its_option():
    with pytest.raises(InvalidParameter) as info:
        build_models("impact", ModelOptions(boundary_restitution=1.5), PAIR)
    assert info.value.field == "boundary_restitution"
    with pytest.raises(InvalidParameter) as info:
        build_models("impact", ModelOptions(stiffness_ratio=0.5), PAIR)
    assert info.value.field == "stiffness_ratio"


def test_options_are_read_from_a_commands_arguments_as_labels():
    arguments = {f.name: None for f in dataclasses.fields(ModelOptions)} | {
        "boundary_law": BoundaryLawChoice("paper"), "switching": False, "load": 0.3}
    assert ModelOptions.of(arguments) == ModelOptions(boundary_law="paper", switching=False)


def test_initial_state():
    assert initial_state(None, None) is StartState.REST
    assert initial_state(None, StartStateChoice("contact")) is StartState.CONTACT
    assert initial_state((1.2, -0.5), None) == (1.2, -0.5)
    with pytest.raises(InvalidParameter, match="not both") as info:
        initial_state((0.0, 0.0), StartStateChoice("rest"))
    assert info.value.field == "start-state"
    with pytest.raises(InvalidParameter) as info:
        initial_state((float("inf"), 0.0), None)
    assert info.value.field == "x0"
