"""Flat rectangular wing plates on pyfe3d's ``Quad4`` shell element (first-order shear theory).

pyfe3d (pinned in ``pyproject.toml``) provides the element matrices; this module lays out a
structured ``n_span x n_chord`` mesh of a rectangular wing in the ``z = 0`` plane, feeds the
isotropic plate properties (:func:`pyfe3d.shellprop_utils.isotropic_plate`, shear correction
5/6) and assembles scipy sparse ``K`` and ``M`` (consistent mass). The element's known pitfalls
are guarded here rather than left to the user:

- the drilling model is set explicitly (``drilling_model = 0``, pyfe3d's physics-based
  Allman / Hughes-Brezzi stiffness; the default before pyfe3d 0.10 was a penalty);
- elements must be larger than the plate thickness: below that pyfe3d switches to its
  thick-plate shear quadrature, and a thin wing meshed that finely is a mesh error;
- at least four elements across the chord: the element's hourglass mode makes strips one
  or two elements wide far too flexible in torsion (checked when the TOML is read).

DOF order per node: ``ux, uy, uz, rx, ry, rz`` (global axes, as for the beams). pyfe3d's FSDT
kinematics give ``rx = dw/dy`` and ``ry = -dw/dx``, and the bending strain at height ``z``
above the mid-plane ``epsilon_yy = -z d(rx)/dy``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fusevib.core.exceptions import ValidationError
from fusevib.structure.aircraft import SolidSection
from fusevib.structure.fe.beams import check_mesh_memory

DOF = 6


@dataclass(frozen=True)
class PlateMesh:
    """Assembled matrices of one rectangular plate.

    Attributes
    ----------
    coordinates : ndarray, shape (n_nodes, 3)
        Node positions (m).
    grid : ndarray of int, shape (n_span + 1, n_chord + 1)
        Node index at span station ``k`` (0 = root) and chord station ``j`` (0 = leading edge).
    K, M : scipy.sparse.csr_array, shape (6 n_nodes, 6 n_nodes)
        Stiffness and consistent mass.
    """

    coordinates: np.ndarray
    grid: np.ndarray
    K: sp.csr_array
    M: sp.csr_array


def plate_mesh(
    root_y: float,
    tip_y: float,
    chord: float,
    n_span: int,
    n_chord: int,
    solid: SolidSection,
) -> PlateMesh:
    """Mesh a rectangular wing plate from ``y = root_y`` to ``tip_y`` (m), chord along x centred on 0.

    Parameters
    ----------
    root_y, tip_y : float
        Span positions of the root and tip edges (m); ``tip_y < root_y`` for a left wing.
    chord : float
        Chord (m): the leading edge at ``x = +chord / 2``, the trailing edge at ``-chord / 2``.
    n_span, n_chord : int
        Elements along the span and across the chord.
    solid : SolidSection
        Thickness (m) and isotropic material.
    """
    from pyfe3d import Quad4, Quad4Data, Quad4Probe
    from pyfe3d.shellprop_utils import isotropic_plate

    if n_span < 1 or n_chord < 1:
        raise ValidationError(f"n_span, n_chord: expected at least 1, got {n_span}, {n_chord}")
    span = abs(tip_y - root_y)
    dy, dx = span / n_span, chord / n_chord
    if min(dx, dy) <= solid.thickness:
        raise ValidationError(
            f"wing.n_elements, wing.chordwise_elements: plate elements {dy:.4g} m x {dx:.4g} m "
            f"must be larger than the thickness {solid.thickness:.4g} m (smaller ones are in "
            "the thick-plate regime of the Quad4 element); use fewer elements"
        )
    data, probe = Quad4Data(), Quad4Probe()
    check_mesh_memory(n_span * n_chord, data.KC0_SPARSE_SIZE, data.M_SPARSE_SIZE, "plate")
    ys = np.linspace(root_y, tip_y, n_span + 1)
    xs = np.linspace(0.5 * chord, -0.5 * chord, n_chord + 1)
    grid = np.arange((n_span + 1) * (n_chord + 1)).reshape(n_span + 1, n_chord + 1)
    coords = np.zeros((grid.size, 3))
    coords[:, 0] = np.tile(xs, n_span + 1)
    coords[:, 1] = np.repeat(ys, n_chord + 1)
    flat = coords.flatten()
    prop = isotropic_plate(thickness=solid.thickness, E=solid.E, nu=solid.nu, rho=solid.rho)
    n_el = n_span * n_chord
    size_k, size_m = data.KC0_SPARSE_SIZE * n_el, data.M_SPARSE_SIZE * n_el
    Kr, Kc, Kv = np.zeros(size_k, np.int64), np.zeros(size_k, np.int64), np.zeros(size_k)
    Mr, Mc, Mv = np.zeros(size_m, np.int64), np.zeros(size_m, np.int64), np.zeros(size_m)
    e = 0
    for k in range(n_span):
        for j in range(n_chord):
            corners = [grid[k, j], grid[k, j + 1], grid[k + 1, j + 1], grid[k + 1, j]]
            # Counter-clockwise seen from +z, so that every element's normal is +z.
            p = coords[corners, :2]
            signed_area = 0.5 * np.sum(
                p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]
            )
            if signed_area < 0.0:
                corners = corners[::-1]
            quad = Quad4(probe)
            quad.drilling_model = 0  # explicit: the physics-based drilling stiffness
            quad.n1, quad.n2, quad.n3, quad.n4 = (int(c) for c in corners)
            quad.c1, quad.c2, quad.c3, quad.c4 = (DOF * int(c) for c in corners)
            quad.init_k_KC0 = e * data.KC0_SPARSE_SIZE
            quad.init_k_M = e * data.M_SPARSE_SIZE
            quad.update_rotation_matrix(flat)
            quad.update_probe_xe(flat)
            quad.update_KC0(Kr, Kc, Kv, prop)
            quad.update_M(Mr, Mc, Mv, prop)
            e += 1
    n = DOF * grid.size
    K = sp.csr_array(sp.coo_array((Kv, (Kr, Kc)), shape=(n, n)))
    # The element has no inertia for the drilling rotation rz. Each node gets that of its
    # tributary patch (a quarter of each element around it, dx x dy) turning about its
    # normal, rho t (dx dy / 4) (dx^2 + dy^2) / 48 per element corner, so that M is positive
    # definite. It is tiny (1e-4 of the translational mass times the element size squared)
    # and acts only on drilling, which bending and torsion barely involve.
    corner_share = np.zeros(grid.shape)
    corner_share[:-1, :-1] += 1
    corner_share[1:, :-1] += 1
    corner_share[:-1, 1:] += 1
    corner_share[1:, 1:] += 1
    drilling = solid.rho * solid.thickness * (dx * dy / 4) * (dx**2 + dy**2) / 48
    rz = DOF * grid.flatten() + 5
    Mr = np.concatenate([Mr, rz])
    Mc = np.concatenate([Mc, rz])
    Mv = np.concatenate([Mv, drilling * corner_share.flatten()])
    M = sp.csr_array(sp.coo_array((Mv, (Mr, Mc)), shape=(n, n)))
    return PlateMesh(coordinates=coords, grid=grid, K=K, M=M)
