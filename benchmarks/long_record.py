"""A long flight-test record: 10^6 samples x (60 inputs + 6 outputs) through `fusevib identify`.

Issue 13's requirement: identified in under 60 s with under 2 GB peak memory. The record is
simulated here from a known order-10 system (five modes, 3 % damping, white inputs, 5 %
output noise), written as a MATLAB ``.mat`` file (one vector per channel, as the reader
expects), and identified by the command line at ``--order 10`` with every other option at
its default (the direct term is decided on held-out data). The command runs in a child
process, so its peak resident memory is the child's own (``ru_maxrss``).

The floor: the data pass the algorithm cannot avoid. Its Gram of the block-Hankel matrix
needs the first block row, ``(past + future) N c^2`` multiply-adds (``c = 66``), and the
output-error regression the filtered inputs' cross-products, ``n N m^2`` (``n = 10``,
``m = 60``); both are timed here as plain matrix products at the machine's measured rate.

Usage::

    python benchmarks/long_record.py [--samples N] [--record]
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.io
import scipy.signal
from _record import record

N_STATES, N_INPUTS, N_OUTPUTS = 10, 60, 6
#: Normalised frequencies (cycles per sample) of the five modes, and their damping ratio.
MODE_FREQUENCIES = np.array([0.02, 0.05, 0.09, 0.14, 0.2])
DAMPING = 0.03
DT_S = 1e-3


def true_system(rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """A real block-diagonal order-10 system with the modes above."""
    A = np.zeros((N_STATES, N_STATES))
    for k, f in enumerate(MODE_FREQUENCIES):
        w = 2 * np.pi * f
        r, th = np.exp(-DAMPING * w), w * np.sqrt(1 - DAMPING**2)
        A[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = r * np.array(
            [[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]]
        )
    B = rng.standard_normal((N_STATES, N_INPUTS)) / np.sqrt(N_INPUTS)
    C = rng.standard_normal((N_OUTPUTS, N_STATES))
    return A, B, C, np.zeros((N_OUTPUTS, N_INPUTS))


def write_record(path: Path, n_samples: int) -> np.ndarray:
    """Simulate the record into ``path``; return the true poles."""
    rng = np.random.default_rng(1)
    A, B, C, D = true_system(rng)
    u = rng.standard_normal((n_samples, N_INPUTS))
    _, y, _ = scipy.signal.dlsim((A, B, C, D, 1.0), u)
    y = y + 0.05 * y.std(axis=0) * rng.standard_normal(y.shape)
    variables = {"time": np.arange(n_samples) * DT_S}
    variables |= {f"u{j + 1}": u[:, j] for j in range(N_INPUTS)}
    variables |= {f"y{j + 1}": y[:, j] for j in range(N_OUTPUTS)}
    scipy.io.savemat(path, variables)
    return np.linalg.eigvals(A)


def gemm_seconds(rows: int, inner: int, cols: int, repeats: int = 3) -> float:
    """Best time of ``(rows x inner) @ (inner x cols)``."""
    a = np.random.default_rng(0).standard_normal((inner, rows)).T
    b = np.random.default_rng(1).standard_normal((inner, cols))
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        a @ b
        best = min(best, time.perf_counter() - start)
    return best


def floor_seconds(n_samples: int, blocks: int) -> tuple[float, float]:
    """Flops of the two unavoidable data passes, and their time at the measured GEMM rate."""
    c = N_INPUTS + N_OUTPUTS
    flops = 2.0 * n_samples * (blocks * c * c + N_STATES * N_INPUTS * N_INPUTS)
    probe = 200_000
    rate = 2.0 * probe * c * (blocks * c) / gemm_seconds(c, probe, blocks * c)
    return flops, flops / rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--record", action="store_true", help="store the table for the report")
    args = parser.parse_args()
    fusevib = Path(sys.executable).with_name("fusevib")
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "long.mat"
        poles = write_record(data, args.samples)
        size_mb = data.stat().st_size / 1e6
        out = Path(tmp) / "model.json"
        command = [
            str(fusevib),
            "identify",
            str(data),
            "--input",
            ",".join(f"u{j + 1}" for j in range(N_INPUTS)),
            "--output",
            ",".join(f"y{j + 1}" for j in range(N_OUTPUTS)),
            "--order",
            str(N_STATES),
            "--out",
            str(out),
            "--json",
        ]
        start = time.perf_counter()
        run = subprocess.run(command, capture_output=True, text=True, check=False)
        seconds = time.perf_counter() - start
        peak_gb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024 / 1e9
        if run.returncode != 0:
            raise SystemExit(f"fusevib identify failed ({run.returncode}): {run.stderr}")
        result = json.loads(run.stdout)
    horizon = result["horizon"]
    blocks = horizon["past"] + horizon["future"]
    flops, floor = floor_seconds(args.samples, blocks)
    fit = float(np.mean(list(result["fit_percent_estimation"].values())))
    identified = np.sort([m["natural_frequency_hz"] for m in result["modal_parameters"]])
    upper = poles[poles.imag > 0]
    true_hz = np.sort(np.abs(np.log(upper))) / (2 * np.pi * DT_S)  # |s| / 2 pi, s = ln z / dt
    error = (
        float(np.max(np.abs(identified - true_hz) / true_hz))
        if identified.size == true_hz.size
        else float("nan")
    )
    rows = [
        [
            f"{args.samples:,} x ({N_INPUTS} + {N_OUTPUTS})",
            f"{size_mb:,.0f}",
            f"{seconds:.1f}",
            f"{peak_gb:.2f}",
            f"{floor:.1f}",
            f"{fit:.2f}",
            f"{error:.1e}",
            result["selection"]["factorisation"],
            str(result["feedthrough"]).lower(),
        ]
    ]
    header = [
        "record",
        "file (MB)",
        "identify (s)",
        "peak memory (GB)",
        "floor (s)",
        "fit on estimation data (%)",
        "largest natural-frequency error (relative)",
        "factorisation",
        "direct term",
    ]
    notes = (
        f"`fusevib identify long.mat --order {N_STATES}` in a child process (wall time, its "
        f"peak resident memory), horizons {horizon['past']}/{horizon['future']} chosen by "
        f"the default. Floor: the Gram's first block row and the filtered inputs' "
        f"cross-products, {flops:.2e} flops, at the GEMM rate measured in the same run. "
        "Requirement (issue 13): under 60 s and 2 GB."
    )
    print(" | ".join(header))
    print(" | ".join(rows[0]))
    print(notes)
    if args.record:
        record("long_record", "A long record: 10^6 samples x 66 channels", header, rows, notes)


if __name__ == "__main__":
    main()
