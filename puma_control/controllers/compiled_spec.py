"""What a controller hands the simulator's compiled loop to run its law compiled: the
:class:`CompiledLaw` its ``compiled_law(native)`` returns, the :class:`NativeKit` it receives,
and the :class:`FinalControl` its ``finish`` callback gets back after the run.

The contract (which laws run compiled, what the loop calls when, the tests a compiled law
needs) is documented in :mod:`puma_control.simulation.compiled_law`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol

import numpy as np

from puma_control.controllers.base import Measurement
from puma_control.model.protocol import RobotModel


class NativeKit(Protocol):
    """What ``compiled_law(native)`` receives to build its compiled law."""

    module: Any
    """The compiled extension ``puma_control._native`` (the law classes)."""

    def plant(self, model: RobotModel) -> Any | None:
        """The compiled twin of ``model`` (a ``_native.Plant``), or None where there is none
        (then return None from ``compiled_law``).

        Args:
            model: The controller's own model.
        """
        ...

    def frame(self, model: RobotModel, frame: str) -> tuple[int, np.ndarray, np.ndarray] | None:
        """Where ``frame`` of ``model`` sits, as a compiled law takes it: the joint it is fixed
        to and its placement in that joint's frame (rotation (3, 3), translation (3,) [m]);
        None for a model without a compiled twin.

        Args:
            model: The controller's own model.
            frame: The frame's name.
        """
        ...


class FinalControl(NamedTuple):
    """The last control instant of a compiled run, for ``CompiledLaw.finish``."""

    t: float
    """Its time, in [s]."""
    measurement: Measurement
    """What the law measured there (``contact_force`` set where the run has an environment)."""
    telemetry: dict[str, np.ndarray]
    """The telemetry the law recorded there, by name."""


@dataclass(frozen=True)
class CompiledLaw:
    """A controller's compiled twin and how the loop records it.

    Attributes:
        law: The compiled law, an instance of a ``_native.Law`` subclass built on
            ``native.plant(model)``.
        model: The controller's model (the law's ``nv`` must be the plant's).
        telemetry: ``(name, shape)`` of each signal of the Python ``telemetry()``, in the
            order the law writes them to its telemetry row (``()`` for a number); their sizes
            add up to the law's ``telemetry_width``.
        needs_force: Whether the law reads the force sensor (it then runs compiled only
            where the plant has an environment).
        finish: ``finish(law, last)``, called once after the run (also after one that
            stopped early) with the :class:`FinalControl` of its last control instant: puts
            the law's final internal state into the Python controller, so that it ends as
            after the same run in Python. None: the controller has no state to bring back.
    """

    law: Any
    model: RobotModel
    telemetry: tuple[tuple[str, tuple[int, ...]], ...]
    needs_force: bool = False
    finish: Callable[[Any, FinalControl], None] | None = None

    @property
    def telemetry_width(self) -> int:
        """Numbers per telemetry row: the sizes of :attr:`telemetry` added up."""
        return sum(int(np.prod(shape, dtype=np.int64)) for _, shape in self.telemetry)
