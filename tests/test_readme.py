"""README.md tells the truth: its shell examples run, its module table and its Python import.

**Shell examples** (``test_every_readme_shell_example_runs``). Every ```` ```bash ```` block is
read in README order, a line ending in ``\\`` joined with the next, a ``#`` comment dropped:

* a line starting with ``fusevib `` is a command, run in-process through the console script's
  entry point :func:`fusevib.cli.main` and expected to exit with code 0, except
  ``fusevib reproduce``, which takes minutes (``tests/report`` runs it);
* ``cd DIR`` changes the directory the next commands run in;
* any other line (the set-up commands, ``source .venv/bin/activate``) is not run.

The commands run in one temporary directory, in order (``identify --out model.json`` before
``predict model.json ...``); the README's own ``fusevib init example-data`` writes the files they
read. An optional part ``[...]`` is run with its brackets dropped, and a word with alternatives
(``wings|points``) once per alternative. A comment that shows JSON (``# {"fit_percent": ...}``)
names keys the command prints; when it is valid JSON its numbers are also the printed ones, to
1 %. A comment of comma-separated names (``# time,w``) is the header of the ``--out`` CSV.

**Module table** (``test_module_table_names_import``), the ``| module | what |`` table of the
Library section. The first column holds one or more backticked modules (a later one without
``fusevib.`` is a sibling of the first: ``fusevib.analysis.modal_reduction``, ``newmark``). In
the second column, every backticked *dotted name* (``Flight``, ``aircraft.AircraftConfig``) is
importable from one of the row's modules: ``from module import first`` (an attribute or a
submodule), then each further part an attribute. Other backticked text is not a name: an
attribute or method of the name before it starts with a dot (``.fit``, ``.model_``), a file
name ends in its extension (``metrics.json``), and code or commands hold other characters
(``fit(u, y, dt=...)``, ``fusevib reproduce``).

**Python blocks** (``test_python_blocks_import_what_they_use``): each ```` ```python ```` block's
imports run, and every ``fv.<name>`` it uses is an attribute of :mod:`fusevib`; the Library
block runs whole, and the turbulence block is ``examples/predict_in_turbulence.py``
(``tests/test_examples.py`` runs that file).
"""

from __future__ import annotations

import ast
import importlib
import itertools
import json
import math
import re
import shlex
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from fusevib.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")

#: Commands not run here, by their first word after ``fusevib``.
NOT_RUN = {"reproduce": "takes minutes; tests/report/test_reproduce.py runs it (--quick)"}


def fenced_blocks(text: str, language: str) -> list[str]:
    """The bodies of the ```` ```language ```` blocks of ``text``, in order."""
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.S | re.M)


def shell_lines(text: str) -> list[tuple[list[str], str]]:
    """Each line of the bash blocks, continuations joined: its words and its comment."""
    lines = []
    for block in fenced_blocks(text, "bash"):
        for line in re.sub(r"\\\n", " ", block).splitlines():
            # a comment starts at a "#" after a space (the commands quote no "#")
            command, _, comment = re.sub(r"(^|\s)#", "\0", line, count=1).partition("\0")
            words = shlex.split(command)
            if words:
                lines.append((words, comment.strip()))
    return lines


def expand(words: list[str]) -> list[list[str]]:
    """Drop the brackets of optional parts; one word list per alternative (``a|b``)."""
    plain = [w.removeprefix("[").removesuffix("]") for w in words]
    choices = [w.split("|") if "|" in w and not w.startswith("'") else [w] for w in plain]
    return [list(combination) for combination in itertools.product(*choices)]


def test_shell_line_rules() -> None:
    text = (
        "```bash\nfusevib frf a.toml [--inputs wings|points] \\\n    --out f.csv  # time,w\n"
        "cd there\nfusevib x --sensors 'V_*' [--json]\n```\n"
    )
    lines = shell_lines(text)
    assert lines == [
        (["fusevib", "frf", "a.toml", "[--inputs", "wings|points]", "--out", "f.csv"], "time,w"),
        (["cd", "there"], ""),
        (["fusevib", "x", "--sensors", "V_*", "[--json]"], ""),
    ]
    assert expand(lines[0][0]) == [
        ["fusevib", "frf", "a.toml", "--inputs", "wings", "--out", "f.csv"],
        ["fusevib", "frf", "a.toml", "--inputs", "points", "--out", "f.csv"],
    ]
    assert expand(lines[2][0]) == [["fusevib", "x", "--sensors", "V_*", "--json"]]


def _json_numbers(value: Any, path: str = "") -> dict[str, float]:
    if isinstance(value, dict):
        return {
            k: v
            for key, item in value.items()
            for k, v in _json_numbers(item, f"{path}.{key}").items()
        }
    if isinstance(value, int | float) and not isinstance(value, bool):
        return {path: float(value)}
    return {}


def check_comment(comment: str, words: list[str], out: str, cwd: Path) -> list[str]:
    """What the comment after a command shows, checked against what it printed or wrote."""
    problems: list[str] = []
    if comment.startswith("{"):
        printed = json.loads(out)
        for key in re.findall(r'"(\w+)"', comment):
            if key not in json.dumps(printed):
                problems.append(f"prints no key {key!r}")
        try:
            shown = json.loads(comment)
        except json.JSONDecodeError:
            return problems
        for path, value in _json_numbers(shown).items():
            got = _json_numbers(printed).get(path)
            if got is None or not math.isclose(got, value, rel_tol=0.01):
                problems.append(f"prints {path} = {got}, the comment shows {value}")
    elif re.fullmatch(r"\w+(,\w+)+", comment) and "--out" in words:
        out_file = cwd / words[words.index("--out") + 1]
        header = out_file.read_text(encoding="utf-8").split("\n", 1)[0]
        if header != comment:
            problems.append(
                f"{out_file.name} has the header {header!r}, the comment shows it as {comment!r}"
            )
    return problems


def test_every_readme_shell_example_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    ran, problems = [], []
    for words, comment in shell_lines(README):
        if words[0] == "cd":
            monkeypatch.chdir(Path.cwd() / words[1])
            continue
        if words[0] != "fusevib" or words[1] in NOT_RUN:
            continue
        for command in expand(words):
            capsys.readouterr()
            code = main(command[1:])
            out, err = capsys.readouterr()
            line = shlex.join(command)
            ran.append(line)
            if code != 0:
                problems.append(f"{line}: exit code {code}: {err.strip()}")
                continue
            problems += [f"{line}: {p}" for p in check_comment(comment, command, out, Path.cwd())]
    assert not problems, "\n".join(problems)
    assert any(line.startswith("fusevib init example-data") for line in ran)
    assert len(ran) >= 20, ran
    # the README says init aircraft writes the same file as the example data's aircraft.toml
    assert Path("my-aircraft.toml").read_bytes() == Path("aircraft.toml").read_bytes()


# --- the module table -------------------------------------------------------------------------

DOTTED_NAME = re.compile(r"[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*")
FILE_EXTENSIONS = (".json", ".html", ".csv", ".toml", ".nc", ".mat", ".md", ".py", ".png")


def module_table(text: str) -> list[tuple[list[str], list[str]]]:
    """The rows of the ``| module | what |`` table: the modules, the names (see the docstring)."""
    section = text.split("\n| module | what |\n", 1)[1]
    rows = []
    for line in section.splitlines()[1:]:
        if not line.startswith("|"):
            break
        first, second = (cell.strip() for cell in line.strip("|").split("|", 1))
        modules = re.findall(r"`([^`]+)`", first)
        package = modules[0].rsplit(".", 1)[0]
        modules = [m if m.startswith("fusevib") else f"{package}.{m}" for m in modules]
        names = [
            code
            for code in re.findall(r"`([^`]+)`", second)
            if DOTTED_NAME.fullmatch(code) and not code.endswith(FILE_EXTENSIONS)
        ]
        rows.append((modules, names))
    return rows


def import_from(module: str, dotted: str) -> object:
    """``from module import first``, then the further parts of ``dotted`` as attributes."""
    first, *rest = dotted.split(".")
    found: object = importlib.import_module(module)
    for part in (first, *rest):
        try:
            found = getattr(found, part)
        except AttributeError:
            if not isinstance(found, ModuleType):
                raise
            found = importlib.import_module(f"{found.__name__}.{part}")
    return found


def test_module_table_rule() -> None:
    text = (
        "x\n| module | what |\n|---|---|\n"
        "| `fusevib.analysis.modal`, `newmark` | `modal_analysis` (`.x`, `f(a)`), `metrics.json`, "
        "`newmark`; `aircraft.AircraftConfig` |\n\nafter\n"
    )
    assert module_table(text) == [
        (
            ["fusevib.analysis.modal", "fusevib.analysis.newmark"],
            ["modal_analysis", "newmark", "aircraft.AircraftConfig"],
        )
    ]
    assert import_from("fusevib.structure", "aircraft.AircraftConfig").__name__ == "AircraftConfig"
    with pytest.raises(ModuleNotFoundError):
        import_from("fusevib.sensing", "read_layout")


def test_module_table_names_import() -> None:
    rows = module_table(README)
    assert len(rows) >= 15
    missing = []
    for modules, names in rows:
        for name in names:
            for module in modules:
                try:
                    import_from(module, name)
                    break
                except (AttributeError, ImportError):
                    continue
            else:
                missing.append(f"{name} from {' or '.join(modules)}")
    assert not missing, missing


# --- the Python blocks ------------------------------------------------------------------------


def test_python_blocks_import_what_they_use() -> None:
    import fusevib

    blocks = fenced_blocks(README, "python")
    assert len(blocks) >= 3
    for block in blocks:
        tree = ast.parse(block)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom):
                exec(compile(ast.Module([node], type_ignores=[]), "<README>", "exec"), {})
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id == "fv"
            ):
                assert hasattr(fusevib, node.attr), f"fv.{node.attr}"
    example = (ROOT / "examples" / "predict_in_turbulence.py").read_text(encoding="utf-8")
    assert blocks[0] in example  # README: "This is examples/predict_in_turbulence.py"


def test_the_library_block_runs() -> None:
    block = next(b for b in fenced_blocks(README, "python") if "fv.thesis_3dof()" in b)
    namespace: dict[str, Any] = {}
    exec(compile(block, "<README Library>", "exec"), namespace)
    assert namespace["sim"].outputs.values.shape == (10001, 3)
