"""The aircraft's finite-element model: two elastic wings on a stiff fuselage, on its supports.

Axes: x forward, y towards the right wing tip, z up; the fuselage reference point (its centre)
is the origin. Each wing is a pyfe3d ``BeamC`` stick model along its elastic axis (the y axis,
at the chord line), flapping in z, from its root at the fuselage side (``y = +-width / 2``) to its
tip. The fuselage is a rigid body (the thesis makes it "comparatively rigid"): one node with six
DOF carrying its mass and inertia; the wing roots and any point masses follow it by rigid-body
kinematics, ``u_root = u_F + theta_F x r``, eliminated exactly (``K_r = T^T K T``).

Supports (``[supports] kind``):

- ``fixed``: the fuselage node is clamped; the wings are cantilevers;
- ``elastic``: the thesis's elastic foundation on the top face (acting in z) and on one side
  face (acting in y), turned into springs by face area
  (:meth:`~fusevib.structure.aircraft.SupportsConfig.face_springs`). The foundation acts normal
  to the faces, so nothing resists fore-aft translation (x): that DOF is a rigid-body mode, as in
  the thesis's ANSYS model;
- ``free``: no support, six rigid-body modes.

DOF labels: ``F.ux ... F.rz`` for the fuselage, ``R<k>.<dof>`` and ``L<k>.<dof>`` for the right
and left wing nodes ``k = 1 .. n_elements`` from root to tip.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fusevib.core.structural import StructuralModel
from fusevib.structure.aircraft import AircraftConfig, SupportKind
from fusevib.structure.fe.beams import DOF, beam_mesh

DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")
FUSELAGE_DOFS = tuple(f"F.{d}" for d in DOF_NAMES)


@dataclass(frozen=True)
class AircraftModel:
    """Assembled aircraft.

    Attributes
    ----------
    structural : StructuralModel
        Sparse ``M``, ``K`` (and zero ``C``: damping is modal, applied in the modal model).
    config : AircraftConfig
    wing_stations_m : ndarray, shape (n_elements + 1,)
        Distance of each wing node from the root (m), root first (the root follows the fuselage).
    """

    structural: StructuralModel
    config: AircraftConfig
    wing_stations_m: np.ndarray

    def wing_dof(self, side: str, node: int, dof: str) -> str:
        """Label of ``dof`` at wing node ``node`` (1 = first node outboard of the root)."""
        return f"{side}{node}.{dof}"


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def _rigid_link(r: np.ndarray) -> np.ndarray:
    """6x6 map from the fuselage node's DOF to those of a point at offset ``r`` (m)."""
    link = np.eye(6)
    link[:3, 3:] = -_skew(r)  # u = u_F + theta x r = u_F - r x theta
    return link


def build_aircraft(config: AircraftConfig) -> AircraftModel:
    """Assemble the aircraft of ``config`` (see the module docstring)."""
    wing, fus = config.wing, config.fuselage
    n_el = wing.n_elements
    half = 0.5 * fus.width
    meshes = {
        "R": beam_mesh(
            [0.0, half, 0.0],
            [0.0, half + wing.semi_span, 0.0],
            n_el,
            wing.section,
            flap_axis=[0.0, 0.0, 1.0],
        ),
        "L": beam_mesh(
            [0.0, -half, 0.0],
            [0.0, -half - wing.semi_span, 0.0],
            n_el,
            wing.section,
            flap_axis=[0.0, 0.0, 1.0],
        ),
    }
    n_wing_free = DOF * n_el  # wing DOFs outboard of the root
    n_reduced = DOF + 2 * n_wing_free
    n_full = 2 * DOF * (n_el + 1)
    # T: full wing DOFs (R nodes 0..n, then L nodes 0..n) from reduced DOFs (F, R1..Rn, L1..Ln).
    T = sp.lil_matrix((n_full, n_reduced))
    for w, side in enumerate(("R", "L")):
        base_full = w * DOF * (n_el + 1)
        root = meshes[side].coordinates[0]
        T[base_full : base_full + DOF, :DOF] = _rigid_link(root)
        for k in range(1, n_el + 1):
            for d in range(DOF):
                T[base_full + DOF * k + d, DOF + w * n_wing_free + DOF * (k - 1) + d] = 1.0
    T_csr = sp.csr_array(T)
    K_full = sp.block_diag([meshes["R"].K, meshes["L"].K], format="csr")
    M_full = sp.block_diag([meshes["R"].M, meshes["L"].M], format="csr")
    K_dense_rigid = np.zeros((DOF, DOF))
    # Fuselage rigid body and point masses at the fuselage node.
    rigid = np.zeros((6, 6))
    rigid[:3, :3] = fus.mass * np.eye(3)
    rigid[3:, 3:] = np.diag(fus.inertia)
    for point in config.point_masses:
        link = _rigid_link(np.asarray(point.position))
        rigid += link[:3].T @ (point.mass * np.eye(3)) @ link[:3]
    labels = list(FUSELAGE_DOFS)
    for side in ("R", "L"):
        labels += [f"{side}{k}.{d}" for k in range(1, n_el + 1) for d in DOF_NAMES]
    keep = np.ones(n_reduced, dtype=bool)
    supports = config.supports
    if supports.kind is SupportKind.ELASTIC:
        springs = supports.face_springs(fus)
        K_dense_rigid = np.diag(
            [
                0.0,  # the foundation acts normal to the faces: nothing resists fore-aft motion
                springs["y"],
                springs["z"],
                springs["rx_top"] + springs["rx_side"],
                springs["ry"],
                springs["rz"],
            ]
        )
    elif supports.kind is SupportKind.FIXED:
        keep[:DOF] = False
    rest = sp.csr_array((n_reduced - DOF, n_reduced - DOF))
    corner_k = sp.csr_array(sp.block_diag([K_dense_rigid, rest]))  # supports at the fuselage node
    corner_m = sp.csr_array(sp.block_diag([rigid, rest]))  # fuselage and point masses
    K_csr = sp.csr_array(T_csr.T @ K_full @ T_csr) + corner_k
    M_csr = sp.csr_array(T_csr.T @ M_full @ T_csr) + corner_m
    K_csr = sp.csr_array(0.5 * (K_csr + K_csr.T))
    M_csr = sp.csr_array(0.5 * (M_csr + M_csr.T))
    index = np.flatnonzero(keep)
    K_csr = sp.csr_array(K_csr[index][:, index])
    M_csr = sp.csr_array(M_csr[index][:, index])
    kept = [labels[i] for i in index]
    units = ["m" if label.split(".")[1].startswith("u") else "rad" for label in kept]
    model = StructuralModel(
        M=M_csr,
        K=K_csr,
        C=sp.csr_array(K_csr.shape),
        dof_labels=tuple(kept),
        dof_units=tuple(units),
    )
    stations = np.linspace(0.0, wing.semi_span, n_el + 1)
    return AircraftModel(structural=model, config=config, wing_stations_m=stations)


_FUSELAGE_WORDS = {
    "ux": "fore-aft (x)",
    "uy": "side (y)",
    "uz": "heave (z)",
    "rx": "roll (rx)",
    "ry": "pitch (ry)",
    "rz": "yaw (rz)",
}
_WING_WORDS = {"uz": "bending", "ry": "torsion", "ux": "in-plane bending"}
#: A wing mode whose rigid-body part carries more of its kinetic energy is named with it.
COUPLED_SHARE = 0.2
_ORDINALS = ("1st", "2nd", "3rd", "4th", "5th", "6th")


def rigid_body_modes(model: AircraftModel) -> np.ndarray:
    """The six rigid-body motions of the whole aircraft: shape (n_dof, 6), one per fuselage DOF.

    Column ``d`` is the displacement of every DOF when the aircraft moves rigidly with a unit
    value of fuselage DOF ``d`` (empty when the fuselage is fixed).
    """
    labels = model.structural.dof_labels
    if labels[0] != FUSELAGE_DOFS[0]:
        return np.zeros((len(labels), 0))
    half = 0.5 * model.config.fuselage.width
    R = np.zeros((len(labels), DOF))
    for i, label in enumerate(labels):
        where, dof = label.split(".")
        d = DOF_NAMES.index(dof)
        if where == "F":
            R[i, d] = 1.0
            continue
        k = int(where[1:])
        y = half + model.wing_stations_m[k]
        position = np.array([0.0, y if where[0] == "R" else -y, 0.0])
        R[i] = _rigid_link(position)[d]
    return R


def describe_modes(
    model: AircraftModel, modes: np.ndarray, frequencies_hz: np.ndarray
) -> tuple[str, ...]:
    """A phrase per mode: "fuselage heave (z)", "wing 1st bending, symmetric", ...

    Each mode is split into the rigid-body motion that follows the fuselage node and the elastic
    rest. When the rigid part carries most of the kinetic energy, the mode is named by the
    fuselage DOF whose rigid motion carries most ("rigid-body" at zero frequency). Otherwise it
    is a wing mode, named by the dominant DOF of the elastic part (``uz`` bending, ``ry``
    torsion, ``ux`` in-plane bending), its symmetry (a mirror-symmetric mode has equal ``uz``,
    ``ux`` and ``ry`` on both wings) and its order (one plus the sign changes along the span).
    A wing mode whose rigid part carries over ``COUPLED_SHARE`` of the kinetic energy adds the
    fuselage motion it is coupled with, and whether the wings flex with it or against it
    ("wing 1st bending, symmetric, against fuselage heave (z)").
    """
    labels = model.structural.dof_labels
    M = model.structural.M
    n_el = model.config.wing.n_elements
    index = {label: i for i, label in enumerate(labels)}
    R = rigid_body_modes(model)
    rigid_mass = R.T @ (M @ R) if R.shape[1] else np.zeros((0, 0))
    # A zero frequency is zero up to round-off, which grows with the stiffness-to-mass scale.
    scale = float(model.structural.K.diagonal().max() / model.structural.M.diagonal().max())
    zero_hz = max(1e-3, math.sqrt(1e-10 * scale) / (2.0 * math.pi))
    phrases = []
    for r in range(modes.shape[1]):
        phi = modes[:, r]
        total = float(phi @ (M @ phi))
        if R.shape[1]:
            fus = phi[:DOF]
            elastic = phi - R @ fus
            elastic_share = float(elastic @ (M @ elastic)) / total
        else:
            fus, elastic, elastic_share = np.zeros(0), phi, 1.0
        rigid = frequencies_hz[r] < zero_hz
        if R.shape[1] and (elastic_share < 0.5 or rigid):
            energy = fus**2 * np.diag(rigid_mass)
            dominant = DOF_NAMES[int(np.argmax(energy))]
            prefix = "rigid-body" if rigid else "fuselage"
            phrases.append(f"{prefix} {_FUSELAGE_WORDS[dominant]}")
            continue
        by_dof = {dof: 0.0 for dof in ("uz", "ry", "ux")}
        weighted = elastic * (M @ elastic)
        for label, e in zip(labels, weighted, strict=True):
            where, dof = label.split(".")
            if where != "F" and dof in by_dof:
                by_dof[dof] += e
        wing_dof = max(by_dof, key=lambda k: by_dof[k])
        right = np.array([elastic[index[f"R{k}.{wing_dof}"]] for k in range(1, n_el + 1)])
        left = np.array([elastic[index[f"L{k}.{wing_dof}"]] for k in range(1, n_el + 1)])
        symmetry = "symmetric" if float(right @ left) >= 0.0 else "antisymmetric"
        field = right if np.max(np.abs(right)) >= np.max(np.abs(left)) else left
        significant = field[np.abs(field) > 0.05 * np.max(np.abs(field))]
        order = 1 + int(np.sum(np.diff(np.sign(significant)) != 0))
        ordinal = _ORDINALS[order - 1] if order <= len(_ORDINALS) else f"{order}th"
        phrase = f"wing {ordinal} {_WING_WORDS[wing_dof]}, {symmetry}"
        if R.shape[1]:
            moved = R @ fus
            rigid_share = float(moved @ (M @ moved)) / total
            if rigid_share > COUPLED_SHARE:
                # Coupled with a fuselage motion: say which, and whether the wings flex with it
                # (the elastic and rigid parts' mass-weighted product positive) or against it.
                dominant = DOF_NAMES[int(np.argmax(fus**2 * np.diag(rigid_mass)))]
                sense = "with" if float(elastic @ (M @ moved)) >= 0.0 else "against"
                phrase += f", {sense} fuselage {_FUSELAGE_WORDS[dominant]}"
        phrases.append(phrase)
    return tuple(phrases)


def vertical_force_loads(
    model: AircraftModel, nodes: Sequence[int], chordwise_offset_m: float
) -> tuple[np.ndarray, list[str]]:
    """Unit vertical (z) forces at wing nodes, applied ``chordwise_offset_m`` ahead of the elastic axis.

    One column per load point, right wing first then left, at the given node numbers
    (1 = first node outboard of the root). Each column is the force and the moment of its
    offset, ``r x F`` with ``r = (offset, 0, 0)``, ``F = (0, 0, 1)``: ``-offset`` about y.

    Returns
    -------
    loads : ndarray, shape (n_dof, 2 len(nodes))
    names : list of str
        ``F_R<k>`` then ``F_L<k>``.
    """
    labels = model.structural.dof_labels
    columns, names = [], []
    for side in ("R", "L"):
        for k in nodes:
            vector = np.zeros(len(labels))
            vector[labels.index(f"{side}{k}.uz")] = 1.0
            vector[labels.index(f"{side}{k}.ry")] = -chordwise_offset_m
            columns.append(vector)
            names.append(f"F_{side}{k}")
    return np.column_stack(columns), names
