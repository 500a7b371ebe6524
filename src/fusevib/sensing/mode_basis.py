"""Mode shapes read at the patch boundaries, for the ``modal`` reconstruction.

The ``modal`` method fits modal coordinates ``q`` to the measured slope changes by least
squares and rebuilds the deflection as ``w = Psi_w q``. It needs, at each patch boundary, every
mode's deflection ``Psi_w`` and slope ``Psi_s`` (so the modal slope change over patch ``i`` is
``Psi_s[i] - Psi_s[i-1]``). Two sources:

- :meth:`ModeBasis.uniform_beam`: the Euler-Bernoulli modes of a uniform beam over the layout's
  span, clamped at the root (``cantilever``, ``root-frame``) or at both ends
  (``clamped-clamped``), in closed form (Meirovitch, *Fundamentals of Vibrations*, 2001,
  Sec. 8.7): ``phi = cosh bx - cos bx - sigma (sinh bx - sin bx)``; a uniform beam's mode shapes
  do not depend on its stiffness or mass;
- :meth:`ModeBasis.from_aircraft`: the FE aircraft's modes along one wing
  (:mod:`fusevib.structure.fe.wing_fields`), the structure the patches are actually on. With a
  moving fuselage, take ``root_frame=True``: each mode is then read relative to the root
  tangent, which is all the patches can see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray
from fusevib.sensing.piezo import PatchLayout


@dataclass(frozen=True, eq=False)
class ModeBasis:
    """Mode shapes at the patch boundaries.

    Attributes
    ----------
    deflection : ndarray, shape (n_patches + 1, n_modes)
        Each mode's deflection at the boundaries (m per unit modal coordinate).
    slope : ndarray, shape (n_patches + 1, n_modes)
        Each mode's slope at the boundaries (rad per unit modal coordinate).
    """

    deflection: FloatArray
    slope: FloatArray

    def __post_init__(self) -> None:
        """Check that ``deflection`` and ``slope`` are 2-D arrays of the same shape."""
        if self.deflection.shape != self.slope.shape or self.deflection.ndim != 2:
            raise ValidationError(
                f"slope: expected the shape of deflection {self.deflection.shape}, "
                f"got {self.slope.shape}"
            )

    @property
    def n_modes(self) -> int:
        """Number of modes."""
        return int(self.deflection.shape[1])

    @property
    def slope_changes(self) -> FloatArray:
        """Each mode's slope change over each patch: shape (n_patches, n_modes)."""
        changes: FloatArray = np.diff(self.slope, axis=0)
        return changes

    @classmethod
    def uniform_beam(cls, layout: PatchLayout, clamped_ends: int, n_modes: int) -> ModeBasis:
        """Euler-Bernoulli modes of a uniform beam from ``x_0`` to ``x_n`` (module docstring).

        Parameters
        ----------
        layout : PatchLayout
            Contiguous patches; the beam spans their boundaries.
        clamped_ends : int
            1: clamped at ``x_0``, free at ``x_n`` (cantilever); 2: clamped at both ends.
        n_modes : int
            Number of modes, at most the number of patches.
        """
        if clamped_ends not in (1, 2):
            raise ValidationError(f"clamped_ends: expected 1 or 2, got {clamped_ends}")
        if not 1 <= n_modes <= layout.n_patches:
            raise ValidationError(
                f"n_modes: expected 1 to {layout.n_patches} (the number of patches), got {n_modes}"
            )
        x = layout.boundaries
        length = float(x[-1] - x[0])
        s = (x - x[0]) / length
        deflection = np.empty((x.size, n_modes))
        slope = np.empty((x.size, n_modes))
        for r in range(n_modes):
            beta = _root(clamped_ends, r + 1)
            # sigma and 1 - sigma, the latter without cancellation (it is O(e^-beta)).
            c, sn, e = math.cos(beta), math.sin(beta), math.exp(-beta)
            if clamped_ends == 1:
                denominator = math.cosh(beta) + c
                sigma = (math.sinh(beta) - sn) / denominator
                one_minus_sigma = (e + c + sn) / denominator
            else:
                denominator = math.sinh(beta) - sn
                sigma = (math.cosh(beta) - c) / denominator
                one_minus_sigma = (c - sn - e) / denominator
            deflection[:, r], slope[:, r] = _shape(beta, sigma, one_minus_sigma, s)
            slope[:, r] /= length
        return cls(deflection=deflection, slope=slope)

    @classmethod
    def from_aircraft(
        cls,
        model: object,
        mode_shapes: FloatArray,
        side: object,
        layout: PatchLayout,
        *,
        root_frame: bool = False,
    ) -> ModeBasis:
        """Read the FE aircraft's modes at the patch boundaries of one wing.

        Parameters
        ----------
        model : AircraftModel
            The assembled aircraft.
        mode_shapes : ndarray, shape (n_dof, n_modes)
            Its modes (``modal_analysis(model.structural, ...).mode_shapes``).
        side : WingSide
            The wing the patches are on.
        layout : PatchLayout
            Patch positions, m from the wing root.
        root_frame : bool
            Read each mode relative to the root tangent (for a fuselage that moves).
        """
        from fusevib.structure.fe.wing_fields import WingQuantity, wing_field

        x = layout.boundaries
        deflection = wing_field(model, side, x, WingQuantity.DEFLECTION) @ mode_shapes  # type: ignore[arg-type]
        slope = wing_field(model, side, x, WingQuantity.SLOPE) @ mode_shapes  # type: ignore[arg-type]
        if root_frame:
            root = wing_field(model, side, [0.0], WingQuantity.DEFLECTION) @ mode_shapes  # type: ignore[arg-type]
            tangent = wing_field(model, side, [0.0], WingQuantity.SLOPE) @ mode_shapes  # type: ignore[arg-type]
            deflection = deflection - root - x[:, None] * tangent
            slope = slope - tangent
        return cls(deflection=np.asarray(deflection), slope=np.asarray(slope))


def _root(clamped_ends: int, n: int) -> float:
    """``beta_n L``: root of ``cos x cosh x = -1`` (cantilever) or ``= 1`` (clamped-clamped)."""
    sign = -1.0 if clamped_ends == 1 else 1.0
    guess = (2 * n - 1) * math.pi / 2 if clamped_ends == 1 else (2 * n + 1) * math.pi / 2

    def f(x: float) -> float:
        # cos x cosh x - sign, scaled by 1 / cosh x to stay O(1) for high modes.
        return math.cos(x) - sign / math.cosh(x)

    return float(scipy.optimize.brentq(f, guess - 1.0, guess + 1.0, xtol=1e-15))


def _shape(
    beta: float, sigma: float, one_minus_sigma: float, s: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """``phi(s)`` and ``d phi / ds`` with ``s = x / L``, without the cancellation of cosh - sinh.

    ``cosh(b) - sigma sinh(b) = e^-b (1 + sigma) / 2 + e^b (1 - sigma) / 2``: with ``1 - sigma``
    given to full relative precision the growing term stays exact for high modes.
    """
    b = beta * s
    em = np.exp(-b)
    ep_term = 0.5 * one_minus_sigma * np.exp(b)
    hyperbolic = 0.5 * (1.0 + sigma) * em + ep_term  # cosh b - sigma sinh b
    hyperbolic_d = -0.5 * (1.0 + sigma) * em + ep_term  # sinh b - sigma cosh b
    phi = hyperbolic - np.cos(b) + sigma * np.sin(b)
    dphi = beta * (hyperbolic_d + np.sin(b) + sigma * np.cos(b))
    return phi, dphi
