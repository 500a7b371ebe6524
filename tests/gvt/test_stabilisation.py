"""Stability flags, chains and the automatic pole selection on hand-built diagrams."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from fusevib.core.exceptions import ModelError
from fusevib.gvt.stabilisation import (
    DAMPING_TOLERANCE,
    FREQUENCY_TOLERANCE,
    MAC_TOLERANCE,
    MIN_CHAIN,
    build_diagram,
    plot_stabilisation,
)

FREQ = np.linspace(1.0, 100.0, 100)


def pole(fn_hz: float, zeta: float) -> complex:
    w = 2 * np.pi * fn_hz
    return complex(-zeta * w, w * np.sqrt(1 - zeta**2))


def diagram(poles, vectors, n_modes=None, frf_sum=None):
    return build_diagram(
        tuple(range(1, len(poles) + 1)),
        [np.array(p, dtype=complex) for p in poles],
        [np.array(v, dtype=complex).reshape(2, -1) for v in vectors],
        frequencies_hz=FREQ,
        frf_sum=np.ones_like(FREQ) if frf_sum is None else frf_sum,
        method="test",
        n_modes=n_modes,
    )


def test_tolerances_are_the_stated_ones():
    assert (FREQUENCY_TOLERANCE, DAMPING_TOLERANCE, MAC_TOLERANCE, MIN_CHAIN) == (
        0.01,
        0.05,
        0.98,
        5,
    )


def test_flags_each_criterion_separately():
    v = [1.0, 0.5]
    w = [0.5, -1.0]  # orthogonal to v: MAC 0
    d = diagram(
        [
            [pole(20.0, 0.02)],
            [pole(20.1, 0.0201)],  # 0.5 % in f, 0.5 % in zeta: stable
            [pole(20.5, 0.0201)],  # 2 % in f: not stable in frequency
            [pole(20.5, 0.025)],  # f stable, zeta +24 %: not stable in damping
            [pole(20.5, 0.025)],  # same pole, orthogonal vector: not stable in MAC
        ],
        [v, v, v, v, w],
        n_modes=1,
    )
    assert [bool(f[0]) for f in d.stable_frequency] == [False, True, False, True, True]
    assert [bool(f[0]) for f in d.stable_damping] == [False, True, True, False, True]
    assert [bool(f[0]) for f in d.stable_mac] == [False, True, True, True, False]
    assert [int(c[0]) for c in d.chain] == [1, 2, 1, 1, 1]


def test_selection_takes_the_long_chains_and_merges_a_mode_seen_twice():
    v = [1.0, 0.5]
    rng = np.random.default_rng(1)
    poles, vectors = [], []
    for order in range(8):
        spurious = pole(float(rng.uniform(60, 95)), float(rng.uniform(0.1, 0.3)))
        # mode A at 10 Hz at every order; mode B at 40 Hz from order 3 on; from order 5 on
        # mode B also appears twice, 0.1 % apart (one group).
        row = [pole(10.0 * (1 + 1e-4 * order), 0.02), spurious]
        if order >= 2:
            row.append(pole(40.0, 0.01))
        if order >= 4:
            row.append(pole(40.04, 0.01))
        poles.append(row)
        vectors.append(np.tile(np.array(v)[:, None], (1, len(row))))
    d = diagram(poles, vectors)
    chosen = [d.natural_frequencies_hz(i)[k] for i, k in d.selected]
    assert len(chosen) == 2
    np.testing.assert_allclose(chosen[0], 10.0 * (1 + 7e-4), rtol=1e-12)
    assert abs(chosen[1] - 40.0) < 0.05
    assert d.selected[0][0] == 7  # the longest chain ends at the highest order
    assert d.n_stable_max == 3


def test_n_modes_beyond_the_diagram_is_an_error():
    v = [1.0, 0.5]
    poles = [[pole(10.0, 0.02)] for _ in range(6)]
    with pytest.raises(ModelError, match="n_modes: asked for 2 modes, but the stabilisation"):
        diagram(poles, [v] * 6, n_modes=2)
    with pytest.raises(ModelError, match="no pole is stable over 5"):
        diagram(poles[:3], [v] * 3)


def test_n_modes_prefers_the_better_supported_groups():
    v = [1.0, 0.5]
    poles = [[pole(10.0, 0.02), pole(50.0, 0.02)] for _ in range(6)]
    poles += [[pole(10.0, 0.02), pole(50.0, 0.02), pole(80.0, 0.02)] for _ in range(2)]
    vectors = [np.tile(np.array(v)[:, None], (1, len(p))) for p in poles]
    d = diagram(poles, vectors, n_modes=3)
    chosen = sorted(round(float(d.natural_frequencies_hz(i)[k]), 6) for i, k in d.selected)
    # 80 Hz is stable only over 2 orders: a candidate only by the fallback (chains >= 2).
    assert chosen == [10.0, 50.0, 80.0]
    # Equal support: the tie goes to the larger FRF sum (here at 50 Hz).
    frf_sum = 1.0 + 10.0 * np.exp(-(((FREQ - 50.0) / 3.0) ** 2))
    d = diagram(poles, vectors, n_modes=1, frf_sum=frf_sum)
    assert [round(float(d.natural_frequencies_hz(i)[k]), 6) for i, k in d.selected] == [50.0]


def test_plot_returns_a_figure():
    v = [1.0, 0.5]
    poles = [[pole(10.0, 0.02)] for _ in range(6)]
    fig = plot_stabilisation(diagram(poles, [v] * 6))
    assert isinstance(fig, Figure)
    assert fig.axes[0].get_ylabel() == "model order"
