"""Does hand tuning beat the default? ``fusevib identify --order auto`` against a grid of settings.

Issue 13: "No hand tuning (order, horizon, method, refinement) should beat the default by more
than a point on the shared records or the synthetic cases." This benchmark measures that gap
on the three measured DaISy records the real-data suite uses, with its protocol (the first
70 % identify, the rest validate, centred with the identification part's means, the
validation record's initial state estimated by least squares for every model; fit
``100 (1 - ||y - yhat|| / ||y - mean(y)||)`` per output, the mean over outputs).

- **Default**: what ``fusevib identify --order auto`` runs: ``SubspaceID()`` (order and direct
  term chosen on a held-out part of the identification data), then simulation-error refinement
  kept only if it improves the held-out fit.
- **Hand tuning**, an oracle: every order 1-12, horizon (automatic, 5, 10, 20, 30), weighting
  (MOESP, N4SID, CVA) and direct term (with, without), scored on the validation data, which a
  user does not have; then simulation-error refinement of the five best of those, also
  scored on the validation data. The best of all is the row's "best hand-tuned" fit.
- **Hand tuning scored on data it was not tuned on**: the best of some 300 settings scored on
  the same few hundred validation samples is partly luck of the draw. So the same grid is also
  tuned on the first half of the validation record and scored on the second, and the reverse;
  the mean, minus the default's mean fit on the same halves, is what hand tuning would gain on
  new data.

- **Cross-validated tuning**, what a user can do without the validation data: for each
  horizon (automatic, and two and three times the automatic past horizon) and weighting, the
  order and direct term the default's held-out rule picks on the identification data; the
  candidate with the best mean fit over four blocked folds of the identification data (each
  block held out in turn, the model identified on the rest as two experiments) is kept, and
  its validation fit reported.

The gap is the oracle's fit minus the default's, in points. A positive gap above 1 is a miss of
the issue's target, and is reported as one, whichever way it is measured.

Run: ``python benchmarks/tuning.py [--record]``.
"""

from __future__ import annotations

import argparse
import itertools
import time
import warnings

import numpy as np
from real_data import RECORDS, split, validation_fit

from fusevib.core.signals import TimeSignals
from fusevib.identification import SubspaceID
from fusevib.identification.initial_state import fit_initial_state
from fusevib.identification.metrics import fit_percent
from fusevib.identification.pem import Criterion, refine
from fusevib.identification.subspace import SubspaceMethod
from fusevib.identification.workflow import identify_signals

ORDERS = range(1, 13)
HORIZONS: tuple[int | None, ...] = (None, 5, 10, 20, 30)
REFINED = 5
FOLDS = 4


def default_fit(
    u: np.ndarray, y: np.ndarray, uv: np.ndarray, yv: np.ndarray
) -> tuple[tuple[float, float, float], str]:
    """Validation fits (whole record, each half) of ``fusevib identify --order auto``'s model."""
    names_u = [f"u{i}" for i in range(u.shape[1])]
    names_y = [f"y{i}" for i in range(y.shape[1])]
    record = TimeSignals(
        np.arange(u.shape[0], dtype=float), np.hstack([u, y]), (*names_u, *names_y)
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = identify_signals(
            [record],
            names_u,
            names_y,
            refine_criterion=Criterion.SIMULATION,
            refine_if_it_helps=True,
        )
    m = result.stored.model
    est = result.estimator
    chosen = (
        f"order {est.order_}, horizon {est.horizon_[0]}/{est.horizon_[1]}, "
        f"D {'yes' if est.feedthrough_ else 'no'}, refined {'yes' if result.refined else 'no'}"
    )
    return halves_fit(m, uv, yv), chosen


def halves_fit(model: object, uv: np.ndarray, yv: np.ndarray) -> tuple[float, float, float]:
    """Validation fit on the whole validation record and on each of its halves."""
    m = model
    half = uv.shape[0] // 2
    return (
        validation_fit(m.A, m.B, m.C, m.D, uv, yv),  # type: ignore[attr-defined]
        validation_fit(m.A, m.B, m.C, m.D, uv[:half], yv[:half]),  # type: ignore[attr-defined]
        validation_fit(m.A, m.B, m.C, m.D, uv[half:], yv[half:]),  # type: ignore[attr-defined]
    )


def tuned_fit(
    u: np.ndarray, y: np.ndarray, uv: np.ndarray, yv: np.ndarray
) -> tuple[float, str, int, tuple[float, float]]:
    """The oracle: the best validation fit over the grid (and refinement of its best).

    Returns the best fit on the whole validation record, its settings, the number of settings
    that could be identified, and the fit of the settings chosen on one half of the validation
    record scored on the other half (tuned on the first half and scored on the second, then
    the reverse): what hand tuning gains on data it was not tuned on.
    """
    scored: list[tuple[tuple[float, float, float], str, object]] = []
    for order, horizon, method, feedthrough in itertools.product(
        ORDERS, HORIZONS, SubspaceMethod, (False, True)
    ):
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            try:
                est = SubspaceID(
                    order=order, horizon=horizon, method=method, feedthrough=feedthrough
                ).fit(u, y, dt=1.0)
            except Exception:  # a setting the data cannot support scores nothing
                continue
        fits = halves_fit(est.model_, uv, yv)
        if all(np.isfinite(fits)):
            label = (
                f"order {order}, horizon {'auto' if horizon is None else horizon}, "
                f"{method.value}, D {'yes' if feedthrough else 'no'}"
            )
            scored.append((fits, label, est.model_))
    n_tried = len(scored)
    # Each choice (by the whole record, by the first half, by the second) refines its own five
    # best: refinement sees only the identification data, so a refined model is one more
    # setting, but which ones are refined must not depend on the half the choice is scored on.
    refined_fits: dict[int, tuple[tuple[float, float, float], str]] = {}
    pools = []
    for k in range(3):
        pool = list(scored)
        for _fits, label, model in sorted(scored, key=lambda e: -e[0][k])[:REFINED]:
            if id(model) not in refined_fits:
                with warnings.catch_warnings(), np.errstate(all="ignore"):
                    warnings.simplefilter("ignore")
                    try:
                        refined = refine(model, u, y, criterion=Criterion.SIMULATION).model  # type: ignore[arg-type]
                        refined_fits[id(model)] = (halves_fit(refined, uv, yv), f"{label}, refined")
                    except Exception:
                        refined_fits[id(model)] = ((np.nan,) * 3, label)
            fits_r, label_r = refined_fits[id(model)]
            if all(np.isfinite(fits_r)):
                pool.append((fits_r, label_r, None))
        pools.append(pool)
    best_fits, best_label, _ = max(pools[0], key=lambda e: e[0][0])
    on_second = max(pools[1], key=lambda e: e[0][1])[0][2]  # tuned on the first half
    on_first = max(pools[2], key=lambda e: e[0][2])[0][1]  # tuned on the second half
    return best_fits[0], best_label, n_tried, (on_first, on_second)


def fold_fit(u: np.ndarray, y: np.ndarray, **settings: object) -> float:
    """Mean held-out fit over ``FOLDS`` blocked folds of the identification data."""
    edges = np.linspace(0, u.shape[0], FOLDS + 1).astype(int)
    fits = []
    for a, b in itertools.pairwise(edges):
        rest_u = [part for part in (u[:a], u[b:]) if part.shape[0]]
        rest_y = [part for part in (y[:a], y[b:]) if part.shape[0]]
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            try:
                est = SubspaceID(**settings).fit(  # type: ignore[arg-type]
                    rest_u if len(rest_u) > 1 else rest_u[0],
                    rest_y if len(rest_y) > 1 else rest_y[0],
                    dt=1.0,
                )
                _, y_hat = fit_initial_state(est.model_, u[a:b], y[a:b])
                fit = float(np.mean(fit_percent(y[a:b], y_hat)))
            except Exception:  # a fold the setting cannot identify scores nothing
                fit = -np.inf
        fits.append(fit if np.isfinite(fit) else -np.inf)
    return float(np.mean(fits))


def cross_validated_fit(
    u: np.ndarray, y: np.ndarray, uv: np.ndarray, yv: np.ndarray
) -> tuple[float, str]:
    """Validation fit of the horizon and weighting that four-fold cross-validation picks."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        past = SubspaceID().fit(u, y, dt=1.0).horizon_[0]
    best: tuple[float, float, str] = (-np.inf, np.nan, "none")
    for horizon, method in itertools.product(
        (None, (2 * past, 2 * past), (3 * past, 3 * past)), SubspaceMethod
    ):
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            try:
                est = SubspaceID(horizon=horizon, method=method).fit(u, y, dt=1.0)
            except Exception:  # a horizon the record is too short for
                continue
        settings = {
            "order": est.order_,
            "horizon": est.horizon_,
            "method": method,
            "feedthrough": est.feedthrough_,
        }
        score = fold_fit(u, y, **settings)
        if score > best[0]:
            m = est.model_
            label = (
                f"order {est.order_}, horizon {est.horizon_[0]}/{est.horizon_[1]}, "
                f"{method.value}, D {'yes' if est.feedthrough_ else 'no'}"
            )
            best = (score, validation_fit(m.A, m.B, m.C, m.D, uv, yv), label)
    return best[1], best[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", action="store_true", help="store the table for the report")
    args = parser.parse_args()
    rows = []
    for name in RECORDS:
        u, y, uv, yv = split(name)
        start = time.perf_counter()
        fits_default, chosen = default_fit(u, y, uv, yv)
        fit_best, label, n_tried, crossed = tuned_fit(u, y, uv, yv)
        fit_cv, label_cv = cross_validated_fit(u, y, uv, yv)
        # Tuned on one half, scored on the other, against the default on the same halves.
        crossed_gap = float(np.mean(crossed)) - float(np.mean(fits_default[1:]))
        rows.append(
            [
                name,
                f"{fits_default[0]:.1f}",
                chosen,
                f"{fit_best:.1f}",
                label,
                f"{fit_best - fits_default[0]:+.1f}",
                str(n_tried),
                f"{crossed_gap:+.1f}",
                f"{fit_cv:.1f}",
                label_cv,
                f"{fit_cv - fits_default[0]:+.1f}",
            ]
        )
        print(" | ".join(rows[-1]), f"({time.perf_counter() - start:.0f} s)", flush=True)
    if args.record:
        from _record import record

        record(
            "tuning",
            "Default identification against the best hand tuning (validation fit, %)",
            [
                "record",
                "default fit",
                "default chose",
                "best hand-tuned fit",
                "hand-tuned settings",
                "gap (points)",
                "settings tried",
                "gap tuned on one validation half, scored on the other (points)",
                "cross-validated tuning fit",
                "cross-validated settings",
                "cross-validated gap (points)",
            ],
            rows,
            "Protocol of benchmarks/real_data.py. Hand tuning: orders 1-12 x horizons (auto, 5, "
            "10, 20, 30) x MOESP/N4SID/CVA x with/without D, scored on the validation data (an "
            f"oracle), then simulation-error refinement of its {REFINED} best; the default "
            "sees only the identification data. Gap tuned on one half: the hand tuning chosen "
            "on the first half of the validation record scored on the second and the reverse, "
            "the mean, minus the default's mean fit on the same halves. Cross-validated "
            "tuning: horizons (auto, 2x and 3x the automatic past) x MOESP/N4SID/CVA, each with "
            "the default's held-out order and D, the best by mean fit over "
            f"{FOLDS} blocked folds of the identification data.",
        )


if __name__ == "__main__":
    main()
