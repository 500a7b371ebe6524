"""Stabilisation diagram: physical poles per model order, their stability, and the selection.

A pole at one model order is *stable in frequency* when a pole of the next lower order lies
within :data:`FREQUENCY_TOLERANCE` (relative) of its natural frequency, *stable in damping*
when that same nearest pole's damping ratio is within :data:`DAMPING_TOLERANCE` (relative),
and *stable in MAC* when their shape vectors' MAC is at least :data:`MAC_TOLERANCE`. A pole
stable in all three continues the *chain* of that lower-order pole; otherwise its chain starts
anew (length 1).

**Automatic selection** (:func:`select_poles`). A pole whose chain is at least
:data:`MIN_CHAIN` orders long is a *candidate*. The candidates of every order, sorted by
natural frequency, are grouped where neighbours differ by at most :data:`FREQUENCY_TOLERANCE`
(relative); each group is one mode, represented by its pole with the longest chain (ties: the
highest order). With ``n_modes=None`` every group is a mode. With ``n_modes=N`` the ``N``
groups with the most candidates are the modes (ties: the larger FRF-sum magnitude); if there
are fewer than ``N`` groups the rule is repeated with every pole stable in all three flags as a
candidate (chains of 2 or more), and if there are still fewer it is an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from fusevib.core.exceptions import ModelError
from fusevib.core.validation import ComplexArray, FloatArray

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Largest relative change of natural frequency between consecutive orders for "stable".
FREQUENCY_TOLERANCE = 0.01
#: Largest relative change of damping ratio between consecutive orders for "stable".
DAMPING_TOLERANCE = 0.05
#: Smallest MAC between the shape vectors at consecutive orders for "stable".
MAC_TOLERANCE = 0.98
#: Shortest chain of consecutive all-stable orders for a pole to be a mode candidate.
MIN_CHAIN = 5


@dataclass(frozen=True, eq=False)
class StabilisationDiagram:
    """Physical poles of each model order with their stability flags and the selection.

    Attributes
    ----------
    orders : tuple of int
        The model orders, ascending (pLSCF: polynomial order; subspace: number of states).
    poles : tuple of ndarray of complex
        Physical poles (rad/s) of each order, shape (n_poles_i,).
    vectors : tuple of ndarray of complex
        Shape vector of each pole, shape (n_dof, n_poles_i), for the MAC check.
    stable_frequency, stable_damping, stable_mac : tuple of ndarray of bool
        The three flags of each pole against the next lower order (all False at the first).
    chain : tuple of ndarray of int
        Length of each pole's chain of consecutive all-stable orders, shape (n_poles_i,).
    selected : tuple of (int, int)
        The selected modes as ``(order index, pole index)``, ascending natural frequency.
    frequencies_hz : ndarray, shape (n_frequencies,)
        The fitted band's frequencies (Hz), for the plot.
    frf_sum : ndarray, shape (n_frequencies,)
        ``sum |H|`` over every output and input at those frequencies, for the plot.
    method : str
        The method that produced the poles (``"lscf"`` or ``"subspace"``).
    """

    orders: tuple[int, ...]
    poles: tuple[ComplexArray, ...]
    vectors: tuple[ComplexArray, ...]
    stable_frequency: tuple[np.ndarray, ...]
    stable_damping: tuple[np.ndarray, ...]
    stable_mac: tuple[np.ndarray, ...]
    chain: tuple[np.ndarray, ...]
    selected: tuple[tuple[int, int], ...]
    frequencies_hz: FloatArray
    frf_sum: FloatArray
    method: str

    def natural_frequencies_hz(self, index: int) -> FloatArray:
        """Undamped natural frequencies (Hz) of the poles of ``orders[index]``."""
        return np.asarray(np.abs(self.poles[index]) / (2.0 * np.pi), dtype=float)

    def damping_ratios(self, index: int) -> FloatArray:
        """Damping ratios of the poles of ``orders[index]``."""
        lam = self.poles[index]
        return np.asarray(-lam.real / np.abs(lam), dtype=float)

    @property
    def n_stable_max(self) -> int:
        """Most poles stable in all three flags at any one order."""
        counts = [
            int(np.sum(a & b & c))
            for a, b, c in zip(
                self.stable_frequency, self.stable_damping, self.stable_mac, strict=True
            )
        ]
        return max(counts, default=0)


def _mac_pairs(a: ComplexArray, b: ComplexArray) -> FloatArray:
    """MAC of column ``k`` of ``a`` with column ``k`` of ``b`` (0 where either is zero)."""
    cross = np.abs(np.einsum("ij,ij->j", a.conj(), b)) ** 2
    norms = np.einsum("ij,ij->j", a.conj(), a).real * np.einsum("ij,ij->j", b.conj(), b).real
    return np.asarray(np.where(norms > 0.0, cross / np.where(norms > 0.0, norms, 1.0), 0.0))


def _flags(
    previous: tuple[ComplexArray, ComplexArray, np.ndarray],
    poles: ComplexArray,
    vectors: ComplexArray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    prev_poles, prev_vectors, prev_chain = previous
    n = poles.shape[0]
    sf, sd, sm = np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, bool)
    chain = np.ones(n, dtype=int)
    if n == 0 or prev_poles.shape[0] == 0:
        return sf, sd, sm, chain
    fn = np.abs(poles) / (2.0 * np.pi)
    zeta = -poles.real / np.abs(poles)
    pfn = np.abs(prev_poles) / (2.0 * np.pi)
    pzeta = -prev_poles.real / np.abs(prev_poles)
    nearest = np.argmin(np.abs(fn[:, None] - pfn[None, :]), axis=1)
    sf = np.abs(fn - pfn[nearest]) <= FREQUENCY_TOLERANCE * fn
    sd = np.abs(zeta - pzeta[nearest]) <= DAMPING_TOLERANCE * zeta
    macs = _mac_pairs(vectors, prev_vectors[:, nearest])
    sm = macs >= MAC_TOLERANCE
    ok = sf & sd & sm
    chain[ok] = prev_chain[nearest[ok]] + 1
    return sf, sd, sm, chain


def build_diagram(
    orders: tuple[int, ...],
    poles: list[ComplexArray],
    vectors: list[ComplexArray],
    *,
    frequencies_hz: FloatArray,
    frf_sum: FloatArray,
    method: str,
    n_modes: int | None = None,
) -> StabilisationDiagram:
    """Flag the poles of consecutive orders and select the modes (rules in the module text).

    Parameters
    ----------
    orders : tuple of int
        Model orders, ascending.
    poles : list of ndarray of complex
        Physical poles (rad/s) of each order.
    vectors : list of ndarray of complex
        Shape vectors (n_dof, n_poles_i) of each order's poles.
    frequencies_hz, frf_sum : ndarray, shape (n_frequencies,)
        Frequencies (Hz) and ``sum |H|`` of the fitted band.
    method : str
        Name of the method, for the plot.
    n_modes : int, optional
        Number of modes to select; ``None`` decides from the diagram.

    Returns
    -------
    StabilisationDiagram
    """
    flags_f, flags_d, flags_m, chains = [], [], [], []
    sorted_poles, sorted_vectors = [], []
    previous: tuple[ComplexArray, ComplexArray, np.ndarray] | None = None
    for lam, vec in zip(poles, vectors, strict=True):
        if previous is None:
            n = lam.shape[0]
            sf, sd, sm = np.zeros(n, bool), np.zeros(n, bool), np.zeros(n, bool)
            chain = np.ones(n, dtype=int)
        else:
            sf, sd, sm, chain = _flags(previous, lam, vec)
        previous = (lam, vec, chain)
        sorted_poles.append(lam)
        sorted_vectors.append(vec)
        flags_f.append(sf)
        flags_d.append(sd)
        flags_m.append(sm)
        chains.append(chain)
    chosen = select_poles(
        sorted_poles, chains, flags_f, flags_d, flags_m, frequencies_hz, frf_sum, n_modes
    )
    return StabilisationDiagram(
        orders=tuple(int(p) for p in orders),
        poles=tuple(sorted_poles),
        vectors=tuple(sorted_vectors),
        stable_frequency=tuple(flags_f),
        stable_damping=tuple(flags_d),
        stable_mac=tuple(flags_m),
        chain=tuple(chains),
        selected=chosen,
        frequencies_hz=np.asarray(frequencies_hz, dtype=float),
        frf_sum=np.asarray(frf_sum, dtype=float),
        method=method,
    )


def _groups(
    poles: list[ComplexArray], chains: list[np.ndarray], members: list[np.ndarray]
) -> list[list[tuple[int, int]]]:
    """Group the member poles of every order by natural frequency (module text)."""
    items = [(i, int(k)) for i, ks in enumerate(members) for k in ks]
    items.sort(key=lambda ik: float(np.abs(poles[ik[0]][ik[1]])))
    groups: list[list[tuple[int, int]]] = []
    last = -np.inf
    for i, k in items:
        fn = float(np.abs(poles[i][k])) / (2.0 * np.pi)
        if groups and fn - last <= FREQUENCY_TOLERANCE * fn:
            groups[-1].append((i, k))
        else:
            groups.append([(i, k)])
        last = fn
    return groups


def select_poles(
    poles: list[ComplexArray],
    chains: list[np.ndarray],
    flags_f: list[np.ndarray],
    flags_d: list[np.ndarray],
    flags_m: list[np.ndarray],
    frequencies_hz: FloatArray,
    frf_sum: FloatArray,
    n_modes: int | None,
) -> tuple[tuple[int, int], ...]:
    """Choose the modes from the diagram (rules in the module text).

    Parameters
    ----------
    poles : list of ndarray of complex
        Physical poles (rad/s) of each order.
    chains : list of ndarray of int
        Chain length of each pole.
    flags_f, flags_d, flags_m : list of ndarray of bool
        Stability in frequency, damping and MAC of each pole.
    frequencies_hz, frf_sum : ndarray, shape (n_frequencies,)
        Frequencies (Hz) and ``sum |H|`` of the band (ties between groups).
    n_modes : int or None
        Number of modes wanted, or ``None`` for every group.

    Returns
    -------
    tuple of (int, int)
        ``(order index, pole index)`` of each selected mode, ascending natural frequency.
    """
    candidates = [np.flatnonzero(c >= MIN_CHAIN) for c in chains]
    groups = _groups(poles, chains, candidates)
    if n_modes is None:
        if not groups:
            raise ModelError(
                f"frf: no pole is stable over {MIN_CHAIN} consecutive model orders; raise "
                "max_order or narrow the band"
            )
    else:
        if len(groups) < n_modes:
            stable = [np.flatnonzero(c >= 2) for c in chains]
            groups = _groups(poles, chains, stable)
        if len(groups) < n_modes:
            raise ModelError(
                f"n_modes: asked for {n_modes} modes, but the stabilisation diagram has only "
                f"{len(groups)} stable physical poles in {frequencies_hz[0]:g}-"
                f"{frequencies_hz[-1]:g} Hz"
            )

        def height(group: list[tuple[int, int]]) -> float:
            i, k = group[0]
            fn = float(np.abs(poles[i][k])) / (2.0 * np.pi)
            return float(np.interp(fn, frequencies_hz, frf_sum))

        groups = sorted(groups, key=lambda g: (-len(g), -height(g)))[:n_modes]
    chosen = [max(g, key=lambda ik: (int(chains[ik[0]][ik[1]]), ik[0])) for g in groups]
    chosen.sort(key=lambda ik: float(np.abs(poles[ik[0]][ik[1]])))
    return tuple(chosen)


def plot_stabilisation(diagram: StabilisationDiagram) -> Figure:
    """Stabilisation diagram over the FRF sum.

    Poles are drawn at (natural frequency, model order): ``o`` stable in frequency, damping and
    MAC, ``d`` stable in frequency and damping only, ``f`` in frequency only, ``+`` new; the
    selected modes are ringed. The FRF sum ``sum |H|`` is drawn on a log right-hand axis.

    Parameters
    ----------
    diagram : StabilisationDiagram
        The diagram to draw.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 5.0))
    ax = fig.add_subplot(1, 1, 1)
    styles = (
        ("stable f, zeta, MAC", "o", "tab:green"),
        ("stable f, zeta", "d", "tab:blue"),
        ("stable f", "s", "tab:orange"),
        ("new", "+", "tab:gray"),
    )
    groups: dict[str, tuple[list[float], list[int]]] = {s[0]: ([], []) for s in styles}
    for i, order in enumerate(diagram.orders):
        fn = diagram.natural_frequencies_hz(i)
        sf, sd, sm = diagram.stable_frequency[i], diagram.stable_damping[i], diagram.stable_mac[i]
        for k in range(fn.shape[0]):
            if sf[k] and sd[k] and sm[k]:
                key = styles[0][0]
            elif sf[k] and sd[k]:
                key = styles[1][0]
            elif sf[k]:
                key = styles[2][0]
            else:
                key = styles[3][0]
            groups[key][0].append(float(fn[k]))
            groups[key][1].append(int(order))
    for name, marker, colour in styles:
        xs, ys = groups[name]
        ax.scatter(xs, ys, marker=marker, s=14, color=colour, label=name, linewidths=0.8)
    ax.scatter(
        [float(diagram.natural_frequencies_hz(i)[k]) for i, k in diagram.selected],
        [diagram.orders[i] for i, _ in diagram.selected],
        marker="o",
        s=90,
        facecolors="none",
        edgecolors="black",
        label="selected",
    )
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("model order")
    ax.set_xlim(float(diagram.frequencies_hz[0]), float(diagram.frequencies_hz[-1]))
    ax.set_title(f"stabilisation diagram ({diagram.method})")
    right = ax.twinx()
    right.semilogy(
        diagram.frequencies_hz, np.maximum(diagram.frf_sum, 1e-300), color="0.35", lw=0.8
    )
    right.set_ylabel("sum |H|")
    ax.set_zorder(right.get_zorder() + 1)  # poles over the FRF curve
    ax.patch.set_visible(False)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=5, fontsize="small")
    fig.tight_layout()
    return fig
