"""One dask cluster for the whole test session, shared by tests/campaign and the CLI tests.

``FUSEVIB_DASK_SCHEDULER`` names an existing scheduler (``.ci/run`` may start one with two
workers); otherwise a real :class:`distributed.LocalCluster` (a scheduler and two worker
processes on localhost, one thread each) is started on first use and stopped when the last
session fixture that uses it is torn down.
"""

from __future__ import annotations

import logging
import os
from typing import Any

ENV = "FUSEVIB_DASK_SCHEDULER"
N_WORKERS = 2

_state: dict[str, Any] = {"cluster": None, "users": 0}


def acquire() -> str:
    """Return the scheduler's address, starting the local cluster on first use."""
    given = os.environ.get(ENV)
    if given:
        return given
    if _state["cluster"] is None:
        from distributed import LocalCluster

        _state["cluster"] = LocalCluster(
            n_workers=N_WORKERS,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # no fixed port 8787 to collide on
            scheduler_kwargs={"dashboard": False},
            silence_logs=logging.ERROR,
        )
    _state["users"] += 1
    return str(_state["cluster"].scheduler_address)


def release() -> None:
    """Stop the local cluster when its last user is done."""
    if os.environ.get(ENV) or _state["cluster"] is None:
        return
    _state["users"] -= 1
    if _state["users"] == 0:
        _state["cluster"].close()
        _state["cluster"] = None
