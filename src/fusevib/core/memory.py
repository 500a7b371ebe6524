"""A memory budget, checked before a large allocation rather than after it.

A step that will allocate arrays whose size the user chose (samples, channels, states)
estimates their bytes first and calls :func:`check_memory`, which refuses an estimate above the
budget with the number and the limit. The budget is ``FUSEVIB_MAX_MEMORY`` (bytes, or with a
``K``, ``M``, ``G`` or ``T`` suffix, powers of 1024) when set, else :data:`DEFAULT_FRACTION` of
the machine's physical memory.
"""

from __future__ import annotations

import os
import re

from fusevib.core.exceptions import ValidationError

#: Share of the physical memory one step may plan to use when ``FUSEVIB_MAX_MEMORY`` is unset.
DEFAULT_FRACTION = 0.5
#: The environment variable that sets the budget.
ENVIRONMENT = "FUSEVIB_MAX_MEMORY"
_SIZE = re.compile(r"^\s*(\d+(?:\.\d*)?)\s*([KMGT]?)i?B?\s*$", re.IGNORECASE)
_POWERS = {"": 0, "K": 1, "M": 2, "G": 3, "T": 4}


def physical_memory_bytes() -> int:
    """Return the machine's physical memory (bytes), from ``sysconf``."""
    return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def memory_budget() -> int:
    """Return the largest allocation (bytes) one step may plan: ``FUSEVIB_MAX_MEMORY`` or a share of RAM."""
    text = os.environ.get(ENVIRONMENT)
    if text is None or not text.strip():
        return int(DEFAULT_FRACTION * physical_memory_bytes())
    match = _SIZE.match(text)
    if match is None:
        raise ValidationError(
            f"{ENVIRONMENT}: expected a size in bytes such as 8G, 512M or 1000000, got {text!r}"
        )
    return int(float(match.group(1)) * 1024 ** _POWERS[match.group(2).upper()])


def check_memory(n_bytes: float, what: str, *, advice: str = "a smaller problem") -> None:
    """Refuse a step whose arrays would need more than :func:`memory_budget`.

    Parameters
    ----------
    n_bytes : float
        Estimated peak size of the step's arrays (bytes).
    what : str
        The arguments that sized the step and what they ask for, for the message
        (``"duration_s, dt: 1000001 samples of 152 channels"``).
    advice : str, default "a smaller problem"
        What to choose instead (``"a larger dt or a shorter duration_s"``).
    """
    budget = memory_budget()
    if n_bytes > budget:
        given = os.environ.get(ENVIRONMENT, "").strip()
        source = (
            f"by {ENVIRONMENT}={given}"
            if given
            else f"({DEFAULT_FRACTION:.0%} of this machine's memory; {ENVIRONMENT} sets it)"
        )
        raise ValidationError(
            f"{what} need about {_size(n_bytes)}, more than the {_size(budget)} allowed "
            f"{source}; choose {advice}"
        )


def _size(n_bytes: float) -> str:
    """Say a size in GiB, or in MiB below 1 GiB (``"23.84 GiB"``, ``"100.0 MiB"``)."""
    if n_bytes >= 2**30:
        return f"{n_bytes / 2**30:.2f} GiB"
    return f"{n_bytes / 2**20:.1f} MiB"
