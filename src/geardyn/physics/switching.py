"""Tooth switching impacts and the seven stages of a meshing cycle (paper 3.5, Tables 3-5).

At each switching instant of a tooth pair's engagement -- mesh-in Mi, double-to-single A,
single-to-double C, mesh-out Mo -- the pair's share of the dynamic meshing force jumps
(0 -> 1/3, 2/3 -> 1, 1 -> 2/3, 1/3 -> 0 of N, :mod:`~geardyn.physics.meshing_force`).
We model each mutation Delta F as a suddenly applied load on the pair's contact spring
K delta^n. Undamped, the relative velocity of the teeth then peaks where the contact
passes the static deflection delta_s = (Delta F / K)^(1/n), with

    (1/2) m_e v^2 = Delta F delta_s - K delta_s^(n+1) / (n+1) = n / (n+1) Delta F delta_s,

which is the approach velocity of the impact (the paper gives only its consequences;
reading 10 of docs/model.md). The impact itself is the energy method
(:func:`~geardyn.physics.impact.energy_impact`) at that velocity; its peak force is then
((n f)^(n/(n+1))) Delta F with f = 3 / (3 + 2 chi), independent of K, so the switching
forces scale exactly with the force mutation and so as 1/h with the speed factor h at
constant power. K is the contact coefficient at the instant (``ContactStiffness``,
:func:`impact_stiffness`); the durations depend on it, as t ~ K^(-1/(2n)).

The coupled force on the pair (section 3.5, "coupling of dynamic force and impact
force") is, by our reading ``SwitchingReading.COUPLED``, the pair's dynamic meshing force
on the loaded side of the switch plus the impact force; ``SwitchingReading.PULSE`` takes
the impact force alone; ``SwitchingReading.UNSHARED`` adds the impact force to the pair's
force on the side of the switch where the pair does not share the load (none before Mi
and after Mo, the whole load after A and before C): a reading found by fitting Table 5,
without a derivation (docs/model.md 6.7).

The seven stages of one engagement are: mesh-in impact, double-tooth meshing (Mi -> A),
double-to-single impact, single-tooth meshing (A -> C), single-to-double impact,
double-tooth meshing (C -> Mo), mesh-out impact. The meshing stages last (eps - 1) T,
(2 - eps) T and (eps - 1) T, the impact stages the impact durations; the percentages are
of the sum of the seven (Table 4).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from geardyn.physics.contact import ContactLaw, ContactStiffness, HysteresisLaw, palmgren_coefficient
from geardyn.physics.errors import check_count
from geardyn.physics.friction import Lubrication
from geardyn.physics.gear import GearPair
from geardyn.physics.impact import ImpactResult, energy_impact, energy_impact_history
from geardyn.physics.mesh_stiffness import pair_stiffness_at, stiffness_at
from geardyn.physics.meshing import MeshGeometry
from geardyn.physics.meshing_force import meshing_force
from geardyn.physics.operating import OperatingPoint

#: The four switching impacts: (name, instant on the line of action).
SWITCHES = (("mesh_in", "Mi"), ("double_to_single", "A"), ("single_to_double", "C"), ("mesh_out", "Mo"))

#: The seven stages of a meshing cycle, in order (paper Table 3).
STAGES = ("mesh_in_impact", "double_mesh_in", "double_to_single_impact", "single_mesh",
          "single_to_double_impact", "double_mesh_out", "mesh_out_impact")


class SwitchingReading(str, enum.Enum):
    """What the peak force of a switching impact is (reading 10 of docs/model.md)."""

    COUPLED = "coupled"
    PULSE = "pulse"
    UNSHARED = "unshared"

    def base(self, instant: str, before: float, after: float) -> float:
        """The force (N) the impact force is added to at ``instant``, from the pair's
        dynamic meshing force ``before`` and ``after`` the switch."""
        if self is SwitchingReading.COUPLED:
            return max(before, after)
        if self is SwitchingReading.PULSE:
            return 0.0
        return before if instant in ("Mi", "C") else after     # the double zone lies after Mi and C


@dataclass(frozen=True)
class SwitchingImpact:
    """One switching impact: the pair's force before and after (N), the mutation (N),
    contact coefficient K (N/m^n), approach velocity (m/s), the impact (energy method)
    and the peak of the coupled force (N)."""

    name: str
    instant: str
    force_before: float
    force_after: float
    mutation: float
    contact: ContactLaw
    impact: ImpactResult
    peak_force: float


@dataclass(frozen=True)
class MeshingCycle:
    """The four switching impacts and the seven stages of one engagement, with the reading
    of their peak forces."""

    operating_point: OperatingPoint
    impacts: dict[str, SwitchingImpact]
    stage_durations: dict[str, float]
    reading: SwitchingReading = SwitchingReading.COUPLED

    @property
    def stage_percentages(self) -> dict[str, float]:
        total = sum(self.stage_durations.values())
        return {k: 100.0 * v / total for k, v in self.stage_durations.items()}

    def record(self) -> dict:
        """The cycle as JSON: the operating point, the impacts' restitution, law and reading,
        its ``stages`` (name, duration in us, share in %) and, by impact, the peak of the
        coupled force, the impact's own peak and the force mutation (N), the approach
        velocity (m/s) and the impact's duration (us)."""
        pct = self.stage_percentages
        law = next(iter(self.impacts.values())).contact
        return {
            "speed_rpm": self.operating_point.speed_rpm, "power_W": self.operating_point.power_W,
            "restitution": law.restitution, "law": law.law.value, "reading": self.reading.value,
            "stages": [{"name": k, "duration_us": v * 1e6, "percent": pct[k]} for k, v in self.stage_durations.items()],
            "peak_force_N": {k: i.peak_force for k, i in self.impacts.items()},
            "impact_force_N": {k: i.impact.peak_force for k, i in self.impacts.items()},
            "force_mutation_N": {k: i.mutation for k, i in self.impacts.items()},
            "approach_velocity_m_per_s": {k: i.impact.velocity_in for k, i in self.impacts.items()},
            "impact_duration_us": {k: i.impact.duration * 1e6 for k, i in self.impacts.items()},
        }

    def stage_rows(self) -> list[dict]:
        """One row per stage for a table file: its duration and share and, on an impact's
        stage, that impact's numbers of :meth:`record` ("" on the other stages)."""
        record = self.record()
        keys = [k for k, v in record.items() if isinstance(v, dict)]
        return [{"stage": st["name"], "duration_us": st["duration_us"], "percent": st["percent"],
                 **{key: record[key].get(st["name"].removesuffix("_impact"), "") for key in keys}}
                for st in record["stages"]]


def approach_velocity(mutation: float, stiffness: float, exponent: float, mass: float) -> float:
    """v (m/s) from (1/2) m v^2 = n/(n+1) Delta F delta_s, delta_s = (Delta F / K)^(1/n)."""
    delta_s = (mutation / stiffness) ** (1.0 / exponent)
    return float(np.sqrt(2.0 * exponent / (exponent + 1.0) * mutation * delta_s / mass))


def impact_stiffness(pair: GearPair, instant: str, stiffness: ContactStiffness | str = ContactStiffness.MESH,
                     exponent: float = 10.0 / 9.0) -> float:
    """The contact coefficient K (N/m^n) of the switching impact at ``instant`` (Mi, A, C
    or Mo) by the reading ``stiffness``: ``mesh``, the mesh stiffness just after the switch
    (the double zone starts after Mi and C, the single zone after A and Mo); ``pair``, the
    stiffness of the switching pair alone there; ``palmgren``, Palmgren's coefficient."""
    stiffness = ContactStiffness(stiffness)
    if stiffness is ContactStiffness.PALMGREN:
        return palmgren_coefficient(pair, exponent)
    geom = MeshGeometry(pair)
    if stiffness is ContactStiffness.PAIR:
        return float(pair_stiffness_at(pair, geom.positions[instant]))
    phase = 0.0 if instant in ("Mi", "C") else geom.double_zone_fraction
    return float(stiffness_at(pair, np.array([phase]))[0])


def switching_impacts(pair: GearPair, op: OperatingPoint, restitution: float,
                      law: HysteresisLaw | str = HysteresisLaw.LANKARANI_NIKRAVESH,
                      exponent: float = 10.0 / 9.0,
                      stiffness: ContactStiffness | str = ContactStiffness.MESH,
                      reading: SwitchingReading | str = SwitchingReading.COUPLED,
                      lubrication: Lubrication = Lubrication()) -> MeshingCycle:
    """The four switching impacts and seven stages of ``pair`` at ``op`` (Tables 3-5)."""
    stiffness, reading = ContactStiffness(stiffness), SwitchingReading(reading)
    geom = MeshGeometry(pair)
    pos = geom.positions
    impacts = {}
    for name, instant in SWITCHES:
        s = np.array([pos[instant]])
        before = float(meshing_force(pair, op, s, lubrication, "left").pair_force[0])
        after = float(meshing_force(pair, op, s, lubrication, "right").pair_force[0])
        if instant == "Mi":
            before = 0.0
        if instant == "Mo":
            after = 0.0
        k = impact_stiffness(pair, instant, stiffness, exponent)
        law_k = ContactLaw(k, exponent, restitution, law)
        mutation = abs(after - before)
        v = approach_velocity(mutation, k, exponent, pair.equivalent_mass)
        imp = energy_impact(law_k, pair.equivalent_mass, v)
        impacts[name] = SwitchingImpact(name, instant, before, after, mutation, law_k, imp,
                                        reading.base(instant, before, after) + imp.peak_force)
    double, single = geom.zone_durations(op.speed_rpm)
    stages = {"mesh_in_impact": impacts["mesh_in"].impact.duration, "double_mesh_in": double,
              "double_to_single_impact": impacts["double_to_single"].impact.duration, "single_mesh": single,
              "single_to_double_impact": impacts["single_to_double"].impact.duration, "double_mesh_out": double,
              "mesh_out_impact": impacts["mesh_out"].impact.duration}
    return MeshingCycle(op, impacts, stages, reading)


def switching_instants(pair: GearPair, op: OperatingPoint) -> dict[str, float]:
    """Times (s from mesh-in) of the four switching impacts of one engagement."""
    pos = MeshGeometry(pair).positions
    speed = op.pinion_speed * pair.tooth(pair.pinion).base_radius
    return {name: (pos[instant] - pos["Mi"]) / speed for name, instant in SWITCHES}


@dataclass(frozen=True)
class CycleForce:
    """Force-time diagram of one engagement: ``time`` (s from mesh-in), the dynamic
    meshing force ``dynamic`` and the coupled force ``coupled`` (N) on the pair."""

    time: np.ndarray
    dynamic: np.ndarray
    coupled: np.ndarray


def cycle_force(pair: GearPair, cycle: MeshingCycle, samples: int = 4000,
                lubrication: Lubrication = Lubrication(), pulse_samples: int = 200) -> CycleForce:
    """The coupled dynamic and impact force over one engagement (paper's force-time
    figures of 3.5). The dynamic meshing force of the pair is sampled along Mi -> Mo (0
    outside it); within each impact's window the coupled force is the impact's base
    (the dynamic force on the loaded side, or 0 for the ``pulse`` reading) plus a pulse
    with the shape of the integrated contact law at the impact's approach velocity,
    scaled to the closed-form peak and duration of the energy method, so that the figure
    shows the numbers of Tables 3 and 5."""
    samples = check_count("samples", samples, 2, 10**6)
    pulse_samples = check_count("pulse_samples", pulse_samples, 2, 10**6)
    pos = MeshGeometry(pair).positions
    op = cycle.operating_point
    speed = op.pinion_speed * pair.tooth(pair.pinion).base_radius
    instants = switching_instants(pair, op)
    pulses = []
    for imp in cycle.impacts.values():
        hist = energy_impact_history(imp.contact, pair.equivalent_mass, imp.impact.velocity_in,
                                     samples=pulse_samples)
        t = instants[imp.name] + hist.time * imp.impact.duration / hist.time[-1]
        base = imp.peak_force - imp.impact.peak_force
        pulses.append((t, base + hist.force * imp.impact.peak_force / hist.force.max()))
    end = instants["mesh_out"]
    time = np.unique(np.concatenate([np.linspace(0.0, end, samples), *(t for t, _ in pulses)]))
    inside = time <= end
    dynamic = np.zeros_like(time)
    dynamic[inside] = meshing_force(pair, op, pos["Mi"] + speed * time[inside], lubrication).pair_force
    coupled = dynamic.copy()
    for t, force in pulses:
        window = (time >= t[0]) & (time <= t[-1])
        coupled[window] = np.interp(time[window], t, force)
    return CycleForce(time=time, dynamic=dynamic, coupled=coupled)
