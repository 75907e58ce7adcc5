"""The integer codes the kernel writes and every layer reads, each defined once: the model,
the contact mode (``Contact``, from :mod:`geardyn.physics.meshing`), the kind and outcome of
an impact in the impact log, and how a run ended. Their values are what files store (the
``flag_values`` of netCDF, the ``status`` of a sweep); ``label`` is the text beside them,
and :func:`flags` the CF attributes of a variable holding one of them."""

from __future__ import annotations

import enum
import re

from geardyn.physics.meshing import Contact


class ModelKind(enum.IntEnum):
    """Which dimensionless model the kernel integrates (paper 4.1)."""

    IMPACT_FREE = 0
    WITH_IMPACTS = 1


class ImpactKind(enum.IntEnum):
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


class Outcome(enum.IntEnum):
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


class Status(enum.IntEnum):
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


__all__ = ["Contact", "ImpactKind", "ModelKind", "Outcome", "Status", "flags"]
