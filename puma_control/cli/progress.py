"""Progress bars (tqdm) for the simulations a command runs.

A bar appears only on a terminal, only for a simulation that takes longer than
:data:`SHOW_AFTER` seconds, and never with ``--quiet``; it is removed when its run ends, so
the command's own output stays as it was.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from puma_control.simulation.progress import reporting_progress

SHOW_AFTER = 1.0
"""A simulation's bar appears after this many seconds of wall time, in [s]."""


def wants_progress(quiet: bool, stream=None) -> bool:
    """Whether to draw bars: not quiet and writing to a terminal.

    Args:
        quiet: The command's ``--quiet`` flag.
        stream: Where bars are drawn (default ``sys.stderr``).
    """
    stream = sys.stderr if stream is None else stream
    return not quiet and bool(getattr(stream, "isatty", lambda: False)())


@contextmanager
def simulation_progress(label: str, *, quiet: bool = False, stream=None) -> Iterator[None]:
    """Within the ``with`` block, each simulation shows a bar of simulated time.

    Args:
        label: What the bars are for (a study's name).
        quiet: Draw nothing.
        stream: Where bars are drawn (default ``sys.stderr``).
    """
    stream = sys.stderr if stream is None else stream
    if not wants_progress(quiet, stream):
        yield
        return
    from tqdm import tqdm

    bars: list[tqdm] = []

    def update(done: float, duration: float) -> None:
        if not bars or done == 0.0:  # a new simulation starts
            if bars:
                bars.pop().close()
            bars.append(
                tqdm(
                    total=duration,
                    desc=label,
                    unit="s",
                    delay=SHOW_AFTER,
                    leave=False,
                    file=stream,
                    # A terminal that reports no size (0 x 0) would hide the bar: assume 80 x 24.
                    ncols=min(shutil.get_terminal_size().columns, 100),
                    nrows=shutil.get_terminal_size().lines,
                    bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s simulated [{elapsed}<{remaining}]",
                )
            )
        bar = bars[-1]
        bar.update(done - bar.n)

    try:
        with reporting_progress(update):
            yield
    finally:
        for bar in bars:
            bar.close()
