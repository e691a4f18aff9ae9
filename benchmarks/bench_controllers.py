"""Time controller updates and simulation throughput, through the public API only.

Absolute times on shared machines are noisy, so every update is reported as ratios measured
in the same run: to one Pinocchio RNEA call on the same model (``x RNEA``), and to a
hand-written minimal numpy + Pinocchio version of the same law (``x minimal``,
``benchmarks/minimal_laws.py``). The timings of a round are interleaved (each batch times
every contender once), so a slow spell of a shared machine hits them all.

    python benchmarks/bench_controllers.py            # all controllers, table on stdout
    python benchmarks/bench_controllers.py --json out.json

Each timing takes ``--repeats`` batches of ``--calls`` calls after a warm-up and reports the
median and the 90th percentile of the per-call time.

Where a controller has a compiled law (``compiled_law``, see
``puma_control/simulation/compiled_law.py``), its compiled update is timed too, inside the
extension (``puma_control._native.law_update_seconds``), against one RNEA timed the same way
(``rnea_seconds``): the ``compiled x RNEA`` column, free of the Python call overhead that
neither pays inside the compiled loop.

The issue's goals: computed torque <= 5x RNEA, robust with state-varying F <= 15x, adaptive
<= 20x, every task-space controller <= 20x, and every update <= 1.5x its minimal version.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Callable

import minimal_laws
import numpy as np
import pinocchio as pin

from puma_control import load_puma
from puma_control.controllers import ComputedTorque, Measurement
from puma_control.controllers.report_settings import (
    CONSTANT_BOUND,
    FORCE_BOUND_N,
    joint_space_controllers,
    task_space_controllers,
)
from puma_control.report.setups import report_joint_trajectory
from puma_control.simulation import Simulator
from puma_control.simulation.compiled_law import NATIVE_KIT
from puma_control.simulation.native import native_available, native_plant, native_status
from puma_control.trajectories import Constant


def per_call_times(function: Callable[[], object], calls: int, repeats: int) -> np.ndarray:
    """Per-call wall time of ``function`` in [s], one value per batch of ``calls`` calls."""
    return interleaved_times({"only": function}, calls, repeats)["only"]


def interleaved_times(functions: dict[str, Callable[[], object]], calls: int, repeats: int) -> dict[str, np.ndarray]:
    """Per-call wall time of each function in [s], one value per batch; every batch round
    times each function once, in turn."""
    for function in functions.values():  # warm-up
        for _ in range(max(10, calls // 10)):
            function()
    batches: dict[str, list[float]] = {name: [] for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            started = time.perf_counter()
            for _ in range(calls):
                function()
            batches[name].append((time.perf_counter() - started) / calls)
    return {name: np.array(values) for name, values in batches.items()}


def minimal_factories(model, reference, controllers):
    """The hand-written minimal law of each controller, name -> ``update(t, q, v, force)``."""
    push = np.array([-1.0, 0.0, 0.0])
    hybrid = controllers["hybrid_force"]
    base = controllers["sliding_adaptive (base parameters)"].base.independent
    hold = controllers["impedance"].reference
    return {
        "computed_torque": minimal_laws.computed_torque(model, reference),
        "sliding_adaptive (30 parameters)": minimal_laws.sliding_adaptive(model, reference),
        "sliding_adaptive (base parameters)": minimal_laws.sliding_adaptive(model, reference, columns=base),
        "sliding_robust (constant F)": minimal_laws.sliding_robust(model, reference, np.array(CONSTANT_BOUND)),
        "sliding_robust (state-varying F)": minimal_laws.sliding_robust(
            model, reference, None, d_max=np.full(3, FORCE_BOUND_N)
        ),
        "impedance": minimal_laws.impedance(model, hold, [100.0, 1000.0, 1000.0], [50.0] * 3),
        "parallel_force": minimal_laws.parallel_force(model, hold, 25.0 * push, 20.0, 50.0, 500.0, 20.0, 95.0),
        "hybrid_force": minimal_laws.hybrid_force(
            model, hold, 25.0 * push, hybrid.omega_p, hybrid.omega_f, 500.0, 50.0, 30.0, 100.0
        ),
    }


def compiled_update_ratios(model, controllers, q, v, a, force, times, calls, repeats) -> dict[str, float]:
    """Median over ``repeats`` batches of (compiled update time / compiled RNEA time), both
    timed inside the extension, per controller name that has a compiled law (none where the
    extension is not installed)."""
    twin = native_plant(model) if native_available() else None
    if twin is None:
        return {}
    from puma_control import _native  # type: ignore[attr-defined]

    ratios: dict[str, float] = {}
    for name, controller in controllers.items():
        make = getattr(controller, "compiled_law", None)
        spec = make(NATIVE_KIT) if callable(make) and "evaluated" not in name else None
        if spec is None:
            continue
        batches = []
        for _ in range(repeats):
            spec.law.reset(0.0, q, v, force)  # each batch starts again at times[0]: a law with a clock needs its reset
            update = _native.law_update_seconds(spec.law, q, v, force, times, calls)
            batches.append(update / _native.rnea_seconds(twin, q, v, a, calls))
        ratios[name] = float(np.median(batches))
    return ratios


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--json", help="also write the figures to this JSON file")
    args = parser.parse_args()

    model = load_puma("planar")
    reference = report_joint_trajectory()
    rng = np.random.default_rng(0)
    q, v, a = rng.uniform(-1, 1, (3, model.nv))
    q = q + reference.evaluate(0.0).position
    pin_model, pin_data = model.pinocchio_model, model.pinocchio_model.createData()
    rows: dict[str, np.ndarray] = {}

    force = np.array([20.0, 0.0, 0.0])
    measurement = Measurement(t=1.0, q=q, v=v, contact_force=force)
    hold = Constant(model.frame_position(q))
    factories = {**joint_space_controllers(model, reference), **task_space_controllers(model, hold, [-1.0, 0.0, 0.0])}
    factories["computed_torque (reference evaluated)"] = lambda: ComputedTorque(model, reference, kp=100.0, kd=20.0)
    controllers = {name: make() for name, make in factories.items()}
    minimal = minimal_factories(model, reference, controllers)
    minimal["computed_torque (reference evaluated)"] = minimal["computed_torque"]
    timed: dict[str, Callable[[], object]] = {"pinocchio_rnea": lambda: pin.rnea(pin_model, pin_data, q, v, a)}
    # Increasing times on the trajectory, one per call (stateful controllers reject going back
    # in time), handed to prepare() first as the simulator hands it a run's control instants.
    count = args.calls * (args.repeats + 2) + 10
    times = np.arange(count) * (reference.t_end / count)
    for name, controller in controllers.items():
        prepare = getattr(controller, "prepare", None)  # the joint-space controllers have it
        if prepare is not None and "evaluated" not in name:
            prepare(times)
        controller.reset(0.0, measurement)
        clock, minimal_clock = iter(times.tolist()), iter(times.tolist())
        timed[f"{name}.update"] = lambda c=controller, k=clock: c.update(next(k), measurement)
        law = minimal[name]
        timed[f"{name}.minimal"] = lambda f=law, k=minimal_clock: f(next(k), q, v, force)
    rows.update(interleaved_times(timed, args.calls, args.repeats))
    rnea_median = float(np.median(rows["pinocchio_rnea"]))
    compiled = compiled_update_ratios(model, controllers, q, v, a, force, times, args.calls, args.repeats)

    # Whole closed loop: 1 ms RK4 steps (4 ABA calls each) with computed torque at 1 kHz, with
    # the compiled plant step (where installed) and with the Python one.
    plant = load_puma("true")
    start = reference.evaluate(0.0).position
    for label, native in (("", None), (", Python step", False)):
        simulator = Simulator(plant, ComputedTorque(model, reference), native=native)
        step_times = per_call_times(lambda s=simulator: s.run(1.0, q0=start), 1, max(3, args.repeats // 2)) / 1000.0
        rows[f"simulator.step (rk4 + computed_torque{label})"] = step_times

    print(
        f"{'what':45s} {'median [us]':>12s} {'p90 [us]':>10s} {'x RNEA':>8s} {'x minimal':>10s} {'compiled x RNEA':>16s}"
    )
    report = {}
    for name, times in rows.items():
        median, p90 = float(np.median(times)), float(np.percentile(times, 90))
        entry = {"median_s": median, "p90_s": p90, "ratio_to_rnea": median / rnea_median}
        minimal_times = rows.get(name.replace(".update", ".minimal")) if name.endswith(".update") else None
        if minimal_times is not None:
            entry["ratio_to_minimal"] = median / float(np.median(minimal_times))
        ratio = compiled.get(name.removesuffix(".update")) if name.endswith(".update") else None
        if ratio is not None:
            entry["compiled_ratio_to_rnea"] = ratio
        report[name] = entry
        to_minimal = f"{entry['ratio_to_minimal']:10.2f}" if "ratio_to_minimal" in entry else " " * 10
        to_rnea = f"{ratio:16.2f}" if ratio is not None else ""
        print(f"{name:45s} {median * 1e6:12.2f} {p90 * 1e6:10.2f} {median / rnea_median:8.1f} {to_minimal} {to_rnea}")
    loop = rows["simulator.step (rk4 + computed_torque)"]
    print(f"simulated seconds per wall second: {1e-3 / float(np.median(loop)):.1f} ({native_status()})")
    print(f"load average at the end: {os.getloadavg()}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(
                {"load_average_at_end": list(os.getloadavg()), "plant_step": native_status(), **report},
                handle,
                indent=2,
            )


if __name__ == "__main__":
    main()
