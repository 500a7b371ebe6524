"""The bad-input suite: careless or unlucky command lines, run through the real CLI.

Every case runs ``fusevib.cli.main`` (the console script's entry point) in its own copy of a
workspace holding the example data, a model, a predictor and a set of damaged files. For each
it asserts

- the exit code: 2 for a user's mistake, 1 for a failure;
- exactly one line on stderr, matching the case's pattern, and no traceback;
- no new file (hidden staging files included), and every file that was there byte-identical.

The cases are grouped by the finding of issue 14 they cover (``F1`` ... ``F9``); the others
are the wider sweep over every command's arguments.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shlex
import shutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from fusevib.cli import main
from fusevib.io.example_data import write_example_data

USAGE, FAILURE = 2, 1


@dataclass(frozen=True)
class Case:
    """One command line, what it must exit with, and the pattern of its one stderr line."""

    id: str
    argv: str
    code: int
    pattern: str
    env: dict[str, str] = field(default_factory=dict)
    setup: Callable[[Path], None] | None = None


def _write(name: str, content: bytes) -> Callable[[Path], None]:
    def setup(directory: Path) -> None:
        (directory / name).write_bytes(content)

    return setup


def _sparse(name: str, size: int) -> Callable[[Path], None]:
    def setup(directory: Path) -> None:
        with (directory / name).open("wb") as handle:
            handle.write(b"time,a\n0,1\n")
            handle.truncate(size)

    return setup


def _fifo(name: str) -> Callable[[Path], None]:
    def setup(directory: Path) -> None:
        os.mkfifo(directory / name)

    return setup


def _socket(name: str) -> Callable[[Path], None]:
    def setup(directory: Path) -> None:
        import socket

        server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        server.bind(str(directory / name))  # the socket file stays after the close
        server.close()

    return setup


def _symlink_to_input(name: str, target: str) -> Callable[[Path], None]:
    def setup(directory: Path) -> None:
        (directory / name).symlink_to(target)

    return setup


def _hardlink_to_input(name: str, target: str) -> Callable[[Path], None]:
    def setup(directory: Path) -> None:
        (directory / name).hardlink_to(directory / target)

    return setup


GIB = 2**30
ID = "identify data.csv --input F1,F3 --output z"
PF = "predictor fit flight1.csv --sensors s1,s2 --outputs z"
SHAPE = "shape voltages.csv --layout layout.toml --boundary cantilever"
GT = "gust turbulence --altitude 100 --airspeed 25 --duration 1 --dt 0.01"
GD = "gust discrete --gradient-length 20 --airspeed 25 --duration 1 --dt 0.01"
SIM = "simulate --preset thesis-3dof --load step --duration 1 --dt 0.01"
FRF = "frf --preset thesis-3dof --fmin 0 --fmax 40 --n 11"
FLY = "fly aircraft.toml --turbulence light --duration 1"
INPUT_AGAIN = r"--out: '.*' is also an input \('.*'\); choose another output name"
FE = "frf-estimate short.csv --excitation F1 --response z"
IF = "identify-frf beam_frf.uff"
UP = "update aircraft.toml gvt.uff --parameters wing.section.thickness"

CASES: list[Case] = [
    # F1: --out is the command's own input
    Case(
        "F1-predict-out-is-data",
        "predict model.json validation.csv --out validation.csv",
        USAGE,
        INPUT_AGAIN,
    ),
    Case(
        "F1-predict-out-is-model",
        "predict model.json validation.csv --out model.json",
        USAGE,
        INPUT_AGAIN,
    ),
    Case("F1-identify-out-is-data", f"{ID} --out data.csv", USAGE, INPUT_AGAIN),
    Case(
        "F1-identify-out-is-second-data",
        "identify data.csv flight1.csv --input F1,F3 --output z --out flight1.csv",
        USAGE,
        INPUT_AGAIN,
    ),
    Case(
        "F1-identify-out-is-data-mat",
        "identify data.mat --input F1,F3 --output z --out data.mat",
        USAGE,
        INPUT_AGAIN,
        setup=None,
    ),
    Case("F1-shape-out-is-layout", f"{SHAPE} --out layout.toml", USAGE, INPUT_AGAIN),
    Case("F1-shape-out-is-voltages", f"{SHAPE} --out voltages.csv", USAGE, INPUT_AGAIN),
    Case(
        "F1-simulate-out-is-forces",
        "simulate aircraft.toml --forces forces.csv --out forces.csv",
        USAGE,
        INPUT_AGAIN,
    ),
    Case(
        "F1-simulate-out-is-aircraft",
        "simulate aircraft.toml --load validation-step --duration 0.1 --dt 0.01 --out aircraft.toml",
        USAGE,
        INPUT_AGAIN,
    ),
    Case(
        "F1-frf-out-is-aircraft",
        "frf aircraft.toml --fmin 0 --fmax 10 --n 3 --out aircraft.toml",
        USAGE,
        INPUT_AGAIN,
    ),
    Case(
        "F1-predictor-out-is-flight",
        f"{PF} --out flight1.csv",
        USAGE,
        r"--out: expected a \.json file name|" + INPUT_AGAIN,
    ),
    Case(
        "F1-predictor-out-is-json-input",
        "predictor fit flight1.json --sensors s1,s2 --outputs z --out flight1.json",
        USAGE,
        INPUT_AGAIN,
        setup=None,
    ),
    Case(
        "F1-fly-out-is-aircraft",
        "fly aircraft.toml --turbulence light --duration 1 --out aircraft.toml",
        USAGE,
        r"--out: expected a \.nc file name|" + INPUT_AGAIN,
    ),
    Case(
        "F1-fly-out-is-layout",
        "fly aircraft.toml --layout layout.nc --turbulence light --duration 1 --out layout.nc",
        USAGE,
        INPUT_AGAIN,
        setup=_write("layout.nc", b""),
    ),
    Case(
        "F1-out-via-dotdot",
        "predict model.json validation.csv --out ./sub/../validation.csv",
        USAGE,
        INPUT_AGAIN,
        setup=lambda d: (d / "sub").mkdir(),
    ),
    Case(
        "F1-out-symlink-to-input",
        "predict model.json validation.csv --out alias.csv",
        USAGE,
        INPUT_AGAIN,
        setup=_symlink_to_input("alias.csv", "validation.csv"),
    ),
    Case(
        "F1-out-hardlink-to-input",
        "predict model.json validation.csv --out hard.csv",
        USAGE,
        INPUT_AGAIN,
        setup=_hardlink_to_input("hard.csv", "validation.csv"),
    ),
    # F2: reproduce --out EXISTING_DIR
    Case(
        "F2-reproduce-foreign-dir",
        "reproduce --quick --out mine",
        USAGE,
        r"--out: 'mine' is a non-empty directory that 'fusevib reproduce' did not write .* or use --force",
    ),
    Case(
        "F2-reproduce-cwd",
        "reproduce --quick --out .",
        USAGE,
        r"--out: '\.' is a non-empty directory",
    ),
    Case(
        "F2-reproduce-out-is-file",
        "reproduce --quick --out data.csv",
        USAGE,
        r"--out: 'data\.csv' exists and is not a directory",
    ),
    Case(
        "F2-reproduce-missing-parent",
        "reproduce --quick --out nowhere/report",
        USAGE,
        r"--out: directory 'nowhere' does not exist",
    ),
    # F3: what sits at the output path
    # A device is only checked (tests/io/test_atomic.py): a regression here would replace
    # /dev/null on the test machine, so the CLI case uses a socket the test owns.
    Case(
        "F3-out-socket",
        f"{SIM} --out sock",
        USAGE,
        r"--out: 'sock' is not a regular file",
        setup=_socket("sock"),
    ),
    Case(
        "F3-out-fifo",
        f"{SIM} --out pipe",
        USAGE,
        r"--out: 'pipe' is not a regular file",
        setup=_fifo("pipe"),
    ),
    Case(
        "F3-out-fifo-gust",
        f"{GT} --out pipe",
        USAGE,
        r"--out: 'pipe' is not a regular file",
        setup=_fifo("pipe"),
    ),
    Case(
        "F3-out-fifo-identify",
        f"{ID} --out pipe.json",
        USAGE,
        r"--out: 'pipe\.json' is not a regular file",
        setup=_fifo("pipe.json"),
    ),
    Case(
        "F3-out-directory",
        f"{SIM} --out mine",
        USAGE,
        r"--out: 'mine' is a directory, expected a file path",
    ),
    Case(
        "F3-out-symlink-loop",
        f"{SIM} --out loop.csv",
        USAGE,
        r"--out: 'loop\.csv' cannot be",
        setup=lambda d: (d / "loop.csv").symlink_to("loop.csv"),
    ),
    Case(
        "F3-out-missing-dir",
        f"{SIM} --out nowhere/x.csv",
        USAGE,
        r"--out: directory 'nowhere' does not exist",
    ),
    Case(
        "F3-init-out-exists",
        "init aircraft --out aircraft.toml",
        USAGE,
        r"--out: 'aircraft\.toml' exists",
    ),
    Case("F3-example-data-exists", "init example-data .", USAGE, r"DIR: .* already holds"),
    # F4: sizes checked before the memory is spent
    Case(
        "F4-horizon-100000",
        f"{ID} --horizon 100000 --out m.json",
        USAGE,
        r"DATA: too few samples for horizons past=100000, future=100000: need at least 799999",
    ),
    Case(
        "F4-horizon-3000",
        f"{ID} --horizon 3000 --out m.json",
        USAGE,
        r"DATA: too few samples for horizons past=3000",
    ),
    Case(
        "F4-horizon-gram-budget",
        f"{ID} --horizon 400 --out m.json",
        USAGE,
        r"--horizon: 800 block rows of 3 channels .* more than the 40\.0 MiB allowed by FUSEVIB_MAX_MEMORY=40M",
        env={"FUSEVIB_MAX_MEMORY": "40M"},
    ),
    Case(
        "F4-sparse-csv",
        "compare model.json big.csv",
        USAGE,
        r"big\.csv",
        setup=_sparse("big.csv", 10 * GIB),
    ),
    Case(
        "F4-sparse-json-model",
        "compare big.json validation.csv",
        USAGE,
        r"big\.json",
        setup=_sparse("big.json", 10 * GIB),
    ),
    Case(
        "F4-sparse-toml",
        "modal big.toml --json",
        USAGE,
        r"big\.toml",
        setup=_sparse("big.toml", 10 * GIB),
    ),
    Case(
        "F4-sparse-layout",
        "shape voltages.csv --layout big.toml --boundary cantilever",
        USAGE,
        r"big\.toml",
        setup=_sparse("big.toml", 10 * GIB),
    ),
    Case("F4-n-elements-1e7", "modal big_mesh.toml --json", USAGE, r"n_elements"),
    Case(
        "F4-turbulence-1e8-samples",
        "gust turbulence --altitude 100 --airspeed 25 --duration 1e4 --dt 1e-4 --out t.csv",
        USAGE,
        r"--dt: 100000001 samples of 10000 s need about .* GiB, more than",
    ),
    Case(
        "F4-turbulence-budget",
        "gust turbulence --altitude 100 --airspeed 25 --duration 100 --dt 1e-3 --out t.csv",
        USAGE,
        r"--dt: 100001 samples of 100 s need about .* MiB, more than the 1\.0 MiB",
        env={"FUSEVIB_MAX_MEMORY": "1M"},
    ),
    Case(
        "F4-discrete-gust-1e12-samples",
        "gust discrete --gradient-length 20 --airspeed 25 --duration 1e9 --dt 1e-3 --out g.csv",
        USAGE,
        r"--dt: 1000000000001 samples",
    ),
    Case(
        "F4-simulate-too-many-samples",
        "simulate --preset thesis-3dof --load step --duration 1e6 --dt 1e-6 --out s.csv",
        USAGE,
        r"--dt: .* samples is too many",
    ),
    Case(
        "F4-bad-budget",
        f"{ID} --out m.json",
        USAGE,
        r"FUSEVIB_MAX_MEMORY: expected a size in bytes",
        env={"FUSEVIB_MAX_MEMORY": "lots"},
    ),
    # F5: truthful reports
    Case(
        "F5-order-beyond-data",
        "identify short.csv --input F1,F3 --output z --order 1000 --out m.json",
        USAGE,
        r"DATA: too few samples for horizons",
    ),
    Case(
        "F5-order-beyond-horizon",
        f"{ID} --order 40 --horizon 30 --out m.json",
        USAGE,
        r"--horizon: expected future \* n_outputs > order \(40\), got future=30 with 1 outputs",
    ),
    Case(
        "F5-predictor-mixed-dt",
        "predictor fit flight1.csv slow.csv --sensors s1,s2 --outputs z --out p.json",
        USAGE,
        r"DATA slow\.csv: sampled every 0\.002 s, expected 0\.001 s",
    ),
    Case(
        "F5-identify-mixed-dt",
        "identify data.csv slow.csv --input F1,F3 --output z --out m.json",
        USAGE,
        r"0\.002",
    ),
    # F6: user errors that came out as exit 1
    Case("F6-latin1-csv", "compare model.json latin1.csv", USAGE, r"latin1\.csv: not UTF-8"),
    Case("F6-latin1-toml", "modal latin1.toml --json", USAGE, r"latin1\.toml: not UTF-8"),
    Case(
        "F6-latin1-layout",
        "shape voltages.csv --layout latin1.toml --boundary cantilever",
        USAGE,
        r"latin1\.toml: not UTF-8",
    ),
    Case("F6-latin1-json", "compare latin1.json validation.csv", USAGE, r"latin1\.json"),
    Case("F6-corrupt-mat", "compare model.json corrupt.mat", USAGE, r"corrupt\.mat"),
    Case("F6-text-as-mat", "compare model.json text.mat", USAGE, r"text\.mat"),
    Case("F6-corrupt-model-mat", "compare corrupt.mat validation.csv", USAGE, r"corrupt\.mat"),
    Case(
        "F6-clamped-one-patch",
        "shape v1.csv --layout one.toml --boundary clamped-clamped",
        USAGE,
        r"--boundary: clamped-clamped needs at least 3 patches .* the layout has 1",
    ),
    Case(
        "F6-clamped-two-patches",
        "shape v2.csv --layout two.toml --boundary clamped-clamped",
        USAGE,
        r"the layout has 2",
    ),
    # F7: misleading messages
    Case(
        "F7-unstable-model",
        "predict unstable.json validation.csv --out p.csv",
        USAGE,
        r"model is unstable \(its largest pole has \|z\| = 1\.5 > 1\)",
    ),
    Case(
        "F7-unstable-compare", "compare unstable.json validation.csv", USAGE, r"model is unstable"
    ),
    Case(
        "F7-mat-2d-variable",
        "identify twod.mat --input F1,F3 --output z --out m.json",
        USAGE,
        r"twod\.mat: variable 'F' has shape \(200, 2\)",
    ),
    Case(
        "F7-ragged-csv",
        "compare model.json ragged.csv",
        USAGE,
        r"ragged\.csv: line 4 has 2 fields, the header has 4",
    ),
    Case(
        "F7-word-in-csv",
        "compare model.json words.csv",
        USAGE,
        r"words\.csv: line 3, column 'F3': 'abc' is not a number",
    ),
    Case("F7-nan-line-number", "compare model.json nan.csv", USAGE, r"nan\.csv: .*line 4"),
    Case(
        "F7-thesis-correction-few-patches",
        "shape v1.csv --layout one.toml --boundary cantilever --method thesis --thesis-correction 1",
        USAGE,
        r"--thesis-correction: Appendix B's references .* this layout has 1 patches",
    ),
    # F8: interrupts (SIGTERM) are in test_sigterm_during_reproduce_leaves_nothing below.
]

# The wider sweep: every command's arguments, one mistake at a time.
_NUMBERS = {
    "nan": r"(NaN|nan|finite)",
    "-1": r"(positive|non-negative|negative|expected)",
    "0": r"(positive|expected)",
    "inf": r"(finite|inf|expected)",
    "abc": r"(is not a valid|Invalid value|expected)",
}
for flag, base in [
    ("--duration", f"{SIM} --out s.csv"),
    ("--dt", f"{SIM} --out s.csv"),
    ("--damping-ratio", f"{SIM} --out s.csv"),
    ("--fmax", f"{FRF} --out f.csv"),
    ("--altitude", f"{GT} --out t.csv"),
    ("--airspeed", f"{GT} --out t.csv"),
    ("--wingspan", f"{GT} --out t.csv"),
    ("--gradient-length", f"{GD} --out g.csv"),
    ("--airspeed", f"{GD} --out g.csv"),
    ("--duration", f"{GD} --out g.csv"),
]:
    for value, pattern in _NUMBERS.items():
        if flag == "--damping-ratio" and value == "0":
            continue  # zero damping is allowed
        argv = re.sub(rf"{flag} \S+", "", base) if flag in base else base
        CASES.append(
            Case(
                f"sweep{flag}={value}[{' '.join(base.split()[:2])}]",
                f"{argv} {flag}={value}",
                USAGE,
                pattern,
            )
        )

CASES += [
    # unknown things
    Case("unknown-command", "fly-away", USAGE, r"No such command"),
    Case("unknown-option", "modal --preset thesis-3dof --colour", USAGE, r"No such option"),
    Case("unknown-preset", "modal --preset cessna --json", USAGE, r"cessna"),
    Case(
        "unknown-load",
        "simulate --preset thesis-3dof --load gust --duration 1 --dt 0.1 --out s.csv",
        USAGE,
        r"--load",
    ),
    Case("unknown-method", f"{ID} --method magic --out m.json", USAGE, r"--method"),
    Case(
        "unknown-input-column",
        "identify data.csv --input F9 --output z --out m.json",
        USAGE,
        r"--input: unknown column 'F9'",
    ),
    Case(
        "unknown-output-column",
        "identify data.csv --input F1 --output w --out m.json",
        USAGE,
        r"--output: unknown column 'w'",
    ),
    Case(
        "repeated-input-column",
        "identify data.csv --input F1,F1 --output z --out m.json",
        USAGE,
        r"--input: repeated column names: F1",
    ),
    Case(
        "empty-input-list",
        "identify data.csv --input , --output z --out m.json",
        USAGE,
        r"--input: expected comma-separated column names",
    ),
    Case(
        "same-column-in-and-out",
        "identify data.csv --input F1,z --output z --out m.json",
        USAGE,
        r"z",
    ),
    Case(
        "unknown-sensor",
        "predictor fit flight1.csv --sensors q1 --outputs z --out p.json",
        USAGE,
        r"--sensors: unknown column 'q1'",
    ),
    Case(
        "sensor-pattern-matches-nothing",
        "predictor fit flight1.csv --sensors 'V_*' --outputs z --out p.json",
        USAGE,
        r"--sensors: unknown column 'V_\*'",
    ),
    Case("unknown-severity", f"{GT} --severity extreme --out t.csv", USAGE, r"--severity"),
    Case("unknown-spectrum", f"{GT} --model gaussian --out t.csv", USAGE, r"--model"),
    Case(
        "unknown-boundary",
        "shape voltages.csv --layout layout.toml --boundary hinged",
        USAGE,
        r"--boundary",
    ),
    Case("unknown-quantity", f"{FRF} --quantity energy --out f.csv", USAGE, r"--quantity"),
    Case("unknown-hold", f"{SIM} --method state-space --hold cubic --out s.csv", USAGE, r"--hold"),
    # orders, horizons, counts
    Case(
        "order-zero",
        f"{ID} --order 0 --out m.json",
        USAGE,
        r"--order: expected a positive integer or 'auto', got 0",
    ),
    Case("order-negative", f"{ID} --order -3 --out m.json", USAGE, r"--order"),
    Case(
        "order-word",
        f"{ID} --order many --out m.json",
        USAGE,
        r"--order: expected a positive integer or 'auto', got 'many'",
    ),
    Case(
        "order-float",
        f"{ID} --order 2.5 --out m.json",
        USAGE,
        r"--order: expected a positive integer or 'auto', got '2\.5'",
    ),
    Case(
        "horizon-zero",
        f"{ID} --horizon 0 --out m.json",
        USAGE,
        r"--horizon: expected a positive integer, got 0",
    ),
    Case("horizon-word", f"{ID} --horizon ten --out m.json", USAGE, r"--horizon"),
    Case(
        "max-order-zero",
        f"{ID} --max-order 0 --out m.json",
        USAGE,
        r"--max-order: expected a positive integer, got 0",
    ),
    Case(
        "steps-zero",
        "compare model.json validation.csv --steps 0",
        USAGE,
        r"--steps: expected a positive integer, got 0",
    ),
    Case("lead-negative", f"{PF} --lead-samples -1 --out p.json", USAGE, r"--lead-samples"),
    Case(
        "lead-longer-than-record",
        f"{PF} --lead-samples 100000 --out p.json",
        USAGE,
        r"--lead-samples: 100000 is not shorter than the record",
    ),
    Case("predictor-order-zero", f"{PF} --order 0 --out p.json", USAGE, r"--order"),
    Case("n-modes-zero", "modal aircraft.toml --n-modes 0 --json", USAGE, r"--n-modes"),
    Case("n-modes-huge", "modal aircraft.toml --n-modes 100000 --json", USAGE, r"--n-modes"),
    Case(
        "shape-n-modes-too-many",
        "shape voltages.csv --layout layout.toml --boundary cantilever --method modal --n-modes 31",
        USAGE,
        r"--n-modes: expected 1 to 30",
    ),
    Case(
        "frf-n-zero", "frf --preset thesis-3dof --fmin 0 --fmax 40 --n 0 --out f.csv", USAGE, r"--n"
    ),
    Case(
        "frf-fmin-above-fmax",
        "frf --preset thesis-3dof --fmin 50 --fmax 40 --n 11 --out f.csv",
        USAGE,
        r"--fmin|--fmax",
    ),
    Case(
        "frf-negative-fmin",
        "frf --preset thesis-3dof --fmin -5 --fmax 40 --n 11 --out f.csv",
        USAGE,
        r"--fmin",
    ),
    Case(
        "dt-above-duration",
        "simulate --preset thesis-3dof --load step --duration 1 --dt 2 --out s.csv",
        USAGE,
        r"--dt: expected a sample time <= --duration",
    ),
    Case("seed-negative", f"{GT} --seed -1 --out t.csv", USAGE, r"--seed"),
    Case("seed-negative-fly", f"{FLY} --seed -4 --out f.nc", USAGE, r"--seed"),
    Case(
        "example-data-seed-negative",
        "init example-data newdir --seed -1",
        USAGE,
        r"--seed: expected a non-negative integer|--seed: expected an integer",
    ),
    Case(
        "altitude-above-low-altitude-model",
        "gust turbulence --altitude 5000 --airspeed 25 --duration 1 --dt 0.01 --out t.csv",
        USAGE,
        r"altitude",
    ),
    # wrong file kinds and names
    Case("missing-data-file", "compare model.json nothere.csv", USAGE, r"nothere\.csv"),
    Case("missing-model-file", "compare nothere.json validation.csv", USAGE, r"nothere\.json"),
    Case("missing-aircraft", "modal nothere.toml --json", USAGE, r"nothere\.toml"),
    Case(
        "missing-layout",
        "shape voltages.csv --layout nothere.toml --boundary cantilever",
        USAGE,
        r"nothere\.toml",
    ),
    Case(
        "missing-predictor", "predictor eval nothere.json validation.csv", USAGE, r"nothere\.json"
    ),
    Case(
        "data-wrong-extension",
        "compare model.json aircraft.toml",
        USAGE,
        r"expected a \.csv, \.nc or \.mat file, got 'aircraft\.toml'",
    ),
    Case("data-is-directory", "compare model.json mine", USAGE, r"mine"),
    Case("model-wrong-extension", "compare data.csv validation.csv", USAGE, r"MODEL"),
    Case(
        "identify-out-extension",
        f"{ID} --out model.txt",
        USAGE,
        r"--out: expected a \.json or \.mat file name, got 'model\.txt'",
    ),
    Case(
        "predictor-out-extension",
        f"{PF} --out p.mat",
        USAGE,
        r"--out: expected a \.json file name, got 'p\.mat'",
    ),
    Case(
        "fly-out-extension",
        f"{FLY} --out f.csv",
        USAGE,
        r"--out: expected a \.nc file name, got 'f\.csv'",
    ),
    Case("hdf5-netcdf", "compare model.json hdf5.nc", USAGE, r"hdf5\.nc: cannot read NetCDF-4"),
    Case("not-netcdf", "compare model.json notnc.nc", USAGE, r"notnc\.nc"),
    Case("truncated-netcdf", "compare model.json truncated.nc", USAGE, r"truncated\.nc"),
    Case("model-not-json", "compare notjson.json validation.csv", USAGE, r"notjson\.json"),
    Case("model-json-list", "compare list.json validation.csv", USAGE, r"list\.json"),
    Case("model-json-wrong-format", "compare format.json validation.csv", USAGE, r"format\.json"),
    Case("model-json-missing-key", "compare nokey.json validation.csv", USAGE, r"nokey\.json"),
    Case(
        "model-json-bad-matrix", "compare badmatrix.json validation.csv", USAGE, r"badmatrix\.json"
    ),
    Case("predictor-is-a-model", "predictor eval model.json validation.csv", USAGE, r"model\.json"),
    Case(
        "predictor-not-json", "predictor eval notjson.json validation.csv", USAGE, r"notjson\.json"
    ),
    Case(
        "model-is-a-predictor", "compare predictor.json validation.csv", USAGE, r"predictor\.json"
    ),
    # damaged CSV files
    Case("csv-empty", "compare model.json empty.csv", USAGE, r"empty\.csv"),
    Case("csv-header-only", "compare model.json header.csv", USAGE, r"header\.csv: no data rows"),
    Case(
        "csv-numbers-first",
        "compare model.json numbers.csv",
        USAGE,
        r"numbers\.csv: the first row holds numbers",
    ),
    Case(
        "csv-duplicate-columns",
        "compare model.json dup.csv",
        USAGE,
        r"dup\.csv: repeated column names: F1",
    ),
    Case(
        "csv-no-time",
        "compare model.json notime.csv",
        USAGE,
        r"notime\.csv: expected a 'time' column",
    ),
    Case(
        "csv-time-backwards",
        "compare model.json backwards.csv",
        USAGE,
        r"backwards\.csv: line 7: time must increase, but 0\.003 s follows 0\.004 s",
    ),
    Case(
        "csv-time-uneven",
        "compare model.json uneven.csv",
        USAGE,
        r"uneven\.csv: time steps are not uniform",
    ),
    Case(
        "csv-one-row",
        "compare model.json onerow.csv",
        USAGE,
        r"onerow\.csv: expected at least 2 samples",
    ),
    Case(
        "csv-empty-header-field",
        "compare model.json emptyname.csv",
        USAGE,
        r"emptyname\.csv: expected a header row of column names",
    ),
    Case("csv-binary", "compare model.json binary.csv", USAGE, r"binary\.csv"),
    Case("csv-missing-model-input", "compare model.json noinput.csv", USAGE, r"F3"),
    Case(
        "identify-too-short",
        "identify tiny.csv --input F1,F3 --output z --out m.json",
        USAGE,
        r"too few samples",
    ),
    Case(
        "identify-constant-input",
        "identify constant.csv --input F1,F3 --output z --order 2 --out m.json",
        USAGE,
        r"not persistently exciting",
    ),
    Case(
        "predict-missing-input-column", "predict model.json noinput.csv --out p.csv", USAGE, r"F3"
    ),
    Case(
        "predictor-eval-missing-sensor",
        "predictor eval predictor.json noinput.csv",
        USAGE,
        r"s2|s1",
    ),
    Case("predictor-eval-wrong-dt", "predictor eval predictor.json slow.csv", USAGE, r"0\.002"),
    Case(
        "shape-voltage-count",
        "shape v1.csv --layout layout.toml --boundary cantilever",
        USAGE,
        r"VOLTAGES: expected 30 voltage columns \(one per patch in layout\.toml\), got 1",
    ),
    Case(
        "shape-modal-needs-contiguous",
        "shape v2.csv --layout gap.toml --boundary cantilever --method modal --n-modes 1",
        USAGE,
        r"contiguous",
    ),
    Case(
        "shape-correction-needs-thesis",
        "shape voltages.csv --layout layout.toml --boundary cantilever --thesis-correction 2",
        USAGE,
        r"--thesis-correction: only with --method thesis",
    ),
    Case(
        "simulate-forces-without-aircraft",
        "simulate --preset thesis-3dof --forces forces.csv --out s.csv",
        USAGE,
        r"--forces: expected an AIRCRAFT",
    ),
    Case(
        "simulate-forces-wrong-columns",
        "simulate aircraft.toml --forces data.csv --out s.csv",
        USAGE,
        r"--forces: expected columns F_R",
    ),
    Case(
        "fly-no-disturbance",
        "fly aircraft.toml --duration 1 --out f.nc",
        USAGE,
        r"--turbulence|--gust",
    ),
    Case(
        "fly-both-disturbances",
        "fly aircraft.toml --turbulence light --gust 20 --duration 1 --out f.nc",
        USAGE,
        r"--turbulence|--gust",
    ),
    Case("fly-airspeed-zero", f"{FLY} --airspeed 0 --out f.nc", USAGE, r"--airspeed"),
    Case("fly-snr-nan", f"{FLY} --snr-db nan --out f.nc", USAGE, r"--snr-db"),
    Case("fly-high-pass-negative", f"{FLY} --high-pass -1 --out f.nc", USAGE, r"--high-pass"),
    Case("fly-dt-huge", f"{FLY} --dt 5 --out f.nc", USAGE, r"--dt"),
    # damaged aircraft and layout TOML
    Case("toml-syntax", "modal syntax.toml --json", USAGE, r"syntax\.toml"),
    Case(
        "toml-negative-span", "modal negspan.toml --json", USAGE, r"negspan\.toml.*wing\.semi_span"
    ),
    Case("toml-nan-span", "modal nanspan.toml --json", USAGE, r"nanspan\.toml.*wing\.semi_span"),
    Case("toml-string-span", "modal strspan.toml --json", USAGE, r"strspan\.toml.*wing\.semi_span"),
    Case("toml-huge-int", "modal hugeint.toml --json", USAGE, r"hugeint\.toml.*n_elements"),
    Case("toml-unknown-key", "modal unknownkey.toml --json", USAGE, r"unknownkey\.toml.*wingspan"),
    Case(
        "toml-unknown-support", "modal support.toml --json", USAGE, r"support\.toml.*supports\.kind"
    ),
    Case("toml-bom-and-latin1", "modal latin1.toml --json", USAGE, r"not UTF-8"),
    Case(
        "layout-overlap",
        "shape v2.csv --layout overlap.toml --boundary cantilever",
        USAGE,
        r"overlap\.toml",
    ),
    Case(
        "layout-empty",
        "shape v1.csv --layout emptylayout.toml --boundary cantilever",
        USAGE,
        r"emptylayout\.toml",
    ),
    Case(
        "layout-negative-length",
        "shape v1.csv --layout backwardpatch.toml --boundary cantilever",
        USAGE,
        r"backwardpatch\.toml",
    ),
    # GVT and campaign commands (frf-estimate, identify-frf, modes, update, campaign)
    Case("G-fe-out-is-record", f"{FE} --out short.csv", USAGE, INPUT_AGAIN),
    Case(
        "G-fe-out-symlink-to-record",
        f"{FE} --out alias.nc",
        USAGE,
        INPUT_AGAIN,
        setup=_symlink_to_input("alias.nc", "short.csv"),
    ),
    Case(
        "G-fe-out-fifo",
        f"{FE} --out pipe.nc",
        USAGE,
        r"--out: 'pipe\.nc' is not a regular file \(a device, FIFO or socket\)",
        setup=_fifo("pipe.nc"),
    ),
    Case(
        "G-fe-record-twice",
        "frf-estimate short.csv ./short.csv --excitation F1 --response z --out f.nc",
        USAGE,
        r"RECORDS: 'short\.csv' is the same file as 'short\.csv'; expected each file once",
    ),
    Case(
        "G-fe-response-is-excitation",
        "frf-estimate short.csv --excitation F1,F3 --response z,F3 --out f.nc",
        USAGE,
        r"--response: 'F3' is also an --excitation column",
    ),
    Case(
        "G-fe-segment-huge",
        f"{FE} --segment 100000000 --out f.nc",
        USAGE,
        r"--segment: expected 2 to 500 \(the shortest record\), got 100000000",
    ),
    Case(
        "G-fe-uff-needs-dof-labels",
        f"{FE} --out f.uff",
        USAGE,
        r"--excitation-dof: a universal file names channels by node and direction; 'F1' is "
        r"not such a label",
    ),
    Case(
        "G-fe-dof-label-repeated",
        "frf-estimate short.csv --excitation F1,F3 --response z --excitation-dof 3+z,3+z "
        "--response-dof 1+z --out f.uff",
        USAGE,
        r"--excitation-dof: repeated DOF labels: 3\+z",
    ),
    Case("G-if-out-is-input", f"{IF} --out beam_frf.uff", USAGE, INPUT_AGAIN),
    Case(
        "G-if-order-beyond-band",
        f"{IF} --order 100000 --out m.json",
        USAGE,
        # 1000 bins above DC, 1 output, 3 inputs: at most (2*1000*3 // 4 - 1) * 1 - 1 states
        r"--order: expected at most 1498 states for the 1000 frequencies of the band "
        r"\(1 outputs, 3 inputs\), got 100000; lower --order",
    ),
    Case(
        "G-if-order-memory",
        f"{IF} --order 998 --out m.json",
        USAGE,
        # 2 * 16 B * 1000 * 998**2 (resolvents) + 4 * 8 B * 1499 * 4 * 2 * 1000 * 3 (QR) = 30.76 GiB
        r"--order: 998 states, 1499 block rows on 1000 frequencies need about 30\.76 GiB, more "
        r"than the 1\.00 GiB allowed by FUSEVIB_MAX_MEMORY=1G",
        env={"FUSEVIB_MAX_MEMORY": "1G"},
    ),
    Case(
        "G-if-max-order-narrow-band",
        f"{IF} --fmin 10 --fmax 12 --out m.json",
        USAGE,
        r"--max-order: expected at most 2 states for the 3 frequencies of the band",
    ),
    Case(
        "G-if-fmin-beyond-file",
        f"{IF} --fmin 1e9 --out m.json",
        USAGE,
        r"--fmin, --fmax: 0 of the file's 1001 frequencies \(0 to 1000 Hz\) are in the band",
    ),
    Case(
        "G-if-truncated-uff",
        "identify-frf cut.uff --out m.json",
        USAGE,
        r"FRF_FILE: cut\.uff: ends inside a data set .* the file looks truncated",
    ),
    Case(
        "G-if-unknown-data-sets",
        "identify-frf ds9999.uff --out m.json",
        USAGE,
        r"FRF_FILE: ds9999\.uff: holds universal-file data sets \[9999\]; expected 58",
    ),
    Case(
        "G-if-modes-not-frfs",
        "identify-frf gvt.uff --out m.json",
        USAGE,
        r"FRF_FILE: gvt\.uff: no FRF records \(data set 58, function type 4\)",
    ),
    Case("G-modes-out-is-input", "modes beam_frf.uff --out beam_frf.uff", USAGE, INPUT_AGAIN),
    Case(
        "G-modes-plot-is-input",
        "modes beam_frf.uff --plot beam_frf.uff",
        USAGE,
        r"--plot: '.*' is also an input",
    ),
    Case(
        "G-modes-fmin-negative",
        "modes beam_frf.uff --fmin -10",
        USAGE,
        r"--fmin: expected a frequency >= 0 Hz, got -10\.0",
    ),
    Case(
        "G-modes-fmin-beyond-file",
        "modes beam_frf.uff --fmin 1e9",
        USAGE,
        r"--fmin: expected below 1000 Hz \(the file's FRFs span 0 to 1000 Hz\), got 1e\+09 Hz",
    ),
    Case(
        "G-modes-fmax-zero",
        "modes beam_frf.uff --fmax 0",
        USAGE,
        r"--fmax: expected above 0 Hz \(the file's FRFs span 0 to 1000 Hz\), got 0 Hz",
    ),
    Case(
        "G-modes-band-too-narrow",
        "modes beam_frf.uff --fmin 10 --fmax 10.5",
        USAGE,
        r"--fmin, --fmax: 1 of the file's 1001 frequencies lie in 10 to 10\.5 Hz; expected at "
        r"least 8",
    ),
    Case(
        "G-modes-n-modes-0",
        "modes beam_frf.uff --n-modes 0",
        USAGE,
        r"--n-modes: expected a positive integer, got 0$",
    ),
    Case(
        "G-modes-truncated-uff",
        "modes cut.uff",
        USAGE,
        r"FILE: cut\.uff: ends inside a data set",
    ),
    Case("G-update-out-is-aircraft", f"{UP} --out aircraft.toml", USAGE, INPUT_AGAIN),
    Case(
        "G-update-out-is-geometry",
        "update aircraft.toml gvtmodes.uff --geometry gvtnodes.uff --parameters "
        "wing.section.thickness --out gvtnodes.uff",
        USAGE,
        INPUT_AGAIN,
    ),
    Case(
        "G-update-out-hardlink-to-aircraft",
        f"{UP} --out hard.toml",
        USAGE,
        INPUT_AGAIN,
        setup=_hardlink_to_input("hard.toml", "aircraft.toml"),
    ),
    Case(
        "G-update-out-suffix",
        f"{UP} --out new.csv",
        USAGE,
        r"--out: expected a \.toml file name, got 'new\.csv'",
    ),
    Case(
        "G-update-unknown-parameter",
        "update aircraft.toml gvt.uff --parameters wing.section.bogus --out new.toml",
        USAGE,
        r"--parameters: 'wing\.section\.bogus' is not a parameter of this aircraft file \(its "
        r"wing section is solid \(thickness, material\), supports elastic\); expected one of "
        r"wing\.section\.thickness, wing\.section\.material\.E",
    ),
    Case(
        "G-update-parameter-repeated",
        "update aircraft.toml gvt.uff --parameters fuselage.mass,fuselage.mass --out new.toml",
        USAGE,
        r"--parameters: repeated parameters: fuselage\.mass",
    ),
    Case(
        "G-update-test-holds-frfs",
        "update aircraft.toml beam_frf.uff --parameters fuselage.mass --out new.toml",
        USAGE,
        r"TEST: beam_frf\.uff: no mode shapes \(data set 55\); it holds FRFs: extract the "
        r"modes first \(fusevib modes beam_frf\.uff --out MODES\.uff\)",
    ),
    Case(
        "G-update-test-truncated",
        "update aircraft.toml gvtcut.uff --parameters fuselage.mass --out new.toml",
        USAGE,
        r"TEST: gvtcut\.uff: ends inside a data set",
    ),
    Case(
        "G-update-aircraft-empty",
        "update blank.toml gvt.uff --parameters fuselage.mass --out new.toml",
        USAGE,
        r"AIRCRAFT: blank\.toml: holds no settings \(empty, or only comments\); expected the "
        r"aircraft TOML to update",
        setup=_write("blank.toml", b"\n# nothing yet\n"),
    ),
    Case(
        "C-neither-spec-nor-example",
        "campaign --out runs",
        USAGE,
        r"CAMPAIGN: expected a CAMPAIGN\.toml file or --example \(one of them\)",
    ),
    Case(
        "C-unknown-key",
        "campaign c_badkey.toml --out runs",
        USAGE,
        r"CAMPAIGN: c_badkey\.toml, line 6: campaign\.sed: unknown key; expected one of seed, "
        r"task",
    ),
    Case(
        "C-string-for-a-number",
        "campaign c_badtype.toml --out runs",
        USAGE,
        r"CAMPAIGN: c_badtype\.toml, line 13: flight\.duration_s: expected a number \(s\), got "
        r"'long'",
    ),
    Case(
        "C-empty-axis",
        "campaign c_emptyaxis.toml --out runs",
        USAGE,
        r"c_emptyaxis\.toml, line 25: sweep\.seed: expected a non-empty list, got \[\]",
    ),
    Case(
        "C-train-outside-sweep",
        "campaign c_train.toml --out runs",
        USAGE,
        r"train\.airspeed_m_s: expected values of sweep\.airspeed_m_s \[20\.0, 25\.0, 30\.0\], "
        r"got 99\.0",
    ),
    Case(
        "C-record-too-long-for-memory",
        "campaign c_longflight.toml --out runs",
        USAGE,
        # 1e9 s at 0.01 s: 1e11 + 1 samples, 6 + 12 * 20 modes = 246 channels and states;
        # 3 copies * 8 B * 246 * (1e11 + 1) = 549852.85 GiB
        r"c_longflight\.toml, line 14: flight\.dt_s: 100000000001 samples a case \(duration_s / "
        r"dt_s \+ 1\) of at least 246 channels and states need about 549852\.85 GiB, more than "
        r"the .* allowed .*; choose a larger dt_s",
    ),
    Case(
        "C-lead-beyond-record",
        "campaign c_lead.toml --out runs",
        USAGE,
        # 30 s at 0.01 s: 3001 samples
        r"c_lead\.toml, line 32: sweep\.lead_samples: expected fewer than the 3001 samples of "
        r"a record",
    ),
    Case(
        "C-out-not-empty",
        "campaign --example --out mine",
        USAGE,
        r"--out: 'mine' is not empty and holds no campaign",
    ),
    Case(
        "C-workers-beyond-memory",
        "campaign --example --out runs --workers 100000",
        USAGE,
        r"--workers: 100000 worker processes \(Python, NumPy and dask in each\) need about "
        # 100000 * 150 MiB = 14648.44 GiB
        r"14648\.44 GiB, more than the 1\.00 GiB allowed by FUSEVIB_MAX_MEMORY=1G; choose "
        r"fewer --workers",
        env={"FUSEVIB_MAX_MEMORY": "1G"},
    ),
    Case(
        "C-workers-and-scheduler",
        "campaign --example --out runs --workers 2 --scheduler tcp://127.0.0.1:1",
        USAGE,
        r"--workers: give --workers or --scheduler, not both",
    ),
    Case(
        "C-scheduler-malformed",
        "campaign --example --out runs --scheduler 'no port'",
        USAGE,
        r"--scheduler: expected an address like tcp://host:8786, got 'no port'",
    ),
    Case(
        "C-scheduler-refused",
        "campaign --example --out runs --scheduler tcp://127.0.0.1:1",
        FAILURE,
        r"fusevib: error: --scheduler: nothing answers at 'tcp://127\.0\.0\.1:1' \(Connection "
        r"refused\)",
    ),
    # fusevib flutter, and the flight tables of an aircraft file (issue 18)
    Case(
        "A-flight-without-table",
        "flutter noflight.toml --speeds 10:20:2",
        USAGE,
        r"AIRCRAFT: noflight\.toml, line 2: supports\.kind: \"flight\" needs a \[flight\] table "
        r"with the airspeed \(m/s\); got none",
        setup=_write("noflight.toml", b'[supports]\nkind = "flight"\n'),
    ),
    Case(
        "A-flight-airspeed-zero",
        "flutter zero.toml --speeds 10:20:2",
        USAGE,
        r"zero\.toml, line 4: flight\.airspeed: expected a positive number \(m/s\), got 0",
        setup=_write("zero.toml", b'[supports]\nkind = "flight"\n[flight]\nairspeed = 0\n'),
    ),
    Case(
        "A-flight-altitude-above-isa",
        "flutter high.toml --speeds 10:20:2",
        USAGE,
        r"high\.toml, line 5: flight\.altitude: expected an altitude from 0 to 20000 m",
        setup=_write(
            "high.toml", b'[supports]\nkind = "flight"\n[flight]\nairspeed = 25.0\naltitude = 3e4\n'
        ),
    ),
    Case(
        "A-flutter-density-negative",
        "flutter flight.toml --speeds 10:20:2 --density -1",
        USAGE,
        r"--density: expected a positive number, got -1\.0 kg/m\^3",
    ),
    Case(
        "A-flutter-altitude-above-isa",
        "flutter flight.toml --speeds 10:20:2 --altitude 3e4",
        USAGE,
        r"--altitude: expected a geometric altitude from 0 to 20000 m",
    ),
    Case(
        "A-flutter-altitude-nan",
        "flutter flight.toml --speeds 10:20:2 --altitude nan",
        USAGE,
        r"--altitude: expected a (finite )?(real )?number",
    ),
    Case(
        "A-flutter-speeds-backwards",
        "flutter flight.toml --speeds 20:10:2",
        USAGE,
        r"--speeds: expected START:STOP:N, airspeeds in m/s with 0 < START < STOP",
    ),
    Case(
        "A-flutter-flight-n-modes-zero",
        "flutter flight.toml --speeds 10:20:2 --n-modes 0",
        USAGE,
        r"--n-modes: expected an integer from 1 to \d+ \(elastic modes of the flying aircraft\)",
    ),
    Case(
        "A-flutter-out-is-aircraft",
        "flutter flight.toml --speeds 10:20:2 --out flight.toml",
        USAGE,
        INPUT_AGAIN,
    ),
]


def _csv(path: Path, names: list[str], rows: np.ndarray) -> None:
    lines = [",".join(names)] + [",".join(repr(float(v)) for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")


def _layout(path: Path, bounds: list[tuple[float, float]]) -> None:
    head = "h31 = 4.0e8\nh_s = 0.002\nh_b = 0.02\n"
    body = "".join(f"\n[[patch]]\nx_start = {a}\nx_end = {b}\n" for a, b in bounds)
    path.write_text(head + body)


@pytest.fixture(scope="module")
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The example data, a model, a predictor, and every damaged file the cases name."""
    import scipy.io

    d = tmp_path_factory.mktemp("bad-input")
    write_example_data(d)
    assert main(["identify", str(d / "data.csv"), "--input", "F1,F3", "--output", "z", "--order", "2",
                 "--out", str(d / "model.json")]) == 0  # fmt: skip
    assert main(["predictor", "fit", str(d / "flight1.csv"), "--sensors", "s1,s2", "--outputs",
                 "z", "--order", "4", "--out", str(d / "predictor.json")]) == 0  # fmt: skip
    (d / "mine").mkdir()
    (d / "mine" / "notes.txt").write_text("my notes\n")
    rng = np.random.default_rng(0)
    data = np.genfromtxt(d / "data.csv", delimiter=",", names=True)
    columns = list(data.dtype.names)
    table = np.column_stack([data[n] for n in columns])
    scipy.io.savemat(d / "data.mat", {n: table[:, k] for k, n in enumerate(columns)})
    slow = table.copy()
    slow[:, 0] *= 2.0
    _csv(d / "slow.csv", columns, slow)
    _csv(d / "short.csv", columns, table[:500])
    _csv(d / "tiny.csv", columns, table[:8])
    constant = table[:2000].copy()
    constant[:, 1:3] = 1.0
    _csv(d / "constant.csv", columns, constant)
    _csv(d / "noinput.csv", ["time", "F1", "z"], table[:100, [0, 1, 5]])
    _csv(d / "notime.csv", columns[1:], table[:20, 1:])
    _csv(d / "dup.csv", ["time", "F1", "F1", "z"], table[:20, [0, 1, 2, 5]])
    _csv(d / "onerow.csv", ["time", "F1", "F3", "z"], table[:1, [0, 1, 2, 5]])
    backwards = table[:20, [0, 1, 2, 5]].copy()
    backwards[5, 0] = backwards[3, 0]
    _csv(d / "backwards.csv", ["time", "F1", "F3", "z"], backwards)
    uneven = table[:20, [0, 1, 2, 5]].copy()
    uneven[10:, 0] += 0.0005
    _csv(d / "uneven.csv", ["time", "F1", "F3", "z"], uneven)
    (d / "ragged.csv").write_text("time,F1,F3,z\n0,1,2,3\n0.001,1,2,3\n0.002,1\n")
    (d / "words.csv").write_text("time,F1,F3,z\n0,1,2,3\n0.001,1,abc,3\n0.002,1,2,3\n")
    (d / "nan.csv").write_text("time,F1,F3,z\n0,1,2,3\n0.001,1,2,3\n0.002,1,nan,3\n")
    (d / "empty.csv").write_bytes(b"")
    (d / "header.csv").write_text("time,F1,F3,z\n")
    (d / "numbers.csv").write_text("0,1,2,3\n0.001,1,2,3\n")
    (d / "emptyname.csv").write_text("time,,F3,z\n0,1,2,3\n0.001,1,2,3\n")
    (d / "binary.csv").write_bytes(bytes(rng.integers(0, 256, 4096, dtype=np.uint8)))
    (d / "latin1.csv").write_bytes("time,F1,F3,z,température\n0,1,2,3,4\n".encode("latin-1"))
    (d / "corrupt.mat").write_bytes(bytes(rng.integers(0, 256, 4096, dtype=np.uint8)))
    (d / "text.mat").write_text("this is not a MATLAB file\n")
    two_d = {"time": np.arange(200) * 1e-3, "F": rng.standard_normal((200, 2))}
    scipy.io.savemat(d / "twod.mat", {**two_d, "z": rng.standard_normal(200)})
    (d / "hdf5.nc").write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(100))
    (d / "notnc.nc").write_text("not netcdf\n")
    (d / "truncated.nc").write_bytes(b"CDF\x01" + bytes(10))
    model = json.loads((d / "model.json").read_text())
    unstable = dict(model)
    unstable["A"] = (1.5 * np.eye(len(model["A"]))).tolist()
    (d / "unstable.json").write_text(json.dumps(unstable))
    (d / "notjson.json").write_text("{not json")
    (d / "list.json").write_text("[1, 2, 3]")
    (d / "format.json").write_text(json.dumps({**model, "format": "someone-else/9"}))
    (d / "nokey.json").write_text(json.dumps({k: v for k, v in model.items() if k != "C"}))
    (d / "badmatrix.json").write_text(json.dumps({**model, "A": [["a"]]}))
    (d / "latin1.json").write_bytes('{"format": "é"}'.encode("latin-1"))
    aircraft = (d / "aircraft.toml").read_text()
    variants = {
        "big_mesh": ("n_elements = 30", "n_elements = 10000000"),
        "negspan": ("semi_span = 1.651", "semi_span = -1.0"),
        "nanspan": ("semi_span = 1.651", "semi_span = nan"),
        "strspan": ("semi_span = 1.651", 'semi_span = "long"'),
        "hugeint": ("n_elements = 30", "n_elements = 1" + "0" * 400),
        "unknownkey": ("semi_span = 1.651", "semi_span = 1.651\nwingspan = 3.3"),
        "support": ('kind = "elastic"', 'kind = "magnetic"'),
        "syntax": ("[wing]", "[wing"),
    }
    for name, (old, new) in variants.items():
        assert old in aircraft, name
        (d / f"{name}.toml").write_text(aircraft.replace(old, new, 1))
    (d / "latin1.toml").write_bytes(aircraft.replace("thesis", "thèse").encode("latin-1"))
    _layout(d / "one.toml", [(0.0, 0.5)])
    _layout(d / "two.toml", [(0.0, 0.5), (0.5, 1.0)])
    _layout(d / "gap.toml", [(0.0, 0.4), (0.5, 1.0)])
    _layout(d / "overlap.toml", [(0.0, 0.6), (0.5, 1.0)])
    _layout(d / "backwardpatch.toml", [(0.5, 0.1)])
    (d / "emptylayout.toml").write_text("h31 = 4.0e8\nh_s = 0.002\nh_b = 0.02\n")
    _csv(d / "v1.csv", ["V1"], np.full((3, 1), 1e-3))
    _csv(d / "v2.csv", ["V1", "V2"], np.full((3, 2), 1e-3))
    _gvt_files(d, rng)
    _campaign_files(d)
    return d


def _gvt_files(d: Path, rng: np.random.Generator) -> None:
    """Damaged and mismatched universal files for frf-estimate, identify-frf, modes, update."""
    import re

    from fusevib.gvt.modeset import ModeSet
    from fusevib.io.uff import write_uff

    beam = (d / "beam_frf.uff").read_bytes()
    (d / "cut.uff").write_bytes(beam[:60000])  # inside the second of its three data sets
    text = beam.decode("ascii")
    header = re.compile(r"^    -1\n    58 *\n", flags=re.MULTILINE)
    (d / "ds9999.uff").write_text(header.sub("    -1\n  9999\n", text))
    shapes = rng.standard_normal((3, 2)) + 0j
    modes = ModeSet(
        natural_frequencies_hz=np.array([8.0, 21.0]),
        damping_ratios=np.array([0.01, 0.02]),
        mode_shapes=shapes,
        dof_labels=("1+z", "2+z", "3+z"),
    )
    on_right_wing = np.array([[0.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 1.5, 0.0]])  # m
    nodes = {"node_ids": np.array([1, 2, 3]), "node_coordinates_m": on_right_wing}
    write_uff(d / "gvt.uff", modes=modes, **nodes)
    write_uff(d / "gvtmodes.uff", modes=modes)
    write_uff(d / "gvtnodes.uff", **nodes)
    whole = (d / "gvt.uff").read_bytes()
    (d / "gvtcut.uff").write_bytes(whole[: len(whole) - 200])


def _campaign_files(d: Path) -> None:
    """The example CAMPAIGN.toml, and one damaged copy per key the cases name."""
    from fusevib.campaign.example import EXAMPLE_TOML

    (d / "camp.toml").write_text(EXAMPLE_TOML)
    variants = {
        "badkey": ("seed = 2026", "seed = 2026\nsed = 1"),
        "badtype": ("duration_s = 30.0", 'duration_s = "long"'),
        "emptyaxis": ("seed = [1, 2, 3, 4]", "seed = []"),
        "train": ("airspeed_m_s = [25.0]", "airspeed_m_s = [99.0]"),
        "longflight": ("duration_s = 30.0", "duration_s = 1.0e9"),
        "lead": ("lead_samples = [0]", "lead_samples = [3001]"),
    }
    for name, (old, new) in variants.items():
        assert old in EXAMPLE_TOML, name
        (d / f"c_{name}.toml").write_text(EXAMPLE_TOML.replace(old, new, 1))


def _snapshot(directory: Path) -> dict[str, object]:
    """Every entry under ``directory``: its bytes' digest (size and mtime for huge files)."""
    state: dict[str, object] = {}
    for path in sorted(directory.rglob("*")):
        key = str(path.relative_to(directory))
        if path.is_symlink() or not path.is_file():
            state[key] = ("entry", path.is_symlink(), path.is_dir())
        elif path.stat().st_size > 64 * 2**20:
            state[key] = (path.stat().st_size, path.stat().st_mtime_ns)
        else:
            state[key] = hashlib.sha256(path.read_bytes()).hexdigest()
    return state


def test_the_suite_is_large_enough() -> None:
    assert len(CASES) >= 150
    assert len({case.id for case in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[case.id for case in CASES])
def test_bad_input(
    case: Case,
    workspace: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    here = tmp_path / "w"
    shutil.copytree(workspace, here, symlinks=True)
    if case.setup is not None:
        case.setup(here)
    monkeypatch.chdir(here)
    monkeypatch.delenv("FUSEVIB_MAX_MEMORY", raising=False)
    for key, value in case.env.items():
        monkeypatch.setenv(key, value)
    before = _snapshot(here)
    capsys.readouterr()
    code = main(shlex.split(case.argv))
    out, err = capsys.readouterr()
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == case.code, err
    assert "Traceback" not in err + out
    assert len(lines) == 1, err
    assert re.search(case.pattern, lines[0]), lines[0]
    after = _snapshot(here)
    assert sorted(after) == sorted(before), "new or removed files"
    changed = [key for key in before if before[key] != after[key]]
    assert not changed, f"changed: {changed}"


def test_sigterm_during_reproduce_leaves_nothing(tmp_path: Path) -> None:
    """F8: SIGTERM, like Ctrl-C, unwinds: exit 143, one line, no staging directory left."""
    import signal
    import subprocess
    import sys
    import time

    process = subprocess.Popen(
        [sys.executable, "-m", "fusevib", "reproduce", "--quick", "--out", "report"],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while not any(p.name.startswith(".report.tmp-") for p in tmp_path.iterdir()):
        assert process.poll() is None
        assert time.monotonic() < deadline
        time.sleep(0.05)
    time.sleep(1.0)  # inside a stage
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 128 + signal.SIGTERM, err
    assert err.splitlines()[-1] == "fusevib: terminated"
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


#: Guarded cases whose refusal must come before the memory is spent (issue 14: under 500 MB).
GUARDED = ["F4-horizon-100000", "F4-horizon-3000", "F4-sparse-csv", "F4-sparse-json-model",
           "F4-sparse-toml", "F4-n-elements-1e7", "F4-turbulence-1e8-samples",
           "F4-discrete-gust-1e12-samples"]  # fmt: skip
PEAK_LIMIT_BYTES = 500 * 2**20
#: Runs the CLI, then records the process's own peak resident memory (VmHWM, of the program
#: after exec; a child's ru_maxrss would include the forked copy of the test process).
_REPORT_PEAK = """
import os, sys
from fusevib.cli import main
code = main(sys.argv[1:])
with open("/proc/self/status") as status, open(os.environ["FUSEVIB_TEST_PEAK_FILE"], "w") as out:
    out.write(next(line for line in status if line.startswith("VmHWM")))
raise SystemExit(code)
"""


@pytest.mark.parametrize("case_id", GUARDED)
def test_guarded_cases_refuse_before_allocating(
    case_id: str, workspace: Path, tmp_path: Path
) -> None:
    """Peak resident memory of the whole process (Python and imports included) stays small."""
    import subprocess
    import sys

    case = next(c for c in CASES if c.id == case_id)
    here = tmp_path / "w"
    shutil.copytree(workspace, here, symlinks=True)
    if case.setup is not None:
        case.setup(here)
    env = {k: v for k, v in os.environ.items() if k != "FUSEVIB_MAX_MEMORY"} | case.env
    log, peak = tmp_path / "stderr.txt", tmp_path / "peak.txt"
    env["FUSEVIB_TEST_PEAK_FILE"] = str(peak)
    with log.open("wb") as stderr:
        code = subprocess.run(
            [sys.executable, "-c", _REPORT_PEAK, *shlex.split(case.argv)],
            cwd=here,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=stderr,
            check=False,
        ).returncode
    err = log.read_text()
    assert code == case.code, err
    assert len(err.splitlines()) == 1, err
    peak_kib = int(peak.read_text().split()[1])  # "VmHWM:   92000 kB"
    assert peak_kib * 1024 < PEAK_LIMIT_BYTES
