"""The study registry: one declarative description per study of the source report.

How to add a study
------------------
Write one module in :mod:`puma_control.report.studies` (importing the package imports every
module in it) that ends with::

    register(Study(
        name="my-study",                       # the name `list`, `run` and `reproduce` use
        summary="one line: what it shows (report Fig. N)",
        setup="one paragraph: plant, model, reference, gains, disturbances",
        simulate=simulate,                     # simulate(quick) -> StudyRun(results, metrics, wall_time)
        metrics=MyMetrics,                     # a frozen StudyMetrics dataclass (typed_metrics.py)
        figures=figures,                       # figures(results, metrics) -> {file stem: Figure}
        notes=notes,                           # notes(metrics) -> [str], from a notes/*.md template
        claims=(Claim(...), ...),              # claims that read MyMetrics' fields
        order=1800,                            # position in the report (the report's order)
    ))

Nothing else needs an edit: ``puma-control list`` and ``run`` read :func:`studies`, and
``reproduce`` runs every registered study of the source report (in the order ``order`` gives), evaluates every
study's claims and schedules the runs from the durations the previous run recorded
(:mod:`puma_control.report.schedule`). The step and the run lengths come from
:mod:`puma_control.report.defaults`.

A study beyond the source report (``beyond_report=True``: the maps, identification, the
adaptive estimates' convergence) is listed and run by name like the others; ``reproduce``
leaves it out (its run time is the report's, and its claims are not the report's) unless
asked with ``--beyond``.

``simulate`` must be a module-level function (it runs in worker processes); ``figures`` and
``notes`` are plain functions of the run's results and metrics, with no state of their own.
:meth:`Study.run` puts the pieces together into a :class:`ScenarioRun`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from puma_control.analysis.figures_png import save_png
from puma_control.errors import InvalidInputError, unknown_name
from puma_control.report.typed_metrics import StudyMetrics
from puma_control.simulation.result import SimulationResult

if TYPE_CHECKING:
    from puma_control.report.claims import Claim

Results = dict[str, SimulationResult]
FigureFunction = Callable[[Results, Any], dict[str, Any]]
NotesFunction = Callable[[Any], list[str]]


@dataclass
class StudyRun:
    """What a study's ``simulate`` returns.

    Attributes:
        results: The simulations it ran, label -> result.
        metrics: The study's typed metrics.
        wall_time: Wall-clock time of the simulations, in [s].
    """

    results: Results
    metrics: StudyMetrics
    wall_time: float


@dataclass
class ScenarioRun:
    """The outcome of one study, with its notes and figures.

    Attributes:
        name: Study name.
        results: The simulations it ran, label -> result.
        metrics: The study's typed metrics; also a mapping of flat names to values (units in
            the names: ``_rad``, ``_m``, ``_N``, ``_s``, ``_percent``).
        notes: One-line statements of what the run shows, from the study's notes template.
        figure_maker: ``figure_maker(results, metrics)``: the study's figures.
        wall_time: Wall-clock time of the run, in [s].
    """

    name: str
    results: Results
    metrics: StudyMetrics
    notes: list[str] = field(default_factory=list)
    figure_maker: FigureFunction | None = None
    wall_time: float = float("nan")

    def figures(self) -> dict[str, Any]:
        """The study's figures, file stem -> ``matplotlib.figure.Figure``."""
        return {} if self.figure_maker is None else self.figure_maker(self.results, self.metrics)

    def save(self, out_dir: str | Path, *, figures: bool = True, compress: bool = True) -> list[Path]:
        """Write the results (``.npz``), the metrics (``metrics.json``) and, if asked, the
        figures (``.png``).

        Args:
            out_dir: Output folder (created if missing).
            figures: Also write the figures as PNG.
            compress: Deflate the results' arrays (see
                :meth:`~puma_control.simulation.result.SimulationResult.save`).

        Returns:
            The paths written.
        """
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        written = [
            result.save(out / f"{self.name}__{label}.npz", compress=compress) for label, result in self.results.items()
        ]
        metrics_path = out / f"{self.name}__metrics.json"
        record = {"scenario": self.name, "wall_time_s": self.wall_time, "metrics": dict(self.metrics)}
        metrics_path.write_text(json.dumps({**record, "notes": self.notes}, indent=2))
        written.append(metrics_path)
        if figures:
            for stem, figure in self.figures().items():
                path = out / f"{stem}.png"
                save_png(figure, path, dpi=110)
                written.append(path)
        return written


@dataclass(frozen=True)
class Study:
    """The declarative description of one study (see the module docs).

    Attributes:
        name: Registry name (``ct-matched``).
        summary: One line: what it shows and which report figures it reproduces.
        setup: One paragraph: plant, controller and its model, reference, disturbances.
        simulate: ``simulate(quick) -> StudyRun``; ``quick`` shortens it for tests.
        metrics: The class of the metrics ``simulate`` returns.
        figures: ``figures(results, metrics) -> {stem: Figure}``, or None.
        notes: ``notes(metrics) -> [line]``, or None.
        claims: The source report's claims that this study's metrics decide.
        order: Position in the report (smaller first).
        beyond_report: A study beyond the source report (maps, identification, ...):
            ``list`` shows it and ``run`` runs it, but ``reproduce`` runs it only with
            ``--beyond``, and its claims are not the source report's.
    """

    name: str
    summary: str
    setup: str
    simulate: Callable[[bool], StudyRun]
    metrics: type[StudyMetrics]
    figures: FigureFunction | None = None
    notes: NotesFunction | None = None
    claims: tuple[Claim, ...] = ()
    order: int = 10_000
    beyond_report: bool = False

    def run(self, quick: bool = False) -> ScenarioRun:
        """Simulate the study and attach its notes and figure function.

        Args:
            quick: Shortened runs (tests and a first look).
        """
        outcome = self.simulate(quick)
        if not isinstance(outcome.metrics, self.metrics):
            raise InvalidInputError(
                f"study {self.name!r} returned {type(outcome.metrics).__name__}, not {self.metrics.__name__}"
            )
        notes = self.notes(outcome.metrics) if self.notes is not None else []
        return ScenarioRun(self.name, outcome.results, outcome.metrics, notes, self.figures, outcome.wall_time)


Scenario = Study
"""The former name of :class:`Study`."""

_REGISTRY: dict[str, Study] = {}


def register(study: Study) -> Study:
    """Add ``study`` to the registry (a second study of the same name is an error).

    Args:
        study: The study's description.

    Returns:
        ``study``.
    """
    if study.name in _REGISTRY and _REGISTRY[study.name] is not study:
        raise InvalidInputError(f"a study named {study.name!r} is already registered")
    _REGISTRY[study.name] = study
    return study


def studies(*, beyond: bool = False) -> dict[str, Study]:
    """The registered studies of the source report, by name, in the report's order
    (importing :mod:`puma_control.report`, or its ``studies`` package, registers every study).

    Args:
        beyond: Also the studies beyond the source report (``beyond_report``), after them.
    """
    chosen = [study for study in _REGISTRY.values() if beyond or not study.beyond_report]
    return {study.name: study for study in sorted(chosen, key=lambda s: (s.beyond_report, s.order, s.name))}


def get_study(name: str) -> Study:
    """The study called ``name``.

    Args:
        name: A registered study's name (``puma-control list``).

    Raises:
        UnknownNameError: No such study; the message lists the known ones.
    """
    try:
        return _REGISTRY[name]
    except KeyError:
        raise unknown_name("scenario", name, list(studies())) from None


scenarios = studies
"""The former name of :func:`studies`."""
get_scenario = get_study
"""The former name of :func:`get_study`."""


def all_claims(registered: Mapping[str, Study] | None = None) -> list[Claim]:
    """Every registered study's claims, ordered by key.

    Args:
        registered: The studies (default: the source report's, :func:`studies`).
    """
    chosen = studies() if registered is None else registered
    return sorted((claim for study in chosen.values() for claim in study.claims), key=lambda claim: claim.key)
