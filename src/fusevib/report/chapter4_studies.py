"""Thesis Chapter 4, beyond its two static cases: convergence, harmonic response, the FE wing.

- **Convergence with the patch count** of every reconstruction method on three closed-form
  Euler-Bernoulli cases: a cantilever under a tip load and under a uniform load, and the
  Table 9 clamped-clamped steel beam under a mid-span load.
- **Harmonic response** (thesis Figs. 38-39, Eq. 4.9): a cantilever driven by 1 N at its
  third node from 1 to 800 Hz, its admittance rebuilt from 25 patches, and the deflection
  shape at 298 Hz. The thesis's beam (Table 8) is missing from its text; the stand-in is the
  Table 9 steel section (0.115 m square, 200 GPa, 7850 kg/m^3) as a 2.5 m cantilever, with
  four modes below 800 Hz and 298 Hz between the third and fourth. The truth is Eq. 4.9 over
  the modes of a 100-element pyfe3d beam with loss factor ``eta = 0.04`` (``zeta = 2 %``).
- **The FE wing** (thesis Figs. 45-47): the default aircraft with its fuselage fixed, 750 N
  spread uniformly over the right wing (the thesis loads its bottom face), 30 patches.
- **The measurement chain on a step** (PVDF cannot hold a static strain): the patch voltages
  of a suddenly applied tip load through a charge amplifier with ``tau = 1 s``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg

from fusevib.io.aircraft_file import default_aircraft
from fusevib.io.tables import write_columns_csv
from fusevib.report import plots
from fusevib.report.chapter_result import ChapterResult, wing_thickness_m
from fusevib.sensing.electronics import MeasurementChain
from fusevib.sensing.mode_basis import ModeBasis
from fusevib.sensing.piezo import PatchLayout, patch_voltages, wing_patch_voltages
from fusevib.sensing.reconstruction import Boundary, Method, ThesisCorrection, reconstruct

#: Thesis Table 9: the steel beam.
STEEL_L_M, STEEL_SIDE_M, STEEL_E_PA, STEEL_RHO = 2.5, 0.115, 2e11, 7850.0
PATCH_COUNTS = (5, 10, 15, 20, 25, 30, 40, 60)
#: Most modes of the modal method's basis (the convergence study and the harmonic cantilever).
MODAL_MODES = 10
WING_LOAD_N = 750.0
#: Harmonic cantilever: patches along it, beam elements per patch, the patch boundary the unit
#: force acts at (counted from the root), the band (Hz) and the frequency of the shape (Hz).
HARMONIC_PATCHES, ELEMENTS_PER_PATCH, FORCE_BOUNDARY = 25, 4, 3
HARMONIC_BAND_HZ = (1.0, 800.0)
SHAPE_HZ = 298.0
#: FE modes of the modal method's basis on the FE wing.
FE_WING_MODES = 20
#: The step through the measurement chain: tip load (N), when it is applied (s), the charge
#: amplifier's time constant (s).
STEP_LOAD_N, STEP_ON_S, STEP_TAU_S = 50.0, 0.5, 1.0
#: Largest difference between the rebuilt tip deflection behind the amplifier and the ideal one
#: times exp(-t / tau), relative to the ideal, that the caption calls an exponential decay (1).
DECAY_TOLERANCE = 1e-6


@dataclass(frozen=True)
class StaticCase:
    """A closed-form static beam and the substrate the patches sit on.

    ``shape(x) -> (w, w')``, its boundary conditions and the substrate thickness the patches
    sit on (m).
    """

    name: str
    length_m: float
    boundary: Boundary
    shape: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    substrate_m: float


def _static_cases(EI: float) -> list[StaticCase]:
    wing = default_aircraft()
    L, skin, P, q = wing.wing.semi_span, wing_thickness_m(wing), 100.0, 100.0

    def tip(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # Gere & Timoshenko
        return P * x**2 * (3 * L - x) / (6 * EI), P * x * (2 * L - x) / (2 * EI)

    def uniform(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w = q * x**2 * (6 * L**2 - 4 * L * x + x**2) / (24 * EI)
        return w, q * x * (3 * L**2 - 3 * L * x + x**2) / (6 * EI)

    Lb = STEEL_L_M
    EIb = STEEL_E_PA * STEEL_SIDE_M**4 / 12

    def clamped(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        left = np.minimum(x, Lb - x)
        w = 5000.0 * left**2 * (3 * Lb - 4 * left) / (48 * EIb)
        slope = 5000.0 * (6 * Lb * left - 12 * left**2) / (48 * EIb)
        return w, slope * np.where(x <= Lb / 2, 1.0, -1.0)

    return [
        StaticCase("cantilever, tip load", L, Boundary.CANTILEVER, tip, skin),
        StaticCase("cantilever, uniform load", L, Boundary.CANTILEVER, uniform, skin),
        StaticCase(
            "clamped-clamped, mid-span load", Lb, Boundary.CLAMPED_CLAMPED, clamped, STEEL_SIDE_M
        ),
    ]


def _error(rebuilt: np.ndarray, truth: np.ndarray) -> float:
    return float(np.max(np.abs(rebuilt - truth)) / np.max(np.abs(truth)))


def convergence_table(EI: float) -> list[dict[str, object]]:
    """Largest error / largest deflection of each method, per case and patch count."""
    rows: list[dict[str, object]] = []
    for case in _static_cases(EI):
        for n in PATCH_COUNTS:
            layout = PatchLayout.uniform(0.0, case.length_m, n, h_b=case.substrate_m)
            w, slope = case.shape(layout.boundaries)
            voltages = patch_voltages(slope[None, :], layout)
            # Modes: at most MODAL_MODES and half the patches (an exact fit of as many modes
            # as patches interpolates the slope changes and oscillates between them).
            basis = ModeBasis.uniform_beam(
                layout,
                2 if case.boundary is Boundary.CLAMPED_CLAMPED else 1,
                min(MODAL_MODES, max(1, n // 2)),
            )
            errors = {
                method.value: _error(
                    reconstruct(
                        voltages,
                        layout,
                        boundary=case.boundary,
                        method=method,
                        modes=basis if method is Method.MODAL else None,
                    ).deflection[0],
                    w,
                )
                for method in (Method.CURVATURE, Method.MODAL, Method.THESIS)
            }
            rows.append({"case": case.name, "patches": n, "error_relative": errors})
    return rows


def harmonic_cantilever(
    figures_dir: Path, result: ChapterResult, *, quick: bool
) -> dict[str, float]:
    """Reproduce the thesis's Figs. 38-39 on the stand-in steel cantilever (module docstring)."""
    from fusevib.structure.aircraft import SectionProperties
    from fusevib.structure.fe.beams import beam_mesh

    side, L = STEEL_SIDE_M, STEEL_L_M
    section = SectionProperties.solid(side, side, STEEL_E_PA, 0.3, STEEL_RHO)
    n_patches, per_patch = HARMONIC_PATCHES, ELEMENTS_PER_PATCH
    mesh = beam_mesh([0, 0, 0], [L, 0, 0], n_patches * per_patch, section, flap_axis=[0, 0, 1])
    # Keep w (uz) and its slope (ry about y: w' = -ry for a beam along +x) of the free nodes.
    n_nodes = mesh.coordinates.shape[0]
    free = np.zeros(mesh.K.shape[0], dtype=bool)
    for k in range(1, n_nodes):
        free[6 * k + 2] = free[6 * k + 4] = True
    K = mesh.K.toarray()[np.ix_(free, free)]
    M = mesh.M.toarray()[np.ix_(free, free)]
    omega2, modes = scipy.linalg.eigh(K, M)
    omega = np.sqrt(omega2)
    eta = 0.04
    # The force node: the third patch boundary outboard of the root (x = 3 L / 25); free DOF
    # rows are (uz, ry) of nodes 1, 2, ...
    force_row = 2 * (FORCE_BOUNDARY * per_patch - 1)
    frequencies = np.linspace(*HARMONIC_BAND_HZ, 160 if quick else 800)
    boundary_nodes = np.arange(0, n_nodes, per_patch)
    layout = PatchLayout.uniform(0.0, L, n_patches, h_b=side)

    def response(f_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 4.9: w and w' at the patch boundaries (complex, m/N and rad/N)."""
        w_hat = 2 * np.pi * f_hz
        gain = modes[force_row] / (omega2[None, :] - w_hat[:, None] ** 2 + 1j * eta * omega2)
        x = gain @ modes.T  # (n_freq, n_free): every free DOF
        w = np.zeros((f_hz.size, n_nodes), dtype=complex)
        slope = np.zeros((f_hz.size, n_nodes), dtype=complex)
        w[:, 1:] = x[:, 0::2]
        slope[:, 1:] = -x[:, 1::2]
        return w[:, boundary_nodes], slope[:, boundary_nodes]

    # The modal method's basis: the beam's own first ten modes at the patch boundaries.
    shapes_w = np.zeros((n_nodes, modes.shape[1]))
    shapes_s = np.zeros((n_nodes, modes.shape[1]))
    shapes_w[1:], shapes_s[1:] = modes[0::2], -modes[1::2]
    basis = ModeBasis(
        deflection=shapes_w[boundary_nodes, :MODAL_MODES],
        slope=shapes_s[boundary_nodes, :MODAL_MODES],
    )

    def rebuilt(slope: np.ndarray, method: Method) -> np.ndarray:
        parts = [
            reconstruct(
                patch_voltages(part, layout),
                layout,
                method=method,
                modes=basis if method is Method.MODAL else None,
            ).deflection
            for part in (slope.real, slope.imag)
        ]
        return np.asarray(parts[0] + 1j * parts[1])

    w, slope = response(frequencies)
    tip = n_patches  # the admittance is drawn at the tip
    ours = rebuilt(slope, Method.CURVATURE)
    thesis = rebuilt(slope, Method.THESIS)
    fig = plots.bode(
        frequencies,
        [
            ("Eq. 4.9, tip (m/N)", w[:, tip], "-"),
            (f"rebuilt from {n_patches} patches (fusevib)", ours[:, tip], "--"),
        ],
        title=f"Cantilever admittance at the tip, 1 N at node {FORCE_BOUNDARY} (thesis Fig. 39)",
        unit="m/N",
    )
    result.add_figure(
        figures_dir,
        "ch4_harmonic_admittance.png",
        "Tip admittance of the stand-in steel cantilever, {:g}-{:g} Hz: modal superposition "
        "(Eq. 4.9) and the deflection rebuilt from {} patch voltages (thesis Fig. 39).".format(
            *HARMONIC_BAND_HZ, n_patches
        ),
        fig,
    )
    write_columns_csv(
        figures_dir / "ch4_harmonic_admittance.csv",
        ["frequency_hz", "tip_mag_m_per_N", "tip_rebuilt_mag_m_per_N", "tip_thesis_method_mag"],
        np.column_stack(
            [frequencies, np.abs(w[:, tip]), np.abs(ours[:, tip]), np.abs(thesis[:, tip])]
        ),
    )
    w298, slope298 = response(np.array([SHAPE_HZ]))
    ours298, thesis298 = rebuilt(slope298, Method.CURVATURE)[0], rebuilt(slope298, Method.THESIS)[0]
    modal298 = rebuilt(slope298, Method.MODAL)[0]
    # At one frequency the response is in phase to within the damping: draw its real part.
    x = layout.boundaries
    fig = plots.time_comparison(
        x,
        [
            ("Eq. 4.8 (m/N)", w298[0].real, "-"),
            (f"rebuilt from {n_patches} patches, curvature", ours298.real, "--"),
            (
                f"rebuilt from {n_patches} patches, modal ({MODAL_MODES} beam modes)",
                modal298.real,
                ":",
            ),
        ],
        title=f"Cantilever deflection at {SHAPE_HZ:g} Hz, 1 N at node {FORCE_BOUNDARY} "
        "(thesis Fig. 38)",
        ylabel="w (m/N), real part",
        xlabel="x along the beam (m)",
    )
    result.add_figure(
        figures_dir,
        "ch4_harmonic_298hz.png",
        f"Deflection shape at {SHAPE_HZ:g} Hz and the shape rebuilt from {n_patches} patches "
        "(thesis Fig. 38).",
        fig,
    )
    write_columns_csv(
        figures_dir / "ch4_harmonic_298hz.csv",
        ["x_m", "w_real_m_per_N", "w_imag_m_per_N", "w_rebuilt_real", "w_rebuilt_imag"],
        np.column_stack([x, w298[0].real, w298[0].imag, ours298.real, ours298.imag]),
    )
    natural = omega / (2 * np.pi)
    peak = float(np.max(np.abs(w[:, tip])))
    return {
        "natural_frequencies_below_800_hz": natural[natural < HARMONIC_BAND_HZ[1]].tolist(),
        # Tip admittance error over the band, relative to the peak tip admittance.
        "admittance_max_error_relative": float(np.max(np.abs(ours[:, tip] - w[:, tip])) / peak),
        "thesis_method_admittance_max_error_relative": float(
            np.max(np.abs(thesis[:, tip] - w[:, tip])) / peak
        ),
        "shape_298_hz_max_error_relative": _error(ours298, w298[0]),
        "shape_298_hz_modal_method_max_error_relative": _error(modal298, w298[0]),
        "shape_298_hz_thesis_method_max_error_relative": _error(thesis298, w298[0]),
    }


def fe_wing_uniform_load(figures_dir: Path, result: ChapterResult) -> dict[str, object]:
    """750 N spread over the right wing of the fixed FE aircraft, 30 patches (thesis Fig. 45-47)."""
    import dataclasses

    from fusevib.analysis.aircraft_response import static_response
    from fusevib.analysis.modal import modal_analysis
    from fusevib.io.aircraft_file import default_aircraft
    from fusevib.structure.aircraft import SupportKind
    from fusevib.structure.fe.aircraft_model import build_aircraft, uniform_wing_load
    from fusevib.structure.fe.wing_fields import WingQuantity, WingSide, wing_field

    base = default_aircraft()
    config = dataclasses.replace(
        base, supports=dataclasses.replace(base.supports, kind=SupportKind.FIXED)
    )
    aircraft = build_aircraft(config)
    model = aircraft.structural
    n, L = config.wing.n_elements, config.wing.semi_span
    layout = PatchLayout.uniform(0.0, L, n, h_b=wing_thickness_m(config))
    x = layout.boundaries
    # 750 N spread uniformly over the right wing, upwards (consistent nodal loads).
    displacement = static_response(aircraft, uniform_wing_load(aircraft, "R", WING_LOAD_N))
    w = wing_field(aircraft, WingSide.RIGHT, x, WingQuantity.DEFLECTION) @ displacement
    voltages = (wing_patch_voltages(aircraft, WingSide.RIGHT, layout) @ displacement)[None, :]
    modes = modal_analysis(model, n_modes=FE_WING_MODES)
    basis = ModeBasis.from_aircraft(aircraft, modes.mode_shapes, WingSide.RIGHT, layout)
    labels = {
        "curvature": "fusevib curvature",
        "modal": f"fusevib modal ({FE_WING_MODES} FE modes)",
        "thesis": "thesis Eqs. 4.6-4.7",
        "thesis_corrected": "thesis + correction factor",
    }
    curves = {
        "curvature": reconstruct(voltages, layout).deflection[0],
        "modal": reconstruct(voltages, layout, method=Method.MODAL, modes=basis).deflection[0],
        "thesis": reconstruct(voltages, layout, method=Method.THESIS).deflection[0],
        "thesis_corrected": reconstruct(
            voltages, layout, method=Method.THESIS, correction=ThesisCorrection()
        ).deflection[0],
    }
    scale = float(np.max(np.abs(w)))
    fig = plots.time_comparison(
        x,
        [("FE wing (m)", w, "-")] + [(labels[key], curve, "--") for key, curve in curves.items()],
        title=f"FE wing, fuselage fixed, {WING_LOAD_N:.0f} N uniform, {n} patches",
        ylabel="w / max(w) of the FE wing",
        scale=1.0 / scale,
        xlabel="y from the wing root (m)",
    )
    result.add_figure(
        figures_dir,
        "ch4_fe_wing_750n.png",
        f"The FE wing under {WING_LOAD_N:.0f} N spread over its span: the FE deflection and the "
        f"deflections rebuilt from {n} patches by each method (thesis Figs. 45 and 47; the thesis's "
        "correction factor as transcribed from its Appendix B).",
        fig,
    )
    write_columns_csv(
        figures_dir / "ch4_fe_wing_750n.csv",
        ["y_m", "w_fe_m", "w_curvature_m", "w_modal_m", "w_thesis_m", "w_thesis_corrected_m"],
        np.column_stack([x, w, *curves.values()]),
    )
    return {
        "fe_max_deflection_m": scale,
        "max_error_relative": {key: _error(curve, w) for key, curve in curves.items()},
        "method_labels": labels,
    }


def decay_caption(n_patches: int, decay_error: float) -> str:
    """Caption of the step through the chain: an exponential decay to :data:`DECAY_TOLERANCE`."""
    decay = (
        "which decays as exp(-t / tau)"
        if decay_error <= DECAY_TOLERANCE
        else f"which departs from exp(-t / tau) by up to {100 * decay_error:.2g} % of the held value"
    )
    return (
        f"Tip deflection rebuilt from {n_patches} patches after a {STEP_LOAD_N:g} N tip load "
        f"applied at {STEP_ON_S:g} s and held: with ideal voltages, and through a charge "
        f"amplifier (first-order high-pass, tau = {STEP_TAU_S:g} s), {decay}."
    )


def step_through_the_chain(figures_dir: Path, result: ChapterResult) -> dict[str, float]:
    """Apply a tip load at ``STEP_ON_S`` and hold it: ideal patch voltage vs the amplifier's."""
    L, EI, P, n = default_aircraft().wing.semi_span, 960.0, STEP_LOAD_N, 30
    layout = PatchLayout.uniform(0.0, L, n, h_b=wing_thickness_m(default_aircraft()))
    x = layout.boundaries
    dt, tau, t_on = 1e-3, STEP_TAU_S, STEP_ON_S
    t = np.arange(0.0, 5.0, dt)
    on = (t >= t_on).astype(float)
    slope = P * x * (2 * L - x) / (2 * EI)
    ideal = on[:, None] * patch_voltages(slope[None, :], layout)
    measured = MeasurementChain(time_constant_s=tau).apply(ideal, dt)
    tip_ideal = reconstruct(ideal, layout).deflection[:, -1]
    tip_measured = reconstruct(measured, layout).deflection[:, -1]
    after = t >= t_on
    expected = tip_ideal[after] * np.exp(-(t[after] - t_on) / tau)
    metrics = {
        "time_constant_s": tau,
        "decay_max_error_relative": float(
            np.max(np.abs(tip_measured[after] - expected)) / np.max(np.abs(tip_ideal))
        ),
        "measured_after_4_tau_relative": float(
            tip_measured[np.searchsorted(t, t_on + 4.0 * tau)] / tip_ideal[-1]
        ),
    }
    fig = plots.time_comparison(
        t,
        [
            ("tip deflection from ideal voltages (mm)", tip_ideal * 1e3, "-"),
            (f"through the charge amplifier, tau = {tau:g} s (mm)", tip_measured * 1e3, "--"),
        ],
        title="A held tip load: PVDF and its amplifier forget a static strain",
        ylabel="mm",
    )
    result.add_figure(
        figures_dir,
        "ch4_step_high_pass.png",
        decay_caption(n, metrics["decay_max_error_relative"]),
        fig,
    )
    write_columns_csv(
        figures_dir / "ch4_step_high_pass.csv",
        ["time_s", "tip_ideal_m", "tip_measured_m"],
        np.column_stack([t, tip_ideal, tip_measured]),
    )
    return metrics
