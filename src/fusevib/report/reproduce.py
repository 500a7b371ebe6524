"""``fusevib reproduce``: run the thesis chain and write the report directory atomically.

The report is built in a temporary sibling directory and moved into place only when every
stage has succeeded, so ``DIR`` is either the complete new report or left as it was; which
directories may be written, and how, is :mod:`fusevib.report.directory`.
A failing stage raises :class:`~fusevib.core.exceptions.StageError` naming the stage.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fusevib import __version__
from fusevib.core.exceptions import StageError
from fusevib.io.atomic import atomic_write_text
from fusevib.report import html
from fusevib.report.benchmarks import section as benchmark_section
from fusevib.report.chapter2 import run_chapter2
from fusevib.report.chapter3 import run_chapter3
from fusevib.report.chapter4 import run_chapter4
from fusevib.report.chapter5 import run_chapter5
from fusevib.report.chapter_result import ChapterResult
from fusevib.report.directory import MARKER, check_report_directory, install_report, marker_text
from fusevib.report.disturbances import run_disturbances
from fusevib.report.gvt import run_gvt
from fusevib.report.in_flight import run_in_flight
from fusevib.report.mount import run_mount
from fusevib.report.robustness import run_robustness

METRICS_SCHEMA = "fusevib.metrics/1"


@dataclass(frozen=True)
class Chapter:
    """One chapter of the report: how it is run, named and introduced.

    Attributes
    ----------
    key : str
        Its key in ``metrics.json`` (``chapters``, ``thesis_errata``).
    stage : str
        Its name in a failure message.
    title, intro : str
        Its section heading and first paragraph in ``report.html``; ``{name}`` fields are
        filled from :func:`_facts`, the models' own values.
    run : callable
        ``run(figures_dir, quick=..., progress=...) -> ChapterResult``.
    thesis : bool
        It reproduces a thesis chapter: its comparison rows and notes go to
        ``thesis_comparison`` and ``thesis_errata``.
    """

    key: str
    stage: str
    title: str
    intro: str
    run: Callable[..., ChapterResult]
    thesis: bool = True


#: The report's chapters, in order: the one place a chapter is named.
CHAPTERS = (
    Chapter(
        "ch2_lumped",
        "chapter 2 (lumped model)",
        "Chapter 2: the 3-DOF lumped model",
        "Three point masses (wing, fuselage, wing) on springs, with {damping_percent:g} % modal damping "
        "(thesis Table 1). Every number the thesis prints for this model, next to fusevib's.",
        run_chapter2,
    ),
    Chapter(
        "ch3_aircraft",
        "chapter 3 (finite-element aircraft)",
        "Chapter 3: the finite-element aircraft",
        "The thesis's UAV as a finite-element model: elastic wings on a rigid fuselage "
        "on its elastic foundation; the thesis's step, sine and FRF cases, and the "
        "force-to-fuselage model identified from random forces and validated on them.",
        run_chapter3,
    ),
    Chapter(
        "ch4_sensing",
        "chapter 4 (PVDF sensing)",
        "Chapter 4: PVDF patches and the rebuilt deflection",
        "Patch voltages from closed-form beams, a harmonic cantilever and the FE wing; "
        "the deflection rebuilt from them by fusevib's curvature and modal methods and "
        "by the thesis's Eqs. 4.6-4.7, side by side, with their error by patch count.",
        run_chapter4,
    ),
    Chapter(
        "ch5_predictor",
        "chapter 5 (predictor under turbulence)",
        "Chapter 5 and beyond: the fuselage predicted from {patches} wing patches",
        "The thesis's static wing cases; then the FE aircraft in turbulence and a 1-cos "
        "gust, {patches_per_wing} PVDF patches per wing with a high-pass charge amplifier and noise, and "
        "a predictor fitted on one turbulence record and validated on records it never "
        "saw, with its inputs, lead time and design alternatives compared.",
        run_chapter5,
    ),
    Chapter(
        "disturbances",
        "disturbances (turbulence)",
        "Beyond the thesis: atmospheric turbulence",
        "Seeded Dryden and von Karman realisations (MIL-F-8785C, low altitude) against the "
        "analytic spectra; the inputs of the turbulence validation of the predictor.",
        run_disturbances,
        thesis=False,
    ),
    Chapter(
        "mount",
        "mount (active payload isolation)",
        "Beyond the thesis: what the prediction buys an active payload mount",
        "A payload on an isolator on the fuselage, in moderate turbulence: rigidly mounted, "
        "on the passive isolator, driven feedforward by the predicted fuselage acceleration, "
        "and with accelerometer feedback added; against the actuator's latency and the "
        "sensor noise.",
        run_mount,
        thesis=False,
    ),
    Chapter(
        "gvt",
        "gvt (ground vibration test)",
        "Beyond the thesis: from a ground vibration test to an updated model",
        "Measured data: FRFs and coherence from five hammer hits (pyFRF's), the modes of a "
        "measured beam by pLSCF with its stabilisation diagram (pyuff's), and the FE "
        "aircraft updated until its modes agree with a simulated test of a perturbed one.",
        run_gvt,
        thesis=False,
    ),
    Chapter(
        "robustness",
        "robustness (conditions not trained on)",
        "Beyond the thesis: the predictor at conditions it was not trained on",
        "A predictor of the Chapter 5 set-up trained at its nominal condition (no payload, "
        "moderate turbulence), then scored on records flown with a payload mass at the fuselage "
        "centre, at other airspeeds and in lighter and more severe turbulence; and a "
        "predictor trained across several conditions, scored on the same records.",
        run_robustness,
        thesis=False,
    ),
    Chapter(
        "in_flight",
        "in flight (free-flying aircraft)",
        "Beyond the thesis: in flight",
        "The default UAV flying free (fusevib/io/flight.toml: tails, unsteady strip "
        "aerodynamics, gusts u, v, w and p): its flight modes, its gust response on all six "
        "fuselage DOF in light and moderate turbulence, its flutter boundary by the p method, "
        "and the six-DOF predictor with each sensor set (flap patches, chordwise patches, "
        "tail root gauges, a fuselage IMU or its gyros), validated on records it was not "
        "trained on.",
        run_in_flight,
        thesis=False,
    ),
)


def _validation(results: dict[str, ChapterResult]) -> list[dict[str, Any]]:
    """Every predictor validation row: Chapter 5's (on the elastic supports), then in flight."""
    elastic = [
        {**row, "configuration": "elastic"}
        for row in results["ch5_predictor"].metrics["validation"]
    ]
    return elastic + list(results["in_flight"].metrics["validation"])


def _stage(
    name: str,
    run: Callable[..., ChapterResult],
    figures: Path,
    quick: bool,
    progress: Callable[[str], None],
) -> ChapterResult:
    try:
        return run(figures, quick=quick, progress=progress)
    except Exception as exc:
        raise StageError(f"stage {name!r} failed: {type(exc).__name__}: {exc}") from exc


def _facts() -> dict[str, float]:
    """Return the models' values that the chapters' titles and introductions quote."""
    from fusevib.analysis.modal import modal_analysis
    from fusevib.io.aircraft_file import default_aircraft
    from fusevib.presets import thesis_3dof

    patches = default_aircraft().wing.n_elements  # one patch per element
    ratios = modal_analysis(thesis_3dof().model).damping_ratios  # the same on every mode
    return {
        "damping_percent": round(100 * float(ratios.mean()), 6),
        "patches_per_wing": patches,
        "patches": 2 * patches,
    }


def _section(title: str, intro: str, chapter: ChapterResult, thesis: bool) -> tuple[str, str]:
    """One report section: introduction, figures, tables, notes, comparison table."""
    body = f"<p>{html.escape(intro)}</p>" + "".join(
        html.figure_block(png, caption, name) for name, caption, png in chapter.figures
    )
    for caption, header, rows in chapter.tables:
        body += html.simple_table(caption, header, rows)
    if chapter.notes:
        heading = "Where the thesis is wrong, and what fusevib does" if thesis else "Notes"
        body += f'<h3>{heading}</h3><ul class="notes">'
        body += "".join(f"<li>{html.escape(note)}</li>" for note in chapter.notes) + "</ul>"
    if chapter.comparison:
        body += "<h3>Thesis numbers reproduced</h3>" + html.comparison_table(chapter.comparison)
    return title, body


def run_reproduce(
    out: str | os.PathLike[str],
    *,
    quick: bool = False,
    force: bool = False,
    progress: Callable[[str], None] = lambda _: None,
) -> Path:
    """Run every stage and write ``report.html``, ``metrics.json`` and ``figures/`` into ``out``.

    Parameters
    ----------
    out : path
        Report directory: new, empty, or an earlier report (see
        :mod:`fusevib.report.directory`); checked before any stage runs.
    quick : bool, default False
        Coarser time and frequency grids (for tests).
    force : bool, default False
        Also write into a non-empty directory that holds no earlier report, replacing only
        the report's own entries there.
    progress : callable, optional
        Called with one line per stage.

    Returns
    -------
    pathlib.Path
        The report directory.
    """
    target = check_report_directory(out, force=force)
    resolved = Path(os.path.realpath(target))
    staging = Path(tempfile.mkdtemp(prefix=f".{resolved.name}.tmp-", dir=resolved.parent))
    staging.chmod(0o755)
    try:
        figures = staging / "figures"
        figures.mkdir()
        facts = _facts()
        results: dict[str, ChapterResult] = {}
        for chapter in CHAPTERS:
            results[chapter.key] = _stage(chapter.stage, chapter.run, figures, quick, progress)
        progress("report: metrics.json and report.html")
        metrics: dict[str, Any] = {
            "schema": METRICS_SCHEMA,
            "fusevib_version": __version__,
            "quick": quick,
            "chapters": {key: result.metrics for key, result in results.items()},
            "predictor": {"validation": _validation(results)},
            "thesis_comparison": [
                row
                for chapter in CHAPTERS
                if chapter.thesis
                for row in results[chapter.key].comparison
            ],
            "thesis_errata": {
                chapter.key: results[chapter.key].notes for chapter in CHAPTERS if chapter.thesis
            },
        }
        atomic_write_text(staging / "metrics.json", json.dumps(metrics, indent=2) + "\n")
        sections = [
            _section(
                chapter.title.format(**facts),
                chapter.intro.format(**facts),
                results[chapter.key],
                chapter.thesis,
            )
            for chapter in CHAPTERS
        ]
        sections.append(benchmark_section())
        document = html.page(
            "fusevib: reproducing 'Prediction of aircraft fuselage vibration'",
            f"fusevib {__version__}{' (quick run)' if quick else ''}. R. Thomas, M.S. thesis, "
            "University of North Dakota, 2015.",
            sections,
        )
        atomic_write_text(staging / "report.html", document)
        atomic_write_text(staging / MARKER, marker_text(__version__))
        install_report(staging, target)
    except BaseException:
        with contextlib.suppress(OSError):
            shutil.rmtree(staging)
        raise
    return target
