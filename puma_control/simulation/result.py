"""``SimulationResult``: time-aligned arrays of one closed-loop run, saved without pickle."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError

_ARRAYS = ("t", "q", "v", "tau", "tau_command", "ee_position", "ee_velocity", "external_wrench", "contact_force")
_FORMAT = "puma-control-result-1"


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

    def save(self, path: str | Path) -> Path:
        """Write to a compressed ``.npz`` (arrays plus the metadata as JSON; no pickle)."""
        out = Path(path)
        if out.suffix != ".npz":
            out = out.with_suffix(out.suffix + ".npz") if out.suffix else out.with_suffix(".npz")
        out.parent.mkdir(parents=True, exist_ok=True)
        header = json.dumps({"format": _FORMAT, "metadata": self.metadata}, default=_json_default)
        np.savez_compressed(out, __header__=np.array(header), **self.to_dict())
        return out

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Read a file written by :meth:`save` (``allow_pickle=False``)."""
        with np.load(Path(path), allow_pickle=False) as data:
            if "__header__" not in data.files:
                raise InvalidInputError(f"{path} is not a puma-control result (no header)")
            header = json.loads(str(data["__header__"]))
            if header.get("format") != _FORMAT:
                raise InvalidInputError(f"{path} has format {header.get('format')!r}, expected {_FORMAT!r}")
            arrays = {name: data[name] for name in data.files if name != "__header__"}
        telemetry = {k.split(".", 1)[1]: v for k, v in arrays.items() if k.startswith("telemetry.")}
        environment = {k.split(".", 1)[1]: v for k, v in arrays.items() if k.startswith("environment.")}
        return cls(
            **{name: arrays[name] for name in _ARRAYS},
            telemetry=telemetry,
            environment=environment,
            metadata=header["metadata"],
        )


def _json_default(value: object) -> object:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"metadata value {value!r} of type {type(value).__name__} is not JSON-compatible")
