"""The whole closed loop compiled: which controllers run their law compiled, and the contract
for writing one.

Where the plant step is compiled (:mod:`puma_control.simulation.native`) and the controller
offers a compiled twin of its update, the simulator runs the law and the plant step in one
compiled loop (``puma_control._native.ClosedLoop``, driven by
:mod:`puma_control.simulation.native_law_loop` in chunks of about 1 % of the run, so that
progress reports and Ctrl-C keep working), with or without an environment. Everything else
runs the controller's ``update`` in Python on the compiled plant step.

Contract for a controller with a compiled law
---------------------------------------------
C++ (``native/``): a subclass of ``puma_native::Law`` (``native/law.hpp``) in the unit's own
``.cpp``/``.hpp``, with ``nv()``, ``telemetry_width()``, ``reset(t0, q, v, force)`` and
``update(m, t, q, v, force, tau, telemetry)``; it computes on the controller's model, a
``Plant&`` it keeps (bind its constructor with ``py::keep_alive<1, 2>()``), takes what depends
on time alone (references, desired forces) as arrays sampled by the controller's
``prepare(times)`` at the run's control instants (``m`` indexes them), and does the Python
update's arithmetic in its order (compiled without fused multiply-add). The unit registers
``py::class_<YourLaw, Law>`` in its ``bind_<unit>(module)``, one line in ``module.cpp``.

Python: the controller gets ``compiled_law(self, native)`` returning a
:class:`~puma_control.controllers.compiled_spec.CompiledLaw` or None:

- ``native`` is a :class:`~puma_control.controllers.compiled_spec.NativeKit`:
  ``native.plant(self.model)`` is the compiled twin of the controller's model (None: return
  None) and ``native.module`` the extension, whose class the law is;
- return None where the compiled law would not give the Python update's numbers: a subclass
  (``type(self) is not YourClass``), options the law does not have, a reference that was not
  prepared;
- ``telemetry`` names the keys and shapes of ``telemetry()`` in the law's row order;
  ``needs_force`` says whether the law reads ``Measurement.contact_force``; ``finish`` brings
  the law's final state back (below).

What the loop does, row ``k`` at ``t = t0 + k dt``, ``m = k // control_steps``:

1. before row 0, ``compiled_law(native)`` (after ``prepare(times)``), then the controller's own
   ``reset(t0, measurement)`` in Python, then ``law.reset(t0, q0, v0, force0)``;
2. at each control row, ``law.update(m, t, q, v, force, tau, telemetry)`` with the measured
   state and the sensed contact force (the force the tool applies to the environment, world
   axes, ``Measurement.contact_force``; zero without an environment). The command must be
   finite (else the run stops as diverged), is clipped to the effects' torque limit and held;
   the command, the applied torque and the telemetry row are recorded where the Python loop
   records ``update``'s output and ``telemetry()``;
3. after the run, also one that diverged, failed or was interrupted, ``finish(law, last)``
   with the :class:`~puma_control.controllers.compiled_spec.FinalControl` of the last control
   row: set the controller's state (estimates, filters, the time of its last update, what
   ``telemetry()`` returns) to what the Python updates would have left.

Compiled runs need no measurement noise and no control delay (those run the Python update,
whose noise draws the run's random stream) and, for a law with ``needs_force``, an
environment. Test a law as ``tests/test_native_step.py`` does: the rows (q, v, torques,
telemetry, interaction) and the controller's final telemetry equal those of
``Simulator(native=False)`` to 1e-12, on the 3-DOF and 6-DOF PUMA and the Panda.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from puma_control.controllers.compiled_spec import CompiledLaw
from puma_control.errors import InvalidInputError
from puma_control.model.protocol import RobotModel
from puma_control.simulation import native

if TYPE_CHECKING:
    from puma_control.simulation.simulator import Simulator


class _Kit:
    """The :class:`~puma_control.controllers.compiled_spec.NativeKit` handed to
    ``compiled_law``."""

    @property
    def module(self) -> Any:
        """The extension ``puma_control._native``."""
        return native._native

    def plant(self, model: RobotModel) -> Any | None:
        """The compiled twin of ``model``, or None.

        Args:
            model: A robot model.
        """
        return native.native_plant(model)

    def frame(self, model: RobotModel, frame: str) -> tuple[int, np.ndarray, np.ndarray] | None:
        """Joint and placement of ``frame`` (:func:`~puma_control.simulation.native.frame_on_joint`),
        or None for a model that is not Pinocchio-backed.

        Args:
            model: A robot model.
            frame: The frame's name.
        """
        return native.frame_on_joint(model, frame) if hasattr(model, "pinocchio_model") else None


NATIVE_KIT = _Kit()
"""What the loop hands every controller's ``compiled_law``."""


def compiled_law(simulator: Simulator) -> CompiledLaw | None:
    """The simulator's controller compiled, or None where its update runs in Python.

    Args:
        simulator: The simulator (its controller, effects and environment), its run prepared.

    Raises:
        InvalidInputError: The controller's compiled law does not fit its own telemetry list.
    """
    effects = simulator.effects
    make = getattr(simulator.controller, "compiled_law", None)
    if effects.noise is not None or effects.control_delay or not callable(make) or not native.native_available():
        return None
    spec = make(NATIVE_KIT)
    if spec is None or (spec.needs_force and not simulator.environment) or spec.law.nv != simulator.plant.nv:
        return None
    if spec.law.telemetry_width != spec.telemetry_width:
        raise InvalidInputError(
            f"{type(simulator.controller).__name__}.compiled_law: the law writes {spec.law.telemetry_width} "
            f"telemetry numbers but its list {spec.telemetry} has {spec.telemetry_width}; make them agree"
        )
    return spec
