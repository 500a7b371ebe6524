"""The parameter vector of prediction-error refinement: real modal form, and its layout.

``A`` is put in real modal form, one 2x2 block per complex pole pair ``a +- i b`` (pairs first),
then a 1x1 block per real pole. Two parameterisations of the blocks:

- ``stable=True`` (stable by construction): a pair is ``r [[cos phi, sin phi], [-sin phi,
  cos phi]]`` with ``r = exp(-exp(s))``, parameters ``(s, phi)``; a real pole is ``tanh(t)``.
  Every iterate has its poles strictly inside the unit circle.
- ``stable=False`` (free): a pair is ``[[a, b], [-b, a]]``, parameters ``(a, b)``; a real pole
  is its value. Poles may sit on or outside the unit circle (integrators, unstable plants).

``theta`` then holds ``B`` (row-major), ``C``, ``D`` (when refined), ``K`` (prediction
criterion) and each experiment's initial state ``x0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ModelError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray

#: Eigenvector condition number above which ``A`` is taken as defective (repeated poles).
MODAL_CONDITION_LIMIT = 1e8


@dataclass(frozen=True)
class Layout:
    """Where each parameter lives in the vector ``theta``.

    Attributes
    ----------
    n, m, p : int
        States, inputs, outputs.
    pairs, reals : int
        Complex pole pairs (the first ``2 pairs`` states) and real poles (the rest).
    feedthrough, with_k, with_x0 : bool
        ``D``, ``K`` and the initial states are parameters.
    n_experiments : int
        Records, each with its own initial state.
    stable : bool
        Stable-by-construction parameterisation of the poles (else free).
    """

    n: int
    m: int
    p: int
    pairs: int
    reals: int
    feedthrough: bool
    with_k: bool
    with_x0: bool
    n_experiments: int = 1
    stable: bool = True

    @property
    def sizes(self) -> list[tuple[str, int]]:
        """``(name, size)`` of each part of ``theta``, in order."""
        n, m, p = self.n, self.m, self.p
        return [
            ("poles", 2 * self.pairs + self.reals),
            ("B", n * m),
            ("C", p * n),
            ("D", p * m if self.feedthrough else 0),
            ("K", n * p if self.with_k else 0),
            ("x0", n * self.n_experiments if self.with_x0 else 0),
        ]

    @property
    def offsets(self) -> dict[str, int]:
        """Index in ``theta`` of the first element of each part."""
        out, start = {}, 0
        for key, size in self.sizes:
            out[key] = start
            start += size
        return out

    @property
    def size(self) -> int:
        """Length of ``theta``."""
        return sum(size for _, size in self.sizes)

    def unpack(self, theta: FloatArray) -> dict[str, FloatArray]:
        """Split ``theta`` into its parts (views)."""
        parts, start = {}, 0
        for key, size in self.sizes:
            parts[key] = theta[start : start + size]
            start += size
        return parts


def modal_form(model: StateSpaceModel) -> tuple[FloatArray, int, int]:
    """Real modal transformation ``T`` (pairs first), and the counts of pairs and real poles.

    ``T^-1 A T`` is block diagonal with blocks ``[[a, b], [-b, a]]`` (pole ``a + i b``, ``b > 0``)
    and then the real poles.

    Raises
    ------
    ModelError
        ``A`` has (nearly) repeated poles: its eigenvectors are ill-conditioned.
    """
    eigenvalues, V = np.linalg.eig(model.A)
    if np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
        raise ModelError("model: A has (nearly) repeated poles; refine needs distinct poles")
    columns, real_columns = [], []
    pairs = 0
    for lam, v in zip(eigenvalues, V.T, strict=True):
        if abs(lam.imag) <= 1e-12 * max(1.0, abs(lam)):
            real_columns.append(v.real / np.linalg.norm(v.real))
        elif lam.imag > 0:
            columns += [v.real, v.imag]
            pairs += 1
    T = np.column_stack(columns + real_columns)
    return T, pairs, len(real_columns)


#: Bounds of the stable pole parameters: past them ``tanh`` and ``exp(-exp(s))`` round to a
#: modulus of exactly 1 in floating point, so they are held where the modulus is
#: ``1 - 1e-12`` (the margin :func:`poles_to_theta` clips a start to) and stability stays strict.
REAL_BOUND = float(np.arctanh(1.0 - 1e-12))
PAIR_BOUND = float(np.log(-np.log(1.0 - 1e-12)))


def poles_to_theta(A_modal: FloatArray, pairs: int, reals: int, stable: bool) -> FloatArray:
    """Pole parameters of a real modal ``A`` (clipped inside the unit circle when ``stable``)."""
    values: list[float] = []
    for k in range(pairs):
        a, b = A_modal[2 * k, 2 * k], A_modal[2 * k, 2 * k + 1]
        if stable:
            r = min(float(np.hypot(a, b)), 1.0 - 1e-12)
            values += [float(np.log(-np.log(r))), float(np.arctan2(b, a))]
        else:
            values += [float(a), float(b)]
    for k in range(reals):
        z = float(A_modal[2 * pairs + k, 2 * pairs + k])
        values.append(float(np.arctanh(np.clip(z, -1 + 1e-12, 1 - 1e-12))) if stable else z)
    return np.asarray(values, dtype=float)


def theta_to_A(theta: FloatArray, pairs: int, reals: int, stable: bool) -> FloatArray:
    """Return the real modal ``A`` of the pole parameters ``theta`` (shape (2 pairs + reals,))."""
    n = 2 * pairs + reals
    A = np.zeros((n, n))
    for k, (a, b) in enumerate(_pair_values(theta, pairs, stable)):
        A[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = [[a, b], [-b, a]]
    reals_theta = theta[2 * pairs : 2 * pairs + reals]
    A[range(2 * pairs, n), range(2 * pairs, n)] = (
        np.tanh(np.clip(reals_theta, -REAL_BOUND, REAL_BOUND)) if stable else reals_theta
    )
    return A


def _pair_values(theta: FloatArray, pairs: int, stable: bool) -> list[tuple[float, float]]:
    out = []
    for k in range(pairs):
        first, second = float(theta[2 * k]), float(theta[2 * k + 1])
        if stable:
            with np.errstate(over="ignore"):  # a huge trial step: r = exp(-inf) = 0, a pole at 0
                r = np.exp(-np.exp(max(first, PAIR_BOUND)))
            out.append((r * np.cos(second), r * np.sin(second)))
        else:
            out.append((first, second))
    return out


def pole_derivatives(
    theta: FloatArray, pairs: int, reals: int, stable: bool
) -> list[tuple[int, FloatArray]]:
    """``dA / d theta_t`` of each pole parameter, as ``(first state, block)``.

    The derivative is zero outside one diagonal block: a 2x2 block at states ``first,
    first + 1`` for a pair, a 1x1 block at ``first`` for a real pole.
    """
    out: list[tuple[int, FloatArray]] = []
    rotation = np.array([[0.0, 1.0], [-1.0, 0.0]])
    for k, (a, b) in enumerate(_pair_values(theta, pairs, stable)):
        block = np.array([[a, b], [-b, a]])
        if stable:
            # r = exp(-exp(s)), so dr/ds = -exp(s - exp(s)), formed in one exponent: for large
            # s, exp(s) r would be inf * 0. Held at PAIR_BOUND, r does not move with s.
            s_k, phi = float(theta[2 * k]), float(theta[2 * k + 1])
            with np.errstate(over="ignore"):
                slope = 0.0 if s_k < PAIR_BOUND else -np.exp(s_k - np.exp(s_k))
            turn = np.array([[np.cos(phi), np.sin(phi)], [-np.sin(phi), np.cos(phi)]])
            out.append((2 * k, slope * turn))
            out.append((2 * k, block @ rotation))
        else:
            out.append((2 * k, np.eye(2)))
            out.append((2 * k, rotation))
    for k in range(reals):
        t = theta[2 * pairs + k]
        held = stable and abs(t) > REAL_BOUND  # tanh held at the bound does not move with t
        slope = 0.0 if held else (1.0 - np.tanh(t) ** 2 if stable else 1.0)
        out.append((2 * pairs + k, np.array([[slope]])))
    return out
