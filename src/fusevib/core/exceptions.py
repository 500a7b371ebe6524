"""Exceptions raised by fusevib.

Every exception derives from :class:`FusevibError`, so a caller can catch all of fusevib's
errors at once, and also from the built-in exception a Python user would expect
(``ValueError`` for bad arguments), as python-control does.
"""


class FusevibError(Exception):
    """Base class of every error fusevib raises on purpose."""


class ValidationError(FusevibError, ValueError):
    """An argument has the wrong type or value (NaN, negative time step, unknown name, ...)."""


class DimensionError(ValidationError):
    """An array has the wrong number of dimensions or the wrong shape."""


class ModelError(FusevibError, ValueError):
    """A model cannot be used for the requested operation.

    Example: the closed-form modal superposition needs classical (proportional) damping.
    """


class StageError(FusevibError, RuntimeError):
    """A stage of a multi-stage run (``fusevib reproduce``) failed; the message names the stage."""


class NotFittedError(FusevibError, ValueError, AttributeError):
    """An estimator was used before ``fit`` (as scikit-learn's ``NotFittedError``)."""
