"""The estimator contract, as scikit-learn's ``sklearn/base.py`` states it.

Shared by :class:`~fusevib.identification.SubspaceID` and
:class:`~fusevib.prediction.FuselagePredictor`.

- ``__init__`` takes keyword-only parameters and only stores them, under the same names;
- :meth:`BaseEstimator.get_params` reads the parameter names from that signature
  (``deep=True`` adds a wrapped estimator's own, as ``estimator__order``);
- :meth:`BaseEstimator.set_params` sets them, nested ones included, and returns ``self``;
- ``fit`` returns ``self``; what it learns ends in ``_`` (``model_``, ``order_``), which is
  how :func:`check_is_fitted` knows a fitted estimator;
- :func:`clone` builds an unfitted copy from the parameters (``sklearn.base.clone`` does the
  same, and works on these estimators when scikit-learn is installed);
- ``repr`` shows only the parameters that differ from their defaults.

Written here rather than inherited from scikit-learn so that the library does not depend on it.
"""

from __future__ import annotations

import copy
import enum
import inspect
from typing import Any, Self

from fusevib.core.exceptions import NotFittedError, ValidationError


class BaseEstimator:
    """Parameters from the constructor's signature, ``set_params``, a short ``repr``."""

    @classmethod
    def _param_names(cls) -> list[str]:
        """Return the constructor's parameter names, sorted (they must be keyword-only)."""
        signature = inspect.signature(cls.__init__)
        names = []
        for parameter in signature.parameters.values():
            if parameter.name == "self":
                continue
            if parameter.kind is not inspect.Parameter.KEYWORD_ONLY:
                raise TypeError(
                    f"{cls.__name__}.__init__: parameter {parameter.name!r} must be keyword-only"
                )
            names.append(parameter.name)
        return sorted(names)

    @classmethod
    def _defaults(cls) -> dict[str, Any]:
        parameters = inspect.signature(cls.__init__).parameters
        return {name: parameters[name].default for name in cls._param_names()}

    def get_params(self, deep: bool = True) -> dict[str, Any]:
        """Return the estimator's parameters, by name.

        Parameters
        ----------
        deep : bool, default True
            Also return the parameters of a wrapped estimator, as ``<name>__<parameter>``.

        Returns
        -------
        dict of str to object
        """
        params: dict[str, Any] = {}
        for name in self._param_names():
            value = getattr(self, name)
            if deep and isinstance(value, BaseEstimator):
                params.update(
                    (f"{name}__{key}", inner) for key, inner in value.get_params(deep=True).items()
                )
            params[name] = value
        return params

    def set_params(self, **params: Any) -> Self:
        """Set parameters, a wrapped estimator's as ``estimator__order=8``.

        Parameters
        ----------
        **params
            New values by parameter name.

        Returns
        -------
        self
        """
        names = self._param_names()
        nested: dict[str, dict[str, Any]] = {}
        for key, value in params.items():
            name, delimiter, inner = key.partition("__")
            if name not in names:
                raise ValidationError(
                    f"{key}: not a parameter of {type(self).__name__}; "
                    f"expected one of: {', '.join(names)}"
                )
            if delimiter:
                nested.setdefault(name, {})[inner] = value
            else:
                setattr(self, name, value)
        for name, inner_params in nested.items():
            wrapped = getattr(self, name)
            if not isinstance(wrapped, BaseEstimator):
                raise ValidationError(
                    f"{name}: {type(self).__name__}.{name} is {wrapped!r}, not an estimator "
                    f"with parameters of its own"
                )
            wrapped.set_params(**inner_params)
        return self

    def __repr__(self) -> str:
        """Show the class name and only the parameters that differ from their defaults."""
        defaults = self._defaults()
        changed = [
            f"{name}={_short(value)}"
            for name, value in self.get_params(deep=False).items()
            if not _same(value, defaults[name])
        ]
        return f"{type(self).__name__}({', '.join(changed)})"


def _short(value: Any) -> str:
    if isinstance(value, enum.Enum):
        return f"{type(value).__name__}.{value.name}"
    return repr(value)


def _same(value: Any, default: Any) -> bool:
    if value is default:
        return True
    if isinstance(value, BaseEstimator) or isinstance(default, BaseEstimator):
        return False
    try:
        return bool(value == default) and type(value) is type(default)
    except (TypeError, ValueError):
        return False


def clone(estimator: BaseEstimator) -> BaseEstimator:
    """Return an unfitted copy of ``estimator``: the same parameters, a wrapped estimator cloned too.

    Parameters
    ----------
    estimator : BaseEstimator
        The estimator to copy (fitted or not).

    Returns
    -------
    BaseEstimator
        A new instance of the same class.
    """
    if not isinstance(estimator, BaseEstimator):
        raise ValidationError(
            f"estimator: expected a fusevib estimator, got {type(estimator).__name__}"
        )
    params = {
        name: clone(value) if isinstance(value, BaseEstimator) else copy.deepcopy(value)
        for name, value in estimator.get_params(deep=False).items()
    }
    return type(estimator)(**params)


def is_fitted(estimator: object) -> bool:
    """Return True when ``fit`` has run: the estimator has a learned attribute (name ending in ``_``)."""
    return any(name.endswith("_") and not name.startswith("__") for name in vars(estimator))


def check_is_fitted(estimator: object, how: str = "fit(...)") -> None:
    """Raise :class:`~fusevib.core.exceptions.NotFittedError` unless ``estimator`` is fitted.

    Parameters
    ----------
    estimator : object
        The estimator to check.
    how : str, default "fit(...)"
        What the message tells the user to call.
    """
    if not is_fitted(estimator):
        raise NotFittedError(
            f"This {type(estimator).__name__} instance is not fitted yet; call {how} first"
        )
