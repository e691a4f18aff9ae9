"""The package's exception hierarchy.

Every error that puma-control raises on purpose derives from :class:`PumaControlError`, so a
caller can catch them all in one place. Where a built-in exception type fits as well
(``ValueError`` for bad values, ``KeyError`` for unknown names, ``FileNotFoundError`` for a
missing file), the package error also derives from it, so generic handlers keep working.
Each message says what was wrong and what to do about it.
"""

from __future__ import annotations

from typing import Any


class PumaControlError(Exception):
    """Base class of every error raised by puma-control.

    Its message follows one convention: what was wrong, then ``"; "`` and what to do, the
    last clause, which starts with a verb ("...got shape (2,); pass one value per degree of
    freedom"). :attr:`problem` and :attr:`remedy` are the two parts.
    """

    @property
    def problem(self) -> str:
        """What was wrong: the message before its last ``"; "``."""
        return split_message(str(self))[0]

    @property
    def remedy(self) -> str:
        """What to do: the message's last clause (after its last ``"; "``), or "" if it has none."""
        return split_message(str(self))[1]


def split_message(message: str) -> tuple[str, str]:
    """Split a message of the package's convention into ``(what was wrong, what to do)``.

    Args:
        message: An error's or a warning's text.
    """
    problem, separator, remedy = message.rpartition("; ")
    return (problem, remedy) if separator else (message, "")


class InvalidInputError(PumaControlError, ValueError):
    """An argument has the wrong shape, type or value (NaN, inf, out of range)."""


class GainError(InvalidInputError):
    """A controller gain has the wrong shape or violates the theory's requirement
    (for example a matrix that must be symmetric positive definite)."""


class ModelError(PumaControlError):
    """A robot model could not be built or queried."""


class URDFFileNotFoundError(ModelError, FileNotFoundError):
    """The URDF file given does not exist."""


class URDFError(ModelError, ValueError):
    """The URDF file exists but is malformed or fails validation."""


class UnknownNameError(ModelError, KeyError):
    """A frame, joint, variant, configuration or scenario name is not known.

    The message lists the names that are known.
    """

    def __str__(self) -> str:  # KeyError would print the message with quotes around it
        return str(self.args[0]) if self.args else ""


class UnsupportedOperationError(ModelError):
    """The operation is not defined for this model (for example writing a reduced model as
    URDF)."""


class MissingDependencyError(PumaControlError, ImportError):
    """An optional dependency is needed for this feature and is not installed."""


class ResultFileError(PumaControlError, ValueError):
    """A saved simulation result cannot be read: not a result file, damaged, too large once
    decompressed, or with arrays of inconsistent keys or shapes. The message names the file."""


class SimulationFailedError(PumaControlError):
    """A simulation stopped before its end: something inside the loop (the controller, an
    environment element, the plant) raised. The original exception is the ``__cause__``.

    Args:
        message: What failed, when, and what to do.
        time: Simulation time of the failing step, in [s].
        result: The rows recorded before the failure.

    Attributes:
        time: Simulation time at which the run stopped, in [s].
        result: The result up to (and excluding) the failed step, so nothing computed is
            lost. ``None`` when the simulator could not build one.
    """

    def __init__(self, message: str, *, time: float, result: Any = None) -> None:
        super().__init__(message)
        self.time = time
        self.result = result

    def __reduce__(self):  # pickle (process pools) calls __init__ with the keywords too
        return _rebuild_stopped_run, (type(self), str(self), self.time, self.result)


def _rebuild_stopped_run(cls: type, message: str, time: float, result: Any) -> BaseException:
    """Rebuild a pickled error of a stopped run (its ``__init__`` takes keywords).

    Args:
        cls: The error's class.
        message: Its message.
        time: Its ``time``, in [s].
        result: Its ``result``.
    """
    return cls(message, time=time, result=result)


class SimulationDivergedError(SimulationFailedError):
    """A simulation produced NaN, inf or a state beyond physical bounds (see
    :class:`SimulationFailedError` for ``time`` and ``result``)."""


class SimulationInterruptedError(KeyboardInterrupt):
    """A simulation was interrupted (Ctrl-C, SIGINT): raised by ``Simulator.run`` in place of
    the ``KeyboardInterrupt``, which is its ``__cause__``, with the rows finished before.

    It is the one error of the package that is not a :class:`PumaControlError`: it derives
    from ``KeyboardInterrupt`` so that an interrupt still stops the program through every
    ``except Exception`` (a sweep's or a study's handler of failed runs) while carrying what
    was computed. Its message follows the package's convention (what happened; what to do).

    Args:
        message: When the run stopped and what to do.
        time: Simulation time of the step that was interrupted, in [s].
        result: The rows recorded before the interrupted step.

    Attributes:
        time: Simulation time at which the run stopped, in [s].
        result: The result up to (and excluding) the interrupted step, ``metadata["status"]``
            ``"interrupted"``.
    """

    def __init__(self, message: str, *, time: float, result: Any = None) -> None:
        super().__init__(message)
        self.time = time
        self.result = result

    def __reduce__(self):  # pickle (process pools) calls __init__ with the keywords too
        return _rebuild_stopped_run, (type(self), str(self), self.time, self.result)

    @property
    def problem(self) -> str:
        """What happened: the message before its last ``"; "``."""
        return split_message(str(self))[0]

    @property
    def remedy(self) -> str:
        """What to do: the message's last clause."""
        return split_message(str(self))[1]


class PumaControlWarning(UserWarning):
    """Base class of every warning issued by puma-control."""


class PhysicalConsistencyWarning(PumaControlWarning):
    """A model's inertial parameters are possible numerically but not for a rigid body (the
    triangle inequality of the principal moments, inertia without mass); issued instead of an
    error where the user opts in (``strict_inertia=False``)."""


class JointLimitError(SimulationDivergedError):
    """A joint left its position limits during a simulation whose joint-limit mode is
    ``"error"`` (see :mod:`puma_control.environment.joint_limits`).

    Attributes:
        time: Simulation time of the first step outside the limits, in [s].
        result: The result up to that step.
    """


def unknown_name(kind: str, name: object, known: list[str] | tuple[str, ...]) -> UnknownNameError:
    """Build an :class:`UnknownNameError` whose message lists the known names.

    Args:
        kind: What was looked up, for example ``"frame"`` or ``"variant"``.
        name: The name that was not found.
        known: The names that exist.
    """
    shown = ", ".join(repr(k) for k in known[:40])
    more = f" (and {len(known) - 40} more)" if len(known) > 40 else ""
    return UnknownNameError(f"unknown {kind} {name!r}; use one of the known {kind}s: {shown}{more}")


class ReportError(PumaControlError):
    """The reproduction of the source report could not be made as asked (an output folder in
    use or not writable, a claim whose check raised)."""


class ClaimError(ReportError):
    """A claim's check raised: a coding error in the claim or its metrics, named by the
    claim's key (the original exception is chained)."""


class StudyNotRunError(UnknownNameError):
    """A claim needs the metrics of a study that did not run or failed."""
