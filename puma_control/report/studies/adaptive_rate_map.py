"""Map: the sliding adaptive controller's stability against adaptation gain and control period.

The controller's sampled update is a symplectic-Euler step of the ``s``-``a~`` oscillator
``H ds/dt = Y_SL a~ - K s``, ``da~/dt = -P Y_SL^T s`` (see
:mod:`puma_control.controllers.sliding_adaptive`), whose frequency obeys
``omega^2 = eig(H^-1 Y_SL P Y_SL^T)``; the step is stable for ``omega T < 2``. With ``P = p I``,
``omega = sqrt(p) omega_1``, where ``omega_1`` is the frequency at ``P = I``. Along the
adaptive study's trajectory (on the sliding surface, ``v_r = v_d``, ``a_r = a_d``) the largest
``omega_1`` (:func:`unit_gain_frequency`) predicts the boundary ``T_max = 2 / (sqrt(p)
omega_1)``. :func:`adaptive_point` runs the study's setup (true plant, planar model,
``K = 10``, ``Lambda = 10``, all 30 standard parameters adapted) at one ``(p, T)`` and reports
the tracking error beside the prediction; a diverged run is a diverged row of the sweep.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from puma_control.controllers.sliding_adaptive import SlidingAdaptive, slotine_li_regressor
from puma_control.errors import InvalidInputError
from puma_control.report.setups import joint_tracking_metrics, report_joint_trajectory
from puma_control.report.studies.adaptive import DT, LAM, K
from puma_control.robots.puma560 import load_puma
from puma_control.simulation.simulator import Simulator

DEFAULTS: dict[str, Any] = {"adaptation_gain": 1000.0, "control_period": DT, "duration": 4.0}
"""Parameters of :func:`adaptive_point`: P (times I), control period [s], run length [s]."""


@cache
def unit_gain_frequency(samples: int = 400) -> float:
    """The largest ``omega_1 = sqrt(max eig(H^-1 Y_SL Y_SL^T))`` [rad/s] along the study's
    10 s trajectory (true plant's H, ``P = I``).

    Args:
        samples: Evenly spaced times at which it is evaluated.
    """
    plant, reference = load_puma("true"), report_joint_trajectory()
    points = reference.sample(np.linspace(0.0, reference.t_end, samples))
    largest = 0.0
    for q, v, a in zip(*points, strict=True):
        regressor = slotine_li_regressor(plant, q, v, v, a)
        eigenvalues = np.linalg.eigvals(np.linalg.solve(plant.mass_matrix(q), regressor @ regressor.T))
        largest = max(largest, float(np.max(eigenvalues.real)))
    return float(np.sqrt(largest))


def predicted_largest_period(adaptation_gain: float) -> float:
    """``T_max = 2 / (sqrt(p) omega_1)`` [s]: the longest stable control period predicted
    for ``P = p I``.

    Args:
        adaptation_gain: p, > 0.
    """
    return 2.0 / (np.sqrt(adaptation_gain) * unit_gain_frequency())


def adaptive_point(values: Mapping[str, Any], seed: int) -> dict[str, float]:
    """Run the adaptive study's setup at one adaptation gain and control period.

    Args:
        values: Any of :data:`DEFAULTS`' names -> value.
        seed: Unused (the run is deterministic); part of the sweep's signature.

    Returns:
        Tracking metrics, ``omega_T_ratio`` (predicted ``omega T``; stable below 2) and
        ``predicted_largest_period_s``.

    Raises:
        SimulationDivergedError: The run diverged.
    """
    unknown = sorted(set(values) - set(DEFAULTS))
    if unknown:
        raise InvalidInputError(f"unknown parameters {unknown}; the adaptive map takes {sorted(DEFAULTS)}")
    p = {**DEFAULTS, **values}
    gain, period = float(p["adaptation_gain"]), float(p["control_period"])
    reference = report_joint_trajectory()
    plant = load_puma("true")
    controller = SlidingAdaptive(load_puma("planar"), reference, k=K, lam=LAM, adaptation_gain=gain)
    result = Simulator(plant, controller, dt=DT, control_period=period).run(
        float(p["duration"]), q0=reference.evaluate(0.0).position
    )
    metrics = joint_tracking_metrics(result, plant)
    metrics["omega_T_ratio"] = float(np.sqrt(gain) * unit_gain_frequency() * period)
    metrics["predicted_largest_period_s"] = predicted_largest_period(gain)
    return metrics


def map_figures(table) -> dict[str, Figure]:
    """``{"adaptive_rate_map": ...}``: the simulated points over (P, T), stable or diverged,
    with the predicted boundary ``T_max(P)``.

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable` of :func:`adaptive_point`.
    """
    gains = np.array([float(r.point.values.get("adaptation_gain", DEFAULTS["adaptation_gain"])) for r in table.rows])
    periods = np.array([float(r.point.values.get("control_period", DEFAULTS["control_period"])) for r in table.rows])
    ok = np.array([r.status == "ok" for r in table.rows])
    return rate_map_figures(gains, periods, ok)


def rate_map_figures(gains: np.ndarray, periods: np.ndarray, stable: np.ndarray) -> dict[str, Figure]:
    """``{"adaptive_rate_map": ...}``: points over (P, T), stable or diverged, with the
    predicted boundary ``T_max(P)``.

    Args:
        gains: Adaptation gain of each point (P = gain * I), shape (N,).
        periods: Control period of each point, in [s], shape (N,).
        stable: Whether each point's run stayed stable, shape (N,), bool.
    """
    ok = np.asarray(stable, dtype=bool)
    figure = Figure(figsize=(8.5, 4.5), layout="constrained")
    axes = figure.add_subplot()
    fine = np.geomspace(max(gains.min(), 1e-9) / 1.5, gains.max() * 1.5, 200)
    axes.plot(fine, 1e3 * np.array([predicted_largest_period(g) for g in fine]), "-", label=r"predicted $\omega T = 2$")
    axes.plot(gains[ok], 1e3 * periods[ok], "o", color="tab:green", label="simulated: stable")
    axes.plot(gains[~ok], 1e3 * periods[~ok], "x", color="tab:red", ms=8, label="simulated: diverged")
    axes.set_xscale("log")
    axes.set_ylim(0.0, 1e3 * periods.max() * 1.15)
    axes.set_xlabel("adaptation gain P (times I)")
    axes.set_ylabel("control period T [ms]")
    axes.grid(True, alpha=0.3)
    axes.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    figure.suptitle("Sliding adaptive control: stability against adaptation gain and control period")
    return {"adaptive_rate_map": figure}
