"""The campaign kernel: a block-diagonal modal recursion run over many records at once.

A modal model's states come in uncoupled pairs (a mode's ``q`` and ``dq``), so its exact
discretisation ``x[k+1] = Phi x[k] + g[k]`` is block-diagonal with real 2 x 2 blocks (lone
states are paired into diagonal blocks). :class:`ModalRecursion` keeps ``Phi`` in that form,
without any eigen-decomposition: no eigenvector conditioning, so repeated, near-zero and zero
frequencies (a free rigid-body mode's double pole at 1) are exact to rounding. It runs a stack
of records ``(n_records, n_samples, n_inputs)`` in time blocks of :data:`BLOCK_SAMPLES` samples
and passes of :data:`RECORDS_PER_PASS` records:

1. the forcing of a whole time block by one matrix product (GEMM) of the inputs with the
   input matrix. When the input reaches each block through one state (``B``'s rows
   ``[0; b_r]``: every structural modal model) it is one modal force per mode, ``f = u b^T``,
   scaled per state by the hold's integrals: half the products of ``u Gamma^T``;
2. the recursion, one sample at a time, vectorised across records and blocks: four
   elementwise operations on the ``(2, n_records, n_blocks)`` state array per sample;
3. the outputs of the whole time block by one GEMM with the columns of ``C`` that are not
   zero (a displacement output reads only the ``q`` half), and the direct term by another
   when ``D`` is not zero.

Cost per record and sample (:meth:`ModalRecursion.flops_per_sample`), with ``m`` inputs,
``n_b`` blocks, ``k`` forcing channels (``n_b`` with one modal force per mode; otherwise
``2 n_b``, or ``4 n_b`` with the first-order hold), ``n_c`` state columns read by ``C`` and
``p`` outputs::

    2 m k  +  2 n_b (6 n_b with FOH)  +  8 n_b  +  2 p n_c  (+ 2 p m with a direct term)

flops: the forcing GEMM, the scaling of the modal forces (one modal force per mode only),
the recursion, the outputs GEMM. For the 40-mode aircraft (60 nodal loads in, 6 fuselage
DOF and 60 patch voltages out, ZOH) that is ``4800 + 80 + 320 + 5280 = 10,480`` flops.
Memory: the outputs, ``8 p`` bytes per record and sample, and one pass's work arrays
(:meth:`ModalRecursion.work_bytes`, 16 MiB for that model), checked by
:func:`fusevib.core.memory.check_memory` before anything is allocated. The recursion's four
elementwise passes per sample are memory-bound numpy calls; the two GEMMs run at BLAS speed.

A model whose state matrix couples more than two states is not in this form: use
:func:`fusevib.core.propagation.propagate` (:func:`fusevib.analysis.transient.simulate_many`
chooses by itself).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.memory import check_memory
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import ArrayInput, FloatArray, as_scalar

#: Samples per time block: the forcing and the outputs of a block are one product each.
BLOCK_SAMPLES = 64
#: Records per pass: the per-sample state array (2, records, blocks) stays in the cache.
RECORDS_PER_PASS = 128

IntArray = NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class BlockStructure:
    """The states of a block-diagonal matrix, paired into blocks of two.

    Attributes
    ----------
    first, second : ndarray of int, shape (n_blocks,)
        The two states of each block. ``second`` is ``n_states`` (one dummy state, always
        zero) where a lone state has no partner; two lone states share a diagonal block.
    n_states : int
        States of the matrix (without the dummy).
    """

    first: IntArray
    second: IntArray
    n_states: int

    @property
    def n_blocks(self) -> int:
        """Number of 2 x 2 blocks."""
        return int(self.first.size)


def block_structure(A: FloatArray) -> BlockStructure | None:
    """Pair the states of ``A`` into uncoupled blocks of at most two; None if ``A`` couples more.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Continuous or discrete state matrix.

    Returns
    -------
    BlockStructure or None
        Blocks in the order of their first state; None when a state is coupled (by a
        non-zero entry of ``A``, either way) to a group of more than two.
    """
    from scipy.sparse.csgraph import connected_components

    n = A.shape[0]
    if n == 0:
        empty = np.zeros(0, dtype=np.intp)
        return BlockStructure(first=empty, second=empty.copy(), n_states=0)
    _, labels = connected_components((A != 0.0) | (A.T != 0.0), directed=False)
    groups: dict[int, list[int]] = {}
    for state, label in enumerate(labels.tolist()):
        groups.setdefault(label, []).append(state)
    if any(len(members) > 2 for members in groups.values()):
        return None
    pairs = [(g[0], g[1]) for g in groups.values() if len(g) == 2]
    lone = [g[0] for g in groups.values() if len(g) == 1] + [n]  # n: the dummy
    pairs += list(zip(lone[0::2], lone[1::2], strict=False))
    pairs.sort()
    return BlockStructure(
        first=np.array([a for a, _ in pairs], dtype=np.intp),
        second=np.array([b for _, b in pairs], dtype=np.intp),
        n_states=n,
    )


def _padded(matrix: FloatArray, axis: int) -> FloatArray:
    """``matrix`` with one zero row (``axis=0``) or column (``axis=1``) for the dummy state."""
    widths = [(0, 0), (0, 0)]
    widths[axis] = (0, 1)
    padded: FloatArray = np.pad(matrix, widths)
    return padded


@dataclass(frozen=True, eq=False)
class ModalRecursion:
    """A block-diagonal modal recursion run over many records at once (the campaign kernel).

    ``x[k+1] = Phi x[k] + g[k]``, ``y = C x + D u``, ``Phi`` block-diagonal in 2 x 2 blocks.
    Build it with :meth:`from_continuous` (exact ZOH or FOH discretisation, block by block)
    or :meth:`from_discrete`, then :meth:`run` stacks of records. See the module docstring
    for the method and its cost.
    """

    blocks: BlockStructure
    diagonal: FloatArray  # (2, 1, n_blocks): Phi[a, a], Phi[b, b]
    off_diagonal: FloatArray  # (2, 1, n_blocks): Phi[a, b], Phi[b, a]
    forcing: FloatArray  # (k, n_inputs): f = u @ forcing.T
    weights: FloatArray | None  # (2, 2, n_blocks): [hold sample, state, block], one force/mode
    first_order: bool
    read_first: FloatArray | None  # (n_outputs, n_blocks), None when C does not read it
    read_second: FloatArray | None
    direct: FloatArray | None  # (n_outputs, n_inputs), None when D is zero
    n_inputs: int
    n_outputs: int

    @classmethod
    def from_continuous(
        cls, model: StateSpaceModel, dt: float, first_order: bool = False
    ) -> ModalRecursion:
        """Discretise a continuous block-diagonal model exactly, block by block (Van Loan).

        Parameters
        ----------
        model : StateSpaceModel
            Continuous model whose ``A`` couples states in pairs at most (a modal model).
        dt : float
            Sample time (s).
        first_order : bool, default False
            The input linear between samples (first-order hold) instead of held (ZOH).

        Returns
        -------
        ModalRecursion
        """
        if model.is_discrete:
            raise ValidationError(f"model: expected a continuous-time model, got dt = {model.dt} s")
        step = as_scalar(dt, "dt", positive=True, unit="s")
        blocks = _structure(model)
        A = _padded(_padded(model.A, 0), 1)
        a, b = blocks.first, blocks.second
        big = np.zeros((blocks.n_blocks, 6, 6))
        for s, row in enumerate((a, b)):
            for t, column in enumerate((a, b)):
                big[:, s, t] = A[row, column]
        big[:, 0:2, 2:4] = np.eye(2)
        big[:, 2:4, 4:6] = np.eye(2)
        E = scipy.linalg.expm(big * step)
        hold0 = E[:, :2, 2:4]  # Gamma0 = hold0 B per block
        hold1 = E[:, :2, 4:6] / step if first_order else None
        return cls._assemble(model, blocks, E[:, :2, :2], hold0, hold1)

    @classmethod
    def from_discrete(cls, model: StateSpaceModel) -> ModalRecursion:
        """Run a discrete block-diagonal model as it is (``x[k+1] = A x[k] + B u[k]``).

        Parameters
        ----------
        model : StateSpaceModel
            Discrete model whose ``A`` couples states in pairs at most.

        Returns
        -------
        ModalRecursion
        """
        if not model.is_discrete:
            raise ValidationError("model: expected a discrete-time model (dt set), got continuous")
        blocks = _structure(model)
        A = _padded(_padded(model.A, 0), 1)
        Phi = np.empty((blocks.n_blocks, 2, 2))
        for s, row in enumerate((blocks.first, blocks.second)):
            for t, column in enumerate((blocks.first, blocks.second)):
                Phi[:, s, t] = A[row, column]
        hold0 = np.broadcast_to(np.eye(2), (blocks.n_blocks, 2, 2))
        return cls._assemble(model, blocks, Phi, hold0, None)

    @classmethod
    def _assemble(
        cls,
        model: StateSpaceModel,
        blocks: BlockStructure,
        Phi: FloatArray,
        hold0: FloatArray,
        hold1: FloatArray | None,
    ) -> ModalRecursion:
        """Build the kernel from the blocks of ``Phi`` and the hold's integrals (n_blocks, 2, 2)."""
        a, b = blocks.first, blocks.second
        B = _padded(model.B, 0)
        rows = np.stack([B[a], B[b]], axis=1)  # (n_blocks, 2, m)
        zero = ~np.any(rows != 0.0, axis=2)  # (n_blocks, 2): a row of B that is exactly zero
        weights: FloatArray | None = None
        if np.all(zero.any(axis=1)):  # one modal force per block: Gamma = hold[:, :, j] b
            j = np.where(zero[:, 1], 0, 1)  # the row that carries the force
            index = np.arange(blocks.n_blocks)
            forcing = rows[index, j]
            h0 = hold0[index, :, j].T  # (2, n_blocks)
            h1 = np.zeros_like(h0) if hold1 is None else hold1[index, :, j].T
            weights = np.stack([h0 - h1, h1])
        else:  # any input pattern: the rows of Gamma0 - Gamma1 (and Gamma1), states a then b
            g0 = np.einsum("bst,btm->sbm", hold0, rows)
            g1 = None if hold1 is None else np.einsum("bst,btm->sbm", hold1, rows)
            parts = [g0 if g1 is None else g0 - g1] + ([] if g1 is None else [g1])
            forcing = np.concatenate([p.reshape(-1, B.shape[1]) for p in parts])
        C = _padded(model.C, 1)
        read_first, read_second = C[:, a], C[:, b]
        return cls(
            blocks=blocks,
            diagonal=np.stack([Phi[:, 0, 0], Phi[:, 1, 1]])[:, None, :].copy(),
            off_diagonal=np.stack([Phi[:, 0, 1], Phi[:, 1, 0]])[:, None, :].copy(),
            forcing=np.ascontiguousarray(forcing),
            weights=weights,
            first_order=hold1 is not None,
            read_first=read_first if np.any(read_first != 0.0) else None,
            read_second=read_second if np.any(read_second != 0.0) else None,
            direct=model.D.copy() if np.any(model.D != 0.0) else None,
            n_inputs=model.n_inputs,
            n_outputs=model.n_outputs,
        )

    # ------------------------------------------------------------ cost
    def flops_per_sample(self) -> int:
        """Floating-point operations per record and sample (see the module docstring)."""
        m, p, n_b = self.n_inputs, self.n_outputs, self.blocks.n_blocks
        read = sum(r is not None for r in (self.read_first, self.read_second)) * n_b
        scale = (3 if self.first_order else 1) * 2 * n_b if self.weights is not None else 0
        direct = 2 * p * m if self.direct is not None else 0
        return int(2 * m * self.forcing.shape[0] + scale + 8 * n_b + 2 * p * read + direct)

    def work_bytes(self, n_records: int) -> int:
        """Bytes of one pass's work arrays for ``n_records`` records (at most a pass's)."""
        r = min(n_records, RECORDS_PER_PASS)
        per_sample = 2 * self.blocks.n_blocks + self.forcing.shape[0] + 2 * self.n_outputs
        return int(8 * r * (BLOCK_SAMPLES + 1) * per_sample)

    # ------------------------------------------------------------ running
    def run(self, inputs: ArrayInput, x0: ArrayInput | None = None) -> FloatArray:
        """Return the outputs of a stack of records, each from its own initial state.

        Parameters
        ----------
        inputs : array_like, shape (n_records, n_samples, n_inputs)
            Input records of equal length, time along the second axis.
        x0 : array_like, shape (n_records, n_states), optional
            Initial states; rest by default.

        Returns
        -------
        ndarray, shape (n_records, n_samples, n_outputs)
            ``y[r, k] = C x_r[k] + D u_r[k]``.
        """
        u = np.asarray(inputs, dtype=float)
        n = self.blocks.n_states
        if u.ndim != 3 or u.shape[2] != self.n_inputs or u.shape[1] < 1:
            raise ValidationError(
                f"inputs: expected shape (n_records, n_samples >= 1, {self.n_inputs}), "
                f"got {u.shape}"
            )
        n_records, n_samples, _ = u.shape
        if x0 is None:
            starts = np.zeros((n_records, n + 1))
        else:
            given = np.asarray(x0, dtype=float)
            if given.shape != (n_records, n):
                raise ValidationError(
                    f"x0: expected shape ({n_records}, {n}) (records, states), got {given.shape}"
                )
            starts = _padded(given, 1)
        check_memory(
            8.0 * n_records * n_samples * self.n_outputs + self.work_bytes(n_records),
            f"inputs: the outputs of {n_records} records of {n_samples} samples and "
            f"{self.n_outputs} outputs",
            advice="fewer records per call",
        )
        out = np.empty((n_records, n_samples, self.n_outputs))
        with np.errstate(over="ignore", invalid="ignore"):
            for r0 in range(0, n_records, RECORDS_PER_PASS):
                r1 = min(r0 + RECORDS_PER_PASS, n_records)
                self._pass(u[r0:r1], starts[r0:r1], out[r0:r1])
        if not np.isfinite(out).all():
            raise ModelError(
                "model: the response overflows (an unstable block, or inputs or x0 too large)"
            )
        return out

    def _pass(self, u: FloatArray, starts: FloatArray, out: FloatArray) -> None:
        """Run one pass of records through every time block, writing ``out``.

        Everything inside a time block is time-major, ``(samples, records, ...)``: the
        forcing comes out of its GEMM in that layout, each sample's states are contiguous,
        and the outputs' GEMM writes straight into the record-major ``out``.
        """
        n_records, n_samples, _ = u.shape
        n_b = self.blocks.n_blocks
        S = np.empty((2, BLOCK_SAMPLES + 1, n_records, n_b))
        S[0, 0] = starts[:, self.blocks.first]
        S[1, 0] = starts[:, self.blocks.second]
        work = np.empty((2, n_records, n_b))
        diagonal, off = self.diagonal, self.off_diagonal
        reads = [
            (h, r.T.copy())
            for h, r in enumerate((self.read_first, self.read_second))
            if r is not None
        ]
        for t0 in range(0, n_samples, BLOCK_SAMPLES):
            count = min(BLOCK_SAMPLES, n_samples - t0)
            self._force(u, t0, count, S)
            for i in range(1, count + 1):
                previous, current = S[:, i - 1], S[:, i]
                np.multiply(previous, diagonal, out=work)
                current += work
                np.multiply(previous[::-1], off, out=work)
                current += work
            target = out[:, t0 : t0 + count].transpose(1, 0, 2)  # (samples, records, p)
            if not reads:
                target[...] = 0.0
            for j, (half, read) in enumerate(reads):
                if j == 0:
                    np.matmul(S[half, :count], read, out=target)
                else:
                    target += np.matmul(S[half, :count], read)
            if self.direct is not None:
                target += np.matmul(u[:, t0 : t0 + count].transpose(1, 0, 2), self.direct.T)
            S[:, 0] = S[:, count]

    def _force(self, u: FloatArray, t0: int, count: int, S: FloatArray) -> None:
        """Write ``g[t0 .. t0 + count - 1]`` into ``S[:, 1 .. count]``."""
        n_records, n_samples, _ = u.shape
        n_b = self.blocks.n_blocks
        stop = t0 + count + (1 if self.first_order else 0)
        window = u[:, t0 : min(stop, n_samples)].transpose(1, 0, 2)  # (samples, records, m)
        if window.shape[0] < stop - t0:  # the last u[k + 1] only feeds x[n_samples]: any value
            window = np.concatenate([window, window[-1:]])
        f = np.matmul(window, self.forcing.T)  # (samples, records, k), one GEMM per sample
        target = S[:, 1 : count + 1]
        if self.weights is not None:
            np.multiply(f[None, :count], self.weights[0][:, None, None, :], out=target)
            if self.first_order:
                target += f[None, 1:] * self.weights[1][:, None, None, :]
            return
        parts = f.reshape(f.shape[0], n_records, -1, 2, n_b)  # (samples, records, j, s, b)
        target[...] = parts[:count, :, 0].transpose(2, 0, 1, 3)
        if self.first_order:
            target += parts[1:, :, 1].transpose(2, 0, 1, 3)


def _structure(model: StateSpaceModel) -> BlockStructure:
    """Return the model's blocks, or raise an error saying it is not in modal (block-diagonal) form."""
    blocks = block_structure(model.A)
    if blocks is None:
        raise ModelError(
            "model: its state matrix couples more than two states, so it is not in modal "
            "(2 x 2 block-diagonal) form; simulate it with fusevib.simulate"
        )
    return blocks
