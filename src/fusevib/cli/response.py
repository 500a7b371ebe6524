"""``fusevib simulate`` and ``frf``: time and frequency responses of a preset or an aircraft."""

from __future__ import annotations

import enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from fusevib.analysis.aircraft_response import AircraftLoadCase
from fusevib.analysis.frequency import FrfQuantity
from fusevib.analysis.transient import Hold
from fusevib.cli.app import app
from fusevib.cli.options import (
    AircraftArgument,
    DampingOption,
    ModesOption,
    PresetOption,
    SineOption,
    flag_names,
    preset,
    read_aircraft_model,
    read_data,
    time_grid,
)
from fusevib.core.exceptions import FusevibError
from fusevib.presets import SineReading

if TYPE_CHECKING:
    from fusevib.analysis.frequency import FrequencyResponse
    from fusevib.core.signals import TimeSignals
    from fusevib.core.statespace import StateSpaceModel
    from fusevib.core.validation import FloatArray


class SimulationMethod(enum.Enum):
    """How ``simulate`` computes a preset's response (two library functions, no library enum)."""

    MODAL = "modal"  # fusevib.analysis.superposition.closed_form_response
    STATE_SPACE = "state-space"  # fusevib.analysis.transient.simulate of the state space


class FrfMethod(enum.Enum):
    """How ``frf`` computes a preset's FRF: ``frf_modal`` or ``frf_full``."""

    MODAL = "modal"
    FULL = "full"


class FrfInputs(enum.Enum):
    """The FE aircraft's FRF inputs: its ten load points, or :func:`wing_resultant_frf` of them."""

    WINGS = "wings"
    POINTS = "points"


def _hold(text: str) -> Hold | None:
    """``--hold zoh|foh|auto``: 'auto' is no hold given (zoh for a step, foh for a sine)."""
    if text == "auto":
        return None
    try:
        return Hold(text)
    except ValueError:
        raise typer.BadParameter(f"expected auto, zoh or foh, got {text!r}") from None


def _aircraft_system(path: Path, n_modes: int) -> StateSpaceModel:
    from fusevib.analysis.aircraft_response import aircraft_state_space

    model = read_aircraft_model(path)
    with flag_names(n_modes="--n-modes"):
        return aircraft_state_space(model, n_modes=n_modes)


def _simulate_aircraft(
    path: Path, load: AircraftLoadCase, forces: Path | None, time: FloatArray, n_modes: int
) -> TimeSignals:
    """Simulate the FE aircraft's response to a thesis case or to forces read from a file."""
    from fusevib.analysis.aircraft_response import CASES, case_forces
    from fusevib.analysis.transient import simulate as run_simulation

    system = _aircraft_system(path, n_modes)
    if forces is None:
        u, hold, t = case_forces(load, time), CASES[load].hold, time
    else:
        data = read_data(forces, "--forces")
        missing = [name for name in system.input_names if name not in data.names]
        if missing:
            raise FusevibError(
                f"--forces: expected columns {', '.join(system.input_names)} (N); "
                f"missing {', '.join(missing)} in {forces.name}"
            )
        u = data.select(system.input_names).values
        hold, t = Hold.FOH, data.time - data.time[0]  # forces linear between samples
    return run_simulation(system, u, dt=float(t[1] - t[0]), hold=hold, states=False).outputs


@app.command()
def simulate(
    out: Annotated[
        Path, typer.Option("--out", help="CSV file to write: time, then one column per output.")
    ],
    aircraft: AircraftArgument = None,
    preset_name: PresetOption = "thesis-3dof",
    load: Annotated[
        AircraftLoadCase,
        typer.Option(
            "--load",
            help="Load case: step or sine for a preset; also validation-step and "
            "validation-sine for an AIRCRAFT (the thesis's Ch. 3 cases).",
        ),
    ] = AircraftLoadCase.STEP,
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
    ] = SimulationMethod.MODAL,
    hold: Annotated[
        Hold | None,
        typer.Option(
            "--hold",
            parser=_hold,
            metavar="<auto|zoh|foh>",
            help="State-space input hold; 'auto' (the default) = zoh for step, foh for sine.",
        ),
    ] = None,
    damping_ratio: DampingOption = 0.05,
    sine_reading: SineOption = SineReading.EQUATIONS,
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
    from fusevib.analysis.transient import simulate as run_simulation
    from fusevib.io import check_writable, write_signals_csv

    sources = [path for path in (aircraft, forces) if path is not None]
    target = check_writable(out, "--out", inputs=sources)
    if aircraft is not None:
        time = time_grid(duration, dt) if forces is None else np.zeros(0)
        write_signals_csv(target, _simulate_aircraft(aircraft, load, forces, time, n_modes))
        return
    if forces is not None:
        raise FusevibError("--forces: expected an AIRCRAFT file to apply them to")
    time = time_grid(duration, dt)
    chosen = preset(preset_name, damping_ratio, sine_reading)
    with flag_names(load="--load"):  # a preset has no validation-* case
        case = chosen.load(load.value)
    if method is SimulationMethod.MODAL:
        response = closed_form_response(chosen.model, case, time)
    else:
        if hold is None:
            hold = Hold.ZOH if load is AircraftLoadCase.STEP else Hold.FOH
        system = structural_state_space(chosen.model, chosen.input_dofs)
        step = float(time[1] - time[0])
        response = run_simulation(system, case.sample(time), dt=step, hold=hold).outputs
    write_signals_csv(target, response)


@app.command()
def frf(
    out: Annotated[Path, typer.Option("--out", help="CSV file to write.")],
    aircraft: AircraftArgument = None,
    preset_name: PresetOption = "thesis-3dof",
    fmin: Annotated[float, typer.Option("--fmin", help="Lowest frequency (Hz).")] = 0.0,
    fmax: Annotated[float, typer.Option("--fmax", help="Highest frequency (Hz).")] = 40.0,
    n: Annotated[int, typer.Option("--n", help="Number of frequencies, evenly spaced.")] = 401,
    quantity: Annotated[
        FrfQuantity,
        typer.Option(
            "--quantity", help="receptance (m/N), mobility (m/s/N) or accelerance (m/s^2/N)."
        ),
    ] = FrfQuantity.RECEPTANCE,
    method: Annotated[
        FrfMethod,
        typer.Option("--method", help="Preset only: 'modal' superposition or the 'full' matrices."),
    ] = FrfMethod.MODAL,
    damping_ratio: DampingOption = 0.05,
    inputs: Annotated[
        FrfInputs,
        typer.Option(
            "--inputs",
            help="AIRCRAFT only: 'wings' = 1 N on each wing spread over its five load points "
            "(F_right_wing, F_left_wing, the thesis's FRF); 'points' = each of the ten points.",
        ),
    ] = FrfInputs.WINGS,
    n_modes: ModesOption = 40,
) -> None:
    """Frequency response of every output to a unit force at each input, written as CSV.

    Columns: frequency_hz, then for each output o and input i: `o/i_mag` (e.g. m/N for
    receptance) and `o/i_phase_deg` (degrees, in (-180, 180]). Preset inputs are named
    F_<dof>. AIRCRAFT outputs are the fuselage's F.ux .. F.rz and the load points' uz, from
    the modal model of its lowest --n-modes modes.

    Example: fusevib frf --preset thesis-3dof --fmin 0 --fmax 40 --n 401 --out frf.csv
    """
    from fusevib.analysis.aircraft_response import wing_resultant_frf
    from fusevib.analysis.frequency import frf_full, frf_modal, frf_state_space
    from fusevib.analysis.modal import modal_analysis
    from fusevib.core.validation import as_scalar
    from fusevib.io import check_writable

    target = check_writable(out, "--out", inputs=() if aircraft is None else (aircraft,))
    low = as_scalar(fmin, "--fmin", nonnegative=True, unit="Hz")
    high = as_scalar(fmax, "--fmax", positive=True, unit="Hz")
    if high <= low:
        raise FusevibError(f"--fmax: expected a frequency above --fmin ({low} Hz), got {high} Hz")
    if not 2 <= n <= 1_000_000:
        raise FusevibError(f"--n: expected between 2 and 1000000 frequencies, got {n}")
    frequencies = np.linspace(low, high, n)
    response: FrequencyResponse
    if aircraft is not None:
        system = _aircraft_system(aircraft, n_modes)
        response = frf_state_space(system, frequencies, quantity=quantity)
        if inputs is FrfInputs.WINGS:
            response = wing_resultant_frf(response)
    else:
        chosen = preset(preset_name, damping_ratio, SineReading.EQUATIONS)
        if method is FrfMethod.MODAL:
            modes = modal_analysis(chosen.model)
            units = chosen.model.dof_units
            response = frf_modal(
                modes, chosen.input_dofs, frequencies, quantity=quantity, dof_units=units
            )
        else:
            response = frf_full(chosen.model, chosen.input_dofs, frequencies, quantity=quantity)
    _write_frf(target, response)


def _write_frf(target: Path, response: FrequencyResponse) -> None:
    """CSV: frequency_hz, then ``o/i_mag`` and ``o/i_phase_deg`` for every output and input."""
    from fusevib.io import write_columns_csv

    header = ["frequency_hz"]
    columns = [np.asarray(response.frequencies_hz)]
    magnitude, phase = response.magnitude, response.phase_deg
    for i, output in enumerate(response.output_names):
        for j, source in enumerate(response.input_names):
            header += [f"{output}/{source}_mag", f"{output}/{source}_phase_deg"]
            columns += [magnitude[:, i, j], phase[:, i, j]]
    write_columns_csv(target, header, np.column_stack(columns))
