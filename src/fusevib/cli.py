"""The ``fusevib`` command line: parse, call the library, print.

Every error a user can cause (bad option, unknown preset, NaN, unwritable output) ends in one
line on stderr and exit code 2; an unexpected failure ends in one line and exit code 1. No
traceback is shown (set ``FUSEVIB_DEBUG=1`` to see one).
"""

from __future__ import annotations

import contextlib
import enum
import json
import os
import sys
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from fusevib.core.exceptions import FusevibError, StageError
from fusevib.identification.estimator import OrderCriterion
from fusevib.identification.pem import Criterion
from fusevib.identification.subspace import SubspaceMethod
from fusevib.loads.gusts import GustDirection
from fusevib.loads.turbulence import Severity, Specification, SpectrumModel
from fusevib.sensing.reconstruction import Boundary
from fusevib.sensing.reconstruction import Method as ReconstructionMethod

if TYPE_CHECKING:
    from fusevib.core.signals import TimeSignals
    from fusevib.core.statespace import StateSpaceModel
    from fusevib.presets import Preset
    from fusevib.structure.fe.aircraft_model import AircraftModel

EXIT_USAGE = 2
EXIT_FAILURE = 1

app = typer.Typer(
    name="fusevib",
    help=(
        "Predict a small aircraft's fuselage vibration from strain sensors on its wings.\n\n"
        "Example: fusevib modal --preset thesis-3dof --json"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


class LoadCase(enum.StrEnum):
    """Load cases of the presets (step, sine) and of the FE aircraft (all four)."""

    step = "step"
    sine = "sine"
    validation_step = "validation-step"
    validation_sine = "validation-sine"


class SineReadingOption(enum.StrEnum):
    """How to read the thesis's "10 Hz" sine."""

    equations = "equations"
    text = "text"


class SimulationMethod(enum.StrEnum):
    """How ``simulate`` computes the response."""

    modal = "modal"
    state_space = "state-space"


class HoldOption(enum.StrEnum):
    """Inter-sample input behaviour for state-space simulation."""

    auto = "auto"
    zoh = "zoh"
    foh = "foh"


class FrfQuantity(enum.StrEnum):
    """Which FRF to write."""

    receptance = "receptance"
    mobility = "mobility"
    accelerance = "accelerance"


class FrfMethod(enum.StrEnum):
    """How ``frf`` computes the FRF."""

    modal = "modal"
    full = "full"


AircraftArgument = Annotated[
    Path | None,
    typer.Argument(
        help="Aircraft TOML (write one with 'fusevib init aircraft'): use its FE model "
        "instead of --preset.",
        show_default=False,
    ),
]
ModesOption = Annotated[int, typer.Option("--n-modes", help="Modes of the FE aircraft to use.")]
PresetOption = Annotated[
    str, typer.Option("--preset", help="Built-in model: thesis-3dof.", show_default=True)
]
DampingOption = Annotated[
    float,
    typer.Option(
        "--damping-ratio", help="Modal damping ratio on every mode (fraction of critical)."
    ),
]
SineOption = Annotated[
    SineReadingOption,
    typer.Option(
        "--sine-reading",
        help="The thesis's sine: 'equations' = sin(10 t), 10 rad/s; 'text' = its '10 Hz'.",
    ),
]


def _preset(name: str, damping_ratio: float, sine_reading: SineReadingOption) -> Preset:
    from fusevib.core.validation import as_scalar
    from fusevib.presets import SineReading, get_preset

    zeta = as_scalar(damping_ratio, "--damping-ratio", nonnegative=True)
    if zeta >= 1.0:
        raise FusevibError(f"--damping-ratio: expected a ratio in [0, 1), got {zeta}")
    return get_preset(name, damping_ratio=zeta, sine_reading=SineReading(sine_reading.value))


def _console() -> Console:
    return Console(stderr=False, highlight=False, soft_wrap=True)


@app.command()
def modal(
    aircraft: AircraftArgument = None,
    preset: PresetOption = "thesis-3dof",
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    damping_ratio: DampingOption = 0.05,
    n_modes: ModesOption = 12,
) -> None:
    """Natural frequencies, damping ratios and mass-normalised mode shapes.

    With an AIRCRAFT file: the lowest --n-modes modes of its finite-element model, each
    described ("fuselage heave (z)", "wing 1st bending, symmetric", ...); its damping ratio
    is the file's.

    Example: fusevib modal --preset thesis-3dof --json; fusevib modal aircraft.toml --json
    """
    from fusevib.analysis.modal import characteristic_polynomial, modal_analysis

    if aircraft is not None:
        _aircraft_modes(aircraft, n_modes, as_json)
        return
    chosen = _preset(preset, damping_ratio, SineReadingOption.equations)
    result = modal_analysis(chosen.model)
    payload = {
        "preset": chosen.name,
        "dof_labels": list(result.dof_labels),
        "dof_units": list(chosen.model.dof_units),
        "natural_frequencies_hz": result.natural_frequencies_hz.tolist(),
        "natural_frequencies_rad_s": result.natural_frequencies_rad_s.tolist(),
        "damped_frequencies_hz": result.damped_frequencies_hz.tolist(),
        "damping_ratios": result.damping_ratios.tolist(),
        "mode_shapes": result.mode_shapes.tolist(),
        "mode_shape_normalisation": "mass (X^T M X = I), largest component positive",
        "classically_damped": result.classically_damped,
        "characteristic_polynomial": {
            "variable": "lambda = omega^2 (rad^2/s^2)",
            "coefficients_highest_first": characteristic_polynomial(chosen.model).tolist(),
        },
    }
    if as_json:
        typer.echo(json.dumps(payload, indent=2))
        return
    table = Table(title=f"Modes of {chosen.name}")
    table.add_column("mode", justify="right")
    table.add_column("f (Hz)", justify="right")
    table.add_column("f_d (Hz)", justify="right")
    table.add_column("zeta", justify="right")
    for label in result.dof_labels:
        table.add_column(f"shape {label}", justify="right")
    for r in range(result.n_modes):
        table.add_row(
            str(r + 1),
            f"{result.natural_frequencies_hz[r]:.4f}",
            f"{result.damped_frequencies_hz[r]:.4f}",
            f"{result.damping_ratios[r]:.4f}",
            *(f"{v:+.4f}" for v in result.mode_shapes[:, r]),
        )
    _console().print(table)


def _read_aircraft_model(path: Path) -> AircraftModel:
    from fusevib.io.aircraft_file import read_aircraft
    from fusevib.structure.fe.aircraft_model import build_aircraft

    return build_aircraft(read_aircraft(path))


def _aircraft_modes(path: Path, n_modes: int, as_json: bool) -> None:
    from fusevib.analysis.modal import modal_analysis
    from fusevib.structure.fe.aircraft_model import describe_modes

    model = _read_aircraft_model(path)
    config = model.config
    structural = model.structural
    if not 1 <= n_modes < structural.n_dof:
        raise FusevibError(f"--n-modes: expected 1 to {structural.n_dof - 1}, got {n_modes}")
    result = modal_analysis(structural, n_modes=n_modes)
    names = describe_modes(model, result.mode_shapes, result.natural_frequencies_hz)
    omega = result.natural_frequencies_rad_s
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(omega > 0.0, config.modal_damping(omega) / (2.0 * omega), 0.0)
    payload = {
        "aircraft": path.name,
        "supports": config.supports.kind.value,
        "n_dof": structural.n_dof,
        "dof_labels": list(structural.dof_labels),
        "dof_units": list(structural.dof_units),
        "natural_frequencies_hz": result.natural_frequencies_hz.tolist(),
        "natural_frequencies_rad_s": result.natural_frequencies_rad_s.tolist(),
        "damped_frequencies_hz": (
            result.natural_frequencies_hz * np.sqrt(np.clip(1.0 - zeta**2, 0.0, None))
        ).tolist(),
        "damping_ratios": zeta.tolist(),
        "mode_descriptions": list(names),
        "mode_shapes": result.mode_shapes.tolist(),
        "mode_shape_normalisation": "mass (X^T M X = I), largest component positive",
    }
    if as_json:
        typer.echo(json.dumps(payload, indent=2))
        return
    table = Table(title=f"Modes of {path.name} ({config.supports.kind.value} supports)")
    table.add_column("mode", justify="right")
    table.add_column("f (Hz)", justify="right")
    table.add_column("description")
    for r, name in enumerate(names):
        table.add_row(str(r + 1), f"{result.natural_frequencies_hz[r]:.3f}", name)
    _console().print(table)


def _aircraft_system(path: Path, n_modes: int) -> StateSpaceModel:
    from fusevib.analysis.aircraft_response import aircraft_state_space

    model = _read_aircraft_model(path)
    if not 1 <= n_modes <= model.structural.n_dof:
        raise FusevibError(f"--n-modes: expected 1 to {model.structural.n_dof}, got {n_modes}")
    return aircraft_state_space(model, n_modes=n_modes)


def _time_grid(duration: float, dt: float) -> np.ndarray:
    from fusevib.core.validation import as_scalar

    duration_s = as_scalar(duration, "--duration", positive=True, unit="s")
    step = as_scalar(dt, "--dt", positive=True, unit="s")
    if step > duration_s:
        raise FusevibError(
            f"--dt: expected a sample time <= --duration ({duration_s} s), got {step} s"
        )
    n_samples = int(np.floor(duration_s / step + 1e-9)) + 1
    if n_samples > 50_000_000:
        raise FusevibError(f"--dt: {n_samples} samples is too many; choose a larger --dt")
    return step * np.arange(n_samples)


def _simulate_aircraft(
    path: Path, load: LoadCase, forces: Path | None, time: np.ndarray, n_modes: int
) -> TimeSignals:
    """The FE aircraft's response to a thesis case or to forces read from a file."""
    from fusevib.analysis.aircraft_response import CASES, AircraftLoadCase, case_forces
    from fusevib.analysis.transient import Hold, simulate

    system = _aircraft_system(path, n_modes)
    if forces is None:
        case = AircraftLoadCase(load.value)
        u, hold, t = case_forces(case, time), CASES[case].hold, time
    else:
        data = _read_data(forces)
        missing = [name for name in system.input_names if name not in data.names]
        if missing:
            raise FusevibError(
                f"--forces: expected columns {', '.join(system.input_names)} (N); "
                f"missing {', '.join(missing)} in {forces.name}"
            )
        u = data.values[:, [data.names.index(name) for name in system.input_names]]
        hold, t = Hold.FOH, data.time - data.time[0]  # forces linear between samples
    return simulate(system, u, dt=float(t[1] - t[0]), hold=hold, states=False).outputs


@app.command()
def simulate(
    out: Annotated[
        Path, typer.Option("--out", help="CSV file to write: time, then one column per output.")
    ],
    aircraft: AircraftArgument = None,
    preset: PresetOption = "thesis-3dof",
    load: Annotated[
        LoadCase,
        typer.Option(
            "--load",
            help="Load case: step or sine for a preset; also validation-step and "
            "validation-sine for an AIRCRAFT (the thesis's Ch. 3 cases).",
        ),
    ] = LoadCase.step,
    forces: Annotated[
        Path | None,
        typer.Option(
            "--forces",
            help="AIRCRAFT only: any force history instead of --load, a CSV/NetCDF/.mat file "
            "with time (s) and columns F_R<k>, F_L<k> (N) at the ten load points.",
        ),
    ] = None,
    duration: Annotated[float, typer.Option("--duration", help="Simulated time (s).")] = 5.0,
    dt: Annotated[float, typer.Option("--dt", help="Sample time (s).")] = 0.0005,
    method: Annotated[
        SimulationMethod,
        typer.Option(
            "--method",
            help="Preset only: 'modal' = exact closed-form modal superposition; 'state-space' = "
            "exact discretisation of the state space.",
        ),
    ] = SimulationMethod.modal,
    hold: Annotated[
        HoldOption,
        typer.Option("--hold", help="State-space input hold; 'auto' = zoh for step, foh for sine."),
    ] = HoldOption.auto,
    damping_ratio: DampingOption = 0.05,
    sine_reading: SineOption = SineReadingOption.equations,
    n_modes: ModesOption = 40,
) -> None:
    """Time response from rest to a load case, written as CSV.

    Preset: a `time` column (s) starting at 0, then one column per DOF in `dof_labels` order
    (displacement, m). AIRCRAFT: the modal model of its lowest --n-modes modes under the
    thesis's five point forces per wing (at a quarter chord), exactly discretised; columns
    F.ux .. F.rz (fuselage, m and rad; absent when it is fixed), then R<k>.uz, L<k>.uz (m) at
    the load points.

    Example: fusevib simulate --preset thesis-3dof --load step --duration 5 --dt 0.0005 --out step.csv
    """
    from fusevib.analysis.state_space import structural_state_space
    from fusevib.analysis.superposition import closed_form_response
    from fusevib.analysis.transient import Hold
    from fusevib.analysis.transient import simulate as run_simulation
    from fusevib.io import check_writable, write_signals_csv

    target = check_writable(out, "--out")
    if aircraft is not None:
        time = _time_grid(duration, dt) if forces is None else np.zeros(0)
        write_signals_csv(target, _simulate_aircraft(aircraft, load, forces, time, n_modes))
        return
    if forces is not None:
        raise FusevibError("--forces: expected an AIRCRAFT file to apply them to")
    time = _time_grid(duration, dt)
    step = float(time[1] - time[0])
    chosen = _preset(preset, damping_ratio, sine_reading)
    case = chosen.load(load.value)
    if method is SimulationMethod.modal:
        response = closed_form_response(chosen.model, case, time)
    else:
        hold_used = {
            HoldOption.zoh: Hold.ZOH,
            HoldOption.foh: Hold.FOH,
            HoldOption.auto: Hold.ZOH if load is LoadCase.step else Hold.FOH,
        }[hold]
        system = structural_state_space(chosen.model, chosen.input_dofs)
        response = run_simulation(system, case.sample(time), dt=step, hold=hold_used).outputs
    write_signals_csv(target, response)


class FrfInputs(enum.StrEnum):
    """Inputs of the FE aircraft's FRF."""

    wings = "wings"
    points = "points"


@app.command()
def frf(
    out: Annotated[Path, typer.Option("--out", help="CSV file to write.")],
    aircraft: AircraftArgument = None,
    preset: PresetOption = "thesis-3dof",
    fmin: Annotated[float, typer.Option("--fmin", help="Lowest frequency (Hz).")] = 0.0,
    fmax: Annotated[float, typer.Option("--fmax", help="Highest frequency (Hz).")] = 40.0,
    n: Annotated[int, typer.Option("--n", help="Number of frequencies, evenly spaced.")] = 401,
    quantity: Annotated[
        FrfQuantity,
        typer.Option(
            "--quantity", help="receptance (m/N), mobility (m/s/N) or accelerance (m/s^2/N)."
        ),
    ] = FrfQuantity.receptance,
    method: Annotated[
        FrfMethod,
        typer.Option("--method", help="Preset only: 'modal' superposition or the 'full' matrices."),
    ] = FrfMethod.modal,
    damping_ratio: DampingOption = 0.05,
    inputs: Annotated[
        FrfInputs,
        typer.Option(
            "--inputs",
            help="AIRCRAFT only: 'wings' = 1 N on each wing spread over its five load points "
            "(F_right_wing, F_left_wing, the thesis's FRF); 'points' = each of the ten points.",
        ),
    ] = FrfInputs.wings,
    n_modes: ModesOption = 40,
) -> None:
    """Frequency response of every output to a unit force at each input, written as CSV.

    Columns: frequency_hz, then for each output o and input i: `o/i_mag` (e.g. m/N for
    receptance) and `o/i_phase_deg` (degrees, in (-180, 180]). Preset inputs are named
    F_<dof>. AIRCRAFT outputs are the fuselage's F.ux .. F.rz and the load points' uz, from
    the modal model of its lowest --n-modes modes.

    Example: fusevib frf --preset thesis-3dof --fmin 0 --fmax 40 --n 401 --out frf.csv
    """
    from fusevib.analysis.frequency import frf_full, frf_modal, frf_state_space
    from fusevib.analysis.modal import modal_analysis
    from fusevib.analysis.state_space import ResponseQuantity
    from fusevib.core.validation import as_scalar
    from fusevib.io import check_writable, write_columns_csv

    target = check_writable(out, "--out")
    low = as_scalar(fmin, "--fmin", nonnegative=True, unit="Hz")
    high = as_scalar(fmax, "--fmax", positive=True, unit="Hz")
    if high <= low:
        raise FusevibError(f"--fmax: expected a frequency above --fmin ({low} Hz), got {high} Hz")
    if not 2 <= n <= 1_000_000:
        raise FusevibError(f"--n: expected between 2 and 1000000 frequencies, got {n}")
    frequencies = np.linspace(low, high, n)
    kind = {
        FrfQuantity.receptance: ResponseQuantity.DISPLACEMENT,
        FrfQuantity.mobility: ResponseQuantity.VELOCITY,
        FrfQuantity.accelerance: ResponseQuantity.ACCELERATION,
    }[quantity]
    if aircraft is not None:
        system = _aircraft_system(aircraft, n_modes)
        response = frf_state_space(system, frequencies)
        H = (
            response.H
            * (2j * np.pi * frequencies[:, None, None])
            ** {
                FrfQuantity.receptance: 0,
                FrfQuantity.mobility: 1,
                FrfQuantity.accelerance: 2,
            }[quantity]
        )
        input_names = list(system.input_names)
        if inputs is FrfInputs.wings:
            half = len(input_names) // 2
            spread = np.zeros((len(input_names), 2))
            spread[:half, 0] = spread[half:, 1] = 1.0 / half  # 1 N per wing
            H, input_names = H @ spread, ["F_right_wing", "F_left_wing"]
        output_names = list(system.output_names)
        magnitude, phase = np.abs(H), np.degrees(np.angle(H))
    else:
        chosen = _preset(preset, damping_ratio, SineReadingOption.equations)
        if method is FrfMethod.modal:
            result = frf_modal(
                modal_analysis(chosen.model),
                chosen.input_dofs,
                frequencies,
                quantity=kind,
                dof_units=chosen.model.dof_units,
            )
        else:
            result = frf_full(chosen.model, chosen.input_dofs, frequencies, quantity=kind)
        output_names, input_names = list(result.output_names), list(result.input_names)
        magnitude, phase = result.magnitude, result.phase_deg
    header = ["frequency_hz"]
    columns = [frequencies]
    for i, output in enumerate(output_names):
        for j, source in enumerate(input_names):
            header += [f"{output}/{source}_mag", f"{output}/{source}_phase_deg"]
            columns += [magnitude[:, i, j], phase[:, i, j]]
    write_columns_csv(target, header, np.column_stack(columns))


DataArgument = Annotated[
    Path,
    typer.Argument(
        help="CSV (header row, a 'time' column in s with uniform steps), NetCDF-3 or .mat file.",
        show_default=False,
    ),
]
ModelArgument = Annotated[
    Path, typer.Argument(help="Model file written by 'fusevib identify' (.json or .mat).")
]
EstimateX0Option = Annotated[
    bool,
    typer.Option(
        "--estimate-x0", help="Estimate the initial state on this record by least squares."
    ),
]


def _read_data(path: Path) -> TimeSignals:
    from fusevib.io.data import read_signals

    return read_signals(path, name="DATA")


def _order(text: str) -> int | None:
    if text.strip().lower() == "auto":
        return None
    try:
        value = int(text)
    except ValueError:
        raise FusevibError(
            f"--order: expected a positive integer or 'auto', got {text!r}"
        ) from None
    if value < 1:
        raise FusevibError(f"--order: expected a positive integer or 'auto', got {value}")
    return value


DataFilesArgument = Annotated[
    list[Path],
    typer.Argument(
        help=(
            "One or more files (experiments identified together), each CSV (header row, a "
            "'time' column in s with uniform steps), NetCDF-3 or .mat."
        ),
        show_default=False,
    ),
]


@app.command()
def identify(
    data: DataFilesArgument,
    input_names: Annotated[
        str, typer.Option("--input", help="Input column names, comma-separated.")
    ],
    output_names: Annotated[
        str, typer.Option("--output", help="Output column names, comma-separated.")
    ],
    out: Annotated[Path, typer.Option("--out", help="Model file to write (.json or .mat).")],
    order: Annotated[
        str, typer.Option("--order", help="Model order, or 'auto' (from the singular values).")
    ] = "auto",
    method: Annotated[
        SubspaceMethod, typer.Option("--method", help="Subspace weighting.")
    ] = SubspaceMethod.MOESP,
    horizon: Annotated[
        int | None,
        typer.Option("--horizon", help="Past and future horizon (samples); default: ARX + AIC."),
    ] = None,
    max_order: Annotated[
        int, typer.Option("--max-order", help="Largest order 'auto' considers.")
    ] = 20,
    order_criterion: Annotated[
        OrderCriterion,
        typer.Option(
            "--order-criterion",
            help="How --order auto chooses: canonical correlations above the noise floor, "
            "or the held-out simulation fit.",
        ),
    ] = OrderCriterion.SINGULAR_VALUES,
    feedthrough: Annotated[
        bool, typer.Option("--feedthrough", help="Estimate a direct input-output term D.")
    ] = False,
    noise_model: Annotated[
        bool,
        typer.Option(
            "--noise-model/--no-noise-model", help="Estimate the innovation gain K (Kalman)."
        ),
    ] = True,
    refine: Annotated[
        bool, typer.Option("--refine", help="Refine by prediction-error minimisation.")
    ] = False,
    criterion: Annotated[
        Criterion,
        typer.Option("--criterion", help="What --refine minimises."),
    ] = Criterion.SIMULATION,
    json_output: Annotated[
        bool, typer.Option("--json", help="Print a JSON summary instead of a table.")
    ] = False,
) -> None:
    """Identify a discrete-time state-space model (subspace, innovation form) from data.

    Several DATA files are separate experiments (e.g. load cases) identified together.

    Example: fusevib identify data.csv --input F1,F2 --output z --order auto --out model.json
    """
    from fusevib.identification.workflow import identify_signals, parse_names
    from fusevib.io import check_writable
    from fusevib.io.models import model_to_dict, write_model

    target = check_writable(out, "--out")
    if target.suffix.lower() not in (".json", ".mat"):
        raise FusevibError(f"--out: expected a .json or .mat file name, got {target.name!r}")
    inputs = parse_names(input_names, "--input")
    outputs = parse_names(output_names, "--output")
    chosen_order = _order(order)
    if horizon is not None and horizon < 1:
        raise FusevibError(f"--horizon: expected a positive integer, got {horizon}")
    if max_order < 1:
        raise FusevibError(f"--max-order: expected a positive integer, got {max_order}")
    records = [_read_data(path) for path in data]
    result = identify_signals(
        records,
        inputs,
        outputs,
        order=chosen_order,
        method=method,
        horizon=horizon,
        max_order=max_order,
        feedthrough=feedthrough,
        noise_model=noise_model,
        order_criterion=order_criterion,
        refine_criterion=criterion if refine else None,
        sources=[path.name for path in data],
    )
    write_model(target, result.stored)
    summary = model_to_dict(result.stored)["provenance"]
    if json_output:
        typer.echo(json.dumps(summary, indent=1))
        return
    table = Table(title=f"identified model -> {target}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("order", str(summary["order"]))
    table.add_row(
        "horizon (past, future)", f"{summary['horizon']['past']}, {summary['horizon']['future']}"
    )
    for name, value in summary["fit_percent_estimation"].items():
        table.add_row(f"fit % on estimation data: {name}", f"{value:.2f}")
    for k, mode in enumerate(summary["modal_parameters"], start=1):
        table.add_row(
            f"mode {k}: frequency (Hz), damping ratio",
            f"{mode['natural_frequency_hz']:.4f}, {mode['damping_ratio']:.4f}",
        )
    _console().print(table)


@app.command()
def compare(
    model: ModelArgument,
    data: DataArgument,
    estimate_x0: EstimateX0Option = False,
    steps: Annotated[
        int | None,
        typer.Option("--steps", help="k-step-ahead prediction instead of simulation (samples)."),
    ] = None,
    json_output: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """NRMSE fit (%) of a model's simulation on data, per output (as MATLAB's compare).

    Simulation starts from the model's x0 (zero if none) unless --estimate-x0 is given.

    Example: fusevib compare model.json validation.csv --json
    """
    from fusevib.identification.workflow import compare_signals
    from fusevib.io.models import read_model

    if steps is not None and steps < 1:
        raise FusevibError(f"--steps: expected a positive integer, got {steps}")
    stored = read_model(model)
    signals = _read_data(data)
    result = compare_signals(
        stored, signals, estimate_x0=estimate_x0, steps=steps, source=data.name
    )
    if json_output:
        typer.echo(json.dumps({"fit_percent": result.fit_percent}))
        return
    table = Table(title=f"fit % of {model.name} on {data.name}")
    table.add_column("output")
    table.add_column("fit %", justify="right")
    for name, value in result.fit_percent.items():
        table.add_row(name, f"{value:.2f}")
    _console().print(table)


@app.command()
def predict(
    model: ModelArgument,
    data: DataArgument,
    out: Annotated[Path, typer.Option("--out", help="CSV file for the simulated outputs.")],
    estimate_x0: EstimateX0Option = False,
) -> None:
    """Simulate a model on the inputs in DATA and write its outputs (CSV with a time column).

    Example: fusevib predict model.json flight.csv --out predicted.csv
    """
    from fusevib.identification.workflow import predict_signals
    from fusevib.io import check_writable, write_signals_csv
    from fusevib.io.models import read_model

    target = check_writable(out, "--out")
    stored = read_model(model)
    signals = _read_data(data)
    write_signals_csv(
        target, predict_signals(stored, signals, estimate_x0=estimate_x0, source=data.name)
    )


gust_app = typer.Typer(
    name="gust",
    help="Atmospheric disturbances as time series: turbulence and discrete gusts.",
    no_args_is_help=True,
)
app.add_typer(gust_app, name="gust")


GustOut = Annotated[Path, typer.Option("--out", help="CSV file to write.")]
GustDuration = Annotated[float, typer.Option("--duration", help="Record length (s).")]
GustDt = Annotated[float, typer.Option("--dt", help="Sample time (s).")]
GustAirspeed = Annotated[float, typer.Option("--airspeed", help="True airspeed (m/s).")]


@gust_app.command("turbulence")
def gust_turbulence(
    out: GustOut,
    altitude: Annotated[
        float, typer.Option("--altitude", help="Height above ground (m), 3 to 304.8.")
    ],
    airspeed: GustAirspeed,
    duration: GustDuration,
    dt: GustDt,
    model: Annotated[
        SpectrumModel, typer.Option("--model", help="Spectrum shape.")
    ] = SpectrumModel.DRYDEN,
    severity: Annotated[
        Severity, typer.Option("--severity", help="light, moderate or severe.")
    ] = Severity.MODERATE,
    seed: Annotated[int, typer.Option("--seed", help="Random seed (non-negative).")] = 0,
    wingspan: Annotated[
        float, typer.Option("--wingspan", help="Wing span (m) for p, q, r; thesis UAV 3.65 m.")
    ] = 3.65,
    specification: Annotated[
        Specification, typer.Option("--spec", help="Document conventions.")
    ] = Specification.MIL_F_8785C,
) -> None:
    """Low-altitude Dryden or von Karman turbulence (MIL-F-8785C): time, u, v, w, p, q, r.

    u, v, w (m/s) are along the body axes (forward, right, down); p, q, r (rad/s).

    Example: fusevib gust turbulence --model dryden --altitude 100 --airspeed 25
    --severity moderate --duration 60 --dt 0.01 --seed 1 --out turb.csv
    """
    from fusevib.io import check_writable, write_signals_csv
    from fusevib.loads.turbulence import generate, low_altitude_field

    target = check_writable(out, "--out")
    field = low_altitude_field(
        altitude,
        airspeed,
        severity,
        wingspan_m=wingspan,
        model=model,
        specification=specification,
    )
    write_signals_csv(target, generate(field, duration_s=duration, dt=dt, seed=seed))


@gust_app.command("discrete")
def gust_discrete(
    out: GustOut,
    gradient_length: Annotated[
        float, typer.Option("--gradient-length", help="Gust gradient H (m); the gust is 2 H long.")
    ],
    airspeed: GustAirspeed,
    duration: GustDuration,
    dt: GustDt,
    amplitude: Annotated[
        float | None,
        typer.Option(
            "--amplitude", help="Peak gust speed (m/s TAS); default: CS 25.341 design value."
        ),
    ] = None,
    altitude: Annotated[
        float, typer.Option("--altitude", help="Altitude (m) for the design value.")
    ] = 0.0,
    alleviation: Annotated[
        float, typer.Option("--alleviation", help="Flight-profile alleviation factor F_g.")
    ] = 1.0,
    start: Annotated[float, typer.Option("--start", help="Time the gust is entered (s).")] = 0.0,
    direction: Annotated[
        GustDirection, typer.Option("--direction", help="Up- or down-gust.")
    ] = GustDirection.UP,
) -> None:
    """A 1 - cos gust (CS/FAR 25.341 form): time, w (m/s, body axes, positive down).

    Example: fusevib gust discrete --gradient-length 20 --airspeed 25 --duration 5 --dt 0.01 --start 1 --out gust.csv
    """
    from fusevib.io import check_writable, write_signals_csv
    from fusevib.loads.gusts import one_minus_cosine_gust

    target = check_writable(out, "--out")
    gust = one_minus_cosine_gust(
        gradient_length,
        airspeed,
        duration_s=duration,
        dt=dt,
        amplitude_m_s=amplitude,
        altitude_m=altitude,
        alleviation=alleviation,
        start_s=start,
        direction=direction,
    )
    write_signals_csv(target, gust)


predictor_app = typer.Typer(
    name="predictor",
    help="Fuselage predictor from wing sensors: fit it, evaluate it.",
    no_args_is_help=True,
)
app.add_typer(predictor_app, name="predictor")


@predictor_app.command("fit")
def predictor_fit(
    data: DataFilesArgument,
    sensors: Annotated[
        str, typer.Option("--sensors", help="Sensor column names, comma-separated.")
    ],
    outputs: Annotated[
        str, typer.Option("--outputs", help="Fuselage column names, comma-separated.")
    ],
    out: Annotated[Path, typer.Option("--out", help="Predictor file to write (.json).")],
    order: Annotated[str, typer.Option("--order", help="Model order or 'auto'.")] = "auto",
    lead_samples: Annotated[
        int, typer.Option("--lead-samples", help="Predict this many samples ahead.")
    ] = 0,
    max_order: Annotated[
        int, typer.Option("--max-order", help="Largest order 'auto' considers.")
    ] = 30,
    json_output: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
) -> None:
    """Fit a fuselage predictor (sensors -> fuselage DOFs) on one or more records.

    Example: fusevib predictor fit flight1.csv flight2.csv --sensors s1,s2 --outputs z,rx --out predictor.json
    """
    from fusevib.identification.workflow import columns, parse_names
    from fusevib.io import check_writable
    from fusevib.prediction import FuselagePredictor

    target = check_writable(out, "--out")
    if target.suffix.lower() != ".json":
        raise FusevibError(f"--out: expected a .json file name, got {target.name!r}")
    if lead_samples < 0:
        raise FusevibError(f"--lead-samples: expected a non-negative integer, got {lead_samples}")
    sensor_names = parse_names(sensors, "--sensors")
    output_names = parse_names(outputs, "--outputs")
    records = [_read_data(path) for path in data]
    u = [columns(r, sensor_names, "--sensors", p.name) for r, p in zip(records, data, strict=True)]
    y = [columns(r, output_names, "--outputs", p.name) for r, p in zip(records, data, strict=True)]
    chosen = _order(order)
    predictor = FuselagePredictor(
        order="auto" if chosen is None else chosen, lead_samples=lead_samples, max_order=max_order
    ).fit(u, y, dt=records[0].dt, sensor_names=sensor_names, output_names=output_names)
    predictor.save(target)
    summary = {
        "order": predictor.order_,
        "lead_time_s": predictor.lead_time_s_,
        "fit_percent_training": predictor.fit_percent_,
    }
    if json_output:
        typer.echo(json.dumps(summary))
        return
    table = Table(title=f"fuselage predictor -> {target}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("order", str(predictor.order_))
    table.add_row("lead (s)", f"{predictor.lead_time_s_:g}")
    for name, value in predictor.fit_percent_.items():
        table.add_row(f"fit % on training data: {name}", f"{value:.2f}")
    _console().print(table)


@predictor_app.command("eval")
def predictor_eval(
    predictor_file: Annotated[Path, typer.Argument(help="Predictor written by 'predictor fit'.")],
    data: DataArgument,
    json_output: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Fit (%) of a predictor's predictions on a record it was not fitted on.

    Prints {"fit_percent": {output: value}, "lead_time_s": ...} with --json.

    Example: fusevib predictor eval predictor.json validation.csv --json
    """
    from fusevib.identification.workflow import columns
    from fusevib.prediction import FuselagePredictor

    predictor = FuselagePredictor.load(predictor_file)
    record = _read_data(data)
    model = predictor.model_
    if model.dt is None or abs(record.dt - model.dt) > 1e-6 * model.dt:
        raise FusevibError(
            f"DATA: sample time {record.dt:.6g} s differs from the predictor's dt = {model.dt} s"
        )
    u = columns(record, model.input_names, "predictor sensors", data.name)
    y = columns(record, model.output_names, "predictor outputs", data.name)
    fits = predictor.score(u, y)
    if json_output:
        typer.echo(json.dumps({"fit_percent": fits, "lead_time_s": predictor.lead_time_s_}))
        return
    table = Table(title=f"fit % of {predictor_file.name} on {data.name}")
    table.add_column("output")
    table.add_column("fit %", justify="right")
    for name, value in fits.items():
        table.add_row(name, f"{value:.2f}")
    _console().print(table)


@app.command()
def shape(
    voltages: Annotated[
        Path,
        typer.Argument(
            help="CSV: a header row, an optional 'time' column, one column per patch (V)."
        ),
    ],
    layout: Annotated[Path, typer.Option("--layout", help="Patch layout (TOML).")],
    boundary: Annotated[
        Boundary, typer.Option("--boundary", help="Boundary conditions of the deflection.")
    ],
    method: Annotated[
        ReconstructionMethod,
        typer.Option(
            "--method",
            help="curvature (right), modal (least-squares fit of uniform-beam modes) or "
            "thesis (Eq. 4.6 as printed).",
        ),
    ] = ReconstructionMethod.CURVATURE,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="CSV of the deflection (m) at the patch boundaries."),
    ] = None,
    json_output: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    n_modes: Annotated[
        int,
        typer.Option(
            "--n-modes",
            help="modal only: uniform-beam modes fitted (at most the number of patches).",
        ),
    ] = 8,
    correction: Annotated[
        float | None,
        typer.Option(
            "--thesis-correction",
            help="thesis only: apply its Appendix B correction factor with this divisor "
            "(the source's value is illegible; 1 is its legible lines).",
        ),
    ] = None,
) -> None:
    """Rebuild the deflection at the patch boundaries from PVDF patch voltages.

    Output rows are samples; columns are the boundaries x_0 .. x_n (named w@<x>).
    With --json: {"x": [...], "deflection": [[...], ...]}.

    Example: fusevib shape voltages.csv --layout layout.toml --boundary cantilever --json
    """
    from fusevib.io import check_writable, write_columns_csv
    from fusevib.io.data import read_signals
    from fusevib.io.layout_file import read_layout
    from fusevib.sensing.reconstruction import reconstruct

    target = None if out is None else check_writable(out, "--out")
    patches = read_layout(layout)
    record = read_signals(voltages, name="VOLTAGES", require_time=False, require_uniform=False)
    if record.n_channels != patches.n_patches:
        raise FusevibError(
            f"VOLTAGES: expected {patches.n_patches} voltage columns (one per patch in "
            f"{layout.name}), got {record.n_channels}"
        )
    basis = None
    if method is ReconstructionMethod.MODAL:
        from fusevib.sensing.mode_basis import ModeBasis

        if not 1 <= n_modes <= patches.n_patches:
            raise FusevibError(
                f"--n-modes: expected 1 to {patches.n_patches} (the number of patches), "
                f"got {n_modes}"
            )
        if not patches.contiguous:
            raise FusevibError("--method modal: expected contiguous patches in the layout")
        clamped = 2 if boundary is Boundary.CLAMPED_CLAMPED else 1
        basis = ModeBasis.uniform_beam(patches, clamped, n_modes)
    fix = None
    if correction is not None:
        from fusevib.sensing.reconstruction import ThesisCorrection

        if method is not ReconstructionMethod.THESIS:
            raise FusevibError("--thesis-correction: only with --method thesis")
        fix = ThesisCorrection(divisor=correction)
    result = reconstruct(
        record.values, patches, boundary=boundary, method=method, modes=basis, correction=fix
    )
    if target is not None:
        header = [f"w@{x:.6g}" for x in result.x]
        write_columns_csv(target, header, result.deflection)
    if json_output or target is None:
        typer.echo(json.dumps({"x": result.x.tolist(), "deflection": result.deflection.tolist()}))


init_app = typer.Typer(
    name="init", help="Write a default input file to start from.", no_args_is_help=True
)
app.add_typer(init_app, name="init")


@init_app.command("aircraft")
def init_aircraft(
    out: Annotated[Path, typer.Option("--out", help="TOML file to write.")],
) -> None:
    """Write the default aircraft (the thesis's UAV), with a comment on every key and its unit.

    Example: fusevib init aircraft --out aircraft.toml
    """
    from fusevib.io import atomic_write_text, check_writable
    from fusevib.io.aircraft_file import DEFAULT_TOML

    target = check_writable(out, "--out")
    if target.exists():
        raise FusevibError(f"--out: {str(target)!r} exists; remove it or choose another name")
    atomic_write_text(target, DEFAULT_TOML)


@app.command()
def reproduce(
    out: Annotated[Path, typer.Option("--out", help="Report directory.")] = Path("fusevib-report"),
    quick: Annotated[bool, typer.Option("--quick", help="Shorter runs, for tests.")] = False,
) -> None:
    """Reproduce the thesis chain on the built-in models: figures and metrics.json.

    Chapters 2 (3-DOF lumped model), 3 (finite-element aircraft), 4 (PVDF sensing) and 5
    (the fuselage predictor under turbulence and gusts), and the turbulence spectra. The
    report directory is written complete or not at all.

    Example: fusevib reproduce --out fusevib-report
    """
    from fusevib.report.reproduce import run_reproduce

    err = Console(stderr=True, highlight=False)
    with stage_progress(err) as progress:
        result = run_reproduce(out, quick=quick, progress=progress)
    err.print(f"report written to {result}")


@contextlib.contextmanager
def stage_progress(console: Console) -> Iterator[Callable[[str], None]]:
    """A progress callback: a rich progress bar on a terminal, one line per stage otherwise."""
    if not console.is_terminal:
        yield lambda line: console.print(line)
        return
    from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        BarColumn(),
        TimeElapsedColumn(),
        console=console,
    ) as bar:
        task = bar.add_task("starting", total=None)
        yield lambda line: bar.update(task, description=line)
        bar.update(task, description="done", total=1, completed=1)


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: object = None,
    line: str | None = None,
) -> None:
    """Show a library warning as one line on stderr, without source code."""
    sys.stderr.write(f"fusevib: warning: {_one_line(str(message))}\n")


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


def _is_usage_error(exc: BaseException) -> bool:
    """A click-style command-line error (typer vendors click in recent releases)."""
    return hasattr(exc, "format_message") and isinstance(getattr(exc, "exit_code", None), int)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``fusevib`` console script; returns the exit code."""
    command = typer.main.get_command(app)
    debug = os.environ.get("FUSEVIB_DEBUG") == "1"
    try:
        with warnings.catch_warnings():
            if not debug:
                warnings.showwarning = _one_line_warning
            result = command.main(args=argv, prog_name="fusevib", standalone_mode=False)
    except KeyboardInterrupt:
        sys.stderr.write("fusevib: interrupted\n")
        return 130
    except StageError as exc:
        if debug:
            raise
        sys.stderr.write(f"fusevib: failed: {_one_line(str(exc))}\n")
        return EXIT_FAILURE
    except FusevibError as exc:
        if debug:
            raise
        sys.stderr.write(f"fusevib: error: {_one_line(str(exc))}\n")
        return EXIT_USAGE
    except OSError as exc:
        if debug:
            raise
        sys.stderr.write(f"fusevib: error: {_one_line(str(exc))}\n")
        return EXIT_FAILURE
    except Exception as exc:
        if _is_usage_error(exc):
            ctx = getattr(exc, "ctx", None)
            name = getattr(ctx, "info_name", None)
            where = f"fusevib {name}" if name and name != "fusevib" else "fusevib"
            message = _one_line(exc.format_message())  # type: ignore[attr-defined]
            if message:  # empty after the help that ``no_args_is_help`` prints
                sys.stderr.write(f"{where}: error: {message}\n")
            return int(exc.exit_code)  # type: ignore[attr-defined]
        if type(exc).__name__ == "Abort":
            sys.stderr.write("fusevib: aborted\n")
            return EXIT_FAILURE
        if debug:
            raise
        sys.stderr.write(f"fusevib: failed: {type(exc).__name__}: {_one_line(str(exc))}\n")
        return EXIT_FAILURE
    return int(result or 0)
