"""Run a campaign on a ``dask.distributed`` cluster: :func:`run_campaign`.

By default fusevib starts a :class:`distributed.LocalCluster` on this machine (worker
processes, one per core, one thread each, BLAS limited to one thread in each) and stops it at
the end; ``scheduler="tcp://host:8786"`` connects to an existing cluster instead. Tasks are
submitted through a window (a few per worker in flight), so neither the scheduler nor the
client ever holds the whole campaign; each result is written into the store by this (the
client) process as it arrives, so there is one writer. A rerun with the same spec resumes:
only the cases not done are submitted, and a group whose predictor was saved
(``DIR/predictors/<group>.json``) is not fitted again.

A SIGINT or SIGTERM that arrives while a case is being written is held until the write is
over, so an interrupted run leaves a store a rerun resumes.
"""

from __future__ import annotations

import itertools
import math
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fusevib.campaign.cases import Case, groups, iter_cases
from fusevib.campaign.cluster import connect, held_signals
from fusevib.campaign.spec import CampaignSpec, TaskKind
from fusevib.campaign.store import (
    STORE_NAME,
    done_mask,
    prepare_store,
    store_matches,
    write_result,
)
from fusevib.campaign.task import CaseResult, FitResult, fit_task, fly_task, score_task
from fusevib.core.exceptions import ValidationError

if TYPE_CHECKING:
    import xarray as xr

#: Tasks in flight per worker.
TASKS_PER_WORKER = 3
PREDICTORS_DIR = "predictors"
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class CampaignResult:
    """What a run did and where it wrote.

    Attributes
    ----------
    out_dir : Path
        The campaign directory.
    store : Path
        ``out_dir / "campaign.zarr"``.
    n_cases : int
        Cases of the campaign.
    n_done_before : int
        Cases already done when this run started (a resumed run).
    n_submitted : int
        Tasks this run submitted to the cluster (fits and cases).
    n_workers : int
        Workers of the cluster.
    elapsed_s : float
        Wall-clock time of the run (s), cluster start and stop included.
    outputs : tuple of Path
        The summary tables and figures written into ``out_dir``.
    """

    out_dir: Path
    store: Path
    n_cases: int
    n_done_before: int
    n_submitted: int
    n_workers: int
    elapsed_s: float
    outputs: tuple[Path, ...]

    def dataset(self) -> xr.Dataset:
        """Open the results (lazily)."""
        from fusevib.campaign.store import open_results

        return open_results(self.store)


def _check_out_dir(out_dir: Path, force: bool) -> None:
    """Refuse an out_dir that is not new, empty or a campaign's, unless ``force``."""
    if out_dir.exists() and not out_dir.is_dir():
        raise ValidationError(f"out: {str(out_dir)!r} is not a directory")
    if not out_dir.exists():
        parent = out_dir.parent
        if not parent.is_dir() or not os.access(parent, os.W_OK):
            raise ValidationError(
                f"out: cannot create {str(out_dir)!r}: {str(parent)!r} is not a writable directory"
            )
        return
    if not os.access(out_dir, os.W_OK):
        raise ValidationError(f"out: {str(out_dir)!r} is not writable")
    if any(out_dir.iterdir()) and not (out_dir / STORE_NAME).exists() and not force:
        raise ValidationError(
            f"out: {str(out_dir)!r} is not empty and holds no campaign; choose another "
            "directory, or use force to write into it"
        )


def run_campaign(
    spec: CampaignSpec,
    out_dir: str | os.PathLike[str],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    force: bool = False,
    progress: Progress | None = None,
    figures: bool = True,
) -> CampaignResult:
    """Run (or resume) a campaign and write its dataset, summary table and figures.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign (:func:`fusevib.campaign.read_campaign`).
    out_dir : path-like
        The campaign directory: new, empty, or holding this campaign (resumed).
    workers : int, optional
        Worker processes of the local cluster fusevib starts (default one per core).
    scheduler : str, optional
        Address of an existing ``dask.distributed`` scheduler to run on instead.
    force : bool, default False
        Replace a campaign of a different spec in ``out_dir``, or write into a non-empty
        directory that holds none.
    progress : callable, optional
        Called as ``progress(cases_done, n_cases)`` when the run starts and after every case.
    figures : bool, default True
        Also draw the figures into ``out_dir/figures`` (the summary table is always written).

    Returns
    -------
    CampaignResult
    """
    start = time.perf_counter()
    target = Path(out_dir)
    _check_out_dir(target, force)
    store = target / STORE_NAME
    matches = store_matches(store, spec)
    if matches is False and not force:
        prepare_store(store, spec, force=False)  # raises: a different spec
    done = done_mask(store) if matches else np.zeros(spec.sweep.shape, dtype=bool)
    n_done_before = int(done.sum())
    report = progress or (lambda done_, total: None)
    n_submitted, n_workers = 0, 0
    if n_done_before < spec.n_cases:
        # Connected first: an unreachable scheduler leaves no new file behind.
        with connect(workers, scheduler) as client:
            target.mkdir(exist_ok=True)
            prepare_store(store, spec, force=force)
            report(n_done_before, spec.n_cases)
            n_workers = len(client.nthreads())
            n_submitted = _execute(client, spec, target, done, n_workers, report)
    else:
        report(n_done_before, spec.n_cases)
    outputs = write_outputs(target, figures=figures)
    return CampaignResult(
        out_dir=target,
        store=store,
        n_cases=spec.n_cases,
        n_done_before=n_done_before,
        n_submitted=n_submitted,
        n_workers=n_workers,
        elapsed_s=time.perf_counter() - start,
        outputs=outputs,
    )


def _pending(spec: CampaignSpec, done: np.ndarray) -> Iterator[Case]:
    """Yield the cases not done, in C order."""
    return (case for case in iter_cases(spec) if not done[case.index])


def _execute(
    client: Any,
    spec: CampaignSpec,
    out_dir: Path,
    done: Any,
    n_workers: int,
    report: Progress,
) -> int:
    """Submit the cases not done, write each result as it comes; return the tasks submitted."""
    from fusevib.prediction.predictor_file import load_predictor, save_predictor

    store = out_dir / STORE_NAME
    prefix = f"fusevib-campaign-{spec.digest[:10]}"
    shape = spec.sweep.shape
    finished = int(done.sum())
    import distributed

    as_completed: Any = distributed.as_completed
    pipeline = as_completed(loop=client.loop)
    meta: dict[Any, tuple[str, Any]] = {}
    # Tasks not yet submitted: generators, so that a large campaign is never listed whole.
    queue: list[Iterator[tuple[Callable[..., CaseResult], tuple[Any, ...], Case]]] = []
    submitted = 0

    def flat(case: Case) -> int:
        index = 0
        for i, n in zip(case.index, shape, strict=True):
            index = index * n + i
        return index

    if spec.task is TaskKind.FLY:
        queue.append((fly_task, (spec, c), c) for c in _pending(spec, done))
    elif spec.task is TaskKind.SCORE:
        assert spec.predictor.file is not None
        given = client.scatter(load_predictor(spec.predictor.file), hash=False)
        queue.append((score_task, (spec, c, given), c) for c in _pending(spec, done))
    else:
        saved_dir = out_dir / PREDICTORS_DIR
        saved_dir.mkdir(exist_ok=True)
        for group in groups(spec):
            train_todo = [c for c in group.train if not done[c.index]]
            score_todo = [c for c in group.score if not done[c.index]]
            if not train_todo and not score_todo:
                continue
            saved = saved_dir / f"{group.key}.json"
            fitted: Any
            if saved.exists() and not train_todo:
                fitted = client.scatter(load_predictor(saved), hash=False)
            else:
                fitted = client.submit(
                    fit_task, spec, group.train, key=f"{prefix}-fit-{group.key}", pure=False
                )
                meta[fitted] = ("fit", (group, saved))
                pipeline.add(fitted)
                submitted += 1
            queue.append(iter([(score_task, (spec, c, fitted), c) for c in score_todo]))
    window = max(2, TASKS_PER_WORKER * n_workers)
    in_flight = 0

    tasks = itertools.chain.from_iterable(queue)

    def top_up() -> None:
        nonlocal in_flight, submitted
        while in_flight < window:
            item = next(tasks, None)
            if item is None:
                return
            function, args, case = item
            future = client.submit(function, *args, key=f"{prefix}-case-{flat(case)}", pure=False)
            meta[future] = ("case", case)
            pipeline.add(future)
            in_flight += 1
            submitted += 1

    top_up()
    for future in pipeline:
        kind, item = meta.pop(future)
        if kind == "fit":
            group, saved = item
            result: FitResult = future.result()
            for entry in result.train:
                if not done[entry.index]:
                    with held_signals():
                        write_result(store, entry)
                    finished += 1
                    report(finished, spec.n_cases)
            save_predictor(result.predictor, saved)
            continue
        entry = future.result()
        future.release()
        with held_signals():
            write_result(store, entry)
        finished += 1
        in_flight -= 1
        report(finished, spec.n_cases)
        top_up()
    if finished != spec.n_cases:  # every pending case was submitted and written
        raise AssertionError(f"campaign: {finished} of {spec.n_cases} cases written")
    return submitted


def write_outputs(out_dir: str | os.PathLike[str], *, figures: bool = True) -> tuple[Path, ...]:
    """Write the summary table and the figures of the campaign in ``out_dir``.

    Parameters
    ----------
    out_dir : path-like
        The campaign directory (with its ``campaign.zarr``).
    figures : bool, default True
        Draw the figures too.

    Returns
    -------
    tuple of Path
        ``summary.csv``, ``summary.md`` and the figures.
    """
    from fusevib.campaign.figures import write_figures
    from fusevib.campaign.store import open_results
    from fusevib.campaign.summary import write_summary

    target = Path(out_dir)
    ds = open_results(target / STORE_NAME)
    tables = write_summary(ds, target)
    return (*tables, *write_figures(ds, target)) if figures else tables


def estimated_tasks(spec: CampaignSpec) -> int:
    """Tasks a fresh run of ``spec`` submits: one per case, plus one fit per group.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    int
    """
    if spec.task is TaskKind.FIT_AND_SCORE:
        found = groups(spec)
        return len(found) + sum(len(g.score) for g in found)
    return math.prod(spec.sweep.shape)
