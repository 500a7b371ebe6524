"""Lumped mass-spring-dashpot models built from their elements.

A model is a set of named point masses (one translational DOF each), springs and dashpots
that connect two DOFs or a DOF to ground. The stiffness and damping matrices are assembled
the usual way: an element of constant ``k`` between DOFs ``a`` and ``b`` adds
``k [[1, -1], [-1, 1]]`` to rows/columns ``(a, b)``; to ground it adds ``k`` to ``(a, a)``.

Example: the thesis's wing-fuselage-wing system (Fig. 6 / Eq. 2.2)::

    lumped_model(
        masses={"x1": 2.0, "x2": 10.0, "x3": 2.0},
        springs=[Spring("x1", GROUND, 17167.5), Spring("x1", "x2", 10002.0),
                 Spring("x2", "x3", 10002.0), Spring("x3", GROUND, 17167.5)],
        damping=ModalDamping(0.05),
    )
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.structural import StructuralModel
from fusevib.core.validation import as_scalar, index_of
from fusevib.structure.damping import DampingSpec, damping_matrix

#: Name used for the fixed ground as one end of a spring or dashpot.
GROUND = "ground"


@dataclass(frozen=True)
class Spring:
    """A linear spring of stiffness ``stiffness`` (N/m) between DOF ``a`` and DOF ``b`` (or ``GROUND``)."""

    a: str
    b: str
    stiffness: float

    def __post_init__(self) -> None:
        """Check that the stiffness (N/m) is non-negative; store it as a float."""
        object.__setattr__(
            self, "stiffness", as_scalar(self.stiffness, "stiffness", nonnegative=True, unit="N/m")
        )


@dataclass(frozen=True)
class Dashpot:
    """A viscous dashpot of coefficient ``coefficient`` (N s/m) between ``a`` and ``b`` (or ``GROUND``)."""

    a: str
    b: str
    coefficient: float

    def __post_init__(self) -> None:
        """Check that the coefficient (N s/m) is non-negative; store it as a float."""
        object.__setattr__(
            self,
            "coefficient",
            as_scalar(self.coefficient, "coefficient", nonnegative=True, unit="N s/m"),
        )


def _assemble(
    labels: tuple[str, ...], elements: Sequence[tuple[str, str, float]], kind: str
) -> np.ndarray:
    n = len(labels)
    matrix = np.zeros((n, n))
    for a, b, value in elements:
        if a == b:
            raise ValidationError(f"{kind}: both ends are {a!r}; expected two different DOFs")
        if a == GROUND:
            a, b = b, a
        i = index_of(labels, a, f"{kind} end")
        matrix[i, i] += value
        if b != GROUND:
            j = index_of(labels, b, f"{kind} end")
            matrix[j, j] += value
            matrix[i, j] -= value
            matrix[j, i] -= value
    return matrix


def lumped_model(
    masses: Mapping[str, float],
    springs: Sequence[Spring],
    dashpots: Sequence[Dashpot] = (),
    damping: DampingSpec | None = None,
    description: str = "",
) -> StructuralModel:
    """Assemble a lumped model from masses, springs and dashpots.

    Parameters
    ----------
    masses : mapping of str to float
        DOF name -> mass (kg), in DOF order.
    springs : sequence of Spring
        Springs between DOFs or to :data:`GROUND` (N/m).
    dashpots : sequence of Dashpot, optional
        Dashpots between DOFs or to ground (N s/m). Mutually exclusive with ``damping``.
    damping : ModalDamping or RayleighDamping, optional
        Proportional damping computed from the assembled ``M`` and ``K``.
    description : str, optional
        Free text stored on the model.

    Returns
    -------
    StructuralModel
        With ``dof_labels`` the keys of ``masses``.
    """
    if not masses:
        raise ValidationError("masses: expected at least one mass, got none")
    if dashpots and damping is not None:
        raise ValidationError(
            "damping: give either dashpots or a damping model (ModalDamping/RayleighDamping), not both"
        )
    labels = tuple(masses)
    if GROUND in labels:
        raise ValidationError(f"masses: {GROUND!r} is reserved for the fixed ground")
    mass = np.array(
        [
            as_scalar(masses[label], f"masses[{label!r}]", positive=True, unit="kg")
            for label in labels
        ]
    )
    M = np.diag(mass)
    K = _assemble(labels, [(s.a, s.b, s.stiffness) for s in springs], "spring")
    if damping is not None:
        C = damping_matrix(M, K, damping)
    else:
        C = _assemble(labels, [(d.a, d.b, d.coefficient) for d in dashpots], "dashpot")
    return StructuralModel(M=M, K=K, C=C, dof_labels=labels, description=description)
