"""The ``puma-control`` command.

Each sub-command lives in its own module of this package with a ``register(sub)`` function
that adds its parser; a new command is one module and one entry in :data:`COMMANDS`.

Sub-commands:
    info       the PUMA 560 models: sizes, joints and limits, masses and COMs, frames, H(qn)
    urdf       write the PUMA 560 URDF files generated from the parameter table
    list       the registered studies
    run        run studies, save their results and metrics (and figures with --plot)
    reproduce  every study of the source report, its figures and the claims table
    sweep      a target over a grid or seeded random samples of its parameters (pool or Dask)
    identify   exciting trajectory and least-squares base parameters of the PUMA, errors vs the true plant
    replay     the 3-D animation of a saved result
    arms       the any-arm studies on catalogue arms or URDF files: the README's robot x controller table
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from puma_control.cli import arms, identify, info, replay, reproduce, studies, sweep, urdf
from puma_control.errors import PumaControlError

COMMANDS = (info, urdf, studies, reproduce, sweep, identify, replay, arms)
"""The modules whose ``register`` adds a sub-command, in the order ``--help`` lists them."""


class _Parser(argparse.ArgumentParser):
    """argparse's parser whose usage errors end, like the package's errors, with what to do."""

    def error(self, message: str):  # type: ignore[override]
        """Print the usage and ``PROG: error: MESSAGE; run `PROG --help` ...``; exit with code 2.

        Args:
            message: argparse's description of the mistake.
        """
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}; run `{self.prog} --help` for the usage\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``puma-control`` command."""
    parser = _Parser(prog="puma-control", description="Model-based control of robot arms on Pinocchio.")
    sub = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``puma-control`` command; returns the exit code (2 for a package error).

    Args:
        argv: The arguments after the program name (default: ``sys.argv[1:]``).
    """
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args))
    except PumaControlError as exc:
        print(f"puma-control: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader of stdout went away (``puma-control info | head``): not an error of ours.
        # Point stdout at /dev/null so the interpreter's final flush does not raise again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
