"""Small numerical helpers shared by the identification algorithms."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray


def robust_cholesky(gram: FloatArray, *, lower: bool = True) -> FloatArray:
    """Cholesky factor of a positive semi-definite Gram matrix.

    Exactly singular Grams (noise-free data, a redundant channel) get the smallest diagonal
    loading, from ``1e-13`` up to ``1e-8`` of the mean diagonal, that makes them factorable;
    beyond that the data are called singular.
    """
    scale = float(np.mean(np.diag(gram)))
    if not np.isfinite(scale) or scale <= 0.0:
        raise ValidationError("data: the data matrix is zero or not finite")
    eye = np.eye(gram.shape[0])
    for loading in (0.0, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8):
        try:
            factor: FloatArray = scipy.linalg.cholesky(
                gram + loading * scale * eye, lower=lower, check_finite=False
            )
            return factor
        except np.linalg.LinAlgError:
            continue
    raise ValidationError(
        "data: the data matrix is singular: the inputs are not persistently exciting, or some "
        "channels are exact combinations of others. Noise-free simulated data do this when "
        "many channels see a few states (60 patches, 10 modes): add measurement noise (for "
        "patches, MeasurementChain(snr_db=40)) or keep fewer channels"
    )


def lstsq(a: FloatArray, b: FloatArray, *, rcond: float | None = None) -> FloatArray:
    """Minimum-norm least-squares solution of ``a x = b`` (``numpy.linalg.lstsq``).

    ``rcond``: singular values below it times the largest count as zero; by default
    ``eps * max(a.shape)``, numpy's choice.
    """
    solution: FloatArray = np.asarray(np.linalg.lstsq(a, b, rcond=rcond)[0], dtype=float)
    return solution
