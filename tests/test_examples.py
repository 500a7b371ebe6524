"""Every script under examples/ runs to completion; the turbulence example stays short."""

import ast
import io
import runpy
import tokenize
from pathlib import Path

import pytest

EXAMPLES_DIR = Path(__file__).parent.parent / "examples"
EXAMPLES = sorted(EXAMPLES_DIR.glob("*.py"))


#: What an example must print, beyond printing something.
EXPECTED = {"predict_in_turbulence.py": "streamed = batch: True"}


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(path, capsys):
    runpy.run_path(str(path), run_name="__main__")
    out = capsys.readouterr().out
    assert out
    assert EXPECTED.get(path.name, "") in out


def code_lines(source: str) -> set[int]:
    """Line numbers holding code: not blank, not only a comment, not the module docstring."""
    tree = ast.parse(source)
    docstring: set[int] = set()
    if (
        tree.body
        and isinstance(tree.body[0], ast.Expr)
        and isinstance(tree.body[0].value, ast.Constant)
    ):
        first = tree.body[0]
        docstring = set(range(first.lineno, (first.end_lineno or first.lineno) + 1))
    lines = set()
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type in (
            tokenize.COMMENT,
            tokenize.NL,
            tokenize.NEWLINE,
            tokenize.INDENT,
            tokenize.DEDENT,
            tokenize.ENDMARKER,
        ):
            continue
        lines.update(range(token.start[0], token.end[0] + 1))
    return lines - docstring


def test_the_turbulence_example_is_twelve_lines_and_two_imports():
    source = (EXAMPLES_DIR / "predict_in_turbulence.py").read_text(encoding="utf-8")
    imports = [n for n in ast.parse(source).body if isinstance(n, ast.Import | ast.ImportFrom)]
    assert len(imports) <= 2
    assert len(code_lines(source)) <= 12


def test_code_lines_counts_statements_not_comments():
    source = '"""Doc\n\nstring."""\n\nimport a  # note\n# only a comment\nx = (1,\n     2)\n'
    assert code_lines(source) == {5, 7, 8}


@pytest.mark.parametrize("page", ["README.md", "docs/api.md"])
def test_the_pages_show_the_turbulence_example_as_it_is(page: str):
    """The first Python block of the README and of the API page is the example, verbatim."""
    source = (EXAMPLES_DIR / "predict_in_turbulence.py").read_text(encoding="utf-8")
    code = source[source.index('"""', 3) + 3 :].strip() + "\n"
    text = (EXAMPLES_DIR.parent / page).read_text(encoding="utf-8")
    block = text.split("```python\n", 1)[1].split("```", 1)[0]
    assert block == code
