"""LAYOUT.toml: where the patches are and what they are made of.

::

    h31 = 0.4e9        # V/m, piezoelectric constant (shared; a patch may override)
    h_s = 2e-3         # m, patch thickness
    h_b = 0.115        # m, substrate (beam or wing skin) thickness

    [[patch]]
    x_start = 0.0      # m along the span
    x_end = 0.1

    [[patch]]
    x_start = 0.1
    x_end = 0.2
    h31 = 0.38e9       # optional per-patch values

Errors name the file, the line and the key.
"""

from __future__ import annotations

import math
import os
import re
import tomllib
from pathlib import Path
from typing import Any

from fusevib.core.exceptions import ValidationError
from fusevib.io.text import read_text
from fusevib.sensing.piezo import PatchLayout

SHARED_KEYS = ("h31", "h_s", "h_b")
PATCH_KEYS = ("x_start", "x_end", *SHARED_KEYS)


def _number(value: Any, where: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValidationError(f"{where}: {key}: expected a number, got {value!r:.60}")
    if not math.isfinite(float(value) if abs(value) < 2**1023 else math.inf):
        raise ValidationError(f"{where}: {key}: expected a finite number, got {value!r:.60}")
    return float(value)


def read_layout(path: str | os.PathLike[str]) -> PatchLayout:
    """Read a patch layout (see the module docstring).

    Parameters
    ----------
    path : path-like
        The TOML file; error messages name it (``layout.toml, line 9 ([[patch]] 2): ...``).

    Returns
    -------
    PatchLayout
        The patches, in the file's order.
    """
    source = Path(path)
    text = read_text(
        source, kind="file", expected="a patch layout TOML file", description="a patch layout"
    )
    try:
        content = tomllib.loads(text)
    except (ValueError, RecursionError) as exc:  # TOMLDecodeError; 5000 digits; [[[[...]]]]
        raise ValidationError(f"{source.name}: {exc}") from None
    patch_lines = [
        i + 1
        for i, line in enumerate(text.splitlines())
        if re.match(r"\s*\[\[\s*patch\s*\]\]", line)
    ]

    def where(index: int | None = None) -> str:
        if index is None:
            return source.name
        line = patch_lines[index] if index < len(patch_lines) else "?"
        return f"{source.name}, line {line} ([[patch]] {index + 1})"

    unknown = sorted(set(content) - {*SHARED_KEYS, "patch"})
    if unknown:
        line = next(
            (
                i + 1
                for i, row in enumerate(text.splitlines())
                if row.strip().startswith(unknown[0])
            ),
            "?",
        )
        allowed = ", ".join((*SHARED_KEYS, "[[patch]]"))
        raise ValidationError(
            f"{source.name}, line {line}: unknown key {unknown[0]!r}; expected {allowed}"
        )
    shared = {key: _number(content[key], where(), key) for key in SHARED_KEYS if key in content}
    patches = content.get("patch")
    if not isinstance(patches, list) or not patches:
        raise ValidationError(f"{where()}: expected at least one [[patch]] table")
    columns: dict[str, list[float]] = {key: [] for key in PATCH_KEYS}
    for index, patch in enumerate(patches):
        if not isinstance(patch, dict):
            raise ValidationError(f"{where(index)}: expected a [[patch]] table, got {patch!r:.60}")
        extra = sorted(set(patch) - set(PATCH_KEYS))
        if extra:
            raise ValidationError(
                f"{where(index)}: unknown key {extra[0]!r}; expected {', '.join(PATCH_KEYS)}"
            )
        for key in PATCH_KEYS:
            if key in patch:
                columns[key].append(_number(patch[key], where(index), key))
            elif key in shared:
                columns[key].append(shared[key])
            else:
                raise ValidationError(
                    f"{where(index)}: missing key {key!r} (give it in the patch or at the top)"
                )
    try:
        return PatchLayout(
            x_start=columns["x_start"],  # type: ignore[arg-type]
            x_end=columns["x_end"],  # type: ignore[arg-type]
            h31=columns["h31"],  # type: ignore[arg-type]
            h_s=columns["h_s"],  # type: ignore[arg-type]
            h_b=columns["h_b"],  # type: ignore[arg-type]
        )
    except ValidationError as exc:
        match = re.match(r"patch (\d+): (.*)", str(exc))
        if match:
            raise ValidationError(f"{where(int(match.group(1)) - 1)}: {match.group(2)}") from None
        raise ValidationError(f"{where()}: {exc}") from None
