"""The compiled twins of the task-space controllers: what each controller's ``compiled_law``
hands the simulator's compiled loop (:mod:`puma_control.simulation.compiled_law`), and the
``finish`` callbacks that bring the law's final state back into the Python controller.

The laws are ``ImpedanceLaw``, ``ParallelForceLaw`` and ``HybridForceLaw`` of
``native/task_space_laws.hpp``: the Python updates of
:class:`~puma_control.controllers.TaskSpaceImpedance`,
:class:`~puma_control.controllers.ParallelForceMotion` and
:class:`~puma_control.controllers.HybridForceMotion` in their formulas and order, on the
controller's own model, at its frame, from the reference (and desired force) that the
controller's ``prepare(times)`` sampled at the run's control instants. Their task-space
dynamics factorise with Eigen where the Python ones call LAPACK (``dgesv``, ``dgesdd``), so the
two agree to round-off, not bit for bit (``tests/test_native_task_space*.py`` state the
tolerance). A law is built only for the class itself (a subclass may change the update), a
Pinocchio-backed model with a compiled twin, and a run the controller was prepared for; the
parallel law also needs evenly spaced control instants, since its filter's zero-order-hold
step is the one the Python update computes for the first period and keeps while the period
stays the same.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from puma_control.controllers.compiled_spec import CompiledLaw, FinalControl, NativeKit
from puma_control.controllers.task_space_base import TASK_DIM, TaskSpaceBase

VECTOR = (TASK_DIM,)
"""Shape of a task-space signal (world axes) in a compiled law's telemetry list."""


def _leading_arguments(controller: Any, native: NativeKit) -> tuple | None:
    """The arguments every task-space law starts with (``TaskSpaceLaw`` of
    ``native/task_space.hpp``): the compiled twin of the controller's model, its frame's joint
    and placement, the singularity settings and the prepared reference ``(p_d, v_d, a_d)``;
    None without a prepared reference (and force) or a compiled twin."""
    if controller._samples is None or (controller.desired_force is not None and controller._forces is None):
        return None
    frame = native.frame(controller.model, controller.frame)
    twin = native.plant(controller.model) if frame is not None else None
    if frame is None or twin is None:
        return None
    p_d, v_d, a_d = controller._samples.table()
    return (twin, *frame, controller.singular_threshold, controller.singular_damping, p_d, v_d, a_d)


def _finish_singularity(controller: TaskSpaceBase, values: dict[str, Any]) -> None:
    controller._singular = float(values["singular"])
    controller._sigma_min = float(values["min_singular_value"])


def _finish_force_law(controller: Any, state: dict[str, Any]) -> None:
    """Hands what both force laws keep (see ForceLaw in native/task_space_laws.hpp) back to the controller."""
    controller._t_last = float(state["t_last"])
    controller._held_error = state["held_error"]
    controller._p_desired, controller._p_error = state["p_desired"], state["p_error"]
    controller._f_desired, controller._f_measured = state["force_desired"], state["force_measured"]
    controller._f_error = state["force_error"]
    _finish_singularity(controller, state)


def impedance_law(controller: Any, native: NativeKit) -> CompiledLaw | None:
    """The compiled :class:`~puma_control.controllers.TaskSpaceImpedance`, or None.

    Args:
        controller: The controller (the class itself; prepared for the run).
        native: The compiled extension and the compiled twin of a model.
    """
    arguments = _leading_arguments(controller, native)
    if arguments is None:
        return None
    law = native.module.ImpedanceLaw(*arguments, controller.stiffness, controller.damping)
    telemetry = (
        *((name, VECTOR) for name in ("p_desired", "p_error", "task_force")),
        ("task_inertia", (TASK_DIM, TASK_DIM)),
        ("singular", ()),
        ("min_singular_value", ()),
    )

    def finish(law: Any, last: FinalControl) -> None:
        values = last.telemetry
        controller._desired, controller._error = values["p_desired"].copy(), values["p_error"].copy()
        controller._force, controller._inertia = values["task_force"].copy(), values["task_inertia"].copy()
        _finish_singularity(controller, values)

    return CompiledLaw(law, controller.model, telemetry, finish=finish)


def parallel_force_law(controller: Any, native: NativeKit) -> CompiledLaw | None:
    """The compiled :class:`~puma_control.controllers.ParallelForceMotion`, or None (also for
    control instants whose spacing changes beyond round-off, where the Python update would
    discretise its filter again). The filter's step is discretised here as the first update
    would (the controller keeps it, as after its first update).

    Args:
        controller: The controller (the class itself; prepared for the run).
        native: The compiled extension and the compiled twin of a model.
    """
    arguments = _leading_arguments(controller, native)
    if arguments is None:
        return None
    steps = np.diff(controller._prepared_times)
    n = TASK_DIM
    if len(steps):
        controller._discretised_for(float(steps[0]))
        if not np.all(np.abs(steps - controller._discrete_dt) <= 1e-9 * steps):
            return None
        phi, gamma, discrete_dt = controller._phi, controller._gamma, controller._discrete_dt
    else:  # one instant: the filter never advances
        phi, gamma, discrete_dt = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, n)), np.nan
    law = native.module.ParallelForceLaw(
        *arguments, controller._forces.table(), controller._hm_inv_d, controller._hm_inv_k, controller._ka_inv,
        controller._ka_inv_kv, np.ascontiguousarray(phi), np.ascontiguousarray(gamma), discrete_dt,
    )  # fmt: skip
    signals = ("p_desired", "p_reference", "p_error", "force_desired", "force_measured", "force_error")
    names = (*signals, "filter_position", "filter_velocity", "filter_acceleration")
    telemetry = (*((name, VECTOR) for name in names), ("singular", ()), ("min_singular_value", ()))

    def finish(law: Any, last: FinalControl) -> None:
        state = law.state()
        _finish_force_law(controller, state)
        controller._filter, controller._filter_acceleration = state["filter"], state["filter_acceleration"]
        controller._p_reference = state["p_reference"]

    return CompiledLaw(law, controller.model, telemetry, needs_force=True, finish=finish)


def hybrid_force_law(controller: Any, native: NativeKit) -> CompiledLaw | None:
    """The compiled :class:`~puma_control.controllers.HybridForceMotion`, or None.

    Args:
        controller: The controller (the class itself; prepared for the run).
        native: The compiled extension and the compiled twin of a model.
    """
    arguments = _leading_arguments(controller, native)
    if arguments is None:
        return None
    c = controller
    law = native.module.HybridForceLaw(
        *arguments, c._forces.table(), c.omega_p, c.omega_f, c.kp, c.kd, c.kf, c.kdf, c.ki, c._integrating,
        c.engage_force, c.release_force,
    )  # fmt: skip
    names = ("p_desired", "p_error", "force_desired", "force_measured", "force_error", "force_command")
    telemetry = (
        *((name, VECTOR) for name in (*names, "force_integral")),
        *((name, ()) for name in ("engaged", "engagements", "singular", "min_singular_value")),
    )

    def finish(law: Any, last: FinalControl) -> None:
        state = law.state()
        _finish_force_law(c, state)
        c._engaged, c._engagements = bool(state["engaged"]), int(state["engagements"])
        c._integral, c._command = state["integral"], state["command"]

    return CompiledLaw(law, controller.model, telemetry, needs_force=True, finish=finish)
