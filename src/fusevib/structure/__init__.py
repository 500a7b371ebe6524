"""Structural models: lumped mass-spring-dashpot systems and their damping."""

from fusevib.structure.damping import ModalDamping, RayleighDamping, damping_matrix
from fusevib.structure.lumped import GROUND, Dashpot, Spring, lumped_model

__all__ = [
    "GROUND",
    "Dashpot",
    "ModalDamping",
    "RayleighDamping",
    "Spring",
    "damping_matrix",
    "lumped_model",
]
