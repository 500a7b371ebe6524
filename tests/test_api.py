"""The flat public API: ``docs/api.md`` lists exactly ``fusevib.__all__``; imports stay light."""

import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

import fusevib

API_PAGE = Path(__file__).parent.parent / "docs" / "api.md"
ROW = re.compile(r"^\| `(?P<name>\w+)` \| .* \| `(?P<home>fusevib(\.\w+)*)` \|$")


def rows() -> list[tuple[str, str]]:
    found = []
    for line in API_PAGE.read_text(encoding="utf-8").splitlines():
        match = ROW.match(line)
        if match:
            found.append((match["name"], match["home"]))
    return found


def documented() -> dict[str, str]:
    return dict(rows())


def test_the_api_page_lists_exactly_the_public_names_once_each():
    names = [name for name, _ in rows()]
    assert len(names) == len(set(names))
    assert set(names) == set(fusevib.__all__) - {"__version__"}


@pytest.mark.parametrize(("name", "home"), sorted(documented().items()))
def test_every_listed_name_imports_from_its_home(name: str, home: str):
    value = getattr(fusevib, name)
    assert getattr(importlib.import_module(home), name) is value


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="has no attribute 'Flihgt'"):
        fusevib.Flihgt  # noqa: B018


def test_import_fusevib_leaves_the_optional_libraries_alone():
    """The library core imports neither plotting, CLI, dataset nor python-control libraries."""
    code = (
        "import sys, fusevib as fv; fv.Flight; fv.FuselagePredictor; fv.simulate; "
        "print(' '.join(m for m in ('matplotlib', 'typer', 'rich', 'xarray', 'control') "
        "if m in sys.modules))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == ""
