"""The scenario registry: each of the source report's studies is a named function that builds
a setup, runs it and returns a :class:`ScenarioRun`.

A scenario module registers its functions with :func:`scenario`; ``puma-control list`` and
``puma-control run NAME`` read the registry.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from puma_control.errors import unknown_name
from puma_control.simulation.result import SimulationResult

FigureMaker = Callable[["ScenarioRun"], dict[str, Any]]


@dataclass
class ScenarioRun:
    """The outcome of one scenario.

    Attributes:
        name: Scenario name.
        results: The simulations it ran, label -> result.
        metrics: Scalar figures of merit, name -> value (units in the name: ``_rad``, ``_m``,
            ``_N``, ``_s``, ``_percent``).
        notes: One-line statements of what the run shows, for the printout.
        figure_maker: Builds the scenario's matplotlib figures, file stem -> Figure.
        wall_time: Wall-clock time of the run, in [s].
    """

    name: str
    results: dict[str, SimulationResult]
    metrics: dict[str, float]
    notes: list[str] = field(default_factory=list)
    figure_maker: FigureMaker | None = None
    wall_time: float = float("nan")

    def figures(self) -> dict[str, Any]:
        """The scenario's figures, file stem -> ``matplotlib.figure.Figure``."""
        return {} if self.figure_maker is None else self.figure_maker(self)

    def save(self, out_dir: str | Path, *, figures: bool = True) -> list[Path]:
        """Write the results (``.npz``), the metrics (``metrics.json``) and, if asked, the
        figures (``.png``) into ``out_dir``; returns the paths written."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        written = [result.save(out / f"{self.name}__{label}.npz") for label, result in self.results.items()]
        metrics_path = out / f"{self.name}__metrics.json"
        metrics_path.write_text(
            json.dumps(
                {"scenario": self.name, "wall_time_s": self.wall_time, "metrics": self.metrics, "notes": self.notes},
                indent=2,
            )
        )
        written.append(metrics_path)
        if figures:
            for stem, figure in self.figures().items():
                path = out / f"{stem}.png"
                figure.savefig(path, dpi=110)
                written.append(path)
        return written


@dataclass(frozen=True)
class Scenario:
    """A registered study.

    Attributes:
        name: Registry name (``ct-matched``).
        summary: One line: what it shows and which report figures it reproduces.
        run: ``run(quick=False) -> ScenarioRun``; ``quick`` shortens it for tests.
    """

    name: str
    summary: str
    run: Callable[..., ScenarioRun]


_REGISTRY: dict[str, Scenario] = {}


def scenario(name: str, summary: str) -> Callable[[Callable[..., ScenarioRun]], Callable[..., ScenarioRun]]:
    """Decorator that registers a scenario function under ``name``."""

    def register(function: Callable[..., ScenarioRun]) -> Callable[..., ScenarioRun]:
        _REGISTRY[name] = Scenario(name, summary, function)
        return function

    return register


def scenarios() -> dict[str, Scenario]:
    """All registered scenarios, by name, in registration order."""
    return dict(_REGISTRY)


def get_scenario(name: str) -> Scenario:
    """The scenario called ``name``."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise unknown_name("scenario", name, list(_REGISTRY)) from None
