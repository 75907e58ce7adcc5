"""Report sections of the paper's section 3: Table 2 (energy versus impulse method),
Tables 3-5 (the seven stages and the switching impacts) and the force-time figures."""

from __future__ import annotations

import numpy as np

from geardyn.dynamics.readings import Reading
from geardyn.parameters.paper import PAPER_POWER_W
from geardyn.parameters.published import published
from geardyn.physics.contact import ContactStiffness
from geardyn.physics.gear import GearPair
from geardyn.physics.impact import energy_impact, energy_impact_history, impulse_impact
from geardyn.physics.operating import OperatingPoint
from geardyn.physics.switching import (
    STAGES,
    SWITCHES,
    SwitchingReading,
    cycle_force,
    switching_impacts,
    switching_instants,
)
from geardyn.plotting.figures import png_bytes
from geardyn.plotting.meshing import cycle_force_figure, impact_history_figure
from geardyn.report.comparison import Check, Figure, Row, Section


def _rows(table: str, label: str, ours, paper, unit: str, tolerance: float | None, keys) -> list[Row]:
    return [Row(table, f"{label} at {k}", float(o), unit, float(p), tolerance) for k, o, p in zip(keys, ours, paper)]


def table2_section(pair: GearPair, reading: Reading = Reading(), brief: bool = False) -> Section:
    """Table 2 with the calibration of ``reading`` (its K); unless ``brief``, the figure."""
    t2 = published()["table2"]
    cal = reading.calibration(pair)
    law, m = cal.energy_law(), pair.equivalent_mass
    velocities = [float(v) for v in t2["velocity_m_per_s"]]
    energy = [energy_impact(law, m, v) for v in velocities]
    impulse = [impulse_impact(cal.impulse_stiffness, m, v) for v in velocities]
    keys = [f"{v:g} m/s" for v in velocities]
    fe, te = np.array([r.peak_force for r in energy]), np.array([r.duration * 1e6 for r in energy])
    fi, ti = np.array([r.peak_force for r in impulse]), np.array([r.duration * 1e6 for r in impulse])
    p = {k: np.array(t2[k], dtype=float) for k in ("energy_peak_force_N", "energy_duration_us",
                                                    "impulse_peak_force_N", "impulse_duration_us")}
    rows = (_rows("Table 2", "energy method peak force", fe, p["energy_peak_force_N"], "N", 0.05, keys)
            + _rows("Table 2", "energy method duration", te, p["energy_duration_us"], "us", 0.05, keys)
            + _rows("Table 2", "impulse method peak force", fi, p["impulse_peak_force_N"], "N", 0.10, keys)
            + _rows("Table 2", "impulse method duration", ti, p["impulse_duration_us"], "us", 0.10, keys))
    for label, ours, paper in (("energy force", fe, p["energy_peak_force_N"]), ("impulse force", fi, p["impulse_peak_force_N"]),
                               ("energy duration", te, p["energy_duration_us"]), ("impulse duration", ti, p["impulse_duration_us"])):
        rows += _rows("Table 2 ratios", f"{label} / its value at 1 m/s", ours[1:] / ours[0], paper[1:] / paper[0], "1",
                      0.01, keys[1:])
    rows += _rows("Table 2 ratios", "energy / impulse peak force", fe / fi, p["energy_peak_force_N"] / p["impulse_peak_force_N"],
                  "1", None, keys)
    rows += _rows("Table 2 ratios", "energy / impulse duration", te / ti, p["energy_duration_us"] / p["impulse_duration_us"],
                  "1", None, keys)
    checks = [
        Check("The energy method gives higher peak forces than the impulse method", bool(np.all(fe > fi)),
              "ratios " + ", ".join(f"{r:.2f}" for r in fe / fi)),
        Check("The energy method gives shorter impacts than the impulse method", bool(np.all(te < ti)),
              "ratios " + ", ".join(f"{r:.2f}" for r in te / ti)),
        Check("As the relative velocity grows the peak force grows and the duration falls (both methods)",
              bool(np.all(np.diff(fe) > 0) and np.all(np.diff(fi) > 0) and np.all(np.diff(te) < 0) and np.all(np.diff(ti) < 0)),
              "monotonic over 1-4 m/s"),
    ]
    meaning = {ContactStiffness.MESH: "the single-tooth-zone mean mesh stiffness, read as the paper's k(t)",
               ContactStiffness.PAIR: "the entering pair's own stiffness at mesh-in"}[cal.stiffness]
    text = (f"Calibration (each fitted once to one number): restitution e = {cal.restitution:.4f} "
            f"({cal.law.value}) from the energy force at 1 m/s, with K = {cal.contact_stiffness:.4e} N/m^(10/9) "
            f"({meaning}); the impulse method's Hertz coefficient {cal.impulse_stiffness:.4e} N/m^1.5 from its "
            "duration at 1 m/s. Those two cells show 0% by construction; every other number is a prediction.")
    figures = [] if brief else [Figure(
        "Integrated impact force histories of the energy method at the calibrated restitution",
        png_bytes(impact_history_figure({f"{v:g} m/s": energy_impact_history(law, m, v) for v in velocities})))]
    return Section("table2", "Energy method versus impulse method (section 3.3, Table 2)", text, rows, checks, figures)


def switching_section(pair: GearPair, reading: Reading = Reading(), brief: bool = False) -> Section:
    """Tables 3-5 with the K, calibration and peak reading of ``reading``; unless
    ``brief``, the force-time figure."""
    pub = published()
    t3, t4, t5 = pub["table3"], pub["table4"], pub["table5"]
    cal = reading.calibration(pair)
    speeds = [float(n) for n in t3["speed_rpm"]]
    cycles = {n: switching_impacts(pair, OperatingPoint(n, PAPER_POWER_W), cal.restitution, cal.law,
                                   stiffness=reading.impact_stiffness, reading=reading.peak) for n in speeds}
    keys = [f"{n:g} r/min" for n in speeds]
    columns = {"mesh_in_impact": "mesh_in_impact", "double_mesh_in": "double_mesh", "double_to_single_impact":
               "double_to_single_impact", "single_mesh": "single_mesh", "single_to_double_impact":
               "single_to_double_impact", "double_mesh_out": "double_mesh", "mesh_out_impact": "mesh_out_impact"}
    rows: list[Row] = []
    for stage in STAGES:
        tol = 0.20 if stage.endswith("impact") else 0.01
        label = stage.replace("_", " ")
        rows += _rows("Table 3", label, [cycles[n].stage_durations[stage] * 1e6 for n in speeds],
                      t3[f"{columns[stage]}_us"], "us", tol, keys)
    for stage in STAGES:
        tol = 0.20 if stage.endswith("impact") else 0.01
        rows += _rows("Table 4", stage.replace("_", " "), [cycles[n].stage_percentages[stage] for n in speeds],
                      t4[f"{columns[stage]}_pct"], "%", tol, keys)
    for name, _ in SWITCHES:
        rows += _rows("Table 5", f"{name.replace('_', ' ')} peak force", [cycles[n].impacts[name].peak_force for n in speeds],
                      t5[f"{name}_N"], "N", 0.15, keys)
    base = cycles[speeds[0]]
    scaling = max(abs(cycles[n].impacts[k].peak_force * n / speeds[0] / base.impacts[k].peak_force - 1)
                  for n in speeds for k, _ in SWITCHES)
    order = [k for k, _ in sorted(((k, base.impacts[k].peak_force) for k, _ in SWITCHES), key=lambda x: -x[1])]
    impact_share = [sum(v for s, v in cycles[n].stage_percentages.items() if s.endswith("impact")) for n in speeds]
    ratio = {k: base.impacts[k].peak_force / base.impacts[k].mutation for k, _ in SWITCHES}
    checks = [
        Check("Peak forces rank double-to-single > single-to-double > mesh-in > mesh-out (conclusion 2)",
              order == ["double_to_single", "single_to_double", "mesh_in", "mesh_out"], " > ".join(order)),
        Check("When the speed grows by h at constant power the switching forces fall to 1/h (within 2%)",
              scaling < 0.02, f"largest deviation of h F from F(1000 r/min): {100 * scaling:.3f}%"),
        Check("The impact stages' share of the meshing cycle grows with speed", bool(np.all(np.diff(impact_share) > 0)),
              "impact share " + ", ".join(f"{s:.3f}%" for s in impact_share)),
        Check("Mesh-in and mesh-out peaks are about 1.1 times the force mutation",
              all(abs(ratio[k] / 1.1 - 1) < 0.15 for k in ("mesh_in", "mesh_out")),
              ", ".join(f"{k} {ratio[k]:.2f}" for k in ("mesh_in", "mesh_out"))),
        Check("Double-to-single and single-to-double peaks are about 4 times the force mutation",
              all(abs(ratio[k] / 4 - 1) < 0.15 for k in ("double_to_single", "single_to_double")),
              ", ".join(f"{k} {ratio[k]:.2f}" for k in ("double_to_single", "single_to_double"))),
    ]
    peaks = {SwitchingReading.COUPLED: "the pair's dynamic meshing force on the loaded side of the switch + the "
                                       "impact force", SwitchingReading.PULSE: "the impact force alone",
             SwitchingReading.UNSHARED: "the pair's force where it does not share the load + the impact force"}
    text = (f"Approach velocity from the energy of the sudden force mutation on the contact spring (K by the "
            f"{reading.impact_stiffness.value} reading), impact by the energy method at the calibrated restitution "
            f"{cal.restitution:.4f}, peak of the coupled force = {peaks[reading.peak]} (docs/model.md, readings 10 and "
            "17). Meshing stages follow from geometry; impact stages are the impact durations.")
    title = "Seven stages of a meshing cycle and the switching impacts (section 3.5, Tables 3-5)"
    if brief:
        return Section("switching", title, text, rows, checks)
    labels = {n: f"{n:g} r/min, {PAPER_POWER_W:g} W" for n in speeds}
    fig = cycle_force_figure({labels[n]: cycle_force(pair, cycles[n]) for n in speeds},
                             {labels[n]: switching_instants(pair, OperatingPoint(n, PAPER_POWER_W)) for n in speeds})
    return Section("switching", title, text, rows, checks,
                   [Figure("Dynamic meshing force and coupled dynamic + impact force over one meshing cycle at 800 W "
                           "(zooms: +-4 us around each switch)", png_bytes(fig))])
