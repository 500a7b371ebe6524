"""State-space models on disk: fusevib's JSON format and MATLAB ``.mat``.

JSON (``format: "fusevib.statespace/1"``)::

    {
      "format": "fusevib.statespace/1",
      "A": [[...]], "B": [[...]], "C": [[...]], "D": [[...]],
      "K": [[...]] or null,          # innovation gain
      "dt": 0.001,                   # s; null for continuous time
      "inputs": ["F_x1", ...], "outputs": ["x2", ...],
      "input_units": ["N", ...], "output_units": ["m", ...],
      "x0": [...] or null,           # initial state used by `fusevib compare/predict`
      "provenance": {...}            # how it was made (method, order, horizons, data, version)
    }

Numbers are written with full float precision, so a model read back is identical.
The ``.mat`` file holds the same keys as MATLAB variables (names as cell arrays, ``K`` and
``x0`` empty when absent, ``provenance`` as a JSON string), ready for ``ss(A, B, C, D, dt)``.
"""

from __future__ import annotations

import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray, as_vector
from fusevib.io.atomic import atomic_write_bytes, atomic_write_text
from fusevib.io.mat_file import load_mat
from fusevib.io.text import read_text

FORMAT = "fusevib.statespace/1"
#: Peak bytes of memory per byte of JSON: ``json`` makes a Python float (24 bytes) and a list
#: slot (8) of each number, from as little as 2 bytes of text (``0,``), and numpy copies the
#: matrices (4 more).
JSON_MEMORY_PER_BYTE = 24.0


@dataclass(frozen=True)
class StoredModel:
    """A model with what travels with it on disk.

    Attributes
    ----------
    model : StateSpaceModel
    x0 : ndarray or None, shape (n_states,)
        Initial state for simulation; ``None`` means zero.
    provenance : dict
        How the model was made (free-form, JSON-serialisable).
    """

    model: StateSpaceModel
    x0: FloatArray | None = None
    provenance: dict[str, Any] = field(default_factory=dict)


def _nested(matrix: FloatArray | None) -> list[list[float]] | None:
    return None if matrix is None else [[float(v) for v in row] for row in np.asarray(matrix)]


def model_to_dict(stored: StoredModel) -> dict[str, Any]:
    """Return the JSON-ready dictionary of a stored model."""
    m = stored.model
    return {
        "format": FORMAT,
        "A": _nested(m.A),
        "B": _nested(m.B),
        "C": _nested(m.C),
        "D": _nested(m.D),
        "K": _nested(m.K),
        "dt": m.dt,
        "inputs": list(m.input_names),
        "outputs": list(m.output_names),
        "input_units": list(m.input_units),
        "output_units": list(m.output_units),
        "states": list(m.state_names),
        "x0": None if stored.x0 is None else [float(v) for v in stored.x0],
        "provenance": stored.provenance,
    }


def write_model(path: str | os.PathLike[str], stored: StoredModel) -> None:
    """Write ``stored`` atomically as JSON (``.json``) or MATLAB (``.mat``), by extension."""
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix == ".json":
        atomic_write_text(target, json.dumps(model_to_dict(stored), indent=1) + "\n")
    elif suffix == ".mat":
        atomic_write_bytes(target, _mat_bytes(stored))
    else:
        raise ValidationError(f"path: expected a .json or .mat file name, got {target.name!r}")


def _mat_bytes(stored: StoredModel) -> bytes:
    import scipy.io

    content = model_to_dict(stored)
    m = stored.model
    variables: dict[str, Any] = {
        "A": m.A,
        "B": m.B,
        "C": m.C,
        "D": m.D,
        "K": np.zeros((0, 0)) if m.K is None else m.K,
        "dt": np.nan if m.dt is None else m.dt,
        "x0": np.zeros(0) if stored.x0 is None else stored.x0,
        "format": FORMAT,
        "provenance": json.dumps(content["provenance"]),
    }
    for key in ("inputs", "outputs", "input_units", "output_units", "states"):
        cell = np.empty((len(content[key]),), dtype=object)
        cell[:] = content[key]
        variables[key] = cell
    buffer = io.BytesIO()
    scipy.io.savemat(buffer, variables, oned_as="column")  # type: ignore[arg-type]
    return buffer.getvalue()


def read_model(path: str | os.PathLike[str]) -> StoredModel:
    """Read a model written by :func:`write_model` (JSON or ``.mat``).

    Parameters
    ----------
    path : path-like
        The file; error messages name it (``model.json: missing key 'A'``).

    Returns
    -------
    StoredModel
        The model, its initial state (or ``None``) and its provenance.
    """
    source = Path(path)
    if not source.is_file():
        raise ValidationError(f"file {str(source)!r} does not exist")
    if source.suffix.lower() == ".mat":
        content = _read_mat_model(source)
    else:
        content = read_json(source, kind="file", expected="a fusevib model JSON file")
    return model_from_dict(content, source.name)


def read_json(path: str | os.PathLike[str], *, kind: str, expected: str) -> Any:
    """Read a JSON file (UTF-8, a byte-order mark allowed), its size checked first.

    Parameters
    ----------
    path : path-like
        The file; error messages name it (``model.json is not valid JSON (line 3, ...``).
    kind : str
        What the file is called when it is missing (``"predictor file"``).
    expected : str
        What it should be (``"a fusevib model JSON file"``).

    Returns
    -------
    object
        The decoded JSON value.
    """
    source = Path(path)
    text = read_text(
        source, kind=kind, expected=expected, bytes_per_file_byte=JSON_MEMORY_PER_BYTE, what="JSON"
    )
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValidationError(
            f"{source.name} is not valid JSON (line {exc.lineno}, column {exc.colno}): "
            f"{exc.msg}; expected {expected}"
        ) from None
    except (ValueError, RecursionError) as exc:  # a 5000-digit number; nesting too deep
        raise ValidationError(
            f"{source.name} is not valid JSON: {exc}; expected {expected}"
        ) from None


def model_from_dict(content: Any, where: str = "model") -> StoredModel:
    """Build a :class:`StoredModel` from the dictionary form, checking every key."""
    if not isinstance(content, dict):
        raise ValidationError(f"{where}: expected a JSON object, got {type(content).__name__}")
    if content.get("format") != FORMAT:
        raise ValidationError(f"{where}: expected format {FORMAT!r}, got {content.get('format')!r}")
    for key in ("A", "B", "C", "D", "dt", "inputs", "outputs"):
        if key not in content:
            raise ValidationError(f"{where}: missing key {key!r}")
    for key in ("inputs", "outputs", "input_units", "output_units", "states"):
        if not isinstance(content.get(key) or [], list | tuple):
            raise ValidationError(
                f"{where}: {key}: expected a list of names, got {content[key]!r:.60}"
            )
    provenance = content.get("provenance") or {}
    if not isinstance(provenance, dict):
        raise ValidationError(
            f"{where}: provenance: expected a JSON object, got {type(provenance).__name__}"
        )
    try:
        model = StateSpaceModel(
            A=np.array(content["A"], dtype=float),
            B=np.array(content["B"], dtype=float),
            C=np.array(content["C"], dtype=float),
            D=np.array(content["D"], dtype=float),
            K=None if content.get("K") is None else np.array(content["K"], dtype=float),
            dt=content["dt"],
            input_names=tuple(content["inputs"]),
            output_names=tuple(content["outputs"]),
            input_units=tuple(content.get("input_units") or ()),
            output_units=tuple(content.get("output_units") or ()),
            state_names=tuple(content.get("states") or ()),
        )
        x0 = content.get("x0")
        start = None if x0 is None else np.array(as_vector(x0, "x0", length=model.n_states))
    except (TypeError, ValueError, OverflowError) as exc:  # ragged, text, 1e400 as an integer
        raise ValidationError(f"{where}: {exc}") from None
    return StoredModel(model=model, x0=start, provenance=dict(provenance))


def _read_mat_model(source: Path) -> dict[str, Any]:
    raw = load_mat(source, squeeze_me=False)

    def first(key: str, default: Any) -> Any:
        value = np.asarray(raw.get(key, default)).reshape(-1)
        return value[0] if value.size else default

    def names(key: str) -> list[str]:
        value = raw.get(key)
        if value is None:
            return []
        cells = [np.asarray(v).reshape(-1) for v in np.asarray(value).reshape(-1)]
        return [str(cell[0]) if cell.size else "" for cell in cells]

    def matrix(key: str) -> Any:
        value = raw.get(key)
        return None if value is None or np.size(value) == 0 else np.asarray(value, dtype=float)

    try:
        dt = float(first("dt", np.nan))
        x0 = matrix("x0")
        provenance = first("provenance", None)
        return {
            "format": str(first("format", "")),
            "A": matrix("A"),
            "B": matrix("B"),
            "C": matrix("C"),
            "D": matrix("D"),
            "K": matrix("K"),
            "dt": None if np.isnan(dt) else dt,
            "inputs": names("inputs"),
            "outputs": names("outputs"),
            "input_units": names("input_units"),
            "output_units": names("output_units"),
            "states": names("states"),
            "x0": None if x0 is None else x0.reshape(-1).tolist(),
            "provenance": {} if provenance is None else json.loads(str(provenance)),
        }
    except (TypeError, ValueError, IndexError, OverflowError, RecursionError) as exc:
        raise ValidationError(f"{source.name}: not a fusevib model: {exc}") from None
