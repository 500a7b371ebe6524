"""Automatic choice of the subspace horizon from ARX fits and Akaike's criterion.

The past horizon of a subspace method is the length of the data window that summarises the
state; the best one is the order of an ARX model that whitens the residuals. As MATLAB's
n4sid does, fusevib fits ARX models of increasing order
``y[k] = sum_{l=1..s} (a_l y[k-l] + b_l u[k-l]) [+ b_0 u[k]] + e[k]`` and keeps the order with
the smallest AIC, ``N log det(Sigma_s) + 2 d_s``.

All orders come from one Cholesky factor: with the regressors sorted by lag and the target
last, the residual covariance of the order-``s`` fit is
``Y^T Y - R[:q_s, y]^T R[:q_s, y]`` where ``R`` is the upper Cholesky factor of the data Gram,
which is itself built from the shift structure (:func:`fusevib.identification.hankel.hankel_gram`).
"""

from __future__ import annotations

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.identification.experiments import Experiments
from fusevib.identification.hankel import GramBank
from fusevib.identification.linalg import robust_cholesky


def arx_aic_order(
    data: Experiments, max_order: int, *, feedthrough: bool, bank: GramBank | None = None
) -> tuple[int, np.ndarray]:
    """ARX order (1 .. ``max_order``) with the smallest AIC, and the AIC of every order.

    ``bank`` (with at least ``max_order + 1`` block rows) lets the caller share the pass over
    the data with the subspace step.

    Returns
    -------
    order : int
    aic : ndarray, shape (max_order,)
    """
    m, p = data.n_inputs, data.n_outputs
    c = m + p
    n_blocks = max_order + 1
    if bank is None or bank.max_blocks < n_blocks:
        bank = GramBank([data.scaled_z(e) for e in range(data.n_experiments)], n_blocks)
    gram, n_rows = bank.leading(n_blocks)
    if n_rows <= n_blocks * c:
        raise ValidationError(
            f"data: too few samples to choose a horizon up to {max_order}; "
            f"give horizon= explicitly or provide more samples"
        )
    # Column order: current input (if D), then [u, y] at lags 1..s, then the current output.
    current = max_order
    order = list(range(current * c, current * c + m)) if feedthrough else []
    for lag in range(1, max_order + 1):
        order += list(range((current - lag) * c, (current - lag + 1) * c))
    target = list(range(current * c + m, current * c + c))
    index = np.array(order + target)
    R = robust_cholesky(gram[np.ix_(index, index)], lower=False)
    q_total = len(order)
    cross = R[:q_total, q_total:]
    yy = gram[np.ix_(target, target)]
    base = m if feedthrough else 0
    aic = np.empty(max_order)
    for s in range(1, max_order + 1):
        q = base + s * c
        residual = (yy - cross[:q].T @ cross[:q]) / n_rows
        sign, logdet = np.linalg.slogdet(residual)
        logdet = logdet if sign > 0 else -np.inf
        aic[s - 1] = n_rows * logdet + 2.0 * p * q
    return int(np.argmin(aic)) + 1, aic
