"""The simulator's environment compiled: the elements of :mod:`puma_control.environment` as
``puma_control._native.Environment`` (``native/environment.hpp``), and where a run's
interaction columns go.

An environment compiles where every element describes itself
(``compiled_element()``, :mod:`puma_control.environment.compiled_spec`): the package's
:class:`~puma_control.environment.PenaltyWall`, :class:`~puma_control.environment.PrescribedForceWall`,
:class:`~puma_control.environment.SpringWall` and :class:`~puma_control.environment.AppliedWrench`,
with force profiles :class:`~puma_control.environment.Constant`, :class:`~puma_control.environment.Ramp`,
:class:`~puma_control.environment.Step` or :class:`~puma_control.environment.Steps`. The
profiles are compiled exactly (the same comparisons and arithmetic as their ``__call__``), not
sampled: the stage times of a step are ``t``, ``t + dt/2`` and ``t + dt`` in the loop's own
roundings, and a compiled profile needs no memory per row. Anything else (a user's own
element, a subclass, a profile given as a plain function) keeps the Python integration.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from puma_control.environment.base import Environment
from puma_control.environment.compiled_spec import CompiledElement
from puma_control.simulation import native
from puma_control.simulation.recorder import Recorder
from puma_control.trajectories.profile_base import CompiledProfile


def _profile(described: CompiledProfile) -> Any:
    module = native._native
    values = np.ascontiguousarray(described.values, dtype=np.float64)
    if described.kind == "constant":
        return module.Profile.constant(values[0])  # type: ignore[union-attr]
    if described.kind == "ramp":
        t_start, t_end = (float(t) for t in described.times)
        return module.Profile.ramp(t_start, t_end, values[0], values[1], values[2])  # type: ignore[union-attr]
    return module.Profile.steps(np.asarray(described.times, dtype=np.float64), values)  # type: ignore[union-attr]


def _add(compiled: Any, element: CompiledElement) -> None:
    profile = _profile(element.profile) if element.profile is not None else None
    if element.kind == "wrench":
        compiled.add_wrench(profile, element.ee_axes, element.contact)
        return
    compiled.add_wall(
        element.kind, element.normal, element.height, element.stiffness, element.damping, element.mass,
        element.ground_stiffness, element.ground_damping, profile,
    )  # fmt: skip


class CompiledEnvironment:
    """A run's environment compiled, and the layout of its logged signals.

    Args:
        environment: The simulator's environment; every element must have a description.
        described: Each element's :class:`~puma_control.environment.compiled_spec.CompiledElement`.
        plant: The plant (its end-effector frame is where the environment acts).
    """

    def __init__(self, environment: Environment, described: list[CompiledElement], plant: Any) -> None:
        self.native = native._native.Environment()  # type: ignore[union-attr]
        self.layout: list[tuple[str, tuple[int, ...]]] = []
        for element, description in zip(environment.elements, described, strict=True):
            _add(self.native, description)
            self.layout += [(f"{element.name}.{key}", shape) for key, shape in description.log]
        self.initial_state = environment.initial_state()
        self.frame = native.frame_on_joint(plant)
        self._log = np.zeros((0, 0))

    def attach(self, loop: Any, recorder: Recorder) -> None:
        """Give ``loop`` the environment, its state rows (row 0 the initial state) and the
        recorder's interaction columns.

        Args:
            loop: The run's ``_native.ClosedLoop``.
            recorder: The run's rows.
        """
        rows = recorder.t.shape[0]
        state = np.zeros((rows, self.native.state_size))
        state[0] = self.initial_state
        self._log = np.full((rows, self.native.log_width), np.nan)
        loop.set_environment(
            self.native, *self.frame, state, recorder.ee_position, recorder.ee_velocity, recorder.external_wrench,
            recorder.contact_force, self._log,
        )  # fmt: skip

    def record(self, recorder: Recorder) -> None:
        """The elements' logged signals of the finished rows, into ``recorder.environment``
        under their Python keys (``"wall.force"``) and shapes.

        Args:
            recorder: The run's rows.
        """
        rows, capacity, offset = recorder.rows, recorder.t.shape[0], 0
        for key, shape in self.layout:
            size = int(np.prod(shape, dtype=np.int64))
            column = recorder.environment.get(key)
            if column is None:
                column = recorder.environment[key] = np.full((capacity, *shape), np.nan)
            column[:rows] = self._log[:rows, offset : offset + size].reshape((rows, *shape))
            offset += size
        recorder.ee_rows = rows


def compiled_environment(environment: Environment, plant: Any) -> CompiledEnvironment | None:
    """``environment`` compiled for a run on ``plant``, or None where an element has no
    compiled form (or the extension is not available).

    Args:
        environment: The simulator's environment (not empty).
        plant: The plant.
    """
    if not native.native_available():
        return None
    described = []
    for element in environment.elements:
        describe = getattr(element, "compiled_element", None)
        description = describe() if callable(describe) else None
        if not isinstance(description, CompiledElement):
            return None
        described.append(description)
    return CompiledEnvironment(environment, described, plant)
