"""Stability of the hybrid study's loop, judged from simulated runs: one probe per ``K_df``, and
bisection between a stable and an unstable probe (used by
:mod:`~puma_control.report.studies.hybrid_sweep`)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from puma_control.analysis.signal_measures import oscillation
from puma_control.errors import InvalidInputError, SimulationDivergedError
from puma_control.model.pinocchio_model import PinocchioModel
from puma_control.report.studies.force_control import DT, PUSH_DIRECTION, ForceStudySetup, force_study_setup
from puma_control.report.studies.hybrid_force import run_hybrid_force
from puma_control.robots.puma560 import load_puma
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
    plant_variant: str | PinocchioModel,
    kdf: float,
    *,
    control_period: float = DT,
    duration: float = SWEEP_DURATION,
    model: PinocchioModel | None = None,
    setup: ForceStudySetup | None = None,
) -> StabilityProbe:
    """Run the hybrid study with ``kdf`` and judge stability: unstable if the run diverges or
    the force oscillation (:func:`oscillation`) over the last 0.25 s is neither below
    ``OSCILLATION_FLOOR`` nor below ``DECAY_REQUIRED`` times the one 0.5 s earlier (a
    sustained or growing oscillation; a contact lost and regained keeps it up).

    Args:
        plant_variant: ``"true"`` or ``"planar"``, or the plant model itself.
        kdf: Force damping, in [N s/m].
        control_period: Controller period, in [s].
        duration: Run length, in [s].
        model: The controller's model, if already loaded (:func:`run_hybrid_force`).
        setup: The force studies' setup, if already made.
    """
    started = time.perf_counter()
    try:
        result, wall_time = run_hybrid_force(
            plant_variant, kdf, duration=duration, control_period=control_period, model=model, setup=setup
        )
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


NEIGHBOUR_STEPS = (1, 1)
"""The first steps of :func:`search_kdf_threshold` away from the middle, in points (one point is
a factor ``ratio`` or less); then each step doubles."""


def bisection_points(low: float, high: float, ratio: float) -> list[float]:
    """The ends of the brackets :func:`find_kdf_threshold` can finish in, in increasing order
    [N s/m]: ``low``, the midpoints it may probe, ``high``, computed with its own arithmetic (so
    each is the very float it would probe).

    Args:
        low: Lower end of the bracket, in [N s/m].
        high: Upper end, in [N s/m].
        ratio: Bisection stops when ``high / low`` is at most this.

    Raises:
        InvalidInputError: Not ``0 < low < high`` and ``ratio > 1`` (finite).
    """
    if not (0.0 < low < high < math.inf and 1.0 < ratio < math.inf):
        raise InvalidInputError(f"need 0 < low < high and ratio > 1, got low={low}, high={high}, ratio={ratio}")
    return _points(low, high, ratio)


def _points(low: float, high: float, ratio: float) -> list[float]:
    if high / low <= ratio:
        return [low, high]
    middle = float(np.sqrt(low * high))
    return _points(low, middle, ratio) + _points(middle, high, ratio)[1:]


def search_kdf_threshold(
    plant_variant: str,
    low: float,
    high: float,
    *,
    ratio: float,
    control_period: float = DT,
    duration: float = SWEEP_DURATION,
) -> tuple[float, list[StabilityProbe]]:
    """:func:`find_kdf_threshold`'s answer with fewer runs when the threshold lies near the
    bracket's middle (the full sweeps centre it on the linear model's prediction).

    It probes only the points bisection could probe (:func:`bisection_points`): bisection's
    first midpoint first, then steps of 1, 1, 2, 4, ... points towards the threshold (the neighbours of the
    prediction first, then doubling) until a stable and an unstable probe bracket it, then
    halves the points between. Where stability is monotone in
    K_df (what a threshold presumes) it ends at bisection's last bracket, so it returns the same
    geometric mean, NaN alike when the threshold is outside ``[low, high]``, and its largest
    stable and smallest unstable probes are bisection's.

    Args:
        plant_variant: ``"true"`` or ``"planar"``.
        low: Lower end of the search, in [N s/m].
        high: Upper end, in [N s/m].
        ratio: The bisection's last bracket has ``high / low`` at most this.
        control_period: Controller period, in [s].
        duration: Run length, in [s].

    Returns:
        The geometric mean of the last bracket (NaN if ``low`` is unstable or ``high``
        stable) and every probe, in the order run.
    """
    points = bisection_points(low, high, ratio)
    last = len(points) - 1
    # The runs differ only in K_df: load the models and the setup once for all of them.
    plant, model, setup = load_puma(plant_variant), load_puma("planar"), force_study_setup()
    stable, unstable = -1, last + 1  # largest stable and smallest unstable index known
    probes: list[StabilityProbe] = []
    # Start at bisection's first midpoint (the linear model's prediction in the full sweeps).
    index = points.index(float(np.sqrt(low * high))) if last > 1 else 0
    steps, step = iter(NEIGHBOUR_STEPS), 1
    while True:
        probe = probe_stability(
            plant, points[index], control_period=control_period, duration=duration, model=model, setup=setup
        )
        probes.append(probe)
        if probe.stable:
            stable = index
        else:
            unstable = index
        if unstable == 0 or stable == last:
            return float("nan"), probes
        if unstable - stable == 1:
            return float(np.sqrt(points[stable] * points[unstable])), probes
        if stable >= 0 and unstable <= last:
            index = (stable + unstable) // 2
        else:  # only one side known: step on towards the other
            step = next(steps, None) or 2 * step
            index = max(0, unstable - step) if stable < 0 else min(last, stable + step)
