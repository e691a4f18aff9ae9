"""Map: the hybrid controller's force-damping stability boundary against the control period.

At each control period ``T`` (a whole multiple of the 1 ms step) :func:`kdf_boundary_point`
finds the K_df [N s/m] above which the hybrid study's loop goes unstable, by bisection in
log K_df with simulated runs (the hybrid study's ``probe_stability``: unstable if the run
diverges or the force oscillation does not decay), between half and twice the prediction of
the sampled linear two-mass model of the normal loop (``normal_loop_threshold``: the
spectral radius of the exact zero-order-hold discretisation crosses 1). Both ends of the
bracket are simulated, so a wrong prediction shows as a wider search, not as a wrong
boundary. Where the linear model says that no K_df >= 1 is stable (the force loop alone,
``K_f = 30``, is then unstable at that period), the simulation is run at ``K_df = 0``: if it
is unstable too, the boundary is 0; if it settles (a bouncing contact can: the linear model
has no contact loss), the bisection runs between 10 N s/m and ``2 m_x / T``.

As ``T`` grows the boundary falls faster than the pure sampled-damping limit ``2 m_x / T``
(the force loop's own sampled dynamics eat the margin), and the linear model tracks the
simulated boundary.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from puma_control.errors import InvalidInputError
from puma_control.report.studies.force_control import DT, force_study_setup
from puma_control.report.studies.hybrid_force import GAINS
from puma_control.report.studies.hybrid_loop import contact_mass, normal_loop_threshold
from puma_control.report.studies.hybrid_stability import find_kdf_threshold, probe_stability

DEFAULTS: dict[str, Any] = {"control_period": DT, "plant": "true", "ratio": 1.05, "duration": 3.0}
"""Parameters of :func:`kdf_boundary_point`: control period [s], plant variant, bisection
ratio (stop when high / low <= ratio), run length [s]."""


def kdf_boundary_point(values: Mapping[str, Any], seed: int) -> dict[str, float]:
    """The simulated and the linear-model K_df boundary at one control period.

    Args:
        values: Any of :data:`DEFAULTS`' names -> value.
        seed: Unused (the runs are deterministic); part of the sweep's signature.

    Returns:
        ``kdf_boundary_Ns_per_m`` (simulated, geometric mean of the last stable and first
        unstable K_df), ``kdf_boundary_low_Ns_per_m`` and ``_high_`` (that bracket),
        ``kdf_boundary_linear_model_Ns_per_m``, ``sampled_damping_limit_Ns_per_m``
        (``2 m_x / T``), ``probes_count``.
    """
    unknown = sorted(set(values) - set(DEFAULTS))
    if unknown:
        raise InvalidInputError(f"unknown parameters {unknown}; the K_df map takes {sorted(DEFAULTS)}")
    p = {**DEFAULTS, **values}
    period, ratio = float(p["control_period"]), float(p["ratio"])
    steps = period / DT
    if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
        raise InvalidInputError(f"control_period must be a whole multiple of {DT} s, got {period}")
    mass = contact_mass()
    linear = normal_loop_threshold(mass, GAINS["kf"], force_study_setup().wall(), period)
    out = {
        "kdf_boundary_linear_model_Ns_per_m": linear,
        "sampled_damping_limit_Ns_per_m": 2.0 * mass / period,
        "contact_apparent_mass_kg": mass,
    }
    run: dict[str, Any] = {"control_period": period, "duration": float(p["duration"])}
    probes_count = 0
    if math.isnan(linear):
        at_zero = probe_stability(p["plant"], 0.0, **run)
        if not at_zero.stable:
            return {
                **out,
                "kdf_boundary_Ns_per_m": 0.0,
                "kdf_boundary_low_Ns_per_m": 0.0,
                "kdf_boundary_high_Ns_per_m": 0.0,
                "probes_count": 1.0,
            }
        # The linear model is (marginally) unstable but the contact run settles: search
        # between a small K_df and the sampled-damping limit.
        brackets = [(10.0, out["sampled_damping_limit_Ns_per_m"])]
        probes_count = 1
    else:
        brackets = [(linear / 2.0, linear * 2.0), (linear / 8.0, linear * 8.0)]
    for low, high in brackets:
        boundary, probes = find_kdf_threshold(p["plant"], low, high, ratio=ratio, **run)
        probes_count += len(probes)
        if not math.isnan(boundary):
            break
    stable = [probe.kdf for probe in probes if probe.stable]
    unstable = [probe.kdf for probe in probes if not probe.stable]
    return {
        **out,
        "kdf_boundary_Ns_per_m": boundary,
        "kdf_boundary_low_Ns_per_m": max(stable) if stable else float("nan"),
        "kdf_boundary_high_Ns_per_m": min(unstable) if unstable else float("nan"),
        "probes_count": float(probes_count),
    }


def linear_boundary_curve(periods: np.ndarray) -> np.ndarray:
    """The linear model's K_df boundary [N s/m] at each control period [s] (NaN where no
    K_df >= 1 is stable).

    Args:
        periods: Control periods, in [s], shape (n,).
    """
    mass, wall = contact_mass(), force_study_setup().wall()
    return np.array([normal_loop_threshold(mass, GAINS["kf"], wall, float(t)) for t in periods])


def kdf_map_figure(periods: np.ndarray, simulated: np.ndarray, low: np.ndarray, high: np.ndarray) -> Figure:
    """The simulated boundary (with its bisection bracket) against the control period, the
    linear sampled model's curve and the ``2 m_x / T`` limit beside it.

    Args:
        periods: Control periods of the simulated points, in [s], shape (n,).
        simulated: Simulated boundary, in [N s/m], shape (n,).
        low: Largest stable K_df probed, in [N s/m], shape (n,).
        high: Smallest unstable K_df probed, in [N s/m], shape (n,).
    """
    fine = np.linspace(0.5e-3, max(float(np.max(periods)), 1e-3) * 1.1, 120)
    mass = contact_mass()
    figure = Figure(figsize=(7.0, 4.5), layout="constrained")
    axes = figure.add_subplot()
    axes.plot(1e3 * fine, linear_boundary_curve(fine), "-", label="sampled linear two-mass model")
    axes.plot(1e3 * fine, 2.0 * mass / fine, ":", color="grey", label=r"$2 m_x / T$ (sampled damping alone)")
    yerr = np.vstack([simulated - low, high - simulated])
    axes.errorbar(
        1e3 * periods,
        simulated,
        yerr=np.nan_to_num(yerr),
        fmt="o",
        color="tab:red",
        capsize=3,
        label="simulated (bisection bracket)",
    )
    axes.set_xlabel("control period T [ms]")
    axes.set_ylabel(r"$K_{df}$ stability boundary [N s/m]")
    axes.set_yscale("symlog", linthresh=100.0)
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.suptitle("Hybrid control: largest stable force damping K_df against the control period")
    return figure


def map_figures(table) -> dict[str, Figure]:
    """``{"hybrid_kdf_boundary_map": ...}`` from a sweep table of :func:`kdf_boundary_point`
    over ``control_period`` (rows that did not finish are left out).

    Args:
        table: A :class:`~puma_control.sweeps.table.SweepTable`.
    """
    rows = [row for row in table.rows if row.status == "ok"]
    periods = np.array([float(row.point.values.get("control_period", DEFAULTS["control_period"])) for row in rows])
    get = lambda key: np.array([row.metrics[key] for row in rows])  # noqa: E731
    figure = kdf_map_figure(
        periods, get("kdf_boundary_Ns_per_m"), get("kdf_boundary_low_Ns_per_m"), get("kdf_boundary_high_Ns_per_m")
    )
    return {"hybrid_kdf_boundary_map": figure}
