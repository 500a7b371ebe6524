"""Direct time integration of the full structural model, ``M x'' + C x' + K x = F(t)``.

Newmark's method (Newmark 1959; Bathe, *Finite Element Procedures*, 2014, Sec. 9.2.4) with the
average-acceleration parameters ``beta = 1/4``, ``gamma = 1/2`` by default: unconditionally
stable, no numerical damping, second-order accurate (the period of a mode of ``omega`` rad/s
lengthens by about ``(omega dt)^2 / 12``). Each step solves

    K_eff x[k+1] = F[k+1] + M (a0 x[k] + a2 v[k] + a3 a[k]) + C (a1 x[k] + a4 v[k] + a5 a[k]),
    K_eff = K + a0 M + a1 C,  a0 = 1 / (beta dt^2),  a1 = gamma / (beta dt),

with one sparse LU factorisation of ``K_eff`` reused for every step.

It is the cross-check of modal superposition: it uses every DOF and no modes, so it carries
the static contribution that a truncated modal model leaves out. It is a per-sample loop
(one sparse solve per step) and therefore slow; the modal model is what fusevib simulates with.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.core.structural import Operator
from fusevib.core.validation import ArrayInput, FloatArray, as_scalar, as_signal_array


def newmark(
    M: Operator,
    C: Operator,
    K: Operator,
    load_vectors: ArrayInput,
    inputs: ArrayInput,
    dt: float,
    *,
    beta: float = 0.25,
    gamma: float = 0.5,
) -> FloatArray:
    """Displacements from rest under ``F(t) = load_vectors @ inputs(t)``.

    Parameters
    ----------
    M, C, K : ndarray or scipy sparse, shape (n_dof, n_dof)
        Mass (kg), damping (N s/m) and stiffness (N/m) matrices.
    load_vectors : array_like, shape (n_dof, n_inputs)
        Nodal load per unit of each input (e.g. a unit force at one DOF).
    inputs : array_like, shape (n_samples, n_inputs)
        Input samples at ``t = k dt`` (N).
    dt : float
        Time step (s).
    beta, gamma : float
        Newmark parameters; ``gamma >= 1/2`` and ``beta >= (gamma + 1/2)^2 / 4`` for
        unconditional stability.

    Returns
    -------
    ndarray, shape (n_samples, n_dof)
        Displacements (m, rad), ``x[0] = 0``.
    """
    step = as_scalar(dt, "dt", positive=True, unit="s")
    b = as_scalar(beta, "beta", positive=True)
    g = as_scalar(gamma, "gamma", positive=True)
    Ms, Cs, Ks = (sp.csc_array(matrix) for matrix in (M, C, K))
    n = Ks.shape[0]
    loads = np.asarray(load_vectors, dtype=float)
    if loads.ndim != 2 or loads.shape[0] != n:
        raise ValidationError(f"load_vectors: expected shape ({n}, n_inputs), got {loads.shape}")
    u = as_signal_array(inputs, "inputs", n_channels=loads.shape[1])
    a0, a1 = 1.0 / (b * step**2), g / (b * step)
    a2, a3 = 1.0 / (b * step), 1.0 / (2.0 * b) - 1.0
    a4, a5 = g / b - 1.0, step * (g / (2.0 * b) - 1.0)
    a6, a7 = step * (1.0 - g), g * step
    solve = scipy.sparse.linalg.factorized(sp.csc_array(Ks + a0 * Ms + a1 * Cs))
    forces = u @ loads.T
    x = np.zeros((u.shape[0], n))
    v = np.zeros(n)
    # Initial acceleration from the equation of motion at rest: M a0 = F0.
    acc = scipy.sparse.linalg.spsolve(Ms, forces[0]) if np.any(forces[0]) else np.zeros(n)
    for k in range(u.shape[0] - 1):
        xk = x[k]
        rhs = (
            forces[k + 1] + Ms @ (a0 * xk + a2 * v + a3 * acc) + Cs @ (a1 * xk + a4 * v + a5 * acc)
        )
        x_next = solve(rhs)
        acc_next = a0 * (x_next - xk) - a2 * v - a3 * acc
        v = v + a6 * acc + a7 * acc_next
        acc = acc_next
        x[k + 1] = x_next
    return x
