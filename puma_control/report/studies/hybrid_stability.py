"""Stability of the hybrid study's loop, judged from simulated runs: one probe per ``K_df``, and
bisection between a stable and an unstable probe (used by
:mod:`~puma_control.report.studies.hybrid_sweep`)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from puma_control.analysis.signal_measures import oscillation
from puma_control.errors import SimulationDivergedError
from puma_control.report.studies.force_control import DT, PUSH_DIRECTION
from puma_control.report.studies.hybrid_force import run_hybrid_force
from puma_control.simulation.result import SimulationResult

SWEEP_DURATION = 3.0
"""Length of each sweep run, in [s] (contact at ~0.85 s)."""
OSCILLATION_WINDOW = 0.25
"""Window of the oscillation measure, in [s]."""
OSCILLATION_FLOOR = 0.01
"""Oscillation measure [N] below which a run counts as settled."""
EARLIER_BY_S = 0.5
"""How much earlier the oscillation the late one is compared with is measured, in [s]."""
DECAY_REQUIRED = 0.8
"""A run is stable if its late oscillation is below ``DECAY_REQUIRED`` times the one 0.5 s
earlier (or below the floor)."""


@dataclass(frozen=True)
class StabilityProbe:
    """One simulated run of the K_df sweep.

    Attributes:
        kdf: Force damping, in [N s/m].
        stable: The verdict (see :func:`probe_stability`).
        oscillation_late: Oscillation measure over the last 0.25 s, in [N].
        oscillation_earlier: The same 0.5 s earlier, in [N].
        diverged: The simulation diverged (``SimulationDivergedError``).
        engagements: How often force control engaged (contact lost and regained).
        wall_time: Wall-clock time of the run, in [s].
        result: The run (up to the divergence if it diverged).
    """

    kdf: float
    stable: bool
    oscillation_late: float
    oscillation_earlier: float
    diverged: bool
    engagements: float
    wall_time: float
    result: SimulationResult | None = None


def probe_stability(
    plant_variant: str, kdf: float, *, control_period: float = DT, duration: float = SWEEP_DURATION
) -> StabilityProbe:
    """Run the hybrid study with ``kdf`` and judge stability: unstable if the run diverges or
    the force oscillation (:func:`oscillation`) over the last 0.25 s is neither below
    ``OSCILLATION_FLOOR`` nor below ``DECAY_REQUIRED`` times the one 0.5 s earlier (a
    sustained or growing oscillation; a contact lost and regained keeps it up).

    Args:
        plant_variant: ``"true"`` or ``"planar"``.
        kdf: Force damping, in [N s/m].
        control_period: Controller period, in [s].
        duration: Run length, in [s].
    """
    started = time.perf_counter()
    try:
        result, wall_time = run_hybrid_force(plant_variant, kdf, duration=duration, control_period=control_period)
    except SimulationDivergedError as error:
        engagements = float(error.result.telemetry["engagements"][-1]) if error.result is not None else float("nan")
        return StabilityProbe(
            kdf, False, float("inf"), float("nan"), True, engagements, time.perf_counter() - started, error.result
        )
    force = result.contact_force @ PUSH_DIRECTION
    late = oscillation(result.t, force, duration, OSCILLATION_WINDOW)
    earlier = oscillation(result.t, force, duration - EARLIER_BY_S, OSCILLATION_WINDOW)
    stable = late <= OSCILLATION_FLOOR or late <= DECAY_REQUIRED * earlier
    return StabilityProbe(
        kdf, bool(stable), late, earlier, False, float(result.telemetry["engagements"][-1]), wall_time, result
    )


def find_kdf_threshold(
    plant_variant: str,
    low: float,
    high: float,
    *,
    ratio: float,
    control_period: float = DT,
    duration: float = SWEEP_DURATION,
) -> tuple[float, list[StabilityProbe]]:
    """Bisection (in log K_df) between a stable ``low`` and an unstable ``high`` [N s/m]
    until ``high / low <= ratio``; returns the geometric mean and every probe (NaN if the
    bracket is not stable-unstable).

    Args:
        plant_variant: ``"true"`` or ``"planar"``.
        low: A stable K_df, in [N s/m].
        high: An unstable K_df, in [N s/m].
        ratio: Bisection stops when ``high / low`` is at most this.
        control_period: Controller period, in [s].
        duration: Run length, in [s].
    """
    probes = [
        probe_stability(plant_variant, value, control_period=control_period, duration=duration) for value in (low, high)
    ]
    if not probes[0].stable or probes[1].stable:
        return float("nan"), probes
    while high / low > ratio:
        middle = float(np.sqrt(low * high))
        probe = probe_stability(plant_variant, middle, control_period=control_period, duration=duration)
        probes.append(probe)
        if probe.stable:
            low = middle
        else:
            high = middle
    return float(np.sqrt(low * high)), probes
