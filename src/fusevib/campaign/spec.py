"""A campaign as frozen dataclasses: what it flies, what it sweeps, what it does per case.

:class:`CampaignSpec` is built from CAMPAIGN.toml by :func:`fusevib.campaign.spec_file.read_campaign`
(the file's keys are described there). It is hashable, and :meth:`CampaignSpec.to_json` gives
its canonical JSON (floats exact, keys sorted): the store keeps it, and a rerun is compared
against it. Files it names (aircraft, layouts, predictor) are held by content, so a changed
file is a different campaign.
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
import math
from dataclasses import dataclass
from typing import Any

from fusevib.loads.turbulence import Severity, SpectrumModel
from fusevib.sensing.electronics import MeasurementChain
from fusevib.sensing.piezo import PatchLayout
from fusevib.structure.aircraft import AircraftConfig

#: Format of the spec stored in the dataset.
SPEC_FORMAT = "fusevib.campaign/1"
#: The swept axes, in the order of the dataset's dimensions.
AXES: tuple[str, ...] = (
    "seed",
    "severity",
    "airspeed_m_s",
    "altitude_m",
    "payload_kg",
    "layout",
    "order",
    "lead_samples",
)
#: Axes that describe the air and the aircraft (a training subset is chosen on these).
CONDITION_AXES: tuple[str, ...] = ("seed", "severity", "airspeed_m_s", "altitude_m", "payload_kg")
#: Most cases a campaign may hold: a bound far above any study, to catch a typo early.
MAX_CASES = 1_000_000


class TaskKind(enum.Enum):
    """What a campaign does with each case."""

    FLY = "fly"  # fly only: summary statistics of the record
    FIT_AND_SCORE = "fit-and-score"  # fit on the training cases, score the rest
    SCORE = "score"  # score a given predictor file on every case


@dataclass(frozen=True)
class LayoutChoice:
    """One patch layout of the ``patches`` axis: its label and its patches on one wing.

    Attributes
    ----------
    label : str
        ``"uniform-<k>"`` for ``k`` equal patches tiling the span, else the layout file's name.
    x_start, x_end : tuple of float
        Patch ends along the span from the root (m).
    h31 : tuple of float
        Piezoelectric constants (V/m).
    h_s, h_b : tuple of float
        Patch and substrate thicknesses (m).
    """

    label: str
    x_start: tuple[float, ...]
    x_end: tuple[float, ...]
    h31: tuple[float, ...]
    h_s: tuple[float, ...]
    h_b: tuple[float, ...]

    @property
    def n_patches(self) -> int:
        """Patches on one wing (the other wing carries their mirror image)."""
        return len(self.x_start)

    def patch_layout(self) -> PatchLayout:
        """Return the :class:`~fusevib.sensing.piezo.PatchLayout` of these patches."""
        return PatchLayout(
            x_start=list(self.x_start),  # type: ignore[arg-type]
            x_end=list(self.x_end),  # type: ignore[arg-type]
            h31=list(self.h31),  # type: ignore[arg-type]
            h_s=list(self.h_s),  # type: ignore[arg-type]
            h_b=list(self.h_b),  # type: ignore[arg-type]
        )

    @classmethod
    def from_layout(cls, label: str, layout: PatchLayout) -> LayoutChoice:
        """Wrap a :class:`~fusevib.sensing.piezo.PatchLayout` under ``label``."""

        def floats(values: Any) -> tuple[float, ...]:
            return tuple(float(v) for v in values)

        return cls(
            label,
            floats(layout.x_start),
            floats(layout.x_end),
            floats(layout.h31),
            floats(layout.h_s),
            floats(layout.h_b),
        )


@dataclass(frozen=True)
class Sweep:
    """The axes of a campaign: each a tuple of values; the cases are their product.

    Attributes
    ----------
    seed : tuple of int
        Replicate numbers (the flights' seeds derive from them and the campaign seed).
    severity : tuple of Severity
        Turbulence severities.
    airspeed_m_s, altitude_m : tuple of float
        Flight conditions (m/s, m).
    payload_kg : tuple of float
        Payload point mass (kg; 0: none).
    layout : tuple of LayoutChoice
        Patch layouts.
    order : tuple of int
        Predictor orders; 0 means automatic (up to ``max_order``, by held-out fit).
    lead_samples : tuple of int
        Predictor leads (samples).
    """

    seed: tuple[int, ...] = (1,)
    severity: tuple[Severity, ...] = (Severity.MODERATE,)
    airspeed_m_s: tuple[float, ...] = (25.0,)
    altitude_m: tuple[float, ...] = (100.0,)
    payload_kg: tuple[float, ...] = (0.0,)
    layout: tuple[LayoutChoice, ...] = ()
    order: tuple[int, ...] = (10,)
    lead_samples: tuple[int, ...] = (0,)

    def values(self, axis: str) -> tuple[Any, ...]:
        """Coordinate values of ``axis`` as stored: strings for severity and layout."""
        raw = getattr(self, axis)
        if axis == "severity":
            return tuple(s.value for s in raw)
        if axis == "layout":
            return tuple(c.label for c in raw)
        return tuple(raw)

    @property
    def shape(self) -> tuple[int, ...]:
        """Length of each axis, in :data:`AXES` order."""
        return tuple(len(getattr(self, axis)) for axis in AXES)


@dataclass(frozen=True)
class PredictorSpec:
    """How predictors are fitted (fit-and-score), or which one is scored (score).

    Attributes
    ----------
    outputs : tuple of str
        Fuselage DOFs predicted (``"z"``, ``"rx"``, ...): the dataset's ``dof`` dimension.
    max_order : int
        Largest order an automatic order (0 on the ``order`` axis) considers.
    horizon : int or None
        Block rows of the subspace fit; None: automatic.
    stable : bool
        Reflect identified poles outside the unit circle.
    file : str or None
        Score: the predictor file (absolute path).
    file_sha256 : str or None
        Its content's SHA-256, so that a changed file is a different campaign.
    """

    outputs: tuple[str, ...] = ("z", "rx", "ry")
    max_order: int = 20
    horizon: int | None = None
    stable: bool = False
    file: str | None = None
    file_sha256: str | None = None


@dataclass(frozen=True)
class CampaignSpec:
    """A campaign: the aircraft, the flights, the sweep and the task per case.

    Attributes
    ----------
    task : TaskKind
        Fly only, fit and score, or score a given predictor.
    seed : int
        Campaign seed (non-negative).
    aircraft : AircraftConfig
        The aircraft, before any payload of the sweep is added.
    aircraft_source : str
        Where it came from (``"default"`` or the file's name).
    n_modes : int
        Modes of the FE model kept.
    duration_s, dt_s : float
        Record length and sample time (s).
    turbulence : SpectrumModel
        Dryden or von Karman.
    chain : MeasurementChain
        The electronics after each patch (its seed is replaced per case).
    payload_position_m : tuple of float
        Where the payload point mass sits (m, aircraft axes from the fuselage centre).
    sweep : Sweep
        The axes.
    train : tuple of (str, tuple) pairs
        Fit-and-score: for each condition axis named, the values a predictor is trained on.
    predictor : PredictorSpec
        How predictors are fitted or which one is scored.
    """

    task: TaskKind
    seed: int
    aircraft: AircraftConfig
    aircraft_source: str
    n_modes: int
    duration_s: float
    dt_s: float
    turbulence: SpectrumModel
    chain: MeasurementChain
    payload_position_m: tuple[float, float, float]
    sweep: Sweep
    train: tuple[tuple[str, tuple[Any, ...]], ...]
    predictor: PredictorSpec

    @property
    def n_cases(self) -> int:
        """Number of cases (the product of the axes' lengths)."""
        return math.prod(self.sweep.shape)

    @property
    def dofs(self) -> tuple[str, ...]:
        """The dataset's ``dof`` dimension: the fuselage DOFs predicted or summarised."""
        return self.predictor.outputs

    def to_json(self) -> str:
        """Canonical JSON of the spec (sorted keys): what a rerun is compared against."""
        return json.dumps({"format": SPEC_FORMAT, **_plain(self)}, sort_keys=True)

    @property
    def digest(self) -> str:
        """SHA-256 of :meth:`to_json` (hex)."""
        return hashlib.sha256(self.to_json().encode()).hexdigest()


def _plain(value: Any) -> Any:
    """Dataclasses, enums and tuples as JSON-ready values (floats kept exact by ``repr``)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    return value
