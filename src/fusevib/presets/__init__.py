"""Built-in models, each bundled with its named load cases."""

from collections.abc import Callable
from typing import Any

from fusevib.core.exceptions import ValidationError
from fusevib.presets.registry import Preset
from fusevib.presets.thesis_3dof import SineReading, thesis_3dof, thesis_eq_2_26_state_space

_PRESETS: dict[str, Callable[..., Preset]] = {"thesis-3dof": thesis_3dof}

#: Names accepted by :func:`get_preset` and the CLI's ``--preset``.
PRESET_NAMES: tuple[str, ...] = tuple(_PRESETS)


def get_preset(name: str, **options: Any) -> Preset:
    """Build the preset called ``name``, passing it the keyword ``options``."""
    if name not in _PRESETS:
        raise ValidationError(
            f"preset: unknown preset {name!r}; expected one of: {', '.join(PRESET_NAMES)}"
        )
    return _PRESETS[name](**options)


__all__ = [
    "PRESET_NAMES",
    "Preset",
    "SineReading",
    "get_preset",
    "thesis_3dof",
    "thesis_eq_2_26_state_space",
]
