"""Benchmark of the bifurcation sweep on one, two local processes and a Dask cluster (run from the repo root):

    python bench/bench_sweep.py [--num 1000] [--repeats 1] [--chunk-size 4]

Times, in one run, the meshing-frequency bifurcation sweep of the impact model with the
force law and the shared damping (``readings.ARGUED``, the model issue 11's targets were
set on; the default rebound law of issue 12 has more impacts per period), paper 4.5,
Table 7 (omega in [0.5, 2.5] with ``num`` values, F 0.1, xi 0.15, eps 0.2, D 1, e the
Table 2 calibration; 300 transient + 100 sampled periods per value, top Lyapunov
exponent on) through ``geardyn.analysis.sweep.sweep`` with

(1) executor 1 (this process),
(2) executor = a 2-process ``ProcessPoolExecutor``,
(3) executor = ``Client.get_executor()`` of a 2-worker Dask ``LocalCluster`` (processes,
    one thread per worker, host 127.0.0.1, no dashboard), when dask.distributed imports.

numba is warmed up (compile / disk-cache load, phase tables, switching pulses) in this
process and in every worker before any timing; the pools and the cluster are started
before the clock starts. The runs of 1 and 2 are interleaved (1, 2, 1, 2, ...) before the
cluster starts (its scheduler lives in this process), then Dask and 2 again (Dask, 2,
...) with the cluster up, so that each comparison sees the same conditions. Prints
the best and median seconds of ``repeats`` runs (the best is used for the ratios: other
processes can only slow a run down), the CPU share each run obtained (CPU seconds of the
working processes over wall seconds times workers, with psutil for the local pool; well
below 100 % means the machine was shared), whether the three results are identical, the
speedup of 2 processes over 1, Dask against the 2 local processes, the time of a
1000-value diagram with 2 workers (measured when ``num`` is 1000, else extrapolated
linearly) and one line per target:
speedup 2 vs 1 >= 1.8, Dask within 15 % of the local 2 workers, 1000 values with 2
workers < 60 s (the goal, < 10 s, printed as GOAL).

``--baseline-src DIR`` (a checkout of an earlier geardyn, e.g. a git worktree of the commit
before issue 11) also times, in fresh processes interleaved with the same for this
checkout, the serial sweep of the first 100 values with each geardyn, and prints the
speedup and issue 11's target as a ratio: the 1000-value diagram (14.2 s with 2 workers
before issue 11 on the machine it was measured on) under 6 s, i.e. a speedup >= 2.37
(goal 3 s: >= 4.73).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from geardyn.analysis.sweep import sweep
from geardyn.dynamics.readings import ARGUED
from geardyn.parameters.calibration import calibrate
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.parameters.paper import table1_pair
from geardyn.physics.errors import GeardynWarning

WORKERS = 2
TRANSIENT, SAMPLES = 300, 100
OMEGA = (0.5, 2.5)
TARGET_SPEEDUP, TARGET_DASK, TARGET_1000_S, GOAL_1000_S = 1.8, 0.15, 60.0, 10.0
#: issue 11: the 1000-value diagram took BEFORE_11_S with 2 workers before it; target and goal
BEFORE_11_S, TARGET_11_S, GOAL_11_S = 14.2, 6.0, 3.0
BASELINE_VALUES, BASELINE_REPEATS = 100, 3
MODEL = ARGUED.models(table1_pair())["impact"]
_SERIAL = """
import sys, time, warnings
import numpy as np
warnings.simplefilter("ignore")
from geardyn.analysis.sweep import sweep
from geardyn.dynamics.models import ImpactModel
from geardyn.parameters.dimensionless import DimensionlessParameters
base = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, backlash=1.0, restitution=float(sys.argv[1]))
values = np.linspace({lo}, {hi}, {num})[:{count}]
try:
    model = ImpactModel(boundary_law="force", damping_rule="shared")     # readings.ARGUED
except TypeError:                                                      # a checkout before the readings were options
    model = ImpactModel()
sweep(model, base, "omega", values[:2], transient=3, samples=3, lyapunov=True)
t0 = time.perf_counter()
sweep(model, base, "omega", values, transient={transient}, samples={samples}, lyapunov=True)
print((time.perf_counter() - t0) / values.size)
"""


def serial_per_value(src: str | None, num: int, restitution: float) -> float:
    """Seconds per value of a serial sweep of the first BASELINE_VALUES values, in a fresh
    process importing geardyn from ``src``/src (None: this checkout)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(src, "src") if src else Path(__file__).resolve().parents[1] / "src")
    script = _SERIAL.format(lo=OMEGA[0], hi=OMEGA[1], num=num, count=min(num, BASELINE_VALUES),
                            transient=TRANSIENT, samples=SAMPLES)
    done = subprocess.run([sys.executable, "-c", script, repr(restitution)], env=env, capture_output=True, text=True,
                          check=True)
    return float(done.stdout.strip().splitlines()[-1])


def compare_baseline(src: str, num: int) -> None:
    """The serial sweep with the geardyn of ``src`` and of this checkout, interleaved."""
    e = base_parameters().restitution
    before, now = [], []
    for _ in range(BASELINE_REPEATS):
        before.append(serial_per_value(src, num, e))
        now.append(serial_per_value(None, num, e))
    b, n = statistics.median(before), statistics.median(now)
    speedup = b / n
    print(f"\nbaseline {src}: serial sweep of the first {min(num, BASELINE_VALUES)} values, {BASELINE_REPEATS} "
          f"interleaved runs each in a fresh process (medians): {b * 1e3:.1f} ms per value before, {n * 1e3:.1f} ms now, "
          f"speedup {speedup:.2f}")
    projected = BEFORE_11_S / speedup
    print(f"TARGET issue 11: 1000 values with 2 workers under {TARGET_11_S:g} s from {BEFORE_11_S:g} s, speedup >= "
          f"{BEFORE_11_S / TARGET_11_S:.2f} : {'PASS' if projected < TARGET_11_S else 'FAIL'} ({speedup:.2f}: "
          f"{projected:.1f} s at the issue's machine speed)")
    print(f"GOAL   issue 11: under {GOAL_11_S:g} s, speedup >= {BEFORE_11_S / GOAL_11_S:.2f} : "
          f"{'PASS' if projected < GOAL_11_S else 'FAIL'} ({speedup:.2f})")


def base_parameters() -> DimensionlessParameters:
    return DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, backlash=1.0,
                                   restitution=calibrate(table1_pair()).restitution)


def warm_up() -> int:
    """Compile or load the kernels and build the model's tables in this process (a tiny
    sweep with the Lyapunov exponent); returns the process id."""
    warnings.simplefilter("ignore", GeardynWarning)
    sweep(MODEL, base_parameters(), "omega", [0.8, 1.6], transient=3, samples=3, lyapunov=True)
    return os.getpid()


def _pid_after(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


def run(values, executor, chunk_size: int):
    (result,) = sweep(MODEL, base_parameters(), "omega", values, transient=TRANSIENT, samples=SAMPLES,
                      lyapunov=True, executor=executor, chunk_size=chunk_size)
    return result


def _cpu_seconds() -> float:
    """CPU seconds (user + system) used so far by the calling process."""
    t = os.times()
    return t.user + t.system


def _process_cpu(pids) -> float | None:
    """CPU seconds used so far by the processes ``pids`` (None without psutil)."""
    try:
        import psutil
    except ImportError:
        return None
    total = 0.0
    for pid in pids:
        t = psutil.Process(pid).cpu_times()
        total += t.user + t.system
    return total


def same(a, b) -> bool:
    return all(np.array_equal(getattr(a, k), getattr(b, k), equal_nan=getattr(a, k).dtype.kind == "f")
               for k in ("values", "poincare", "period", "tle", "status", "impacts_per_period"))


def local_pool() -> tuple[ProcessPoolExecutor, set[int]]:
    """A 2-process pool whose every worker has warmed up (initializer) and is running,
    with the workers' process ids."""
    pool = ProcessPoolExecutor(WORKERS, initializer=warm_up)
    pids = {f.result() for f in [pool.submit(_pid_after, 0.5) for _ in range(2 * WORKERS)]}
    if len(pids) != WORKERS:
        print(f"  note: {len(pids)} of {WORKERS} pool workers answered the warm-up")
    return pool, pids


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--num", type=int, default=1000, help="number of omega values (default 1000)")
    parser.add_argument("--repeats", type=int, default=1,
                        help="timed runs of each executor (1, 2 interleaved, then Dask, 2; default 1)")
    parser.add_argument("--chunk-size", type=int, default=16,
                        help="values per task (default 16, as geardyn.analysis.sweep.sweep)")
    parser.add_argument("--baseline-src", default=None,
                        help="a checkout of an earlier geardyn to time the serial sweep against (issue 11's target)")
    args = parser.parse_args(argv)
    if args.num < 2 or args.repeats < 1 or args.chunk_size < 1:
        parser.error("--num must be >= 2, --repeats and --chunk-size >= 1")
    warnings.simplefilter("ignore", GeardynWarning)
    values = np.linspace(*OMEGA, args.num)
    b = base_parameters()
    print(f"geardyn sweep benchmark: the impact model (force law, shared damping), omega in [{OMEGA[0]}, {OMEGA[1]}] "
          f"with {args.num} values, "
          f"F {b.load}, xi {b.damping}, eps {b.error}, D {b.backlash}, e {b.restitution:.4f}; "
          f"{TRANSIENT} transient + {SAMPLES} sampled periods per value, lyapunov=True")
    print(f"repeats {args.repeats}, chunk size {args.chunk_size}; {os.cpu_count()} CPUs; python {sys.version.split()[0]}, "
          f"numpy {np.__version__}")
    print(f"load average (1 min) at the start: {os.getloadavg()[0]:.2f}")

    t0 = time.perf_counter()
    warm_up()
    print(f"warm-up in this process (excluded): {time.perf_counter() - t0:.2f} s")
    t0 = time.perf_counter()
    pool, pids = local_pool()
    print(f"2-process pool started and warmed up (excluded): {time.perf_counter() - t0:.2f} s")
    try:
        from dask import distributed
    except ImportError:
        distributed = None
        print("dask.distributed is not importable: the Dask run is skipped (pip install 'dask[distributed]')")

    # executor name -> (executor, function giving the CPU seconds of the processes doing the work, workers)
    runs = {"1": (1, _cpu_seconds, 1), "2": (pool, lambda: _process_cpu(pids), WORKERS)}
    times = {k: [] for k in ("1", "2", "dask")}
    shares = {k: [] for k in times}
    results = {}

    def measure(key: str) -> None:
        executor, cpu, workers = runs[key]
        c0 = cpu()
        t0 = time.perf_counter()
        results[key] = run(values, executor, args.chunk_size)
        wall = time.perf_counter() - t0
        c1 = cpu()
        times[key].append(wall)
        shares[key].append(None if c0 is None or c1 is None else (c1 - c0) / (wall * workers))

    cluster = client = None
    try:
        # phase 1, before the cluster exists (its scheduler runs in this process and would
        # take the GIL from the serial run): 1 and 2 interleaved
        for _ in range(args.repeats):
            measure("1")
            measure("2")
        # phase 2: Dask and the local pool interleaved, under the same conditions
        if distributed is not None:
            t0 = time.perf_counter()
            cluster = distributed.LocalCluster(n_workers=WORKERS, processes=True, threads_per_worker=1,
                                               host="127.0.0.1", dashboard_address=None)
            client = distributed.Client(cluster)
            client.wait_for_workers(WORKERS)
            client.run(warm_up)
            print(f"Dask LocalCluster started and warmed up (excluded): {time.perf_counter() - t0:.2f} s")
            runs["dask"] = (client.get_executor(), lambda: sum(client.run(_cpu_seconds).values()), WORKERS)
            for _ in range(args.repeats):
                measure("dask")
                measure("2")
    finally:
        pool.shutdown()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    times = {k: v for k, v in times.items() if v}
    print(f"load average (1 min) at the end (this benchmark included): {os.getloadavg()[0]:.2f}")

    labels = {"1": "executor 1 (this process)", "2": "executor 2 (local processes)",
              "dask": "Dask LocalCluster, 2 workers"}
    best_share = {k: shares[k][int(np.argmin(times[k]))] for k in times}

    def pct(x):
        return "n/a" if x is None else f"{100 * x:.0f}%"

    print(f"\n{'run':32} {'best s':>8} {'median s':>9} {'CPU share':>10}  all runs (s, CPU share)")
    for key in times:
        print(f"{labels[key]:32} {min(times[key]):8.2f} {statistics.median(times[key]):9.2f} {pct(best_share[key]):>10}  "
              + ", ".join(f"{t:.2f} ({pct(c)})" for t, c in zip(times[key], shares[key])))
    print("(CPU share: CPU seconds of the working processes / (wall seconds x workers), of the best run; "
          "well below 100% means other processes took CPU time and the timing understates the speed)")
    contended = any(c is not None and c < 0.9 for c in best_share.values())
    if contended:
        print("WARNING: a best run got less than 90% of its CPUs (the machine was shared): rerun on an idle machine")

    ref = results["1"]
    for key, result in results.items():
        if key != "1":
            print(f"result of executor {key} identical to executor 1: {'yes' if same(ref, result) else 'NO'}")
    best = {k: min(v) for k, v in times.items()}
    print(f"per value (executor 1, best): {best['1'] / args.num * 1e3:.1f} ms; periodic values "
          f"{int((ref.period > 0).sum())} of {args.num}")

    speedup = best["1"] / best["2"]
    print(f"\nspeedup 2 processes vs 1 (best times): {speedup:8.2f}")
    dask_ratio = best["dask"] / best["2"] if "dask" in best else None
    if dask_ratio is not None:
        print(f"Dask / local 2 processes (best times): {dask_ratio:8.3f}")
    measured = args.num == 1000
    t1000 = best["2"] * (1000 / args.num)
    how = "measured" if measured else f"extrapolated from {args.num} values"
    print(f"1000-value diagram, 2 workers:          {t1000:8.2f} s ({how})")
    print()
    print(f"TARGET speedup 2 vs 1 >= {TARGET_SPEEDUP:g} : {'PASS' if speedup >= TARGET_SPEEDUP else 'FAIL'} "
          f"({speedup:.2f})")
    if dask_ratio is None:
        print(f"TARGET Dask within {100 * TARGET_DASK:g}% of local 2 workers : SKIPPED (no dask.distributed)")
    else:
        print(f"TARGET Dask within {100 * TARGET_DASK:g}% of local 2 workers : "
              f"{'PASS' if dask_ratio <= 1 + TARGET_DASK else 'FAIL'} ({100 * (dask_ratio - 1):+.1f}%)")
    print(f"TARGET 1000-value diagram with 2 workers < {TARGET_1000_S:g} s : "
          f"{'PASS' if t1000 < TARGET_1000_S else 'FAIL'} ({t1000:.1f} s, {how})")
    print(f"GOAL   1000-value diagram with 2 workers < {GOAL_1000_S:g} s : "
          f"{'PASS' if t1000 < GOAL_1000_S else 'FAIL'} ({t1000:.1f} s, {how})")
    identical = all(same(ref, r) for r in results.values())
    print(f"TARGET results identical on every executor : {'PASS' if identical else 'FAIL'}")
    if contended:
        print("NOTE: CPU share below 90% during the timings: the PASS / FAIL lines above are not conclusive")
    if args.baseline_src:
        compare_baseline(args.baseline_src, args.num)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
