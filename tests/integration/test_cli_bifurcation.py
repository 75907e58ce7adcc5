"""``geardyn bifurcation`` (paper 4.5-4.8): JSON contract, netCDF and PNG output,
continuation, bad input.

References: the command-line contract of tests/integration/test_cli.py (module docstring:
--json on stdout, exit 0, or exit 2 with one line on stderr and no traceback) and of
src/geardyn/cli/sweeps.py; the sweep semantics of geardyn.analysis.sweep (module docstring and
``transitions``: a change of period between neighbouring values is reported at their
midpoint); the dataset layout of geardyn.io.datasets.sweep_dataset (dims direction,
<vary>, sample) with a model dimension added by the command.
"""

from __future__ import annotations

import pytest
import xarray as xr
from typer.testing import CliRunner

from geardyn.dynamics.steady_state import MAX_PERIOD
from tests.integration.test_cli import PNG_MAGIC, assert_user_error, ok_json, run

pytestmark = pytest.mark.filterwarnings("ignore::geardyn.physics.errors.GeardynWarning")

SHORT = ("bifurcation", "--model", "impact", "--vary", "omega", "--start", "0.8", "--stop", "1.2", "--num", "6",
         "--transient", "50", "--samples", "20")
VALUES = [0.8, 0.88, 0.96, 1.04, 1.12, 1.2]


@pytest.fixture(scope="module")
def runner():
    return CliRunner()


@pytest.fixture(scope="module")
def payload(runner):
    return ok_json(runner, *SHORT, "--lyapunov")


def _label(p):
    return "non-periodic" if p is None else f"period-{p}"


def test_bifurcation_json_keys(payload):
    assert payload["vary"] == "omega"
    assert payload["values"] == pytest.approx(VALUES, abs=1e-12)
    assert len(payload["period"]) == 6
    assert all(p is None or (isinstance(p, int) and not isinstance(p, bool) and 1 <= p <= MAX_PERIOD)
               for p in payload["period"])
    assert len(payload["tle"]) == 6
    assert all(isinstance(t, float) for t in payload["tle"])          # --lyapunov: computed everywhere
    assert list(payload["models"]) == ["impact"]
    (entry,) = payload["models"]["impact"]
    assert entry["direction"] == "fixed"
    assert entry["period"] == payload["period"] and entry["tle"] == payload["tle"]
    assert entry["status"] == [0] * 6


def test_bifurcation_transitions_follow_the_periods(payload):
    found = payload["transitions"]
    assert isinstance(found, list)
    for t in found:
        assert set(t) == {"value", "kind", "from", "to"}
        assert isinstance(t["kind"], str) and 0.8 < t["value"] < 1.2
    periods, values = payload["period"], payload["values"]
    changes = [(0.5 * (values[i - 1] + values[i]), _label(periods[i - 1]), _label(periods[i]))
               for i in range(1, 6) if periods[i] != periods[i - 1]]
    period_kinds = {"period-doubling", "inverse period-doubling", "to non-periodic", "to periodic", "period change"}
    reported = [(t["value"], t["from"], t["to"]) for t in found if t["kind"] in period_kinds]
    assert len(reported) == len(changes)
    for (v, a, b), (w, c, d) in zip(reported, changes):
        assert v == pytest.approx(w, abs=1e-12) and (a, b) == (c, d)


def test_bifurcation_without_lyapunov_has_null_tle(runner):
    data = ok_json(runner, *SHORT[:-4], "--transient", "10", "--samples", "4")
    assert data["tle"] == [None] * 6


def test_bifurcation_writes_netcdf(runner, tmp_path):
    path = tmp_path / "x.nc"
    data = ok_json(runner, *SHORT, "--lyapunov", "--out", path)
    assert data["out"] == str(path)
    with xr.open_dataset(path) as ds:
        assert {"poincare_x", "period", "tle"} <= set(ds.data_vars)
        assert ds["poincare_x"].dims == ("model", "direction", "omega", "sample")
        assert ds.sizes["model"] == 1 and ds.sizes["direction"] == 1
        assert ds.sizes["omega"] == 6 and ds.sizes["sample"] == 20
        assert list(ds["model"].values) == ["impact"]
        assert ds["omega"].values.tolist() == pytest.approx(VALUES, abs=1e-12)
        assert ds["period"].values[0, 0].tolist() == [-1 if p is None else p for p in data["period"]]
        assert ds["tle"].values[0, 0].tolist() == pytest.approx(data["tle"], rel=1e-12)


def test_bifurcation_writes_png(runner, tmp_path):
    path = tmp_path / "f.png"
    result = run(runner, *SHORT, "--plot", path)
    assert result.exit_code == 0, (result.output, result.exception)
    assert path.read_bytes()[:8] == PNG_MAGIC


def test_bifurcation_continuation_both(runner, tmp_path):
    """Both models, both directions: every model's transitions per direction in the table,
    the ranges where up and down differ per model (JSON and table), the file titled by both."""
    both = (*SHORT[:2], "both", *SHORT[3:-4], "--transient", "20", "--samples", "8", "--continuation", "both")
    data = ok_json(runner, *both, "--out", tmp_path / "b.nc")
    assert set(data["models"]) == {"impact", "impact-free"}
    for name, entries in data["models"].items():
        assert [e["direction"] for e in entries] == ["up", "down"], name
        up, down = entries
        assert up["values"] == pytest.approx(VALUES, abs=1e-12)
        assert down["values"] == pytest.approx(VALUES[::-1], abs=1e-12)
        assert len(up["period"]) == len(down["period"]) == 6
    assert set(data["hysteresis"]) == {"impact", "impact-free"}
    assert all(VALUES[0] <= a <= b <= VALUES[-1] for ranges in data["hysteresis"].values() for a, b in ranges)
    with xr.open_dataset(tmp_path / "b.nc") as ds:
        assert ds.attrs["title"] == "geardyn bifurcation sweep over omega, impact and impact-free models"
    text = " ".join(run(runner, *both).stdout.split())      # titles wrap in a narrow terminal
    for name in ("impact", "impact-free"):
        for way in ("up", "down"):
            assert f"({name} model, going {way})" in text
        assert f"{name} model: where the up and down" in text


@pytest.mark.parametrize("args, mention", [
    (("--vary", "speed"), "vary"),
    (("--num", "1"), "num"),
    (("--start", "nan"), "start"),
    (("--model", "three"), "model"),
    (("--continuation", "sideways"), "continuation"),
    (("--workers", "0"), "workers"),
    (("--plot", "f.jpg"), "plot"),
    (("--damping", "-1"), "damping"),
], ids=["vary-speed", "num-1", "start-nan", "model-three", "continuation", "workers-0", "plot-jpg", "damping-neg"])
def test_bifurcation_bad_input(runner, tmp_path, monkeypatch, args, mention):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "never.nc"
    result = run(runner, *SHORT, "--out", out, *args)
    assert_user_error(result, mention)
    assert not out.exists() and not (tmp_path / "f.jpg").exists()
