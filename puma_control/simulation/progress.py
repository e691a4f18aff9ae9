"""Progress of simulations, reported to whoever asked for it (a progress bar, a log).

:meth:`Simulator.run <puma_control.simulation.simulator.Simulator.run>` reports through its
``progress`` argument, or, when that is None, through the callback set with
:func:`reporting_progress` in the current context. So a command-line tool can show progress
for simulations that a study starts deep inside its code, without the study passing it on.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar

ProgressCallback = Callable[[float, float], None]
"""``callback(done, duration)``: simulated time done and the run's duration, both in [s]."""

_CURRENT: ContextVar[ProgressCallback | None] = ContextVar("puma_control_progress", default=None)


def current_progress() -> ProgressCallback | None:
    """The callback set by the innermost :func:`reporting_progress`, or None."""
    return _CURRENT.get()


@contextmanager
def reporting_progress(callback: ProgressCallback | None) -> Iterator[None]:
    """Within the ``with`` block, simulations without a ``progress`` argument report to
    ``callback``.

    Args:
        callback: Called as ``callback(done, duration)`` with simulated times in [s]; None
            turns reporting off.
    """
    token = _CURRENT.set(callback)
    try:
        yield
    finally:
        _CURRENT.reset(token)
