"""Simulation benchmark: the 40-mode flight model, 1,000 records of 20 s at 1 kHz.

Part 1 simulates the plant :class:`fusevib.scenario.Flight` flies (the default aircraft: 40
modes, 80 states; nodal lift at the 60 wing nodes in; the fuselage's 6 DOF and the 60 patch
voltages out) from rest under 1,000 seeded random load records, each 20 s at 1 kHz (20,001
samples), with the loads held over each sample (ZOH, as ``Flight.fly``):

- fusevib's kernel, :class:`fusevib.analysis.modal_recursion.ModalRecursion` (what
  ``simulate_many`` and ``Flight.fly_many`` run): in this process (BLAS on both cores), and
  on a ``dask.distributed.LocalCluster`` of 1 and of 2 worker processes (one thread each)
  splitting the records in chunks;
- its flop count at this machine's GEMM rate, measured in the same run on the kernel's own
  two product shapes: the time the kernel would take if it were nothing but its GEMMs at
  that rate, for its whole flop count;
- per-record peers on a subset of the records, their time scaled to 1,000 records:
  fusevib ``simulate`` (today's per-record kernel), ``scipy.signal.lsim`` (``interp=False``:
  ZOH) and python-control's ``forced_response`` (its input is linear between samples, so it
  is compared with the kernel's first-order-hold run of the same records).

The records: two independent white-noise channels (as a gust's ``w`` and ``p``) spread over
the 60 nodes by two fixed random patterns (10 N rms per node), so that generating them costs
little next to the simulation. Each chunk of records is generated from its own seed, outside
the kernel's timer in this process and inside the workers' tasks (the cluster times include
it; its time in this process is given in the notes). The outputs are reduced to each
record's rms per channel (the cluster returns only those); all runs must agree.

Part 2 times building the FE aircraft (pyfe3d elements + sparse assembly) and its 40-mode
sparse eigen-solve against model size, next to a dense ``scipy.linalg.eigh`` of the same
matrices (what a user without a sparse solver would run), up to the sizes it can handle.

Run: ``python benchmarks/simulation.py [--quick] [--record]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
import warnings

import control
import numpy as np
import scipy.linalg
import scipy.signal

from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.modal_recursion import ModalRecursion
from fusevib.analysis.transient import Hold, simulate
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.structural import dense
from fusevib.io.aircraft_file import default_aircraft
from fusevib.scenario import Flight
from fusevib.structure.fe.aircraft_model import build_aircraft

N_MODES, DURATION_S, DT_S = 40, 20.0, 1e-3
N_SAMPLES = round(DURATION_S / DT_S) + 1
#: Records per chunk (a task on the cluster): inputs and outputs of about 1 GB.
CHUNK = 50
SEED = 2026


def flight_system() -> StateSpaceModel:
    """The continuous plant of the default flight: 60 nodal loads -> 6 fuselage DOF + 60 V."""
    return Flight(default_aircraft(), n_modes=N_MODES).system


def chunk_inputs(chunk: int, n_records: int, n_inputs: int) -> np.ndarray:
    """Loads (N) of one chunk: two white channels through two fixed patterns, seeded."""
    patterns = 10.0 / np.sqrt(2.0) * np.random.default_rng(SEED).standard_normal((2, n_inputs))
    white = np.random.default_rng([SEED, chunk]).standard_normal((n_records, N_SAMPLES, 2))
    inputs: np.ndarray = white @ patterns
    return inputs


def rms(outputs: np.ndarray) -> np.ndarray:
    """Rms of each record's channels, shape (n_records, n_outputs)."""
    return np.sqrt(np.mean(outputs**2, axis=1))


def run_chunk(
    kernel: ModalRecursion, chunk: int, n_records: int
) -> tuple[np.ndarray, float, float]:
    """Generate and simulate one chunk: each record's rms, the kernel's time and CPU time (s).

    On a worker BLAS runs in the calling thread (one thread per worker), so the thread's CPU
    time is the kernel's whole CPU time.
    """
    u = chunk_inputs(chunk, n_records, kernel.n_inputs)
    start, cpu = time.perf_counter(), time.thread_time()
    outputs = kernel.run(u)
    return rms(outputs), time.perf_counter() - start, time.thread_time() - cpu


def chunks(n_realisations: int) -> list[tuple[int, int]]:
    """``(chunk index, records in it)`` covering ``n_realisations``."""
    return [(k, min(CHUNK, n_realisations - k * CHUNK)) for k in range(-(-n_realisations // CHUNK))]


def gemm_rate(kernel: ModalRecursion) -> float:
    """Measured rate (flop/s) of the kernel's two GEMM shapes, best of 5 each, summed flops."""
    rng = np.random.default_rng(0)
    rows = 128 * 64  # a pass of records times a time block
    a1 = rng.standard_normal((rows, kernel.n_inputs))
    b1 = rng.standard_normal((kernel.n_inputs, kernel.forcing.shape[0]))
    a2 = rng.standard_normal((rows, kernel.blocks.n_blocks))
    b2 = rng.standard_normal((kernel.blocks.n_blocks, kernel.n_outputs))
    best = []
    for a, b in ((a1, b1), (a2, b2)):
        a @ b
        times = []
        for _ in range(5):
            start = time.perf_counter()
            for _ in range(20):
                a @ b
            times.append((time.perf_counter() - start) / 20)
        best.append(min(times))
    flops = 2 * rows * (a1.shape[1] * b1.shape[1] + a2.shape[1] * b2.shape[1])
    return flops / sum(best)


def on_cluster(
    kernel: ModalRecursion, n_realisations: int, n_workers: int
) -> tuple[float, np.ndarray, float, float]:
    """Wall time (s) of the records on a LocalCluster of ``n_workers`` processes, their rms,
    and the workers' summed kernel time (s)."""
    from dask.distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        shared = client.scatter(kernel, broadcast=True)
        client.submit(run_chunk, shared, 10_000, 2).result()  # warm up every import
        start = time.perf_counter()
        futures = [
            client.submit(run_chunk, shared, k, n, pure=False) for k, n in chunks(n_realisations)
        ]
        results = client.gather(futures)
        wall = time.perf_counter() - start
    inside = float(sum(t for _, t, _ in results))
    cpu = float(sum(c for _, _, c in results))
    return wall, np.vstack([r for r, _, _ in results]), inside, cpu


def part_simulation(n_realisations: int, n_peer: int) -> tuple[list[list[str]], str]:
    system = flight_system()
    kernel = ModalRecursion.from_continuous(system, DT_S)
    kernel_foh = ModalRecursion.from_continuous(system, DT_S, first_order=True)
    flops = kernel.flops_per_sample() * n_realisations * N_SAMPLES
    print(
        f"Part 1: {system.n_states} states ({N_MODES} modes), {system.n_inputs} loads -> "
        f"{system.n_outputs} outputs, {N_SAMPLES} samples ({DURATION_S:g} s at "
        f"{1 / DT_S:g} Hz), {n_realisations} realisations, {kernel.flops_per_sample()} "
        f"flops per record and sample"
    )
    load_before = os.getloadavg()[0]
    rate = gemm_rate(kernel)
    limit = flops / rate
    scale = n_realisations

    # The kernel in this process, chunk by chunk (generation outside its timer).
    kernel.run(chunk_inputs(10_000, 2, system.n_inputs)[:, :300])  # warm up
    rms_here, seconds, generate, kernel_cpu = [], 0.0, 0.0, 0.0
    for k, n in chunks(n_realisations):
        start = time.perf_counter()
        u = chunk_inputs(k, n, system.n_inputs)
        generate += time.perf_counter() - start
        start, cpu = time.perf_counter(), time.process_time()
        y = kernel.run(u)
        seconds += time.perf_counter() - start
        kernel_cpu += time.process_time() - cpu
        rms_here.append(rms(y))
    reference_rms = np.vstack(rms_here)

    # The peers on the first records of chunk 0.
    u0 = chunk_inputs(0, max(n_peer, 1), system.n_inputs)[:n_peer]
    y_zoh, y_foh = kernel.run(u0), kernel_foh.run(u0)
    t = DT_S * np.arange(N_SAMPLES)
    lti = scipy.signal.StateSpace(system.A, system.B, system.C, system.D)
    plant = control.ss(system.A, system.B, system.C, system.D)
    peers = {
        "fusevib simulate, one record at a time (ZOH)": (
            lambda u: simulate(system, u, dt=DT_S, hold=Hold.ZOH, states=False).outputs.values,
            y_zoh,
        ),
        "scipy.signal.lsim (interp=False: ZOH)": (
            lambda u: scipy.signal.lsim(lti, u, t[: u.shape[0]], interp=False)[1],
            y_zoh,
        ),
        "control.forced_response (linear input: FOH)": (
            lambda u: np.asarray(control.forced_response(plant, t[: u.shape[0]], u.T).outputs).T,
            y_foh,
        ),
    }
    peer_rows = []
    for name, (run, reference) in peers.items():
        run(u0[0][:200])  # warm up imports and caches
        start, cpu = time.perf_counter(), time.process_time()
        outputs = [run(u) for u in u0]
        elapsed = (time.perf_counter() - start) * scale / n_peer
        peer_cpu = (time.process_time() - cpu) * scale / n_peer
        peak = np.abs(reference).max(axis=(0, 1))
        diff = max(
            float((np.abs(y - r).max(axis=0) / peak).max())
            for y, r in zip(outputs, reference, strict=True)
        )
        peer_rows.append((name, n_peer, elapsed, peer_cpu, diff))

    cluster_rows = []
    for workers in (1, 2):
        wall, rms_cluster, inside, cpu = on_cluster(kernel, n_realisations, workers)
        diff = float(np.max(np.abs(rms_cluster - reference_rms) / reference_rms.max(axis=0)))
        plural = "s" if workers > 1 else ""
        name = f"fusevib kernel, LocalCluster of {workers} worker{plural}"
        cluster_rows.append((name, n_realisations, wall, cpu, diff, inside))

    table = []
    print(
        f"{'method':<60}{'records':>8}{'time (s)':>10}{'CPU (s)':>9}{'ms/record':>11}"
        f"{'x kernel':>10}{'max diff':>10}"
    )

    def row(name: str, n: int, elapsed: float, cpu: float | None, diff: float | None) -> None:
        per = 1e3 * elapsed / scale
        diff_text = "-" if diff is None else f"{diff:.1e}"
        cpu_text = "-" if cpu is None else f"{cpu:.1f}"
        ratio = elapsed / seconds
        print(
            f"{name:<60}{n:>8}{elapsed:>10.2f}{cpu_text:>9}{per:>11.1f}{ratio:>10.2f}"
            f"{diff_text:>10}"
        )
        table.append(
            [name, str(n), f"{elapsed:.2f}", cpu_text, f"{per:.1f}", f"{ratio:.2f}", diff_text]
        )

    row("fusevib kernel (ModalRecursion), this process", n_realisations, seconds, kernel_cpu, 0.0)
    for name, n, wall, cpu, diff, _ in cluster_rows:
        row(name, n, wall, cpu, diff)
    for name, n, elapsed, cpu, diff in peer_rows:
        row(name + f", scaled from {n}", n, elapsed, cpu, diff)
    row(
        f"flop count at the measured GEMM rate ({rate / 1e9:.1f} GFLOP/s)",
        n_realisations,
        limit,
        None,
        None,
    )
    notes = (
        f"{kernel.flops_per_sample()} flops per record and sample, {flops / 1e9:.0f} GFLOP in "
        f"all; GEMM rate measured in the same run on the kernel's two product shapes "
        f"({rate / 1e9:.1f} GFLOP/s, BLAS on {2} threads); generating the inputs took "
        f"{generate:.2f} s in this process (outside the kernel's time, inside the cluster "
        f"tasks: the workers' kernel time summed to "
        + ", ".join(f"{inside:.1f} s ({name[-9:]})" for name, *_, inside in cluster_rows)
        + f"). Load average (1 min) {load_before:.1f} before the run and "
        f"{os.getloadavg()[0]:.1f} after it (other jobs shared the 2 cores)"
        + f". Peers timed on {n_peer} records and scaled to {n_realisations}. Max diff: "
        "largest difference from the kernel (for the cluster: of the records' rms; for "
        "forced_response: from the kernel's FOH run) relative to each output's peak. CPU: "
        "the process's CPU time (both BLAS threads) here, the tasks' thread CPU time summed "
        "on the cluster (one BLAS thread per worker), scaled like the time for the peers."
    )
    print(notes + "\n")
    return table, notes


def part_scaling(sizes: list[int]) -> list[list[str]]:
    print("Part 2: FE aircraft build and 40-mode eigen-solve vs model size")
    print(
        f"{'elements/wing':>14}{'DOF':>8}{'build (s)':>11}{'eigsh 40 (s)':>14}"
        f"{'dense eigh (s)':>16}{'x sparse':>10}"
    )
    rows: list[list[str]] = []
    for n in sizes:
        base = default_aircraft()
        config = dataclasses.replace(base, wing=dataclasses.replace(base.wing, n_elements=n))
        start = time.perf_counter()
        aircraft = build_aircraft(config)
        build = time.perf_counter() - start
        start = time.perf_counter()
        sparse_modes = modal_analysis(aircraft.structural, n_modes=N_MODES)
        solve = time.perf_counter() - start
        n_dof = aircraft.structural.n_dof
        dense_text, ratio_text = "-", "-"
        if n_dof <= 4000:
            K, M = dense(aircraft.structural.K), dense(aircraft.structural.M)
            start = time.perf_counter()
            values = scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=(0, N_MODES - 1))
            full = time.perf_counter() - start
            dense_hz = np.sqrt(np.clip(values, 0.0, None)) / (2 * np.pi)
            # Same frequencies; the rigid-body mode's zero is round-off for both (< 1e-3 Hz).
            gap = np.abs(dense_hz - sparse_modes.natural_frequencies_hz)
            assert np.all(gap < 1e-3 + 1e-7 * dense_hz), f"eigensolvers disagree by {gap.max()} Hz"
            dense_text, ratio_text = f"{full:.3f}", f"{full / solve:.1f}"
        print(f"{n:>14}{n_dof:>8}{build:>11.3f}{solve:>14.3f}{dense_text:>16}{ratio_text:>10}")
        rows.append([str(n), str(n_dof), f"{build:.3f}", f"{solve:.3f}", dense_text, ratio_text])
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100 realisations, smaller models")
    parser.add_argument("--record", action="store_true", help="store the tables for the report")
    args = parser.parse_args()
    warnings.simplefilter("error", RuntimeWarning)
    simulation, notes = part_simulation(100 if args.quick else 1000, 2 if args.quick else 5)
    scaling = part_scaling([10, 30, 100] if args.quick else [10, 30, 100, 300, 1000, 3000])
    if args.record:
        from _record import record

        record(
            "simulation",
            f"Simulation: the {N_MODES}-mode flight model (60 loads -> 6 fuselage DOF + 60 patch "
            f"voltages), {DURATION_S:g} s at {1 / DT_S:g} Hz, seeded random load records",
            [
                "method",
                "records run",
                "time (s)",
                "CPU (s)",
                "per record (ms)",
                "time / kernel",
                "max diff / peak",
            ],
            simulation,
            notes,
        )
        record(
            "simulation_scaling",
            "FE aircraft build and 40-mode sparse eigen-solve vs model size, next to a dense "
            "scipy.linalg.eigh of the same matrices",
            [
                "elements per wing",
                "DOF",
                "build (s)",
                "sparse 40 modes (s)",
                "dense eigh (s)",
                "dense / sparse",
            ],
            scaling,
            name_of_script="simulation",
        )


if __name__ == "__main__":
    main()
