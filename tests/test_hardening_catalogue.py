"""The bad-input catalogue: every case of the ``tests/test_hardening_<category>.py`` modules is
a row of ``docs/bad_input.md``, and this module checks that the table and the cases agree.

A case is one kind of bad input or fault, what to do to produce it, and what the user gets: a
package error (its class and a fragment of its message), a package warning, or, for the
command line, exit code 2 with a one-line message. Every message follows the package's
convention (:class:`~puma_control.errors.PumaControlError`): what was wrong, ``"; "``, then
what to do, a clause that starts with a verb of :data:`REMEDY_VERBS`; each case names a
fragment of both parts and both are checked. Each case runs under a guard against hangs
(:data:`GUARD_SECONDS`). Regenerate the table after adding cases with::

    PYTHONPATH=. python tests/test_hardening_catalogue.py
"""

from __future__ import annotations

import contextlib
import importlib
import io
import re
import signal
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from puma_control.errors import PumaControlError, SimulationInterruptedError, split_message

CATEGORIES = ("urdf", "model", "controllers", "simulator", "results", "cli", "viewer")
"""The categories, in the order of the table; each has a module ``test_hardening_<name>.py``."""

GUARD_SECONDS = 20
"""Longest time a case may take before it counts as a hang, in [s]: the issue's "within 20 s".
Measured on 2 busy cores, the slowest case (a 300 MB zip bomb refused from its table of
contents) takes about 1 s and the first command-line case, which imports the command's
modules, about 1.5 s."""

REMEDY_VERBS = frozenset(
    "add call check choose connect correct draw fix give install keep load lock lower merge move name pass raise "
    "put remove rename return run save select simulate split start swap use wrap write".split()
)
"""The verbs a message's what-to-do clause may start with (imperatives a user can act on)."""

DOC = Path(__file__).resolve().parent.parent / "docs" / "bad_input.md"


class CommandFailed(Exception):
    """The command line exited with a non-zero code (raised by :func:`run_cli`)."""

    def __init__(self, code: int, stderr: str) -> None:
        super().__init__(f"exit {code}: {stderr}")
        self.code = code
        self.stderr = stderr


@dataclass(frozen=True)
class Case:
    """One row of the catalogue.

    Attributes:
        bad_input: What is wrong, in words (the table's first column).
        action: Does the bad thing, given a fresh temporary folder.
        expected: The error class the user gets (a package error), a package warning class,
            or :class:`CommandFailed` for the command line.
        fragment: Text the message must contain.
        check: Further assertions on the raised error (for example the partial result).
        remedy: Text the message's what-to-do part (its last clause) must contain.
    """

    bad_input: str
    action: Callable[[Path], object]
    expected: type[BaseException]
    fragment: str
    check: Callable[[BaseException], None] | None = None
    remedy: str = ""


def run_cli(*args: str) -> None:
    """Run ``puma-control ARGS``; raise :class:`CommandFailed` on a non-zero exit code.

    Args:
        args: The command-line arguments.
    """
    from puma_control.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(list(args))
        except SystemExit as exc:  # argparse's usage errors
            code = int(exc.code or 0)
    if code:
        raise CommandFailed(code, err.getvalue())


@contextlib.contextmanager
def hang_guard(seconds: int = GUARD_SECONDS) -> Iterator[None]:
    """Fail with ``TimeoutError`` if the body runs longer than ``seconds`` (a hang, not a
    speed measurement).

    Args:
        seconds: Allowed time, in [s].
    """

    def expire(signum, frame):
        raise TimeoutError(f"no answer within {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def check_message(case: Case, message: str) -> None:
    """Check that ``message`` says what was wrong (the case's fragment) and then what to do
    (a last clause that starts with one of :data:`REMEDY_VERBS` and holds the case's remedy).

    Args:
        case: The case.
        message: The error's, warning's or command line's message.
    """
    problem, remedy = split_message(message)
    assert case.remedy, f"the case {case.bad_input!r} names no remedy"
    assert case.fragment in problem, f"what was wrong: {case.fragment!r} not in {problem!r}"
    assert remedy.split(" ", 1)[0] in REMEDY_VERBS, f"what to do: {remedy!r} does not start with a verb to act on"
    assert case.remedy in remedy, f"what to do: {case.remedy!r} not in {remedy!r}"


def check_case(case: Case, tmp_path: Path) -> None:
    """Run one case and check that the user gets what the catalogue says.

    Args:
        case: The case.
        tmp_path: A fresh temporary folder.
    """
    with hang_guard():
        if issubclass(case.expected, Warning):
            with pytest.warns(case.expected) as record:
                case.action(tmp_path)
            messages = [str(w.message) for w in record if isinstance(w.message, case.expected)]
            assert any(case.fragment in message for message in messages), messages
            check_message(case, next(message for message in messages if case.fragment in message))
            return
        with pytest.raises(case.expected) as info:
            case.action(tmp_path)
    error = info.value
    if case.expected is CommandFailed:
        assert error.code == 2, error.stderr
        lines = error.stderr.strip().splitlines()
        assert lines and "Traceback" not in error.stderr, error.stderr
        assert lines[-1].startswith("puma-control"), error.stderr
        check_message(case, lines[-1].split(": error: ", 1)[-1])
    else:
        assert isinstance(error, PumaControlError | SimulationInterruptedError), (
            f"{type(error).__name__} is not a package error"
        )
        check_message(case, str(error))
        assert (error.problem, error.remedy) == split_message(str(error))
    if case.check is not None:
        case.check(error)


def case_ids(cases: list[Case]) -> list[str]:
    """Short test ids of the cases: their bad-input text, made identifier-like.

    Args:
        cases: The cases of one category.
    """
    return [re.sub(r"[^A-Za-z0-9]+", "_", case.bad_input).strip("_")[:60] for case in cases]


def all_cases() -> dict[str, list[Case]]:
    """Category -> its cases, from the ``test_hardening_<category>`` modules."""
    here = str(Path(__file__).resolve().parent)
    if here not in sys.path:
        sys.path.insert(0, here)
    return {name: importlib.import_module(f"test_hardening_{name}").CASES for name in CATEGORIES}


def _escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_catalogue() -> str:
    """The Markdown table of every case, by category, with the counts."""
    cases = all_cases()
    total = sum(len(rows) for rows in cases.values())
    lines = [
        "# Bad input and faults: what the user gets",
        "",
        "Every row is a test (`tests/test_hardening_<category>.py`, one parametrised case per row);",
        "`tests/test_hardening_catalogue.py` checks that this table matches them. Errors are the",
        "package's own (`puma_control.errors`); the message names what was wrong, then after `; `",
        "what to do (a clause that starts with a verb); the test checks a fragment of each part.",
        "The command line prints one line `puma-control: error: ...` and exits with code 2.",
        "Each case runs under a 20 s guard against hangs. Regenerate with",
        "`PYTHONPATH=. python tests/test_hardening_catalogue.py`.",
        "",
        "Limits: a URDF file has at most 10 MB, 1000 links and 1000 joints of which 100 move,",
        "and 100 000 XML elements (`puma_control.model.urdf_checks`); a saved result expands to at most 256 MiB",
        "(`SimulationResult.load(path, max_bytes=...)`); a simulation records at most 10 million",
        "rows (`puma_control.simulation.run_checks`); a 3-D animation has at most 20 000 frames, and a",
        "viewer connects only to a Meshcat server on 127.0.0.1 that answers within 2 s",
        "(`puma_control.viz.view_checks`).",
        "",
        "Ctrl-C (`KeyboardInterrupt`) inside `Simulator.run` raises `SimulationInterruptedError`, whose",
        "`result` holds every row finished before (status `interrupted`) and whose `__cause__` is the",
        "interrupt. It is a `KeyboardInterrupt`, not an `Exception` (the one package error that is not a",
        "`PumaControlError`), so an interrupt still stops a program through every `except Exception`",
        "(`tests/test_simulation_interrupt.py`, with a real SIGINT to a simulating process).",
        "`with_parameters` refuses a negative mass or an inertia that is not positive semi-definite;",
        "`allow_nonphysical=True` accepts it with a `PhysicalConsistencyWarning` (identified or adaptive",
        "estimates can be such; `SlidingAdaptive.estimated_model` passes it).",
        "",
        "Inertias that break the triangle inequality, and rotational inertia on a massless link,",
        "are errors by default; `PinocchioModel.from_urdf(..., strict_inertia=False)` turns them",
        "into a `PhysicalConsistencyWarning`.",
        "",
        "| Category | Cases |",
        "|---|---|",
    ]
    lines += [f"| {name} | {len(rows)} |" for name, rows in cases.items()]
    lines += [f"| **total** | **{total}** |", ""]
    number = 0
    for name, rows in cases.items():
        lines += [f"## {name}", "", "| # | Bad input | What the user gets | What to do |", "|---|---|---|---|"]
        for case in rows:
            number += 1
            gets = (
                f"exit code 2, `{_escape(case.fragment)}`"
                if case.expected.__name__ == CommandFailed.__name__  # also when run as a script
                else f"`{case.expected.__name__}`: `{_escape(case.fragment)}`"
            )
            lines.append(f"| {number} | {_escape(case.bad_input)} | {gets} | {_escape(case.remedy)} |")
        lines.append("")
    return "\n".join(lines)


def test_the_catalogue_in_the_docs_matches_the_cases():
    assert DOC.read_text() == render_catalogue(), "docs/bad_input.md is stale: run tests/test_hardening_catalogue.py"


def test_the_catalogue_has_at_least_150_cases_in_every_category():
    cases = all_cases()
    assert sum(len(rows) for rows in cases.values()) >= 150
    assert all(cases.values())


def test_every_bad_input_is_described_once():
    texts = [(name, case.bad_input) for name, rows in all_cases().items() for case in rows]
    assert len(texts) == len(set(texts))


if __name__ == "__main__":
    DOC.write_text(render_catalogue())
    print(f"wrote {DOC}")
