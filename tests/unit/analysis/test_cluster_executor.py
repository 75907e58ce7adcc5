"""The executor of a Dask cluster (geardyn.analysis.sweep.cluster_executor), without a real
cluster: what it refuses, as ``InvalidParameter("scheduler")`` in one line, and how soon.

Reference: its contract (an address that is not one is refused before any connection; a
scheduler that cannot be reached is refused after the client's 10 s timeout, not waited
for). Nothing listens on TCP port 1 of this machine (a privileged port, no service).

Found writing these tests: while the error of an address Dask's client cannot parse is kept
(by a caller, a REPL's last exception, pytest), the half-started client it refers to stays
alive as the process's current client and Dask's configuration asks for the distributed
scheduler: xarray then fails to write a netCDF file (the client's address error) and a Dask
computation hangs. Each test here therefore drops its errors and collects them before the
next one (``client_collected``), and one test, expected to fail, shows the leak.
"""

from __future__ import annotations

import copy
import gc
import time

import pytest

from geardyn.analysis.sweep import cluster_executor
from geardyn.physics.errors import InvalidParameter

dask = pytest.importorskip("dask")
pytest.importorskip("dask.distributed")


@pytest.fixture(autouse=True)
def client_collected():
    """After each test, a half-started client freed (with it Dask's configuration restored) so
    as not to break the Dask computations of the tests that follow."""
    saved = copy.deepcopy(dask.config.config)
    yield
    gc.collect()
    dask.config.config.clear()
    dask.config.config.update(saved)


@pytest.mark.parametrize("address", ["", "   ", "tcp://host :8786", "tcp://host:8786\n", "\ttcp://host:8786"],
                         ids=["empty", "blank", "inner-space", "newline", "tab"])
def test_an_address_that_is_empty_or_has_whitespace_is_refused_at_once(address):
    start = time.monotonic()
    with pytest.raises(InvalidParameter) as info:
        cluster_executor(address)
    assert time.monotonic() - start < 1.0                  # no connection was tried
    assert info.value.field == "scheduler"
    assert "must be a scheduler address such as tcp://host:8786" in str(info.value)
    assert repr(address) in str(info.value)


def test_an_address_without_a_port_says_what_is_wrong():
    with pytest.raises(InvalidParameter) as info:
        cluster_executor("not-an-address")
    message = str(info.value)
    assert info.value.field == "scheduler" and "\n" not in message
    assert "cannot reach a Dask scheduler at 'not-an-address'" in message


def test_an_unreachable_scheduler_is_refused_within_seconds():
    start = time.monotonic()
    with pytest.raises(InvalidParameter) as info:
        cluster_executor("tcp://127.0.0.1:1")
    elapsed = time.monotonic() - start
    assert elapsed < 30.0                                  # the client's 10 s timeout, not a hang
    message = str(info.value)
    assert info.value.field == "scheduler" and "\n" not in message
    assert "cannot reach a Dask scheduler at 'tcp://127.0.0.1:1'" in message
    assert info.value.__cause__ is None and info.value.__suppress_context__   # one line, no traceback chain


def test_a_refused_address_leaves_dasks_configuration_as_it_was():
    before = dask.config.get("scheduler", None)
    with pytest.raises(InvalidParameter) as info:        # the caller keeps the error, as a REPL does
        cluster_executor("not-an-address")
    while_kept = dask.config.get("scheduler", None)
    del info                                             # not kept by the failure's traceback
    gc.collect()
    assert while_kept == before
