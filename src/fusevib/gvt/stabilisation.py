"""Stabilisation diagram: physical poles per model order, their stability, and the selection.

A pole at one model order is *stable in frequency* when a pole of the next lower order lies
within :data:`FREQUENCY_TOLERANCE` (relative) of its natural frequency, *stable in damping*
when that same nearest pole's damping ratio is within :data:`DAMPING_TOLERANCE` (relative),
and *stable in MAC* when their shape vectors' MAC is at least :data:`MAC_TOLERANCE`. A pole
stable in all three continues the *chain* of that lower-order pole; otherwise its chain starts
anew (length 1).

**Automatic selection** (:func:`select_poles`). A pole is a mode candidate when its chain is at
least :data:`MIN_CHAIN` orders long. With ``n_modes=None`` the selection order is the highest
order with the largest number of candidates, and every candidate there is a mode. With
``n_modes=N`` the selection order is the highest order with at least ``N`` candidates (or, if
none has, with at least ``N`` poles stable in all three at that order), and the ``N`` poles
with the longest chains there are the modes (ties go to the larger FRF-sum magnitude).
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
    selected_order : int
        Index into ``orders`` of the order the modes are taken from.
    selected : tuple of int
        Indices into ``poles[selected_order]`` of the selected modes, ascending frequency.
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
    selected_order: int
    selected: tuple[int, ...]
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
        order = np.argsort(np.abs(lam))
        lam, vec = lam[order], vec[:, order]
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
    index, chosen = select_poles(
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
        selected_order=index,
        selected=chosen,
        frequencies_hz=np.asarray(frequencies_hz, dtype=float),
        frf_sum=np.asarray(frf_sum, dtype=float),
        method=method,
    )


def select_poles(
    poles: list[ComplexArray],
    chains: list[np.ndarray],
    flags_f: list[np.ndarray],
    flags_d: list[np.ndarray],
    flags_m: list[np.ndarray],
    frequencies_hz: FloatArray,
    frf_sum: FloatArray,
    n_modes: int | None,
) -> tuple[int, tuple[int, ...]]:
    """Choose the selection order and the modes at it (rules in the module text).

    Returns
    -------
    tuple
        Index of the selection order, and the indices of the selected poles there (ascending
        frequency).
    """
    candidates = [np.flatnonzero(c >= MIN_CHAIN) for c in chains]
    stable = [np.flatnonzero(a & b & c) for a, b, c in zip(flags_f, flags_d, flags_m, strict=True)]
    counts = [len(c) for c in candidates]
    if n_modes is None:
        best = max(counts, default=0)
        if best == 0:
            raise ModelError(
                f"frf: no pole is stable over {MIN_CHAIN} consecutive model orders; raise "
                "max_order or narrow the band"
            )
        index = max(i for i, c in enumerate(counts) if c == best)
        return index, tuple(int(k) for k in candidates[index])
    pool = [i for i, c in enumerate(counts) if c >= n_modes]
    use = candidates
    if not pool:
        pool = [i for i, s in enumerate(stable) if len(s) >= n_modes]
        use = stable
    if not pool:
        most = max((len(s) for s in stable), default=0)
        raise ModelError(
            f"n_modes: asked for {n_modes} modes, but the stabilisation diagram has at most "
            f"{most} stable physical poles at one order in {frequencies_hz[0]:g}-"
            f"{frequencies_hz[-1]:g} Hz"
        )
    index = max(pool)
    members = use[index]
    fn = np.abs(poles[index][members]) / (2.0 * np.pi)
    height = np.interp(fn, frequencies_hz, frf_sum)
    rank = sorted(range(len(members)), key=lambda k: (-chains[index][members[k]], -height[k]))
    chosen = sorted(int(members[k]) for k in rank[:n_modes])
    return index, tuple(chosen)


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
    chosen = diagram.natural_frequencies_hz(diagram.selected_order)[list(diagram.selected)]
    ax.scatter(
        chosen,
        [diagram.orders[diagram.selected_order]] * len(chosen),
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
        diagram.frequencies_hz, np.maximum(diagram.frf_sum, 1e-300), color="black", lw=0.8
    )
    right.set_ylabel("sum |H|")
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    return fig
