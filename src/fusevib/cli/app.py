"""The ``fusevib`` typer app, its entry point and how errors and warnings are shown.

Every error a user can cause (bad option, unknown preset, NaN, unwritable output) ends in one
line on stderr and exit code 2; an unexpected failure ends in one line and exit code 1; Ctrl-C
ends with 130. No traceback is shown (set ``FUSEVIB_DEBUG=1`` to see one).

The commands live in the other modules of :mod:`fusevib.cli`, each registering its commands on
:data:`app` when imported (see :data:`fusevib.cli.COMMAND_MODULES`).
"""

from __future__ import annotations

import os
import sys
import warnings

import typer
from rich.console import Console

from fusevib.core.exceptions import FusevibError, StageError

EXIT_USAGE = 2
EXIT_FAILURE = 1
EXIT_INTERRUPTED = 130

app = typer.Typer(
    name="fusevib",
    help=(
        "Predict a small aircraft's fuselage vibration from strain sensors on its wings.\n\n"
        "Example: fusevib modal --preset thesis-3dof --json"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def console() -> Console:
    """Return the console tables are printed on (stdout, no highlighting, long lines kept whole)."""
    return Console(stderr=False, highlight=False, soft_wrap=True)


def _one_line_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: object = None,
    line: str | None = None,
) -> None:
    """Show a library warning as one line on stderr, without source code."""
    sys.stderr.write(f"fusevib: warning: {_one_line(str(message))}\n")


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


def _is_usage_error(exc: BaseException) -> bool:
    """Tell whether ``exc`` is a click-style command-line error (typer vendors click in recent releases)."""
    return hasattr(exc, "format_message") and isinstance(getattr(exc, "exit_code", None), int)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``fusevib`` console script.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``fusevib``; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        The exit code: 0, 1 (failure), 2 (usage error) or 130 (interrupted).
    """
    command = typer.main.get_command(app)
    debug = os.environ.get("FUSEVIB_DEBUG") == "1"
    try:
        with warnings.catch_warnings():
            if not debug:
                warnings.showwarning = _one_line_warning
            result = command.main(args=argv, prog_name="fusevib", standalone_mode=False)
    except KeyboardInterrupt:
        sys.stderr.write("fusevib: interrupted\n")
        return EXIT_INTERRUPTED
    except StageError as exc:
        if debug:
            raise
        sys.stderr.write(f"fusevib: failed: {_one_line(str(exc))}\n")
        return EXIT_FAILURE
    except FusevibError as exc:
        if debug:
            raise
        sys.stderr.write(f"fusevib: error: {_one_line(str(exc))}\n")
        return EXIT_USAGE
    except OSError as exc:
        if debug:
            raise
        sys.stderr.write(f"fusevib: error: {_one_line(str(exc))}\n")
        return EXIT_FAILURE
    except Exception as exc:
        if _is_usage_error(exc):
            ctx = getattr(exc, "ctx", None)
            name = getattr(ctx, "info_name", None)
            where = f"fusevib {name}" if name and name != "fusevib" else "fusevib"
            message = _one_line(exc.format_message())  # type: ignore[attr-defined]
            if message:  # empty after the help that ``no_args_is_help`` prints
                sys.stderr.write(f"{where}: error: {message}\n")
            return int(exc.exit_code)  # type: ignore[attr-defined]
        if type(exc).__name__ == "Abort":
            sys.stderr.write("fusevib: aborted\n")
            return EXIT_FAILURE
        if debug:
            raise
        sys.stderr.write(f"fusevib: failed: {type(exc).__name__}: {_one_line(str(exc))}\n")
        return EXIT_FAILURE
    return int(result or 0)
