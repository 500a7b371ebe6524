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
(``h_s^2`` and ``h_s h_b h31`` have different units); its correction factor (Appendix B) is
garbled in the source text and is not offered.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from fusevib.core.validation import ArrayInput, FloatArray, as_signal_array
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
        ``curvature`` (default) or the thesis's ``thesis``.
    """
    boundary, method = Boundary(boundary), Method(method)
    phi = as_signal_array(voltages, "voltages", n_channels=layout.n_patches)
    x = layout.boundaries
    lengths = layout.lengths
    if method is Method.THESIS:
        a = -2.0 * phi / (layout.h_s**2 + layout.h_s * layout.h_b * layout.h31)[None, :]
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


def _clamp_far_end(change: FloatArray, lengths: FloatArray) -> FloatArray:
    """Smallest correction of the slope changes giving ``w'(x_n) = 0`` and ``w(x_n) = 0``.

    With ``s_j = sum_{i <= j} d_i`` and the trapezoidal rule, ``w_n = sum_i c_i d_i`` with
    ``c_i = (l_i / 2 + sum_{j > i} l_j)``; both end conditions are linear in ``d``:
    ``G d = 0`` with ``G = [1 ... 1; c_1 ... c_n]``. The minimum-norm correction is
    ``d - G^T (G G^T)^-1 G d``.
    """
    n = lengths.size
    tail = np.concatenate([np.cumsum(lengths[::-1])[::-1][1:], [0.0]])  # sum of l_j for j > i
    G = np.vstack([np.ones(n), 0.5 * lengths + tail])
    scale = np.array([1.0, 1.0 / float(np.sum(lengths))])[:, None]
    G = scale * G
    residual = change @ G.T  # (N, 2)
    corrected: FloatArray = change - residual @ np.linalg.solve(G @ G.T, G)
    return corrected
