"""Predictor benchmark: streaming latency and batch throughput, 60 sensors -> 6 DOF, order 20.

Compared in one run with what a user would write or pick instead: a plain per-sample numpy
loop (``y = C x + D u; x = A x + B u``), ``scipy.signal.dlsim`` and python-control's
``forced_response``. Run: ``python benchmarks/predictor.py``.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.signal

from fusevib.core.statespace import StateSpaceModel
from fusevib.prediction import FuselagePredictor

N_SENSORS, N_OUTPUTS, ORDER, N_SAMPLES = 60, 6, 20, 100_000


def random_model(rng: np.random.Generator) -> StateSpaceModel:
    poles = 0.98 * np.exp(1j * rng.uniform(0.05, 1.0, ORDER // 2))
    A = np.zeros((ORDER, ORDER))
    for k, z in enumerate(poles):
        A[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = [[z.real, z.imag], [-z.imag, z.real]]
    T = rng.standard_normal((ORDER, ORDER))
    return StateSpaceModel(
        T @ A @ np.linalg.inv(T),
        rng.standard_normal((ORDER, N_SENSORS)),
        rng.standard_normal((N_OUTPUTS, ORDER)),
        rng.standard_normal((N_OUTPUTS, N_SENSORS)),
        dt=1e-3,
    )


def plain_loop(model: StateSpaceModel, u: np.ndarray) -> np.ndarray:
    A, B, C, D = model.A, model.B, model.C, model.D
    x = np.zeros(model.n_states)
    y = np.empty((u.shape[0], model.n_outputs))
    for k in range(u.shape[0]):
        y[k] = C @ x + D @ u[k]
        x = A @ x + B @ u[k]
    return y


def best_of(call, repeats: int = 3) -> float:  # type: ignore[no-untyped-def]
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    import argparse

    import control

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", action="store_true", help="store the table for the report")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    model = random_model(rng)
    u = rng.standard_normal((N_SAMPLES, N_SENSORS))
    predictor = FuselagePredictor.from_model(model)

    batch = best_of(lambda: predictor.predict(u))
    loop = best_of(lambda: plain_loop(model, u[:20_000])) * N_SAMPLES / 20_000
    dlsim = best_of(
        lambda: scipy.signal.dlsim((model.A, model.B, model.C, model.D, 1e-3), u[:20_000])
    )
    dlsim *= N_SAMPLES / 20_000
    system = control.ss(model.A, model.B, model.C, model.D, 1e-3)
    forced = best_of(lambda: control.forced_response(system, U=u[:20_000].T)) * N_SAMPLES / 20_000

    def step_latencies(check: bool) -> np.ndarray:
        predictor.reset()
        out = np.empty(20_000)
        for k in range(out.size):
            start = time.perf_counter_ns()
            predictor.step(u[k], check=check)
            out[k] = time.perf_counter_ns() - start
        return out

    latencies = step_latencies(check=True)  # the default: shape and finite values checked
    unchecked = step_latencies(check=False)  # the documented opt-out for a hot loop
    y_stream = np.empty((2000, N_OUTPUTS))
    predictor.reset()
    for k in range(2000):
        y_stream[k] = predictor.step(u[k])
    agreement = np.max(np.abs(y_stream - predictor.predict(u[:2000])))

    print(f"60 sensors -> 6 outputs, order {ORDER}, {N_SAMPLES} samples; one run, best of 3")
    print("| what | samples/s | time / fusevib batch time |")
    print("|---|---|---|")
    table = []
    for name, seconds in (
        ("fusevib `predict` (batch)", batch),
        ("plain per-sample numpy loop", loop),
        ("scipy.signal.dlsim", dlsim),
        ("python-control forced_response", forced),
    ):
        table.append([name, f"{N_SAMPLES / seconds:,.0f}", f"{seconds / batch:.1f}"])
        print("| " + " | ".join(table[-1]) + " |")
    stream = (
        f"streaming `step`: median {np.median(latencies) / 1000:.1f} us, 99th percentile "
        f"{np.percentile(latencies, 99) / 1000:.1f} us per sample "
        f"({1e9 / np.median(latencies):,.0f} samples/s) with its input checked; "
        f"`step(check=False)`: median {np.median(unchecked) / 1000:.1f} us, 99th percentile "
        f"{np.percentile(unchecked, 99) / 1000:.1f} us; stream vs batch max difference "
        f"{agreement:.1e}"
    )
    print(stream)
    if args.record:
        from _record import record

        record(
            "predictor",
            f"Predictor throughput: 60 sensors -> 6 outputs, order {ORDER}, {N_SAMPLES} samples",
            ["what", "samples/s", "time / fusevib batch time"],
            table,
            stream,
        )


if __name__ == "__main__":
    main()
