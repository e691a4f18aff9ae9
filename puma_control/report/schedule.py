"""Scheduling the studies of a reproduction from the durations the previous run recorded.

After a reproduction, :func:`record_durations` writes each study's wall time into
``durations.json`` in the output folder; the next reproduction into that folder starts the
longest studies first (:func:`longest_first`), so the workers finish close together. Without
a record (a new folder, an unreadable file, a study not seen before) the order is neutral:
unknown studies keep the registry's order, after the known ones.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

DURATIONS_FILE = "durations.json"
"""Name of the durations record in the output folder."""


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


def longest_first(names: Sequence[str], durations: Mapping[str, float]) -> list[str]:
    """``names`` with the longest recorded studies first; unrecorded ones after, in order.

    Args:
        names: Study names, in the registry's order.
        durations: Recorded wall times, in [s].
    """
    known = sorted((n for n in names if n in durations), key=lambda n: -durations[n])
    return known + [n for n in names if n not in durations]
