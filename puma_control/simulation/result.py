"""``SimulationResult``: time-aligned arrays of one closed-loop run, saved without pickle."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError, ResultFileError
from puma_control.simulation.result_file import (
    MAX_RESULT_BYTES,
    RESULT_FORMAT,
    ROW_ARRAYS,
    check_result_arrays,
    read_result_file,
)

_ARRAYS = tuple(ROW_ARRAYS)


@dataclass(eq=False)
class SimulationResult:
    """What a simulation recorded, one row per integration step (row k at time ``t[k]``).

    Attributes:
        t: Times, in [s], shape (N,).
        q: Plant joint positions, in [rad], shape (N, nq).
        v: Plant joint velocities, in [rad/s], shape (N, nv).
        tau: Torque applied to the plant over ``[t[k], t[k+1])`` (after torque limits),
            in [N m], shape (N, nv).
        tau_command: Torque the controller asked for (before limits), in [N m], shape (N, nv).
        ee_position: End-effector frame origin, world, in [m], shape (N, 3).
        ee_velocity: End-effector linear velocity, world, in [m/s], shape (N, 3).
        external_wrench: ``f_ext`` the environment applies to the end-effector, world axes,
            ``[force; torque]`` in [N], [N m], shape (N, 6).
        contact_force: What a force sensor at the tool reads (noise-free): the force the tool
            applies to the environment's contacts, ``-f_ext`` of the contacts, world, in [N],
            shape (N, 3).
        telemetry: Controller signals (held between control instants), name -> (N, ...).
        environment: Environment signals, ``"element.signal"`` -> (N, ...).
        metadata: Plain JSON-compatible description: models, controller settings, step sizes,
            seeds, versions, status.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    tau_command: np.ndarray
    ee_position: np.ndarray
    ee_velocity: np.ndarray
    external_wrench: np.ndarray
    contact_force: np.ndarray
    telemetry: dict[str, np.ndarray] = field(default_factory=dict)
    environment: dict[str, np.ndarray] = field(default_factory=dict)
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        """Check the arrays as :meth:`load` checks a file's: numeric, ``t`` 1-D, finite and
        increasing, every other array with one row per time and consistent columns.

        Raises:
            InvalidInputError: A missing, non-numeric or inconsistent array, or metadata that is
                not a dict.
        """
        for name in _ARRAYS:
            setattr(self, name, np.asarray(getattr(self, name)))
        for table in ("telemetry", "environment"):
            if not isinstance(getattr(self, table), dict):
                raise InvalidInputError(
                    f"SimulationResult: {table} must be a dict of name -> array, got "
                    f"{type(getattr(self, table)).__name__}; pass a dict"
                )
            setattr(self, table, {str(k): np.asarray(v) for k, v in getattr(self, table).items()})
        if not isinstance(self.metadata, dict):
            raise InvalidInputError(
                f"SimulationResult: metadata must be a dict, got {type(self.metadata).__name__}; pass a dict"
            )

        def fail(problem: str) -> InvalidInputError:
            return InvalidInputError(
                f"SimulationResult: {problem}; pass arrays of one row per time, as the Simulator records them"
            )

        check_result_arrays(self.to_dict(), fail)

    @property
    def completed(self) -> bool:
        """False if the run stopped early (divergence); the arrays hold what was computed."""
        return self.metadata.get("status") == "completed"

    @property
    def q_desired(self) -> np.ndarray | None:
        """The controller's desired joint positions if it reports them (``q_desired``)."""
        return self.telemetry.get("q_desired")

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def to_dict(self) -> dict[str, np.ndarray]:
        """Flat dict of arrays: the fields, ``telemetry.<name>`` and ``environment.<name>``."""
        out = {name: getattr(self, name) for name in _ARRAYS}
        out.update({f"telemetry.{k}": v for k, v in self.telemetry.items()})
        out.update({f"environment.{k}": v for k, v in self.environment.items()})
        return out

    def save(self, path: str | Path, *, compress: bool = True) -> Path:
        """Write to an ``.npz`` (arrays plus the metadata as JSON; no pickle).

        Args:
            path: Output file; ``.npz`` is appended when it has another suffix or none.
            compress: Deflate the arrays (about half the size; writing then takes some 30
                times longer). :meth:`load` and ``numpy.load`` read either.

        Returns:
            The file written.

        Raises:
            ResultFileError: The file cannot be written (a folder in the way, no permission), or
                the metadata holds something JSON cannot write (nothing is written then).
        """
        out = Path(path)
        if out.suffix != ".npz":
            out = out.with_suffix(out.suffix + ".npz") if out.suffix else out.with_suffix(".npz")
        try:
            header = json.dumps({"format": RESULT_FORMAT, "metadata": self.metadata}, default=_json_default)
        except (TypeError, ValueError) as exc:  # an object in the metadata, or a reference cycle
            raise ResultFileError(
                f"cannot write result {out}: {exc}; keep numbers, strings, lists, dicts and arrays in metadata"
            ) from exc
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            arrays: dict[str, Any] = {"__header__": np.array(header), **self.to_dict()}
            (np.savez_compressed if compress else np.savez)(out, **arrays)
        except OSError as exc:
            raise ResultFileError(f"cannot write result {out}: {exc.strerror or exc}; choose another path") from exc
        return out

    @classmethod
    def load(cls, path: str | Path, *, max_bytes: int = MAX_RESULT_BYTES) -> SimulationResult:
        """Read a file written by :meth:`save`, without pickle, checking what it holds (see
        :mod:`puma_control.simulation.result_file`).

        Args:
            path: The ``.npz`` file.
            max_bytes: Largest accepted decompressed size, in [bytes] (default 256 MiB).

        Raises:
            ResultFileError: Not a result file, damaged, larger than ``max_bytes`` once
                decompressed, or with missing, unexpected or inconsistent arrays; the message
                names the file.
        """
        metadata, arrays = read_result_file(path, max_bytes)
        telemetry = {k.split(".", 1)[1]: v for k, v in arrays.items() if k.startswith("telemetry.")}
        environment = {k.split(".", 1)[1]: v for k, v in arrays.items() if k.startswith("environment.")}
        return cls(
            **{name: arrays[name] for name in _ARRAYS},
            telemetry=telemetry,
            environment=environment,
            metadata=metadata,
        )


def _json_default(value: object) -> object:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"metadata value {value!r} of type {type(value).__name__} is not JSON-compatible")
