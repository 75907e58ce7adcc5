"""Benchmark of the dynamics kernel against the solve_ivp reference (run from the repo root):

    python bench/bench_dynamics.py [--repeats N] [--baseline-repeats M] [--criterion all|sampled]

Measures, in one process and after warming numba up (compile / cache load excluded):

(a) the kernel on the impact-free model with square-wave stiffness, friction off, paper
    Case 1 (F 0.5, omega 1.2, xi 0.05, eps 0.12, D 1), 300 transient + 100 sampled periods,
    at the loosest rtol (atol = rtol / 100) whose Poincare points agree with solve_ivp to
    1e-7 (chosen and printed by the script);
(b) the reference: tests.reference.ivp.reference_poincare (solve_ivp DOP853,
    rtol 1e-11, events at the kinks) for the same 400 periods;
(c) the impact model (TVMS, friction, switching pulses) on Case 1, same periods and
    tolerance, with the force law and the shared damping (``readings.ARGUED``: the model
    issue 11's targets were set on; the default rebound law of issue 12 makes Case 1 a
    different motion, with about twice the impacts, so its time per step is printed as
    (f) beside it, not checked);
(d) the impact-free model with the TVMS stiffness, same periods and tolerance;

(e) the machine yardstick, ``bench/yardstick.c`` (compiled here with the system's C
    compiler): a plain fixed-step C RK4 of the impact-free square-wave model with its kinks
    located, 500 steps per period, the same 400 periods;

and prints medians, ms per trajectory, kernel steps, the ratios and one line per target:
solve_ivp / kernel >= 250, impact / impact-free (TVMS, the same stiffness) <= 2, and the
times per step of issue 11 (impact model with TVMS <= 250 ns, impact-free square <= 120
ns on the machine where the yardstick took 20.7 ns per step), checked as multiples of
the yardstick measured in the same run (<= 12.1 and <= 5.8 times its time per step),
with the CPU share of the process.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from geardyn.dynamics.codes import Status
from geardyn.dynamics.models import (
    ImpactFreeModel,
    ImpactModel,
    MeshExcitation,
    StiffnessModel,
)
from geardyn.dynamics.readings import ARGUED
from geardyn.dynamics.simulate import Integration, simulate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair
from geardyn.physics.errors import GeardynWarning

# the solve_ivp reference is test support (tests/reference/ivp.py), imported from the repository root
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.reference.ivp import reference_poincare

CASE1 = DimensionlessParameters(load=0.5, omega=1.2, damping=0.05, error=0.12, backlash=1.0)
TRANSIENT, SAMPLED = 300, 100
ACCURACY = 1e-7
RTOL_CANDIDATES = (1e-12, 3e-12, 1e-11, 3e-11, 1e-10, 3e-10, 1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 3e-7, 1e-6)
TARGET_SPEEDUP, TARGET_IMPACT_RATIO = 250.0, 2.0
#: issue 11: ns per step of the impact model with TVMS and of the impact-free square model,
#: on the machine where the C yardstick took YARDSTICK_NS per step
TARGET_IMPACT_NS, TARGET_SQUARE_NS, YARDSTICK_NS = 250.0, 120.0, 20.7
YARDSTICK_STEPS = 500


def yardstick(repeats: int):
    """(median ns per step, CPU share) of bench/yardstick.c on Case 1's square-wave model,
    or None without a C compiler."""
    compiler = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
    if compiler is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        library = Path(tmp) / "yardstick.so"
        subprocess.run([compiler, "-O2", "-shared", "-fPIC", "-o", str(library),
                        str(Path(__file__).with_name("yardstick.c")), "-lm"], check=True)
        c = ctypes.CDLL(str(library))
    c.yardstick.restype = ctypes.c_long
    c.yardstick.argtypes = [ctypes.c_double] * 8 + [ctypes.c_long] * 2 + [ctypes.c_double] * 2 + [
        ctypes.POINTER(ctypes.c_double)]
    f = square_fraction()
    single = 1.0 / (f * 1.7 + 1.0 - f)
    out = (ctypes.c_double * 2)()
    p = CASE1

    def call():
        return c.yardstick(p.load, p.omega, p.damping, p.error, p.backlash, f, 1.7 * single, single,
                           TRANSIENT + SAMPLED, YARDSTICK_STEPS, 0.0, 0.0, out)

    cpu0, wall0 = time.process_time(), time.perf_counter()
    med, _, steps = timed(call, repeats)
    share = (time.process_time() - cpu0) / (time.perf_counter() - wall0)
    return med / steps * 1e9, share


def square_fraction() -> float:
    return MeshExcitation(stiffness=StiffnessModel.SQUARE).double_zone_fraction


def integration(rtol: float) -> Integration:
    return Integration(rtol=rtol, atol=rtol * 1e-2)


def timed(fn, repeats: int):
    """(median seconds, all seconds, last result) of ``repeats`` calls of ``fn``."""
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times, result


def run(model, rtol: float):
    return simulate(model, CASE1, periods=SAMPLED, transient=TRANSIENT, integration=integration(rtol))


def deviation(tr, ref: np.ndarray) -> tuple[float, float]:
    """Max deviation from the reference over all Poincare points and over the sampled ones."""
    d = np.abs(tr.poincare - ref)
    return float(d.max()), float(d[TRANSIENT:].max())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="repeats of each kernel timing (median)")
    parser.add_argument("--baseline-repeats", type=int, default=None,
                        help="repeats of the solve_ivp baseline (default min(3, repeats); about 2.5 s each)")
    parser.add_argument("--criterion", choices=("all", "sampled"), default="sampled",
                        help="Poincare points that must match solve_ivp to 1e-7: the 101 of the periodic steady "
                             "state (the issue's target, default) or all 401, the transient included")
    args = parser.parse_args(argv)
    repeats = max(1, args.repeats)
    baseline_repeats = max(1, args.baseline_repeats if args.baseline_repeats is not None else min(3, repeats))
    warnings.simplefilter("ignore", GeardynWarning)

    square = ImpactFreeModel(MeshExcitation(stiffness=StiffnessModel.SQUARE, friction=False))
    tvms = ImpactFreeModel(MeshExcitation(stiffness=StiffnessModel.TVMS))
    impact = ARGUED.models(table1_pair())["impact"]
    default = ImpactModel()
    total = TRANSIENT + SAMPLED

    print(f"geardyn dynamics benchmark: paper Case 1 (F {CASE1.load}, omega {CASE1.omega}, xi {CASE1.damping}, "
          f"eps {CASE1.error}, D {CASE1.backlash}), {TRANSIENT} transient + {SAMPLED} sampled periods")
    print(f"repeats: kernel {repeats}, solve_ivp {baseline_repeats}; numpy {np.__version__}, python {sys.version.split()[0]}")

    # warm-up: compile (or load from the numba disk cache) and build the phase tables
    t0 = time.perf_counter()
    for model in (square, tvms, impact, default):
        simulate(model, CASE1, periods=2, transient=1)
    print(f"warm-up (numba compile / cache load, phase tables; excluded): {time.perf_counter() - t0:.2f} s")

    # (b) the solve_ivp reference, which also gives the accuracy reference
    t_ref, ref_times, ref = timed(lambda: reference_poincare(square, CASE1, total), baseline_repeats)

    # choose the loosest rtol that matches the reference (stop at the first that does not)
    print(f"\nrtol selection (deviation from solve_ivp, max over |x|, |v|; criterion: {args.criterion} "
          f"Poincare points <= {ACCURACY:g}; atol = rtol / 100)")
    print(f"  {'rtol':>8} {'all 401':>10} {'sampled 101':>12} {'steps':>8}")
    chosen = None
    for rtol in RTOL_CANDIDATES:
        tr = run(square, rtol)
        dev_all, dev_sampled = deviation(tr, ref)
        print(f"  {rtol:8.0e} {dev_all:10.2e} {dev_sampled:12.2e} {tr.counts['steps']:8d}")
        ok = tr.status is Status.OK and (dev_all if args.criterion == "all" else dev_sampled) <= ACCURACY
        if not ok:
            break
        chosen = rtol
    if chosen is None:
        print("no candidate rtol reaches the accuracy target")
        print("TARGET accuracy <= 1e-07 : FAIL")
        return 1
    print(f"  chosen rtol = {chosen:g}")

    rows = {}
    cpu0, wall0 = time.process_time(), time.perf_counter()
    for key, label, model in (("a", "(a) kernel, impact-free, square wave", square),
                              ("c", "(c) kernel, impact model (TVMS, friction, pulses)", impact),
                              ("d", "(d) kernel, impact-free, TVMS", tvms),
                              ("f", "(f) kernel, impact model, default reading", default)):
        med, times, tr = timed(lambda m=model: run(m, chosen), repeats)
        assert tr.status is Status.OK, (label, tr.status)
        rows[key] = (label, med, times, tr)
    share = (time.process_time() - cpu0) / (time.perf_counter() - wall0)
    stick = yardstick(repeats)
    tr_a = rows["a"][3]
    dev_all, dev_sampled = deviation(tr_a, ref)

    print(f"\n{'run':52} {'median ms':>10} {'min ms':>8} {'max ms':>8} {'steps':>8} {'rejected':>8} {'evals':>9} {'ns/step':>8}")
    for key in ("a", "c", "d", "f"):
        label, med, times, tr = rows[key]
        c = tr.counts
        print(f"{label:52} {med * 1e3:10.2f} {min(times) * 1e3:8.2f} {max(times) * 1e3:8.2f} {c['steps']:8d} "
              f"{c['rejected']:8d} {c['evaluations']:9d} {med / c['steps'] * 1e9:8.0f}")
    print(f"{'(b) solve_ivp DOP853 rtol 1e-11 (reference_poincare)':52} {t_ref * 1e3:10.2f} "
          f"{min(ref_times) * 1e3:8.2f} {max(ref_times) * 1e3:8.2f} {'':>8} {'':>8} {'':>9} {'':>8}")
    print(f"\nper trajectory ({total} periods): kernel {rows['a'][1] * 1e3:.2f} ms, impact {rows['c'][1] * 1e3:.2f} ms, "
          f"TVMS {rows['d'][1] * 1e3:.2f} ms, solve_ivp {t_ref * 1e3:.1f} ms")
    print(f"kernel (a) vs solve_ivp at rtol {chosen:g}: deviation {dev_all:.2e} (all Poincare points), "
          f"{dev_sampled:.2e} (sampled)")
    print(f"impact model: {rows['c'][3].counts['impacts']} impacts logged, "
          f"{rows['c'][3].counts['max_consecutive_boundary_impacts']} max consecutive boundary impacts")

    speedup = t_ref / rows["a"][1]
    impact_ratio = rows["c"][1] / rows["d"][1]
    print(f"\nratio solve_ivp / kernel (a):             {speedup:8.1f}")
    print(f"ratio impact (c) / impact-free TVMS (d):  {impact_ratio:8.2f}")
    print(f"ratio impact (c) / impact-free square (a): {rows['c'][1] / rows['a'][1]:8.2f}")
    print(f"ratio impact-free TVMS (d) / square (a):  {rows['d'][1] / rows['a'][1]:8.2f}")
    print()
    print(f"TARGET accuracy deviation <= {ACCURACY:g} ({args.criterion}) : "
          f"{'PASS' if (dev_all if args.criterion == 'all' else dev_sampled) <= ACCURACY else 'FAIL'} "
          f"({dev_all if args.criterion == 'all' else dev_sampled:.2e} at rtol {chosen:g})")
    print(f"TARGET solve_ivp / kernel >= {TARGET_SPEEDUP:g} : {'PASS' if speedup >= TARGET_SPEEDUP else 'FAIL'} "
          f"({speedup:.1f})")
    print(f"TARGET impact / impact-free <= {TARGET_IMPACT_RATIO:g} : "
          f"{'PASS' if impact_ratio <= TARGET_IMPACT_RATIO else 'FAIL'} ({impact_ratio:.2f})")
    ns = {key: rows[key][1] / rows[key][3].counts["steps"] * 1e9 for key in ("a", "c")}
    print(f"\nCPU share of the kernel timings: {share:.0%}"
          + (" (below 90 %: the machine was shared, the timings are not conclusive)" if share < 0.9 else ""))
    if stick is None:
        print("yardstick: no C compiler (cc / gcc) found; the per-step targets are not checked")
        return 0
    stick_ns, stick_share = stick
    print(f"(e) yardstick bench/yardstick.c (fixed-step C RK4, impact-free square, {YARDSTICK_STEPS} steps per period): "
          f"{stick_ns:.1f} ns per step, CPU share {stick_share:.0%}")
    for key, label, target in (("c", "impact model, TVMS", TARGET_IMPACT_NS), ("a", "impact-free square", TARGET_SQUARE_NS)):
        limit = target / YARDSTICK_NS
        ratio = ns[key] / stick_ns
        print(f"TARGET {label} per step <= {target:g} ns at a {YARDSTICK_NS} ns yardstick, i.e. <= {limit:.2f} "
              f"yardsticks : {'PASS' if ratio <= limit else 'FAIL'} ({ns[key]:.0f} ns = {ratio:.2f} yardsticks, "
              f"{ratio * YARDSTICK_NS:.0f} ns at the issue's machine speed)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
