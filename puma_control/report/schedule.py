"""Scheduling the studies of a reproduction from the durations the previous run recorded.

After a reproduction, :func:`record_durations` writes each study's wall time into
``durations.json`` in the output folder; the next reproduction into that folder starts the
longest studies first (:func:`longest_first`), so the workers finish close together. A study
without a record (a new folder, an unreadable file, a study not seen before) is placed by its
:data:`TYPICAL_TASK_SECONDS`, so that a first run does not start its longest study last;
studies in neither keep the registry's order, after the others.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

DURATIONS_FILE = "durations.json"
"""Name of the durations record in the output folder."""
TYPICAL_TASK_SECONDS = {
    "hybrid-kdf-sweep": 32.0,
    "hybrid-force": 28.0,
    "impedance-wall": 25.0,
    "parallel-force": 19.0,
    "impedance-step": 15.0,
    "robust-sign-150": 9.5,
    "robust-varying-150": 9.5,
    "ct-disturbed-150": 9.0,
    "robust-constant-250": 7.0,
    "robust-constant-150": 7.0,
    "robust-matched-150": 5.0,
    "adaptive-p1000": 3.0,
    "adaptive-payload": 2.0,
    "adaptive-p1": 2.0,
    "robust-bound": 1.0,
    "ct-disturbed": 1.0,
    "ct-matched": 1.0,
    "ct-mismatched": 1.0,
    "ct-payload": 1.0,
}
"""Study name -> a full run's task time, in [s] (simulations, results and figures, measured on
a 2-core machine): only the order matters, for the studies a folder has no record of."""
TIMINGS_FILE = "timings.json"
"""Name of the record of where a reproduction's time went (see :func:`record_timings`)."""


def read_durations(out_dir: str | Path) -> dict[str, float]:
    """The wall times [s] the previous reproduction in ``out_dir`` recorded, by study name.

    Args:
        out_dir: The output folder.

    Returns:
        An empty dict if there is no readable record; entries that are not finite positive
        numbers are left out.
    """
    path = Path(out_dir) / DURATIONS_FILE
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {
        str(name): float(seconds)
        for name, seconds in data.items()
        if isinstance(seconds, (int, float)) and math.isfinite(seconds) and seconds > 0
    }


def record_durations(out_dir: str | Path, durations: Mapping[str, float]) -> Path:
    """Write ``durations.json`` into ``out_dir``.

    Args:
        out_dir: The output folder.
        durations: Study name -> wall time, in [s] (non-finite values are left out).

    Returns:
        The path written.
    """
    path = Path(out_dir) / DURATIONS_FILE
    finite = {name: round(float(s), 3) for name, s in durations.items() if math.isfinite(s)}
    path.write_text(json.dumps(finite, indent=2, sort_keys=True))
    return path


def longest_first(
    names: Sequence[str], durations: Mapping[str, float], typical: Mapping[str, float] = TYPICAL_TASK_SECONDS
) -> list[str]:
    """``names`` longest first, each by its recorded duration or else its typical one; those
    with neither after them, in order.

    Args:
        names: Study names, in the registry's order.
        durations: Recorded wall times, in [s].
        typical: Estimates for the studies without a record, in [s].
    """
    estimate = {n: durations[n] if n in durations else typical[n] for n in names if n in durations or n in typical}
    known = sorted(estimate, key=lambda n: -estimate[n])
    return known + [n for n in names if n not in estimate]


def record_timings(
    out_dir: str | Path, stages: Mapping[str, float], studies: Mapping[str, Mapping[str, float]]
) -> Path:
    """Write ``timings.json`` into ``out_dir``: where the reproduction's wall time went.

    Args:
        out_dir: The output folder.
        stages: The main process's stages -> wall time, in [s] (``prepare``, ``studies``,
            ``claims``, ``report``).
        studies: Study name -> its task's stages -> wall time, in [s] (``run``, ``results``,
            ``figures``; see :class:`~puma_control.report.runner.StudyOutcome`).

    Returns:
        The path written.
    """
    totals = {
        stage: sum(times.get(stage, 0.0) for times in studies.values()) for stage in ("run", "results", "figures")
    }
    record = {
        "main_process_s": {name: round(seconds, 3) for name, seconds in stages.items()},
        "study_tasks_total_s": {name: round(seconds, 3) for name, seconds in totals.items()},
        "study_tasks_s": {
            name: {stage: round(seconds, 3) for stage, seconds in times.items()}
            for name, times in sorted(studies.items())
        },
    }
    path = Path(out_dir) / TIMINGS_FILE
    path.write_text(json.dumps(record, indent=2))
    return path
