"""Sensor placement: choose ``k`` patches out of a candidate set.

Two methods, both returning a frozen :class:`Placement` (the chosen candidates in the order
chosen, and the criterion at each step):

* :func:`qr_placement`, the fast default: QR factorisation with column pivoting of the
  sensitivity matrix's transpose (Businger and Golub 1965; for sensor placement Manohar et
  al., "Data-driven sparse sensor placement", IEEE Control Systems Magazine 38(3), 2018). Each
  step takes the candidate whose sensitivity row has the largest part orthogonal to those
  already chosen (the criterion: that part's norm, ``|R_jj|``), greedily maximising the volume
  spanned by the chosen rows. Cost: one pivoted QR, ``O(n_candidates n_dof^2)``.
* :func:`greedy_placement`, the accurate one: forward selection on held-out fit. Each step
  adds the candidate that most improves the fit (%) of a linear least-squares predictor,
  fitted on training records and scored on held-out ones (:func:`held_out_fit`); the
  criterion is that fit. Cost: ``k n_candidates`` least-squares fits.

The sensitivity matrix has one row per candidate and one column per quantity to observe
(for a flight: the patch voltages per unit modal displacement, the patch rows of
:attr:`fusevib.scenario.Flight.system`'s ``C`` on the ``q`` states).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import ArrayInput, FloatArray, as_count, as_matrix


class PlacementMethod(enum.Enum):
    """How the candidates were chosen."""

    QR = "qr"
    GREEDY = "greedy"


@dataclass(frozen=True)
class Placement:
    """The chosen candidates.

    Attributes
    ----------
    indices : tuple of int
        Chosen candidates (rows of the sensitivity, columns of the data), in the order chosen.
    criterion : tuple of float
        The criterion after each step: ``|R_jj|`` for QR (the chosen row's norm orthogonal to
        the earlier ones, in the sensitivity's units), the held-out fit (%) for greedy.
    method : PlacementMethod
    names : tuple of str
        Names of the chosen candidates (``"c<i>"`` when none were given).
    """

    indices: tuple[int, ...]
    criterion: tuple[float, ...]
    method: PlacementMethod
    names: tuple[str, ...]

    @property
    def k(self) -> int:
        """Number of chosen candidates."""
        return len(self.indices)


def _names(names: Sequence[str] | None, count: int) -> tuple[str, ...]:
    if names is None:
        return tuple(f"c{i}" for i in range(count))
    given = tuple(str(name) for name in names)
    if len(given) != count:
        raise ValidationError(f"names: expected one per candidate ({count}), got {len(given)}")
    return given


def _k(k: int, count: int) -> int:
    chosen = as_count(k, "k", minimum=1)
    if chosen > count:
        raise ValidationError(f"k: expected at most the {count} candidates, got {chosen}")
    return chosen


def qr_placement(
    sensitivity: ArrayInput, k: int, *, names: Sequence[str] | None = None
) -> Placement:
    """Choose ``k`` candidates by QR with column pivoting on the sensitivity's transpose.

    Parameters
    ----------
    sensitivity : array_like, shape (n_candidates, n_dof)
        Each candidate's reading of each quantity to observe (e.g. V per unit modal
        displacement).
    k : int
        Candidates to choose, 1 to ``n_candidates``. Beyond the sensitivity's rank the
        criterion falls to rounding: the later choices add no new direction.
    names : sequence of str, optional
        Candidate names (default ``c0``, ``c1``, ...).

    Returns
    -------
    Placement
    """
    S = as_matrix(sensitivity, "sensitivity")
    count = S.shape[0]
    chosen = _k(k, count)
    _, R, pivots = scipy.linalg.qr(S.T, mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(R))
    residual = np.zeros(count)
    residual[: diagonal.size] = diagonal
    all_names = _names(names, count)
    indices = tuple(int(i) for i in pivots[:chosen])
    return Placement(
        indices=indices,
        criterion=tuple(float(v) for v in residual[:chosen]),
        method=PlacementMethod.QR,
        names=tuple(all_names[i] for i in indices),
    )


def held_out_fit(
    train_inputs: ArrayInput,
    train_outputs: ArrayInput,
    test_inputs: ArrayInput,
    test_outputs: ArrayInput,
    *,
    lags: int = 1,
) -> Callable[[Sequence[int]], float]:
    """Return a score: the held-out fit (%) of a least-squares predictor from chosen candidates.

    The predictor is linear in the chosen candidates' samples ``k, k-1, .., k-lags+1`` (an
    FIR least-squares fit with a constant), fitted on the training record and scored on the
    test record by the NRMSE fit ``100 (1 - ||y - yhat|| / ||y - mean(y)||)``, averaged over
    the outputs. The training Gram matrix of every candidate's regressors is formed once, so
    a score costs one small solve (the normal equations of the chosen columns) and one
    product with the test regressors.

    Parameters
    ----------
    train_inputs, test_inputs : array_like, shape (n_samples, n_candidates)
        The candidates' signals (time first).
    train_outputs, test_outputs : array_like, shape (n_samples, n_outputs)
        The quantities to predict.
    lags : int, default 1
        Samples of each candidate used (1: the present sample only).

    Returns
    -------
    callable
        ``score(indices) -> float``, the mean held-out fit (%).
    """
    n_lags = as_count(lags, "lags", minimum=1)
    arrays = []
    for name, value in (
        ("train_inputs", train_inputs),
        ("train_outputs", train_outputs),
        ("test_inputs", test_inputs),
        ("test_outputs", test_outputs),
    ):
        arrays.append(as_matrix(value, name))
    Xa, Ya, Xb, Yb = arrays
    if Xa.shape[1] != Xb.shape[1]:
        raise ValidationError(
            f"test_inputs: expected {Xa.shape[1]} candidates like train_inputs, got {Xb.shape[1]}"
        )
    for X, Y, name in ((Xa, Ya, "train"), (Xb, Yb, "test")):
        if X.shape[0] != Y.shape[0] or X.shape[0] <= n_lags:
            raise ValidationError(
                f"{name}_outputs: expected the {X.shape[0]} samples of {name}_inputs "
                f"(more than lags = {n_lags}), got {Y.shape[0]}"
            )
    if Ya.shape[1] != Yb.shape[1]:
        raise ValidationError(
            f"test_outputs: expected {Ya.shape[1]} outputs like train_outputs, got {Yb.shape[1]}"
        )

    count = Xa.shape[1]

    def regressors(X: FloatArray) -> FloatArray:
        """Stack a constant, then every candidate at lag 0, then at lag 1, ..."""
        n = X.shape[0] - n_lags + 1
        lagged = [X[n_lags - 1 - lag : n_lags - 1 - lag + n] for lag in range(n_lags)]
        return np.hstack([np.ones((n, 1)), *lagged])

    # The training Gram matrix once: each score solves only its own small system.
    Phi_a, Phi_b = regressors(Xa), regressors(Xb)
    gram = Phi_a.T @ Phi_a
    cross = Phi_a.T @ Ya[n_lags - 1 :]
    target = Yb[n_lags - 1 :]
    spread = np.linalg.norm(target - target.mean(axis=0), axis=0)
    if np.any(spread == 0.0):
        raise ValidationError("test_outputs: an output is constant; its fit is undefined")

    def score(indices: Sequence[int]) -> float:
        index = np.asarray(indices, dtype=int)
        columns = np.concatenate([[0], *[1 + lag * count + index for lag in range(n_lags)]])
        theta = np.linalg.lstsq(gram[np.ix_(columns, columns)], cross[columns], rcond=None)[0]
        error = np.linalg.norm(target - Phi_b[:, columns] @ theta, axis=0)
        return float(np.mean(100.0 * (1.0 - error / spread)))

    return score


def greedy_placement(
    score: Callable[[Sequence[int]], float],
    n_candidates: int,
    k: int,
    *,
    names: Sequence[str] | None = None,
) -> Placement:
    """Choose ``k`` candidates by forward selection: each step adds the one that scores best.

    Parameters
    ----------
    score : callable
        ``score(indices) -> float``, larger is better (:func:`held_out_fit`).
    n_candidates : int
        Number of candidates.
    k : int
        Candidates to choose, 1 to ``n_candidates``.
    names : sequence of str, optional
        Candidate names.

    Returns
    -------
    Placement
        Ties go to the lowest index.
    """
    count = as_count(n_candidates, "n_candidates", minimum=1)
    chosen_k = _k(k, count)
    all_names = _names(names, count)
    chosen: list[int] = []
    criterion: list[float] = []
    for _ in range(chosen_k):
        best, best_value = -1, -np.inf
        for candidate in range(count):
            if candidate in chosen:
                continue
            value = score([*chosen, candidate])
            if value > best_value:
                best, best_value = candidate, value
        chosen.append(best)
        criterion.append(float(best_value))
    return Placement(
        indices=tuple(chosen),
        criterion=tuple(criterion),
        method=PlacementMethod.GREEDY,
        names=tuple(all_names[i] for i in chosen),
    )


def uniform_layout(n_candidates: int, k: int) -> tuple[int, ...]:
    """Spread k candidates evenly over the candidate set: the uniform layout to beat.

    Parameters
    ----------
    n_candidates, k : int
        Candidates, and how many to take (1 to ``n_candidates``).

    Returns
    -------
    tuple of int
        ``floor((i + 1/2) n / k)`` for ``i = 0 .. k - 1``: distinct and increasing.
    """
    count = as_count(n_candidates, "n_candidates", minimum=1)
    chosen = _k(k, count)
    return tuple(math.floor((i + 0.5) * count / chosen) for i in range(chosen))
