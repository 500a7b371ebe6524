"""Prediction-error refinement benchmark: analytic-Jacobian Levenberg-Marquardt against the old solver.

Cases (issue 13's targets, on the 2-core machine):

1. 12 states, 2 inputs -> 2 outputs, 1,400 samples (target under 5 s);
2. 20 states, 2 inputs -> 8 outputs, 6,000 samples (target under 20 s);
3. 10 states, 60 inputs -> 6 outputs, 20,000 samples (target under 60 s).

Each case: a random stable, lightly damped (1-5 %) modal system hidden by a random similarity
transform, white-noise inputs, 30 dB of white noise on the outputs, and a separate validation
realisation. The start is the true model perturbed (poles' damping by about 30 %, their
frequencies by 1 %, ``B`` and ``C`` by 10 %), from a zero initial state. (A subspace estimate
of these white-input records is already at the noise floor, so it leaves nothing to refine.)

Solvers: ``lm`` (default: Levenberg-Marquardt on the normal equations assembled from the
analytic sensitivities), ``scipy-trf`` (``scipy.optimize.least_squares`` trust-region reflective
with the same analytic Jacobian formed explicitly) and ``finite-difference`` (the solver before
issue 13: the same with a 2-point finite-difference Jacobian). Each runs in a child process
with a wall-time cap; a capped run is reported as "> cap". Time is the wall time of
``refine``; "evals" counts residual evaluations, "jacs" Jacobians (finite differences: one
per parameter each, not counted). Fit is the NRMSE fit (%) of the model's simulation from zero
state on the validation record, averaged over outputs (30 dB of noise caps it near 96.8 %).

Run::

    python benchmarks/pem.py --record        # all cases, both criteria, all solvers
    python benchmarks/pem.py --cases 1 --solvers lm --threads 1

The lm solver runs with the default BLAS threads and with one (``--threads``): on a machine
shared with other jobs, two BLAS threads on two busy cores can be several times slower than
one.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import queue
import signal
import sys
import time
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.signal

from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.metrics import fit_percent
from fusevib.identification.pem import Criterion, Solver, refine
from fusevib.identification.simulation import discrete_response

SNR_DB = 30.0
SIZES = {1: (12, 2, 2, 1400), 2: (20, 2, 8, 6000), 3: (10, 60, 6, 20_000)}
TARGETS_S = {1: 5.0, 2: 20.0, 3: 60.0}


@dataclass(frozen=True)
class Case:
    number: int
    start: StateSpaceModel
    x0: np.ndarray
    u: np.ndarray
    y: np.ndarray
    u_val: np.ndarray
    y_val: np.ndarray


def _modal_system(n: int, m: int, p: int, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """Poles ``z`` (one per pair) and real modal ``B``, ``C`` of a lightly damped system."""
    modes = n // 2
    wn = np.sort(rng.uniform(0.1, 2.0, modes))
    zeta = rng.uniform(0.01, 0.05, modes)
    z = np.exp(-zeta * wn + 1j * wn * np.sqrt(1 - zeta**2))
    return z, rng.standard_normal((n, m)), rng.standard_normal((p, n))


def _modal_A(z: np.ndarray) -> np.ndarray:
    n = 2 * z.size
    A = np.zeros((n, n))
    for k, pole in enumerate(z):
        A[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = [[pole.real, pole.imag], [-pole.imag, pole.real]]
    return A


def make_case(number: int) -> Case:
    """The data and perturbed start of case ``number`` (seeded).

    The start has every pole's damping (``1 - |z|``) off by a factor ``exp(0.3 N(0, 1))`` and
    its angle by a factor ``1 + 0.01 N(0, 1)``, and ``B``, ``C`` off by 10 % RMS; all hidden
    by the same random similarity transform as the truth.
    """
    n, m, p, N = SIZES[number]
    rng = np.random.default_rng(100 + number)
    z, B, C = _modal_system(n, m, p, rng)
    T = rng.standard_normal((n, n))
    Tinv = np.linalg.inv(T)
    A = T @ _modal_A(z) @ Tinv
    D = np.zeros((p, m))
    records = []
    for _ in range(2):
        u = rng.standard_normal((N, m))
        _, y, _ = scipy.signal.dlsim((A, T @ B, C @ Tinv, D, 1.0), u)
        y = np.asarray(y).reshape(N, p)
        rms = np.sqrt(np.mean(y**2, axis=0))
        records += [u, y + rng.standard_normal(y.shape) * rms * 10 ** (-SNR_DB / 20)]
    u, y, u_val, y_val = records
    radius = 1 - (1 - np.abs(z)) * np.exp(0.3 * rng.standard_normal(z.size))
    angle = np.angle(z) * (1 + 0.01 * rng.standard_normal(z.size))
    z_start = radius * np.exp(1j * angle)
    B_start = B + 0.1 * rng.standard_normal(B.shape)
    C_start = C + 0.1 * rng.standard_normal(C.shape)
    start = StateSpaceModel(T @ _modal_A(z_start) @ Tinv, T @ B_start, C_start @ Tinv, D, dt=1.0)
    return Case(number, start, np.zeros(n), u, y, u_val, y_val)


def validation_fit(model: StateSpaceModel, case: Case) -> float:
    y_hat, _ = discrete_response(model, case.u_val)
    return float(np.mean(fit_percent(case.y_val, y_hat)))


def _child(number: int, criterion: str, solver: str, out: Any) -> None:
    case = make_case(number)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        result = refine(
            case.start,
            case.u,
            case.y,
            criterion=Criterion(criterion),
            x0=case.x0,
            solver=Solver(solver),
        )
        elapsed = time.perf_counter() - t0
    out.put(
        {
            "time": elapsed,
            "evals": result.iterations,
            "jacs": result.jacobian_evaluations,
            "converged": result.converged,
            "cost_before": result.cost_before,
            "cost_after": result.cost_after,
            "fit_start": validation_fit(case.start, case),
            "fit": validation_fit(result.model, case),
        }
    )


THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def run(
    number: int, criterion: str, solver: str, cap_s: float, threads: str
) -> dict[str, Any] | None:
    """One refinement in a fresh process; None when it exceeds ``cap_s`` (plus set-up).

    ``threads`` is "default" or a count of BLAS threads, set in the child's environment
    before numpy loads (a spawned process).
    """
    saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    if threads != "default":
        os.environ.update(dict.fromkeys(THREAD_VARIABLES, threads))
    context = multiprocessing.get_context("spawn")
    out = context.Queue()
    # Daemonic: ended when this process exits, also on SIGTERM (see main), so a killed run
    # leaves no refinement behind to load the machine's next timing.
    child = context.Process(target=_child, args=(number, criterion, solver, out), daemon=True)
    child.start()
    for name, value in saved.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
    try:
        result: dict[str, Any] = out.get(timeout=cap_s + 60.0)  # + data set-up
    except queue.Empty:
        child.kill()
        child.join()
        return None
    child.join()
    if result["time"] > cap_s:
        return None
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default="1,2,3", help="comma-separated case numbers")
    parser.add_argument("--criteria", default="simulation,prediction")
    parser.add_argument("--solvers", default="lm,scipy-trf,finite-difference")
    parser.add_argument(
        "--threads", default="default,1", help="BLAS thread settings for the lm solver"
    )
    parser.add_argument("--cap", type=float, default=150.0, help="wall-time cap per run, s")
    parser.add_argument("--record", action="store_true", help="store the table for the report")
    args = parser.parse_args()
    # SIGTERM (kill, timeout) exits through SystemExit, so the daemonic child is ended too.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    header = [
        "case",
        "criterion",
        "solver",
        "BLAS threads",
        "time (s)",
        "target (s)",
        "evals",
        "jacs",
        "fit start (%)",
        "fit (%)",
    ]
    rows: list[list[str]] = []
    capped: set[tuple[str, str]] = set()  # (criterion, solver) that exceeded the cap
    load_before = os.getloadavg()[0]
    for number in map(int, args.cases.split(",")):
        n, m, p, N = SIZES[number]
        label = f"{number}: {n} states, {m} x {p}, {N:,} samples"
        target = f"{TARGETS_S[number]:.0f}"
        for criterion in args.criteria.split(","):
            for solver in args.solvers.split(","):
                settings = args.threads.split(",") if solver == "lm" else ["default"]
                for threads in settings:
                    if (criterion, solver) in capped:  # a smaller case already exceeded the cap
                        row = [label, criterion, solver, threads, f"> {args.cap:.0f} (not run)"]
                        rows.append([*row, target, "", "", "", ""])
                        print(" | ".join(rows[-1]), flush=True)
                        continue
                    result = run(number, criterion, solver, args.cap, threads)
                    if result is None:
                        capped.add((criterion, solver))
                        row = [label, criterion, solver, threads, f"> {args.cap:.0f}", target]
                        rows.append([*row, "", "", "", ""])
                    else:
                        rows.append(
                            [
                                label,
                                criterion,
                                solver,
                                threads,
                                f"{result['time']:.2f}",
                                target,
                                str(result["evals"]),
                                str(result["jacs"]),
                                f"{result['fit_start']:.2f}",
                                f"{result['fit']:.2f}",
                            ]
                        )
                    print(" | ".join(rows[-1]), flush=True)
    load_after = os.getloadavg()[0]
    notes = (
        f"Load average (1 min) {load_before:.1f} before and {load_after:.1f} after the run, on "
        f"{os.cpu_count()} cores shared with other jobs. Cap {args.cap:.0f} s per run; once a "
        "solver exceeds it on a case, its larger cases are not run."
    )
    print(notes)
    if args.record:
        from _record import record

        record("pem", "Prediction-error refinement (issue 13 targets)", header, rows, notes)


if __name__ == "__main__":
    main()
