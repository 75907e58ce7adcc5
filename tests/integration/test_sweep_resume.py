"""An interrupted sweep resumes from its chunk store to the result of an uninterrupted
run (issue: "a test kills a sweep mid-way and resumes it")."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
import textwrap

import numpy as np
import pytest
import zarr

from geardyn.analysis.store import chunk_folder
from geardyn.analysis.sweep import sweep
from geardyn.dynamics.models import ImpactModel
from geardyn.parameters.dimensionless import DimensionlessParameters
from geardyn.physics.errors import InvalidParameter

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

BASE = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, restitution=0.555)
VALUES = np.linspace(0.6, 2.0, 24)
SETTINGS = dict(transient=150, samples=40, lyapunov=True, chunk_size=2)

SCRIPT = textwrap.dedent("""
    import sys, time, warnings
    warnings.simplefilter("ignore")
    import numpy as np
    from geardyn.analysis.sweep import sweep
    from geardyn.dynamics.models import ImpactModel
    from geardyn.parameters.dimensionless import DimensionlessParameters
    base = DimensionlessParameters(load=0.1, omega=1.2, damping=0.15, error=0.2, restitution=0.555)
    slow = sys.argv[2] == "slow"
    def progress(n):
        if slow:
            time.sleep(0.4)       # room for the test to kill us between chunks
    sweep(ImpactModel(), base, "omega", np.linspace(0.6, 2.0, 24), transient=150, samples=40, lyapunov=True,
          chunk_size=2, store=sys.argv[1], progress=progress)
""")


def _done(path) -> int:
    try:
        return int(np.sum(zarr.open_group(str(path), mode="r")["done"][:]))
    except Exception:   # the store is being created
        return 0


def test_killed_sweep_resumes_to_the_same_result(tmp_path):
    result = tmp_path / "sweep.nc"                         # the sweep's chunks go beside its result
    store = chunk_folder(result) / "impact"
    script = tmp_path / "run.py"
    script.write_text(SCRIPT, encoding="utf-8")
    proc = subprocess.Popen([sys.executable, str(script), str(result), "slow"])
    deadline = time.monotonic() + 120
    while _done(store) < 3 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done_at_kill = _done(store)
    assert 3 <= done_at_kill < 12, done_at_kill          # killed mid-way, some chunks on disk
    subprocess.run([sys.executable, str(script), str(result), "fast"], check=True)
    assert _done(store) == 12
    resumed = sweep(ImpactModel(), BASE, "omega", VALUES, store=result, **SETTINGS)[0]   # all read back
    fresh = sweep(ImpactModel(), BASE, "omega", VALUES, **SETTINGS)[0]
    for name in ("poincare", "period", "tle", "status", "impacts_per_period"):
        np.testing.assert_array_equal(getattr(resumed, name), getattr(fresh, name), err_msg=name)


def test_a_store_of_another_sweep_is_refused(tmp_path):
    store = tmp_path / "s.nc"
    sweep(ImpactModel(), BASE, "omega", VALUES[:4], transient=10, samples=5, chunk_size=2, store=store)
    with pytest.raises(InvalidParameter) as info:
        sweep(ImpactModel(), BASE, "omega", VALUES[:4] + 0.01, transient=10, samples=5, chunk_size=2, store=store)
    assert info.value.field == "out"
