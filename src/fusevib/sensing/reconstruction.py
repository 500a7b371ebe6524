"""Rebuilding the deflection at the patch boundaries from patch voltages.

``curvature`` (default, physically right): each voltage gives its patch's slope change,
``d_i = -Phi_i l_i / (h31 h_s r)``; the slopes at the boundaries are their running sum from the
root slope, and the deflection integrates the slopes with the trapezoidal rule,
``w_i = w_{i-1} + l_i (w'_{i-1} + w'_i) / 2`` (exact when the curvature is constant over each
patch; second-order accurate otherwise). Boundary conditions:

- ``cantilever``: ``w = w' = 0`` at ``x_0``;
- ``root-frame``: the same arithmetic, read as the deflection relative to the root tangent
  (what patches on a wing measure when the fuselage moves: they see only curvature);
- ``clamped-clamped``: ``w = w' = 0`` at both ends. Two conditions more than the integration
  needs: the measured slope changes get the smallest correction (least squares) that makes the
  far end satisfy them exactly.

``thesis``: the thesis's Eqs. 4.6-4.7 as printed, for comparison only:
``a_i = -2 Phi_i / (h_s^2 + h_s h_b h31)`` taken as the slope of patch ``i`` and
``z_i = a_i l_i + z_{i-1}`` from ``z_0 = 0``. Eq. 4.6 is not even dimensionally consistent
(``h_s^2`` and ``h_s h_b h31`` have different units). Its "correction factor" is offered as
:class:`ThesisCorrection`, transcribed from the thesis's Appendix B script: from patch 17 of
30 on, each patch's slope gets the slope of patch 16 or 17 added (the script's pattern), divided
by a factor whose value the source text has lost (garbled ``/(correction factor``); the default
divisor 1 is the script's lines that do survive (``a(17) = ... + a(16)``). The script also plots
``z / 815``, an unexplained scale not reproduced. It is an ad hoc fix for the wrong equation,
and the ``curvature`` method needs none.

``modal``: the slope changes are fitted by least squares with the slope changes of a set of
mode shapes (:class:`fusevib.sensing.mode_basis.ModeBasis`: a uniform beam's, or the FE
model's), ``q = argmin |S q - d|``, and the deflection is rebuilt as ``w = Psi_w q``. With the
modes of the real structure and fewer modes than patches it filters noise and can rebuild
between patches; with too few modes it cannot represent a static shape (a tip load needs many
cantilever modes), so the mode count is the user's trade-off.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from fusevib.core.exceptions import DimensionError, ValidationError
from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array
from fusevib.sensing.mode_basis import ModeBasis
from fusevib.sensing.piezo import PatchLayout


class Boundary(enum.Enum):
    """Boundary conditions of the rebuilt deflection."""

    CANTILEVER = "cantilever"
    CLAMPED_CLAMPED = "clamped-clamped"
    ROOT_FRAME = "root-frame"


class Method(enum.Enum):
    """How voltages become a deflection."""

    CURVATURE = "curvature"
    THESIS = "thesis"
    MODAL = "modal"


#: Patches on the thesis's wing (Table 9), the layout Appendix B refers to.
THESIS_PATCHES = 30
#: The thesis's Appendix B: the patch (1-based, of 30) whose slope is added to each later patch.
APPENDIX_B_REFERENCES = {
    17: 16, 18: 16, 19: 16, 20: 17, 21: 17, 22: 17, 23: 16,
    24: 16, 25: 16, 26: 16, 27: 17, 28: 17, 29: 17, 30: 17,
}  # fmt: skip


@dataclass(frozen=True)
class ThesisCorrection:
    """The thesis's slope "correction factor" (Appendix B), for the ``thesis`` method only.

    Attributes
    ----------
    references : dict of int to int
        For each corrected patch (1-based), the patch whose slope is added to it.
    divisor : float
        The added slope is divided by this (its value is illegible in the source).
    """

    references: dict[int, int] = field(default_factory=lambda: dict(APPENDIX_B_REFERENCES))
    divisor: float = 1.0

    def apply(self, slopes: FloatArray) -> FloatArray:
        """Corrected segment slopes, shape (n_samples, n_patches)."""
        n = slopes.shape[1]
        if self.references == APPENDIX_B_REFERENCES and n != THESIS_PATCHES:
            raise ValidationError(
                f"correction: Appendix B's references (patches 16 to 30) are for the thesis's "
                f"{THESIS_PATCHES}-patch layout; this layout has {n} patches: give references "
                "for it, or apply no correction"
            )
        bad = [p for pair in self.references.items() for p in pair if not 1 <= p <= n]
        if bad:
            raise ValidationError(
                f"correction: patch numbers must be 1 to {n} (the layout's patches), got {bad[0]}"
            )
        if self.divisor == 0.0:
            raise ValidationError("correction: expected a non-zero divisor, got 0")
        corrected = slopes.copy()
        for patch, reference in sorted(self.references.items()):
            corrected[:, patch - 1] += corrected[:, reference - 1] / self.divisor
        return corrected


@dataclass(frozen=True)
class Deflection:
    """Rebuilt deflection.

    Attributes
    ----------
    x : ndarray, shape (n_patches + 1,)
        Patch boundaries (m).
    deflection : ndarray, shape (n_samples, n_patches + 1)
        ``w`` (m) at each boundary, one row per sample.
    slope : ndarray, shape (n_samples, n_patches + 1)
        ``w'`` (rad) at each boundary (``curvature`` method; the thesis method's segment slopes
        are not boundary slopes, and this is NaN for it).
    """

    x: FloatArray
    deflection: FloatArray
    slope: FloatArray


def reconstruct(
    voltages: ArrayInput,
    layout: PatchLayout,
    *,
    boundary: Boundary = Boundary.CANTILEVER,
    method: Method = Method.CURVATURE,
    modes: ModeBasis | None = None,
    correction: ThesisCorrection | None = None,
) -> Deflection:
    """Deflection at the patch boundaries, vectorised over time samples.

    Parameters
    ----------
    voltages : array_like, shape (n_samples, n_patches)
        Patch open-circuit voltages (V), patches in layout order.
    layout : PatchLayout
        Contiguous patches.
    boundary : Boundary
        Cantilever, clamped-clamped or root-frame (module docstring).
    method : Method
        ``curvature`` (default), ``modal`` or the thesis's ``thesis``.
    modes : ModeBasis, optional
        The mode shapes of the ``modal`` method (required by it). With ``boundary``
        ``cantilever`` or ``root-frame`` they should satisfy the root clamp; with
        ``clamped-clamped`` both.
    correction : ThesisCorrection, optional
        The thesis's correction factor, ``thesis`` method only.
    """
    boundary, method = Boundary(boundary), Method(method)
    phi = as_signal_array(voltages, "voltages", n_channels=layout.n_patches)
    x = layout.boundaries
    lengths = layout.lengths
    if correction is not None and method is not Method.THESIS:
        raise ValidationError("correction: the correction factor belongs to the thesis method")
    if method is Method.MODAL:
        if modes is None:
            raise ValidationError("modes: the modal method needs a ModeBasis (mode shapes)")
        if modes.deflection.shape[0] != x.size:
            raise DimensionError(
                f"modes: expected shapes at the {x.size} patch boundaries, got "
                f"{modes.deflection.shape[0]}"
            )
        if modes.n_modes > layout.n_patches:
            raise ValidationError(
                f"modes: expected at most {layout.n_patches} modes (one per patch), got "
                f"{modes.n_modes}"
            )
        change = -phi / layout.gains[None, :]
        q = np.linalg.lstsq(modes.slope_changes, change.T, rcond=None)[0]  # (n_modes, N)
        return Deflection(x=x, deflection=(modes.deflection @ q).T, slope=(modes.slope @ q).T)
    if modes is not None:
        raise ValidationError("modes: mode shapes are only used by the modal method")
    if method is Method.THESIS:
        a = -2.0 * phi / (layout.h_s**2 + layout.h_s * layout.h_b * layout.h31)[None, :]
        if correction is not None:
            a = correction.apply(a)
        w = np.concatenate(
            [np.zeros((phi.shape[0], 1)), np.cumsum(a * lengths[None, :], axis=1)], axis=1
        )
        return Deflection(x=x, deflection=w, slope=np.full_like(w, np.nan))
    change = -phi / layout.gains[None, :]  # slope change over each patch (rad)
    if boundary is Boundary.CLAMPED_CLAMPED:
        change = _clamp_far_end(change, lengths)
    slope = np.concatenate([np.zeros((phi.shape[0], 1)), np.cumsum(change, axis=1)], axis=1)
    steps = 0.5 * lengths[None, :] * (slope[:, :-1] + slope[:, 1:])
    w = np.concatenate([np.zeros((phi.shape[0], 1)), np.cumsum(steps, axis=1)], axis=1)
    return Deflection(x=x, deflection=w, slope=slope)


#: Fewest patches a clamped-clamped deflection can be rebuilt from: two end conditions fix two
#: of the slope changes, so two patches give only the zero deflection.
CLAMPED_MIN_PATCHES = 3


def _clamp_far_end(change: FloatArray, lengths: FloatArray) -> FloatArray:
    """Smallest correction of the slope changes giving ``w'(x_n) = 0`` and ``w(x_n) = 0``.

    With ``s_j = sum_{i <= j} d_i`` and the trapezoidal rule, ``w_n = sum_i c_i d_i`` with
    ``c_i = (l_i / 2 + sum_{j > i} l_j)``; both end conditions are linear in ``d``:
    ``G d = 0`` with ``G = [1 ... 1; c_1 ... c_n]``. The minimum-norm correction is
    ``d - G^T (G G^T)^-1 G d``.
    """
    n = lengths.size
    if n < CLAMPED_MIN_PATCHES:
        raise ValidationError(
            f"boundary: clamped-clamped needs at least {CLAMPED_MIN_PATCHES} patches (its two "
            f"far-end conditions leave n - 2 free slope changes), the layout has {n}"
        )
    tail = np.concatenate([np.cumsum(lengths[::-1])[::-1][1:], [0.0]])  # sum of l_j for j > i
    G = np.vstack([np.ones(n), 0.5 * lengths + tail])
    scale = np.array([1.0, 1.0 / float(np.sum(lengths))])[:, None]
    G = scale * G
    residual = change @ G.T  # (N, 2)
    corrected: FloatArray = change - residual @ np.linalg.solve(G @ G.T, G)
    return corrected
