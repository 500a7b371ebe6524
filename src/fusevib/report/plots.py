"""Figures, drawn on :class:`matplotlib.figure.Figure` objects (no pyplot, no global state).

Each function returns a figure; :func:`save_png` writes it atomically and returns the bytes.
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MultipleLocator

from fusevib.io.atomic import atomic_write_bytes

PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


def save_png(figure: Figure, path: str | os.PathLike[str], dpi: int = 110) -> bytes:
    """Render ``figure`` to PNG, write it atomically to ``path`` and return the bytes."""
    buffer = io.BytesIO()
    # Fixed metadata keeps the PNG bytes identical from run to run.
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": None})
    data = buffer.getvalue()
    atomic_write_bytes(path, data)
    return data


def time_comparison(
    time: np.ndarray,
    curves: Sequence[tuple[str, np.ndarray, str]],
    *,
    title: str,
    ylabel: str,
    scale: float = 1.0,
    xlabel: str = "time (s)",
) -> Figure:
    """Overlay curves over time (or any abscissa); ``curves`` are ``(label, values, linestyle)``."""
    fig = Figure(figsize=(8.0, 3.6), layout="constrained")
    ax = fig.add_subplot()
    for i, (label, values, style) in enumerate(curves):
        ax.plot(
            time,
            np.asarray(values) * scale,
            style,
            color=PALETTE[i % len(PALETTE)],
            label=label,
            linewidth=1.4 if style == "-" else 1.1,
        )
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return fig


def spectra(
    frequencies_hz: np.ndarray,
    curves: Sequence[tuple[str, np.ndarray, str]],
    *,
    title: str,
    ylabel: str,
) -> Figure:
    """Log-log power spectral densities; ``curves`` are ``(label, psd, linestyle)``."""
    fig = Figure(figsize=(8.0, 3.8), layout="constrained")
    ax = fig.add_subplot()
    for i, (label, values, style) in enumerate(curves):
        ax.loglog(frequencies_hz, values, style, color=PALETTE[i % len(PALETTE)], label=label)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(loc="best", fontsize="small")
    return fig


def bode(
    frequencies_hz: np.ndarray,
    curves: Sequence[tuple[str, np.ndarray, str]],
    *,
    title: str,
    unit: str,
) -> Figure:
    """Bode magnitude (log scale) and phase (degrees) of complex FRFs ``(label, H, style)``."""
    fig = Figure(figsize=(8.0, 5.2), layout="constrained")
    ax_mag, ax_phase = fig.subplots(2, 1, sharex=True)
    for i, (label, H, style) in enumerate(curves):
        color = PALETTE[i % len(PALETTE)]
        ax_mag.semilogy(frequencies_hz, np.abs(H), style, color=color, label=label)
        phase = np.degrees(np.unwrap(np.angle(H)))
        ax_phase.plot(frequencies_hz, phase, style, color=color, label=label)
    ax_mag.set_ylabel(f"|H| ({unit})")
    ax_mag.set_title(title)
    ax_phase.set_ylabel("phase, unwrapped (deg)")
    ax_phase.set_xlabel("frequency (Hz)")
    ax_phase.yaxis.set_major_locator(MultipleLocator(90.0))
    for ax in (ax_mag, ax_phase):
        ax.grid(True, alpha=0.3, which="both")
    ax_mag.legend(loc="best", fontsize="small")
    return fig


def mode_shapes(
    dof_labels: Sequence[str],
    shapes: np.ndarray,
    frequencies_hz: np.ndarray,
    *,
    title: str,
) -> Figure:
    """Bar-and-line plot of mode shapes, one panel per mode (``shapes`` is (n_dof, n_modes))."""
    n_modes = shapes.shape[1]
    fig = Figure(figsize=(3.0 * n_modes, 3.0), layout="constrained")
    axes = fig.subplots(1, n_modes, sharey=True, squeeze=False)[0]
    x = np.arange(len(dof_labels))
    for r, ax in enumerate(axes):
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.plot(x, shapes[:, r], "o-", color=PALETTE[r % len(PALETTE)])
        ax.set_xticks(x, list(dof_labels))
        ax.set_title(f"mode {r + 1}: {frequencies_hz[r]:.3f} Hz", fontsize="medium")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("mass-normalised shape (kg$^{-1/2}$)")
    fig.suptitle(title)
    return fig
