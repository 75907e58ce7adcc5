"""The integer codes the kernel writes and every layer reads, each defined once: the model,
the contact mode (``Contact``, from :mod:`geardyn.physics.meshing`), the kind and outcome of
an impact in the impact log, how a run ended, and the readings of the paper's section 4.1
that are model options (boundary law, damping rule, time base of the switching pulses,
start state). Their values are what files store (the ``flag_values`` of netCDF, the
``status`` of a sweep); ``label`` is the text beside them (and the word a user types:
:meth:`Coded.parse`), and :func:`flags` the CF attributes of a variable holding one of
them. ``Pulses`` (the switching pulses of a reading: their time base, or none) is a word
beside them, not a code."""

from __future__ import annotations

import enum
import re

from geardyn.physics.errors import InvalidParameter
from geardyn.physics.meshing import Contact


class Coded(enum.IntEnum):
    """An integer code whose ``label`` (lower case, dashes) is what a user types and reads."""

    @property
    def label(self) -> str:
        return self.name.lower().replace("_", "-")

    @classmethod
    def parse(cls, value, name: str | None = None):
        """The member whose label (or name, or code) is ``value``; else ``InvalidParameter``
        naming the option ``name`` and the choices."""
        if isinstance(value, cls):
            return value
        for member in cls:
            if value in (member.label, member.name, member.name.lower()) or (
                    isinstance(value, int) and not isinstance(value, bool) and value == int(member)):
                return member
        option = name or re.sub(r"(?<!^)(?=[A-Z])", "_", cls.__name__).lower()
        raise InvalidParameter(option, f"must be one of {', '.join(m.label for m in cls)}, got {value!r}")

    @classmethod
    def labels(cls) -> list[str]:
        return [m.label for m in cls]


class ModelKind(Coded):
    """Which dimensionless model the kernel integrates (paper 4.1)."""

    IMPACT_FREE = 0
    IMPACT = 1


class BoundaryLaw(Coded):
    """What happens at x = +-D reached from disengagement (readings 14, 15):

    * ``FORCE``: the boundary maximum impact force F_max against the force that presses the
      teeth together, F_d at +D and -F_d at -D: F_max > that force rebounds
      (x' -> -e x'), otherwise the teeth enter contact with x' -> e x';
    * ``PAPER``: the printed table literally: at +D always x' -> e x' (both printed rows),
      at -D a rebound when F_kmax < F_k = -F_d, else entry;
    * ``REBOUND``: the classical impact oscillator, always x' -> -e x';
    * ``ABSORB``: always entry with x' -> e x'.

    Under every law a rebound slower than the chatter velocity ends in contact (a stick)."""

    FORCE = 0
    PAPER = 1
    REBOUND = 2
    ABSORB = 3


class DampingRule(Coded):
    """The damping term of the impact model (reading 18): ``SHARED``: sum_c h_c L_c xi x' in
    contact (the load shares split it); ``PER_PAIR``: the paper's F_c1 and F_c2 each carry
    xi x', so sum_c h_c xi x' over the pairs in their meshing windows (2 xi x' in the
    double-tooth zone), in every state; ``UNIFORM``: xi x' in every state. In the backlash
    ``SHARED`` and ``UNIFORM`` give xi x'; ``damping_in_backlash=False`` drops it there."""

    SHARED = 0
    PER_PAIR = 1
    UNIFORM = 2


class PulseTime(Coded):
    """The time base of the switching pulses' width (reading 20): ``REFERENCE``: the impact
    duration over the mesh period at the reference operating point; ``MODEL``: the impact
    duration in the model's own dimensionless time tau = omega_n t."""

    REFERENCE = 0
    MODEL = 1


class Pulses(enum.StrEnum):
    """The switching pulses of a reading (reading 20): a :class:`PulseTime` (its label) or
    ``OFF``, none (the model without switching)."""

    REFERENCE = PulseTime.REFERENCE.label
    MODEL = PulseTime.MODEL.label
    OFF = "off"

    @property
    def pulse_time(self) -> PulseTime | None:
        """The time base of the pulses, None for ``OFF``."""
        return None if self is Pulses.OFF else PulseTime.parse(self.value)


class StartState(Coded):
    """Where a run starts at tau = 0: ``REST`` at x = 0, x' = 0 (in the backlash), or in
    ``CONTACT``: static tooth surface contact, x = D + F / k_c (k_c the contact stiffness at
    tau = 0), x' = 0."""

    REST = 0
    CONTACT = 1


class ImpactKind(Coded):
    """What an impact of the log is: one of the four switching impacts (paper 3.5) or a
    boundary impact at x = +D (tooth surface) or x = -D (tooth back)."""

    MESH_IN = 0
    DOUBLE_TO_SINGLE = 1
    SINGLE_TO_DOUBLE = 2
    MESH_OUT = 3
    SURFACE_BOUNDARY = 4
    BACK_BOUNDARY = 5

    @property
    def label(self) -> str:
        return self.name.lower().replace("_boundary", " boundary").replace("_", "-")


class Outcome(Coded):
    """What followed an impact: a rebound, entry into meshing, sticking (chattering ended),
    or a switching pulse met in contact or while disengaged."""

    REBOUND = 0
    ENTER = 1
    STICK = 2
    PULSE_IN_CONTACT = 3
    PULSE_DISENGAGED = 4

    @property
    def label(self) -> str:
        return {Outcome.REBOUND: "rebound", Outcome.ENTER: "enter meshing", Outcome.STICK: "stick (chatter ended)",
                Outcome.PULSE_IN_CONTACT: "pulse in contact", Outcome.PULSE_DISENGAGED: "pulse while disengaged"}[self]


class Status(Coded):
    """How a run ended (a failed run is data, not an exception)."""

    OK = 0
    MAX_STEPS = 1
    DIVERGED = 2
    STEP_UNDERFLOW = 3

    @property
    def label(self) -> str:
        return self.name.lower()


def flags(codes: type[enum.IntEnum]) -> dict:
    """CF ``flag_values`` / ``flag_meanings`` of a variable holding ``codes``."""
    words = (re.sub(r"[^0-9A-Za-z]+", "_", m.label).strip("_") for m in codes)
    return {"flag_values": [int(m) for m in codes], "flag_meanings": " ".join(words)}


__all__ = ["BoundaryLaw", "Coded", "Contact", "DampingRule", "ImpactKind", "ModelKind", "Outcome", "PulseTime",
           "Pulses", "StartState", "Status", "flags"]


def label_of(value):
    """What a user types and reads for an option's value: a code's ``label``, another
    enum's value, anything else as it is."""
    if isinstance(value, Coded):
        return value.label
    return value.value if isinstance(value, enum.Enum) else value
