"""Straight beam stick models on pyfe3d's ``BeamC`` element (Timoshenko, 2 nodes, 6 DOF each).

pyfe3d (pinned in ``pyproject.toml``) provides the element matrices; this module lays nodes
along a line, feeds the section properties, and assembles scipy sparse ``K`` and ``M``.
Section properties enter as products (``EI``, ``GJ``, ``EA``): pyfe3d's ``BeamProp`` takes
``E`` and the geometric properties separately, so ``E = 1`` and the area and inertias carry
the stiffness. The transverse shear stiffness is ``kappa G A`` with ``G = E / (2 (1 + nu))``,
``nu = 0.3`` and ``kappa = 5/6`` (pyfe3d applies no correction itself), i.e. the section's
shear stiffness is that of an isotropic solid of the same ``EA``.

DOF order per node: ``ux, uy, uz, rx, ry, rz`` (pyfe3d's), global axes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory
from fusevib.core.validation import ArrayInput
from fusevib.structure.aircraft import SectionProperties

DOF = 6
#: Poisson's ratio and shear correction used for the Timoshenko shear stiffness.
SHEAR_NU = 0.3
SHEAR_FACTOR = 5.0 / 6.0


@dataclass(frozen=True)
class BeamMesh:
    """Assembled matrices of one beam stick model.

    Attributes
    ----------
    coordinates : ndarray, shape (n_nodes, 3)
        Node positions (m).
    K, M : scipy.sparse.csr_array, shape (6 n_nodes, 6 n_nodes)
        Stiffness (N/m, N m/rad) and consistent mass (kg, kg m^2).
    """

    coordinates: np.ndarray
    K: sp.csr_array
    M: sp.csr_array


#: Copies of the element triplets alive while the sparse matrices are assembled: the triplets,
#: the COO and CSR arrays, the transformed products and their symmetric parts.
ASSEMBLY_COPIES = 6


def check_mesh_memory(n_elements: int, k_entries: int, m_entries: int, kind: str) -> None:
    """Refuse a mesh whose assembly would not fit the memory budget, before it is built.

    Parameters
    ----------
    n_elements : int
        Elements in the mesh.
    k_entries, m_entries : int
        Sparse stiffness and mass entries per element (pyfe3d's ``KC0_SPARSE_SIZE`` and
        ``M_SPARSE_SIZE``).
    kind : str
        ``"beam"`` or ``"plate"``, for the message.
    """
    per_element = ASSEMBLY_COPIES * 24.0 * (k_entries + m_entries)  # row, column, value
    check_memory(
        n_elements * per_element,
        f"wing.n_elements: {n_elements} {kind} elements",
        advice="fewer elements (a few hundred per wing converge the low modes)",
    )


def beam_mesh(
    start: ArrayInput,
    end: ArrayInput,
    n_elements: int,
    section: SectionProperties,
    *,
    flap_axis: ArrayInput,
) -> BeamMesh:
    """Mesh a straight beam from ``start`` to ``end`` (m) with ``n_elements`` equal elements.

    Parameters
    ----------
    start, end : array_like, shape (3,)
        Beam ends (m).
    n_elements : int
        Number of equal elements.
    section : SectionProperties
        ``EI_flap`` bends the beam towards ``flap_axis``.
    flap_axis : array_like, shape (3,)
        Direction of flapwise deflection (e.g. z, up, for a wing along y).
    """
    from pyfe3d import BeamC, BeamCData, BeamCProbe
    from pyfe3d.beamprop import BeamProp

    if n_elements < 1:
        raise ValidationError(f"n_elements: expected at least 1, got {n_elements}")
    p0, p1 = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    if length <= 0.0:
        raise ValidationError("end: expected a point different from start")
    flap = np.asarray(flap_axis, dtype=float)
    flap = flap - axis * (flap @ axis) / length**2
    if np.linalg.norm(flap) < 1e-12:
        raise ValidationError("flap_axis: expected a direction not along the beam")
    n_nodes = n_elements + 1
    coords = p0 + np.linspace(0.0, 1.0, n_nodes)[:, None] * axis[None, :]
    data = BeamCData()
    probe = BeamCProbe()
    check_mesh_memory(n_elements, data.KC0_SPARSE_SIZE, data.M_SPARSE_SIZE, "beam")
    size_k, size_m = data.KC0_SPARSE_SIZE * n_elements, data.M_SPARSE_SIZE * n_elements
    Kr, Kc, Kv = np.zeros(size_k, np.int64), np.zeros(size_k, np.int64), np.zeros(size_k)
    Mr, Mc, Mv = np.zeros(size_m, np.int64), np.zeros(size_m, np.int64), np.zeros(size_m)
    prop = BeamProp()
    # pyfe3d's local y is given by the vxy vector; its Izz bends in the local xy plane.
    # With vxy = flap direction: local y = flap, so bending towards flap uses Izz (EI_flap).
    E = 1.0
    G = E / (2.0 * (1.0 + SHEAR_NU))
    prop.E = E
    prop.G = G
    prop.A = section.EA / E
    prop.Izz = section.EI_flap / E
    prop.Iyy = section.EI_chord / E
    prop.GJ = section.GJ
    # pyfe3d applies no shear correction: the Timoshenko shear moduli carry it.
    prop.G12 = SHEAR_FACTOR * G
    prop.G13 = SHEAR_FACTOR * G
    prop.intrho = section.mass_per_length
    # Rotary inertia per length: split the polar inertia in proportion to the bending inertias.
    share = section.EI_flap / (section.EI_flap + section.EI_chord)
    prop.intrhoy2 = section.polar_inertia_per_length * share
    prop.intrhoz2 = section.polar_inertia_per_length * (1.0 - share)
    flat = coords.flatten()
    for e in range(n_elements):
        beam = BeamC(probe)
        beam.init_k_KC0 = e * data.KC0_SPARSE_SIZE
        beam.init_k_M = e * data.M_SPARSE_SIZE
        beam.n1, beam.n2 = e, e + 1
        beam.c1, beam.c2 = DOF * e, DOF * (e + 1)
        beam.update_rotation_matrix(float(flap[0]), float(flap[1]), float(flap[2]), flat)
        beam.update_probe_xe(flat)
        beam.update_KC0(Kr, Kc, Kv, prop)
        beam.update_M(Mr, Mc, Mv, prop)
    n = DOF * n_nodes
    K = sp.csr_array(sp.coo_array((Kv, (Kr, Kc)), shape=(n, n)))
    M = sp.csr_array(sp.coo_array((Mv, (Mr, Mc)), shape=(n, n)))
    return BeamMesh(coordinates=coords, K=K, M=M)
