"""Steps 1-2 of subspace identification: horizons, the LQ factor, the weighted projection.

With the rows of the block-Hankel data matrix ordered ``[U_f; W_p; Y_f]`` (``W_p = [U_p;
Y_p]``) and ``H = L Q`` (:mod:`fusevib.identification.lq`)::

    [U_f]   [L11  0    0  ] [Q1]
    [W_p] = [L21  L22  0  ] [Q2]
    [Y_f]   [L31  L32  L33] [Q3]

the part of ``Y_f`` orthogonal to ``U_f`` and explained by ``W_p`` is ``L32 Q2``. That holds
when ``L11`` and ``L22`` are non-singular. Real inputs often are not so kind: a periodic
multisine of ``l`` lines spans only ``2 l`` directions of ``U_f``, and a strongly coloured
input leaves directions of amplitude ``1e-9`` of the largest. The projection here is
therefore rank-revealing (as in Verhaegen and Verdult, *Filtering and System Identification*,
2007, sec. 9.6, with SVDs in place of the inverses):

1. ``L11 = U1 S1 V1^T``; the directions of ``V1`` whose singular value is below the noise
   floor (:data:`RANK_TOLERANCE` of the largest) are not in the row space of ``U_f``, so
   ``W_p``'s and ``Y_f``'s components along them belong to the part orthogonal to ``U_f``:
   ``W' = [L21 V1_0, L22]``, ``Y' = [L31 V1_0, L32]``.
2. ``W' = U2 S2 V2^T`` with the same floor; ``L32' = Y' V2_r`` is the projection, and the
   oblique projection is ``O = M W_p`` with ``M = Y' V2_r S2_r^-1 U2_r^T``.

With full-rank blocks both steps reduce to the triangular formulas, which are used directly.
The floor is a noise level, not round-off: data from a 24-bit converter resolve ``2^-24`` of
full scale, and nothing below that is signal (for simulated data without noise, round-off of
the factorisation is the floor, whichever is larger).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray
from fusevib.identification.experiments import Experiments
from fusevib.identification.hankel import GramBank, check_enough_samples, check_gram_memory
from fusevib.identification.horizon import arx_aic_order
from fusevib.identification.lq import Factorisation, lq_factor, ordered_rows
from fusevib.identification.subspace import SubspaceMethod

#: The largest Hankel Gram (rows) the automatic horizon allows (20 MB, a tenth of a second to factor).
MAX_AUTO_GRAM_ROWS = 1600
#: The largest past horizon the automatic choice considers.
MAX_AUTO_HORIZON = 50

#: Singular values below this fraction of a block's largest are noise (see the module text):
#: the resolution of a 24-bit converter.
RANK_TOLERANCE = 2.0**-24


def _auto_cap(data: Experiments) -> int:
    """Largest past horizon the automatic choice considers (Gram size and record length)."""
    c = data.n_inputs + data.n_outputs
    cap = max(2, min(MAX_AUTO_HORIZON, MAX_AUTO_GRAM_ROWS // (2 * c)))
    shortest = min(data.n_samples)
    return max(2, min(cap, (shortest - 1) // (4 * c) if shortest > 8 * c else 2))


def choose_horizon(
    data: Experiments,
    max_order: int,
    *,
    feedthrough: bool,
    bank: GramBank | None = None,
    given_order: int | None = None,
) -> tuple[int, int, FloatArray | None]:
    """Past and future horizons: the ARX-AIC order, and at least what the states need.

    The order is bounded by the rank of ``L32``, whose ``future * n_outputs`` rows must exceed
    ``max_order``; a ``given_order`` (one the user chose, not searched for) also needs
    ``past * (n_inputs + n_outputs)`` columns above it. An automatic order is counted among
    the singular values the horizons give, so it never exceeds that rank.

    Parameters
    ----------
    data : Experiments
        Scaled records.
    max_order : int
        Largest order the horizons must allow.
    feedthrough : bool
        The ARX models have a direct term.
    bank : GramBank, optional
        Grams to share with the subspace step.
    given_order : int, optional
        An order the user chose.

    Returns
    -------
    past, future : int
        Horizons (samples).
    aic : ndarray or None
        AIC of each ARX order.
    """
    order, aic = arx_aic_order(data, _auto_cap(data), feedthrough=feedthrough, bank=bank)
    needed = math.ceil((max_order + 1) / data.n_outputs)
    future = max(order, needed, 2)
    past = max(order, 2)
    if given_order is not None:
        past = max(past, math.ceil((given_order + 1) / (data.n_inputs + data.n_outputs)))
    return past, future, aic


def _inverse_sqrt(matrix: FloatArray) -> tuple[FloatArray, FloatArray]:
    values, vectors = np.linalg.eigh(matrix)
    values = np.clip(values, values.max() * 1e-12, None)
    root = (vectors * np.sqrt(values)) @ vectors.T
    inv_root = (vectors / np.sqrt(values)) @ vectors.T
    return inv_root, root


@dataclass(frozen=True)
class Projection:
    """The subspace step's factorisation, reusable for every candidate order.

    Attributes
    ----------
    U, singular_values : ndarray
        Left singular vectors and singular values of the weighted projection.
    weight_back : ndarray or None
        ``W1^-1`` (CVA), applied to ``U`` to obtain ``Gamma``.
    canonical_correlations : ndarray
        CVA singular values, whatever the method.
    state_map : ndarray, shape (future * n_outputs, rows of W_p)
        ``M``: the oblique projection is ``state_map @ W_p``.
    past, future : int
        Horizons (block rows).
    arx_aic : ndarray or None
        AIC of each ARX order, when the horizon was chosen automatically.
    n_columns : int
        Columns of the Hankel matrix.
    factorisation : Factorisation
        How the LQ factor was computed.
    input_rank, past_rank : int
        Numerical ranks of ``U_f`` and of ``W_p`` orthogonal to it, at :data:`RANK_TOLERANCE`.
    past_input_rank : int
        Numerical rank of ``U_p`` orthogonal to ``U_f``: the directions that carry the state
        from the past inputs.
    input_rows : int
        Rows of ``[U_f; U_p]``. When ``input_rank + past_input_rank`` is below it the inputs
        are rank-deficient (periodic, or coloured below the noise floor) and an order above
        ``past_input_rank`` cannot be realised (:attr:`order_limit`).
    """

    U: FloatArray
    singular_values: FloatArray
    weight_back: FloatArray | None
    canonical_correlations: FloatArray
    state_map: FloatArray
    past: int
    future: int
    arx_aic: FloatArray | None
    n_columns: int
    factorisation: Factorisation = Factorisation.GRAM_CHOLESKY
    input_rank: int = 0
    past_rank: int = 0
    past_input_rank: int = 0
    input_rows: int = 0

    @property
    def input_limited(self) -> bool:
        """The inputs are rank-deficient, so their rank bounds the order."""
        return self.input_rank + self.past_input_rank < self.input_rows

    @property
    def max_order(self) -> int:
        """Largest order this projection can realise."""
        p = int(self.U.shape[0]) // self.future
        rank = int(self.U.shape[1])
        limit = self.past_input_rank if self.input_limited else rank
        return max(0, min(self.future * p - 1, rank, limit))


def _floor(L: FloatArray) -> float:
    """Singular values at or below this are noise: the rank tolerance or round-off.

    Relative to the largest row of the data matrix (about 1: the channels have unit RMS),
    not to a block's own largest singular value, so a block that holds only round-off is
    seen as empty.
    """
    reference = float(np.sqrt(np.max(np.einsum("ij,ij->i", L, L))))
    return reference * max(RANK_TOLERANCE, int(L.shape[0]) * float(np.finfo(float).eps))


def _full_rank(diag: FloatArray, floor: float) -> bool:
    """Tell whether a triangular block's diagonal is safely above the noise floor."""
    return bool(diag.size == 0 or diag.min() > 1e3 * floor)


@dataclass(frozen=True)
class _Blocks:
    """``L32`` (in some orthonormal coordinates), the residual ``L33 L33^T``, and ``M``."""

    L32: FloatArray
    residual: FloatArray
    state_map: FloatArray
    input_rank: int
    past_rank: int
    past_input_rank: int


def _rank(matrix: FloatArray, floor: float) -> int:
    return int(np.sum(np.linalg.svd(matrix, compute_uv=False) > floor))


def _check_dependent_inputs(L: FloatArray, m: int) -> None:
    """Refuse inputs of which one is, at every instant, a combination of the others.

    Then no data determine their separate columns of ``B`` and ``D``, whatever the path. The
    first ``m`` rows of the factor are the inputs at one instant; a diagonal entry at the
    noise floor means that input adds nothing to the ones before it.
    """
    floor = _floor(L)
    diag = np.diag(L)[:m]
    dependent = np.flatnonzero(diag <= floor)
    if dependent.size:
        raise ValidationError(
            "data: the data matrix is singular: the inputs are not persistently exciting "
            f"(input column {dependent[0] + 1} is a combination of the others at every instant)"
        )


def _split_blocks(L: FloatArray, rf: int, rp: int, rpu: int) -> _Blocks:
    """Return the projection blocks from the LQ factor, rank-revealing where one is singular.

    ``rf``, ``rp`` and ``rpu`` are the rows of ``U_f``, ``W_p`` and ``U_p`` (the first rows
    of ``W_p``).
    """
    L11 = L[:rf, :rf]
    L21, L22 = L[rf : rf + rp, :rf], L[rf : rf + rp, rf : rf + rp]
    L31, L32, L33 = L[rf + rp :, :rf], L[rf + rp :, rf : rf + rp], L[rf + rp :, rf + rp :]
    floor = _floor(L)
    if _full_rank(np.diag(L11), floor) and _full_rank(np.diag(L22), floor):
        state_map = scipy.linalg.solve_triangular(L22.T, L32.T, lower=False).T
        return _Blocks(L32, L33 @ L33.T, state_map, rf, rp, rpu)
    _, s1, v1t = np.linalg.svd(L11)
    input_rank = int(np.sum(s1 > floor))
    outside = v1t[input_rank:].T  # directions not in the row space of U_f
    w_perp = np.hstack([L21 @ outside, L22])
    y_perp = np.hstack([L31 @ outside, L32])
    u2, s2, v2t = np.linalg.svd(w_perp, full_matrices=False)
    past_rank = int(np.sum(s2 > floor))
    if past_rank == 0:
        raise ValidationError(
            "data: the past inputs and outputs carry nothing that the future inputs do not: "
            "there is no dynamics to identify"
        )
    kept = v2t[:past_rank].T
    projected = y_perp @ kept
    residual = y_perp @ y_perp.T - projected @ projected.T + L33 @ L33.T
    state_map = (projected / s2[:past_rank]) @ u2[:, :past_rank].T
    past_input_rank = _rank(w_perp[:rpu], floor)
    return _Blocks(projected, residual, state_map, input_rank, past_rank, past_input_rank)


def gram_bank(data: Experiments, past: int | None, future: int | None) -> GramBank:
    """Build the Grams :func:`project` starts from, for ``data`` and these horizons.

    Parameters
    ----------
    data : Experiments
        Scaled records.
    past, future : int or None
        Horizons as given to :func:`project` (``None``: automatic).

    Returns
    -------
    GramBank
    """
    records = [data.scaled_z(e) for e in range(data.n_experiments)]
    if past is None or future is None:
        blocks = min(2 * _auto_cap(data), max(data.n_samples))
    else:
        check_enough_samples(data, past, future)
        blocks = past + future
    check_gram_memory(blocks, data.n_inputs + data.n_outputs)
    return GramBank(records, blocks)


def project(
    data: Experiments,
    *,
    method: SubspaceMethod,
    past: int | None,
    future: int | None,
    max_order: int,
    feedthrough: bool,
    given_order: int | None = None,
    bank: GramBank | None = None,
) -> Projection:
    """Run steps 1-2 of the algorithm: horizons, LQ factor, weighted SVD.

    Parameters
    ----------
    data : Experiments
        Scaled records.
    method : SubspaceMethod
        Weighting.
    past, future : int or None
        Horizons; ``None`` chooses them (see :func:`choose_horizon`).
    max_order : int
        Largest order to be realised from the projection.
    feedthrough : bool
        The model has a direct term (used by the automatic horizon).
    given_order : int, optional
        An order the user chose; an automatic past horizon is made long enough to hold it.
    bank : GramBank, optional
        The Grams of ``data`` from :func:`gram_bank` with the same horizons, to share one pass
        over a long record between several projections of it (built here otherwise).

    Returns
    -------
    Projection
    """
    m, p = data.n_inputs, data.n_outputs
    arx_aic: FloatArray | None = None
    records = [data.scaled_z(e) for e in range(data.n_experiments)]
    longest = max(data.n_samples)
    automatic = past is None and future is None
    if past is None or future is None:
        cap = _auto_cap(data)
        if bank is None or bank.max_blocks < min(2 * cap, longest):
            check_gram_memory(min(2 * cap, longest), m + p)
            bank = GramBank(records, min(2 * cap, longest))
        auto_past, auto_future, arx_aic = choose_horizon(
            data, max_order, feedthrough=feedthrough, bank=bank, given_order=given_order
        )
        past = auto_past if past is None else past
        future = auto_future if future is None else future
    else:
        check_enough_samples(data, past, future)
        if bank is None or bank.max_blocks < past + future:
            check_gram_memory(past + future, m + p)
            bank = GramBank(records, past + future)
    if future * p <= max_order:
        raise ValidationError(
            f"horizon: expected future * n_outputs > order ({max_order}), got future={future} "
            f"with {p} outputs"
        )
    check_enough_samples(data, past, future)
    blocks = past + future
    if bank.max_blocks < blocks:
        check_gram_memory(blocks, m + p)
        bank = GramBank(records, blocks)
    full, n_columns = bank.leading(blocks)
    index = ordered_rows(past, future, m, p)
    gram = full[np.ix_(index, index)] / n_columns
    factor = lq_factor(gram, records, index, blocks, n_columns)
    rf, rp = future * m, past * (m + p)
    _check_dependent_inputs(factor.L, m)
    parts = _split_blocks(factor.L, rf, rp, past * m)
    deficient = parts.input_rank + parts.past_input_rank < rf + past * m
    if automatic and deficient and parts.past_input_rank < max_order:
        narrower = _horizons_for_rank(parts, past, future, m, p, max_order)
        if narrower is not None and narrower != (past, future):
            projection = project(
                data,
                method=method,
                past=narrower[0],
                future=narrower[1],
                max_order=min(max_order, narrower[1] * p - 1),
                feedthrough=feedthrough,
            )
            return dataclasses.replace(projection, arx_aic=arx_aic)
    L32 = parts.L32
    inv_w1, w1 = _inverse_sqrt(L32 @ L32.T + parts.residual)
    weighted = inv_w1 @ L32
    canonical = np.asarray(np.linalg.svd(weighted, compute_uv=False), dtype=float)
    weight_back = None
    if method is SubspaceMethod.MOESP:
        U, s, _ = np.linalg.svd(L32, full_matrices=False)
    elif method is SubspaceMethod.N4SID:
        projected = parts.state_map @ factor.L[rf : rf + rp, : rf + rp]
        U, s, _ = np.linalg.svd(projected, full_matrices=False)
    else:
        U, s, _ = np.linalg.svd(weighted, full_matrices=False)
        weight_back = w1
    return Projection(
        U=U,
        singular_values=s,
        weight_back=weight_back,
        canonical_correlations=canonical,
        state_map=parts.state_map,
        past=past,
        future=future,
        arx_aic=arx_aic,
        n_columns=n_columns,
        factorisation=factor.path,
        input_rank=parts.input_rank,
        past_rank=parts.past_rank,
        past_input_rank=parts.past_input_rank,
        input_rows=rf + past * m,
    )


def _horizons_for_rank(
    parts: _Blocks, past: int, future: int, m: int, p: int, max_order: int
) -> tuple[int, int] | None:
    """Horizons that leave the past inputs enough directions outside the future inputs'.

    A periodic input of ``l`` lines spans ``r = 2 l`` directions however long the window
    (its Hankel rows are dependent). The states are carried by the past inputs' directions
    outside those of ``U_f``, about ``r - future m``, so an order ``n`` needs
    ``future m <= r - n`` as well as ``future p > n``. Returns the horizons for the largest
    order up to ``max_order`` that satisfies both, or None if none does.
    """
    total = parts.input_rank + parts.past_input_rank  # directions of [U_f; U_p]
    for order in range(max_order, 0, -1):
        needed = math.ceil((order + 1) / p)
        if needed * m <= total - order:
            return max(past, math.ceil(order / m) + 1), needed
    return None
