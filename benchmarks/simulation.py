"""Simulation benchmark: the 40-mode FE aircraft, 20 s at 1 kHz, 100 load realisations.

Part 1 simulates the same continuous modal state space (40 modes, 80 states, the ten wing
point forces of the thesis's Ch. 3 -> the six fuselage DOF) under 100 seeded random force
records, each 20 s at 1 kHz, with

- fusevib: :func:`fusevib.analysis.transient.simulate` (exact first-order-hold discretisation,
  then the blocked modal scan of :mod:`fusevib.core.recursion`, outputs only), one record at a
  time, and :func:`~fusevib.analysis.transient.simulate_many`, the whole campaign in one call
  (one discretisation and decomposition, records scanned together);
- ``scipy.signal.lsim`` (its default linear interpolation of the input = first-order hold);
- python-control's ``forced_response`` (also linear between samples);

in one run, checks that all three give the same response, and reports the times and ratios.

Part 2 times building the FE aircraft (pyfe3d elements + sparse assembly) and its 40-mode
sparse eigen-solve against model size, next to a dense ``scipy.linalg.eigh`` of the same
matrices (what a user without a sparse solver would run), up to the sizes it can handle.

Run: ``python benchmarks/simulation.py [--quick]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
import warnings

import control
import numpy as np
import scipy.linalg
import scipy.signal

from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.modal_reduction import modal_state_space
from fusevib.analysis.transient import Hold, simulate, simulate_many
from fusevib.core.fuselage import FUSELAGE_FE_LABELS
from fusevib.core.structural import dense
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.fe.aircraft_model import build_aircraft, vertical_force_loads

N_MODES, DURATION_S, DT_S = 40, 20.0, 1e-3


def aircraft_system(n_elements: int = 30) -> object:
    base = default_aircraft()
    config = dataclasses.replace(base, wing=dataclasses.replace(base.wing, n_elements=n_elements))
    aircraft = build_aircraft(config)
    nodes = [round(k * n_elements / 5) for k in range(1, 6)]
    loads, names = vertical_force_loads(aircraft, nodes, 0.25 * config.wing.chord)
    modes = modal_analysis(aircraft.structural, n_modes=N_MODES)
    return modal_state_space(
        aircraft.structural,
        modes,
        [],
        list(FUSELAGE_FE_LABELS),
        damping_ratio=config.damping_ratio,
        load_vectors=loads,
        input_names=names,
    )


def part_simulation(n_realisations: int) -> list[list[str]]:
    system = aircraft_system()
    t = np.arange(0.0, DURATION_S + DT_S / 2, DT_S)
    rng = np.random.default_rng(2026)
    forces = [10.0 * rng.standard_normal((t.size, system.n_inputs)) for _ in range(n_realisations)]
    A, B, C, D = system.A, system.B, system.C, system.D
    lti = scipy.signal.StateSpace(A, B, C, D)
    plant = control.ss(A, B, C, D)

    def run_fusevib(u: np.ndarray) -> np.ndarray:
        return simulate(system, u, dt=DT_S, hold=Hold.FOH, states=False).outputs.values

    def run_lsim(u: np.ndarray) -> np.ndarray:
        return scipy.signal.lsim(lti, u, t[: u.shape[0]])[1]

    def run_control(u: np.ndarray) -> np.ndarray:
        return np.asarray(control.forced_response(plant, t[: u.shape[0]], u.T).outputs).T

    print(
        f"Part 1: {system.n_states} states ({N_MODES} modes), {system.n_inputs} forces -> "
        f"{system.n_outputs} fuselage DOF, {t.size} samples ({DURATION_S:g} s at "
        f"{1 / DT_S:g} Hz), {n_realisations} realisations"
    )
    results: dict[str, tuple[float, list[np.ndarray]]] = {}
    # The campaign at once: one discretisation and decomposition, records scanned together.
    simulate_many(system, [u[:100] for u in forces[:2]], dt=DT_S, hold=Hold.FOH)  # warm up
    start = time.perf_counter()
    campaign = simulate_many(system, forces, dt=DT_S, hold=Hold.FOH)
    campaign_seconds = time.perf_counter() - start
    for name, run in (
        ("fusevib simulate (FOH)", run_fusevib),
        ("scipy.signal.lsim", run_lsim),
        ("control.forced_response", run_control),
    ):
        run(forces[0][:100])  # warm up imports and caches
        start = time.perf_counter()
        outputs = [run(u) for u in forces]
        results[name] = (time.perf_counter() - start, outputs)
    results["fusevib simulate_many (all records)"] = (campaign_seconds, campaign)
    reference = results["fusevib simulate (FOH)"]
    print(
        f"{'method':<26}{'total (s)':>11}{'per record (ms)':>17}{'x fusevib':>11}{'max diff':>11}"
    )
    table = []
    for name, (elapsed, outputs) in results.items():
        scale = max(float(np.max(np.abs(y))) for y in reference[1])
        diff = max(float(np.max(np.abs(a - b))) for a, b in zip(outputs, reference[1], strict=True))
        print(
            f"{name:<26}{elapsed:>11.2f}{1e3 * elapsed / n_realisations:>17.1f}"
            f"{elapsed / reference[0]:>11.1f}{diff / scale:>11.1e}"
        )
        table.append(
            [
                name,
                f"{elapsed:.2f}",
                f"{1e3 * elapsed / n_realisations:.0f}",
                f"{elapsed / reference[0]:.1f}",
                f"{diff / scale:.1e}",
            ]
        )
    print("(max diff: largest difference from fusevib's response, relative to its peak)\n")
    return table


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
    parser.add_argument("--quick", action="store_true", help="10 realisations, smaller models")
    parser.add_argument("--record", action="store_true", help="store the tables for the report")
    args = parser.parse_args()
    warnings.simplefilter("error", RuntimeWarning)
    simulation = part_simulation(10 if args.quick else 100)
    scaling = part_scaling([10, 30, 100] if args.quick else [10, 30, 100, 300, 1000, 3000])
    if args.record:
        from _record import record

        record(
            "simulation",
            f"Simulation: the {N_MODES}-mode FE aircraft, {DURATION_S:g} s at {1 / DT_S:g} Hz, "
            "seeded random force records, on the same continuous state space",
            ["method", "total (s)", "per record (ms)", "time / fusevib", "max diff / peak"],
            simulation,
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
