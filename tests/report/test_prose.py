"""Report prose: every number in a note is the computed one; every judgement follows its threshold.

Chapter 2's notes are checked against the closed-form physics of the 3-DOF chain (conftest) and
the thesis's printed values; the wording helpers are checked on either side of their thresholds.
"""

from __future__ import annotations

import numpy as np
import pytest

from fusevib.report import chapter2 as ch2
from fusevib.report import chapter2_identification as ch2id
from fusevib.report import thesis_values as thesis
from fusevib.report.chapter5_static import CASES, case_title
from fusevib.structure.aircraft import SupportKind

from ..conftest import symmetric_3dof_eigenvalues, symmetric_mode_ratio

TOL = ch2id.ROUNDING_TOLERANCE


@pytest.fixture(scope="module")
def chapter(tmp_path_factory: pytest.TempPathFactory) -> object:
    return ch2.run_chapter2(tmp_path_factory.mktemp("ch2"), quick=True)


def _rows(chapter: object, text: str) -> list[dict[str, object]]:
    return [r for r in chapter.comparison if text in str(r["quantity"])]  # type: ignore[attr-defined]


# --- the helpers, on either side of their thresholds ------------------------------------------


def test_rounding_note_follows_the_rounding_tolerance() -> None:
    assert ch2id.rounding_note(10.0, 10.0 * (1 + 0.5 * TOL)) == "rounding"
    assert ch2id.rounding_note(10.0, 10.0 * (1 - 0.5 * TOL), "agrees") == "agrees"
    assert ch2id.rounding_note(10.0, 10.0 * (1 + 3 * TOL)) == f"differs by +{300 * TOL:.2g} %"
    assert ch2id.rounding_note(0.0, 1e-20).startswith("differs: the thesis prints 0")


def test_ansys_note_agrees_or_differs_by_the_tolerance() -> None:
    assert "agrees with" in ch2.ansys_note([0.5 * TOL, -0.9 * TOL])
    assert ch2.ansys_note([0.001, -0.0123]).endswith(
        "differs from its own lumped model by up to 1.2 %"
    )


def test_percent_text_gives_a_value_or_a_range() -> None:
    assert ch2id.percent_text([0.02, 0.02001]) == "2.0 %"
    assert ch2id.percent_text([0.0087, 0.0577, 0.0614]) == "0.9-6.1 %"


def test_shape_text_drops_trailing_zeros_and_round_off() -> None:
    assert ch2.shape_text([1.0, -0.4, 1.0]) == "[1, -0.4, 1]"
    assert ch2.shape_text([1.0, 3e-16, -1.0]) == "[1, 0, -1]"
    assert ch2.shape_text([1.0, 2.4778, 10.0]) == "[1, 2.478, 10]"


def test_mode_shape_note_judges_by_the_tolerance() -> None:
    close = np.array([1.0, 1.0 + 0.5 * TOL, 1.0])
    assert ch2.mode_shape_note((1.0, 1.0, 1.0), close, True) == "Eq. 2.7's [1, 1, 1] agrees"
    at_rest = ch2.mode_shape_note((1.0, 0.0, -1.0), np.array([1.0, 1e-17, -1.0]), True)
    assert at_rest.endswith("the fuselage is at rest in this mode")
    wrong = ch2.mode_shape_note((1.0, 1.0, 1.0), np.array([1.0, 2.0, 1.0]), False)
    assert wrong.startswith("Eq. 2.7 is wrong for this mode ([1, 1, 1] is not a mode")
    assert "is [1, 2, 1]" in wrong
    assert wrong.endswith("its mass-normalised matrix is wrong too")


def test_damped_frequency_note_names_the_undamped_frequency_only_when_it_fits() -> None:
    undamped, damped = 100.0, 99.0
    assert ch2.damped_frequency_note(2, 100.01, damped, undamped) == (
        "the thesis uses the undamped 100.00 rad/s for mode 2"
    )
    assert ch2.damped_frequency_note(1, 99.01, damped, undamped) == "rounding"
    assert ch2.damped_frequency_note(1, 95.0, damped, undamped).startswith("differs by")


def test_damping_note_says_not_only_when_the_ratios_differ() -> None:
    model = np.full(3, 0.05)
    assert ", not 5.0 %" in ch2.damping_note(np.full(3, 0.02), model, model)
    assert "not" not in ch2.damping_note(model * (1 + 0.5 * TOL), model, model)


def test_static_case_titles_name_the_thesis_loads() -> None:
    # Thesis Ch. 5 (Figs. 49-52): 50 N / 75 N with the fuselage fixed, 50 N / 100 N on springs.
    assert case_title(SupportKind.FIXED, 50.0, 75.0) == "fuselage fixed, 50 N / 75 N"
    assert [case_title(kind, r, left) for _, kind, r, left, _ in CASES] == [
        "fuselage fixed, 50 N / 75 N",
        "elastic supports, 50 N / 100 N",
    ]


# --- Chapter 2 as run: its prose against the closed form and the thesis --------------------


def test_table_3_notes_quote_the_rows_relative_differences(chapter: object) -> None:
    frequencies = np.sqrt(symmetric_3dof_eigenvalues()) / (2 * np.pi)
    ansys = _rows(chapter, "(Table 3, ANSYS)")
    relative = (frequencies - np.array(thesis.TABLE_3_ANSYS_HZ)) / np.array(thesis.TABLE_3_ANSYS_HZ)
    assert [r["relative_difference"] for r in ansys] == pytest.approx(relative, rel=1e-9)
    worst = 100 * np.max(np.abs(relative))
    assert worst > 100 * TOL  # the ANSYS model is off by more than rounding
    for row in ansys:
        assert row["note"] == (
            f"the thesis's ANSYS model differs from its own lumped model by up to {worst:.1f} %"
        )
    for row in _rows(chapter, "(Table 3, theoretical)"):
        agrees = bool(abs(row["relative_difference"]) <= TOL)  # type: ignore[arg-type]
        assert (row["note"] == "agrees to the thesis's rounding") is agrees


def test_mode_shape_notes_quote_the_closed_form_modes(chapter: object) -> None:
    eigenvalues = symmetric_3dof_eigenvalues()
    rows = _rows(chapter, "shape x2/x1 (Eq. 2.7)")
    for mode in (0, 2):  # the symmetric modes, x1 = x3
        ours = ch2.shape_text([1.0, symmetric_mode_ratio(eigenvalues[mode]), 1.0])
        assert f"the solution of (K - w^2 M) x = 0 is {ours}" in str(rows[mode]["note"])
        assert str(rows[mode]["note"]).startswith("Eq. 2.7 is wrong for this mode")
        assert ours in chapter.notes[0]  # type: ignore[attr-defined]
    assert str(rows[1]["note"]).endswith("the fuselage is at rest in this mode")


def test_step_notes_follow_the_printed_rates(chapter: object) -> None:
    omega = np.sqrt(symmetric_3dof_eigenvalues())
    zeta = chapter.metrics["damping_ratios"]  # type: ignore[attr-defined]
    expected = (
        f"({ch2id.percent_text(np.array(ch2.EQ_2_17_DECAY_RATES) / omega)} damping, "
        f"not {ch2id.percent_text(zeta)}); Eqs. 2.19-2.21 use "
        f"{ch2id.percent_text(np.array(thesis.STEP_DECAY_RATES) / omega)}"
    )
    decay = _rows(chapter, "decay rate")
    assert all(str(row["note"]).endswith(expected) for row in decay)
    assert decay[0]["note"] + "." in chapter.notes  # type: ignore[attr-defined,operator]
    damped = _rows(chapter, "damped frequency")
    # Mode 2 is the antisymmetric mode, omega^2 = (k + s) / m_w.
    assert damped[1]["note"] == f"the thesis uses the undamped {omega[1]:.2f} rad/s for mode 2"
    assert [damped[0]["note"], damped[2]["note"]] == ["rounding", "rounding"]
    q2 = _rows(chapter, "sine generalised force amplitude Q2")[0]
    assert str(q2["note"]).startswith("0 to round-off")


def test_eq_2_26_note_quotes_the_printed_dashpots(chapter: object) -> None:
    eq226 = chapter.metrics["thesis_eq_2_26"]  # type: ignore[attr-defined]
    note = next(n for n in chapter.notes if n.startswith("Table 4"))  # type: ignore[attr-defined]
    # Thesis Table 4 / Eq. 2.26: b2 = 14.1436 N s/m in the wing rows, 31.626 N s/m in the fuselage's.
    assert "inconsistent dashpot values (b2 = 14.1436 N s/m in the wing rows, 31.626 N s/m" in note
    asymmetry = eq226["implied_damping_matrix_max_asymmetry_n_s_per_m"]
    assert asymmetry == pytest.approx(31.626 - 14.1436, rel=1e-12)
    assert f"asymmetric by {asymmetry:.2f} N s/m" in note
    assert ", ".join(f"{z:.4f}" for z in eq226["damping_ratios"]) + " instead of 0.05" in note
