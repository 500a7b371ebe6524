"""State propagation ``x[k+1] = A x[k] + forcing[k]`` by modal scans, robust to defective ``A``.

:func:`propagate` diagonalises ``A`` and runs one scalar recursion per pole
(:func:`~fusevib.core.recursion.first_order_scan`); the groups of states that a defective or
nearly defective ``A`` couples (a rigid-body mode's double pole at 1, repeated filter poles)
go through the matrix recursion (:func:`~fusevib.core.recursion.linear_scan`) instead.
:class:`OutputPropagator` and :func:`propagate_outputs` give the outputs ``C x`` without
keeping the whole state history.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.recursion import first_order_scan, linear_scan

#: Above this eigenvector condition number the modal recursion is not trusted.
MODAL_CONDITION_LIMIT = 1e8


def _modal_propagate(A: np.ndarray, forcing: np.ndarray, x0: np.ndarray) -> np.ndarray | None:
    """Return the modal scan, or None when ``A``'s eigenvectors are too ill-conditioned to trust."""
    eigenvalues, V = np.linalg.eig(A)
    if np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
        return None
    W = np.linalg.inv(V).T  # modal coordinates xi = x @ W
    # A real forcing: two real products instead of promoting the (N, n) forcing to complex.
    modal_forcing = (
        forcing @ W if np.iscomplexobj(forcing) else forcing @ W.real + 1j * (forcing @ W.imag)
    )
    xi = first_order_scan(eigenvalues, modal_forcing, x0 @ W)
    states: np.ndarray = xi.real @ V.T.real - xi.imag @ V.T.imag
    return states


def _conditioned(A: np.ndarray) -> bool:
    V = np.linalg.eig(A)[1]
    return bool(np.linalg.cond(V) <= MODAL_CONDITION_LIMIT)


def _split_defective(A: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """States safe for the modal scan (one index array) and the defective groups, of a defective ``A``.

    The groups are the sets of states ``A`` does not couple (in a modal model: one per mode).
    A group whose own eigenvectors are ill-conditioned is defective; the others are scanned
    together unless that brings back the ill-conditioning (shared repeated poles), in which
    case every group is treated on its own.
    """
    from scipy.sparse.csgraph import connected_components

    n_groups, labels = connected_components(np.abs(A) + np.abs(A.T) > 0.0, directed=False)
    groups = [np.flatnonzero(labels == g) for g in range(n_groups)]
    if n_groups == 1:
        return np.zeros(0, dtype=int), groups
    conditioned = [_conditioned(A[np.ix_(g, g)]) for g in groups]
    regular = [g for g, ok in zip(groups, conditioned, strict=True) if ok]
    defective = [g for g, ok in zip(groups, conditioned, strict=True) if not ok]
    index = np.concatenate(regular) if regular else np.zeros(0, dtype=int)
    if index.size and not _conditioned(A[np.ix_(index, index)]):
        return np.zeros(0, dtype=int), groups
    return index, defective


def propagate(A: np.ndarray, forcing: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
    """States of ``x[k+1] = A x[k] + forcing[k]`` for ``k = 0 .. N-1``.

    By the modal scan (:func:`first_order_scan` on the eigenvalues of ``A``). When ``A`` is
    defective or nearly so (eigenvector condition number above ``MODAL_CONDITION_LIMIT``: a
    rigid-body mode's double pole at 1, repeated filter poles), the groups of states ``A``
    does not couple are taken apart; the well-conditioned groups still go through the modal
    scan together, and only the defective ones through the matrix-power :func:`linear_scan`.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix.
    forcing : ndarray, shape (N, n)
        Per-sample input to the states (``B u[k]`` or ``B u[k] + K y[k]``).
    x0 : ndarray, shape (n,), optional
        Initial state; zero by default.

    Returns
    -------
    ndarray, shape (N, n)
        ``x[0] = x0``, ``x[1]``, ..., ``x[N-1]``.
    """
    n = A.shape[0]
    x0 = np.zeros(n) if x0 is None else x0
    if n == 0:
        return np.zeros((forcing.shape[0], 0))
    states = _modal_propagate(A, forcing, x0)
    if states is not None:
        return states
    regular, defective = _split_defective(A)
    out = np.empty((forcing.shape[0], n))
    for group in defective:
        out[:, group] = linear_scan(A[np.ix_(group, group)], forcing[:, group], x0[group])
    if regular.size:
        part = _modal_propagate(A[np.ix_(regular, regular)], forcing[:, regular], x0[regular])
        assert part is not None  # _split_defective checked it
        out[:, regular] = part
    return out


def equal_length_batches(records: Sequence[np.ndarray], size: int) -> Iterator[list[int]]:
    """Yield the indices of ``records`` in batches of equal length (samples), ``size`` at most.

    Records of one length can be stacked and run together; the batch size bounds the copy.

    Parameters
    ----------
    records : sequence of ndarray, each (N_k, ...)
        Time-first records.
    size : int
        Largest batch.

    Yields
    ------
    list of int
        Indices into ``records``, in their order within each length.
    """
    by_length: dict[int, list[int]] = {}
    for k, record in enumerate(records):
        by_length.setdefault(record.shape[0], []).append(k)
    for members in by_length.values():
        for first in range(0, len(members), size):
            yield members[first : first + size]


@dataclass(frozen=True, eq=False)
class _ModalPart:
    """The modal scan of a well-conditioned (sub)system, one pole of each conjugate pair."""

    poles: np.ndarray  # (r,) complex
    inputs: np.ndarray  # (r, m) complex: modal input matrix
    outputs: np.ndarray  # (p, r) complex, conjugate pairs counted twice
    initial: np.ndarray  # (r, n_sub) complex: modal coordinates from the sub-state
    index: np.ndarray  # the states of the subsystem

    @classmethod
    def prepare(
        cls, A: np.ndarray, G: np.ndarray, C: np.ndarray, index: np.ndarray
    ) -> _ModalPart | None:
        eigenvalues, V = np.linalg.eig(A)
        if np.linalg.cond(V) > MODAL_CONDITION_LIMIT:
            return None
        W = np.linalg.inv(V)  # xi = W x
        # A, G, C are real: the modal coordinates of a conjugate pair are conjugate, so one of
        # them is scanned and counted twice (its real part), a real pole once.
        kept = eigenvalues.imag >= 0.0
        weight = np.where(eigenvalues.imag > 0.0, 2.0, 1.0)[kept]
        return cls(
            poles=eigenvalues[kept],
            inputs=(W @ G)[kept],
            outputs=(C @ V)[:, kept] * weight,
            initial=W[kept],
            index=index,
        )

    def apply(self, records: list[np.ndarray], x0s: list[np.ndarray]) -> list[np.ndarray]:
        """Return the outputs of each record (same length), all scanned together as extra channels."""
        r = self.poles.size
        forcing = np.hstack(
            [u @ self.inputs.T.real + 1j * (u @ self.inputs.T.imag) for u in records]
        )
        start = np.concatenate([self.initial @ x0[self.index] for x0 in x0s])
        xi = first_order_scan(np.tile(self.poles, len(records)), forcing, start)
        out = []
        for k in range(len(records)):
            part = xi[:, k * r : (k + 1) * r]
            out.append(part.real @ self.outputs.T.real - part.imag @ self.outputs.T.imag)
        return out


@dataclass(frozen=True, eq=False)
class OutputPropagator:
    """``C x[k]`` for ``x[k+1] = A x[k] + G u[k]``, prepared once for many input records.

    The eigen-decomposition (and, for a defective ``A``, the split into uncoupled groups, see
    :func:`propagate`) is done once; each call then costs only the scans. Records of equal
    length are scanned together, as extra channels of one blocked scan, ``chunk`` at a time.
    """

    modal: _ModalPart | None
    defective: tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], ...]
    n_states: int
    n_outputs: int

    @classmethod
    def prepare(cls, A: np.ndarray, G: np.ndarray, C: np.ndarray) -> OutputPropagator:
        """For real ``A`` (n, n), ``G`` (n, m), ``C`` (p, n)."""
        n = A.shape[0]
        everything = np.arange(n)
        modal = _ModalPart.prepare(A, G, C, everything) if n else None
        groups: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        if n and modal is None:
            regular, defective = _split_defective(A)
            for g in defective:
                groups.append((A[np.ix_(g, g)], G[g], C[:, g], g))
            if regular.size:
                sub = A[np.ix_(regular, regular)]
                modal = _ModalPart.prepare(sub, G[regular], C[:, regular], regular)
                assert modal is not None  # _split_defective checked it
        return cls(modal=modal, defective=tuple(groups), n_states=n, n_outputs=C.shape[0])

    def __call__(self, inputs: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        """Return the outputs (N, p) of one record of inputs (N, m) from ``x0`` (zero by default)."""
        return self.many([inputs], None if x0 is None else [x0])[0]

    def many(
        self, records: list[np.ndarray], x0s: list[np.ndarray] | None = None, *, chunk: int = 16
    ) -> list[np.ndarray]:
        """Return the outputs of several records of inputs, each (N_k, m); those of equal length together."""
        starts = x0s if x0s is not None else [np.zeros(self.n_states)] * len(records)
        out: list[np.ndarray] = [np.zeros((u.shape[0], self.n_outputs)) for u in records]
        for A, G, C, g in self.defective:
            for k, (u, x0) in enumerate(zip(records, starts, strict=True)):
                out[k] += linear_scan(A, u @ G.T, x0[g]) @ C.T
        if self.modal is not None:
            for batch in equal_length_batches(records, chunk):
                parts = self.modal.apply([records[k] for k in batch], [starts[k] for k in batch])
                for k, part in zip(batch, parts, strict=True):
                    out[k] += part
        return out


def propagate_outputs(
    A: np.ndarray,
    inputs: np.ndarray,
    G: np.ndarray,
    C: np.ndarray,
    x0: np.ndarray | None = None,
) -> np.ndarray:
    """``C x[k]`` for ``x[k+1] = A x[k] + G inputs[k]``, without forming the states.

    For a real system with few outputs and inputs this is several times cheaper than
    :func:`propagate` followed by ``@ C.T``: the inputs enter the modal coordinates directly,
    only one pole of each conjugate pair is scanned, and the outputs are read from the modal
    coordinates. A defective ``A`` is split as in :func:`propagate`. For many records of the
    same system, prepare an :class:`OutputPropagator` once.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Real state matrix.
    inputs : ndarray, shape (N, m)
        Real inputs; ``G inputs[k]`` drives the states.
    G : ndarray, shape (n, m)
        Real input matrix.
    C : ndarray, shape (p, n)
        Real output matrix.
    x0 : ndarray, shape (n,), optional
        Initial state; zero by default.

    Returns
    -------
    ndarray, shape (N, p)
        ``C x[0]``, ..., ``C x[N-1]``.
    """
    if A.shape[0] == 0:
        return np.zeros((inputs.shape[0], C.shape[0]))
    return OutputPropagator.prepare(A, G, C)(inputs, x0)
