"""The cases of a campaign: the product of its axes, each with seeds of its own.

A case's flight seeds come from :class:`numpy.random.SeedSequence` with the campaign seed and
a SHA-256 digest of the case's *flight coordinates* (seed, severity, airspeed, altitude,
payload) as entropy: not Python's ``hash`` (salted per process), and not the case's position,
so that the results depend neither on the worker nor on the order of the cases or of an
axis's values. Layouts, orders and leads are left out on purpose: cases that differ only in
them fly the same air (common random numbers), so that their fits compare designs, not
realisations.

In a fit-and-score campaign the cases fall into *groups*, one per combination of the axes
that ``[train]`` does not name (layouts, orders and leads always among them); each group's
predictor is fitted on its training cases (the product of the ``[train]`` values) and scores
the others.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from fusevib.campaign.spec import AXES, CONDITION_AXES, CampaignSpec, TaskKind


@dataclass(frozen=True)
class Case:
    """One case: its position along every axis and its coordinate values.

    Attributes
    ----------
    index : tuple of int
        Position along each axis, in :data:`~fusevib.campaign.spec.AXES` order.
    values : tuple
        The coordinate values (as the dataset stores them: strings for severity and layout,
        0 for an automatic order), in the same order.
    """

    index: tuple[int, ...]
    values: tuple[Any, ...]

    def value(self, axis: str) -> Any:
        """Coordinate value of ``axis``."""
        return self.values[AXES.index(axis)]

    def coordinates(self) -> dict[str, Any]:
        """Axis name -> value."""
        return dict(zip(AXES, self.values, strict=True))

    def label(self) -> str:
        """``seed=1, severity=moderate, ...``: the case for a message."""
        return ", ".join(f"{a}={v}" for a, v in zip(AXES, self.values, strict=True))


def iter_cases(spec: CampaignSpec) -> Iterator[Case]:
    """Yield every case of ``spec``, the last axis fastest (C order of the dataset).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Yields
    ------
    Case
    """
    axes = [spec.sweep.values(axis) for axis in AXES]
    for index in itertools.product(*(range(len(values)) for values in axes)):
        yield Case(index, tuple(values[i] for values, i in zip(axes, index, strict=True)))


def _digest_words(payload: dict[str, Any]) -> list[int]:
    """SHA-256 of canonical JSON (sorted keys, floats by ``repr``) as eight 32-bit words."""
    digest = hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).digest()
    return [int.from_bytes(digest[k : k + 4], "little") for k in range(0, 32, 4)]


def flight_coordinates(case: Case) -> dict[str, Any]:
    """Return the coordinates a case's flight seeds derive from (the condition axes)."""
    return {axis: case.value(axis) for axis in CONDITION_AXES}


def case_seeds(campaign_seed: int, case: Case) -> tuple[int, int]:
    """Return the turbulence and sensor-noise seeds of ``case``'s flight (31-bit each).

    Parameters
    ----------
    campaign_seed : int
        The campaign seed (non-negative).
    case : Case
        The case.

    Returns
    -------
    turbulence_seed, noise_seed : int
        ``SeedSequence([campaign_seed, *sha256 words of the flight coordinates])``'s first
        two 32-bit words, shifted right by one bit.
    """
    entropy = [int(campaign_seed), *_digest_words(flight_coordinates(case))]
    state = np.random.SeedSequence(entropy).generate_state(2)
    return int(state[0] >> 1), int(state[1] >> 1)


def is_training(spec: CampaignSpec, case: Case) -> bool:
    """Tell whether ``case`` is a training case (fit-and-score: every ``[train]`` value met)."""
    if spec.task is not TaskKind.FIT_AND_SCORE:
        return False
    return all(case.value(axis) in values for axis, values in spec.train)


@dataclass(frozen=True)
class Group:
    """The cases that share one predictor in a fit-and-score campaign.

    Attributes
    ----------
    key : str
        ``group-<12 hex digits>``: a digest of the group's coordinates (stable across runs),
        the predictor's file name.
    coordinates : dict
        The values of the axes ``[train]`` does not name.
    train : tuple of Case
        The training cases (the product of the ``[train]`` values).
    score : tuple of Case
        The others.
    """

    key: str
    coordinates: dict[str, Any]
    train: tuple[Case, ...]
    score: tuple[Case, ...]


def groups(spec: CampaignSpec) -> list[Group]:
    """Return the groups of a fit-and-score campaign (empty for the other tasks).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    list of Group
        In the order of their first case.
    """
    if spec.task is not TaskKind.FIT_AND_SCORE:
        return []
    named = {axis for axis, _ in spec.train}
    free = [axis for axis in AXES if axis not in named]
    found: dict[tuple[Any, ...], tuple[list[Case], list[Case]]] = {}
    for case in iter_cases(spec):
        key = tuple(case.value(axis) for axis in free)
        train, score = found.setdefault(key, ([], []))
        (train if is_training(spec, case) else score).append(case)
    out = []
    for key, (train, score) in found.items():
        coordinates = dict(zip(free, key, strict=True))
        words = _digest_words({"group": coordinates})
        digest = "".join(f"{w:08x}" for w in words)[:12]
        out.append(Group(f"group-{digest}", coordinates, tuple(train), tuple(score)))
    return out
