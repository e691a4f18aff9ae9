"""Closed-loop speed against peers: puma-control, a hand-written numpy + Pinocchio floor,
MuJoCo (RK4 and its default Euler) and Drake (fixed-step RK3), on the same computed-torque
workload (``benchmarks/peers.py``) for the 3-DOF and 6-DOF PUMA and the 7-DOF Panda.

Ours three ways where the compiled extension is installed: ``ours`` (the package's
``ComputedTorque``, whose law the simulator then runs compiled with the plant step), ``ours,
law in Python`` (the same law as a user's own Python controller: its ``update`` at every step,
only the plant step compiled) and ``ours, all Python`` (``Simulator(native=False)``).

One process; every round runs each contender once on each robot, in turn (interleaved, so
that a slow spell of a shared machine hits them all); min and median over the rounds, and
each contender's time relative to ours.

    python benchmarks/bench_peers.py                       # table on stdout
    python benchmarks/bench_peers.py --json benchmarks/results/peers.json --markdown

MuJoCo and Drake are optional (``pip install puma-control[bench]``); a contender whose
package is missing is skipped and reported so.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from importlib.metadata import PackageNotFoundError, version

import numpy as np
from peers import DT, drake_available, run_drake, run_floor, run_mujoco, run_ours, workloads

from puma_control.simulation.native import native_available, native_status


def contenders() -> dict:
    """Contender name -> ``run(workload, steps) -> q``, the optional ones if installed."""
    out = {"ours": run_ours}
    if native_available():
        out["ours, law in Python"] = lambda work, steps: run_ours(work, steps, python_law=True)
        out["ours, all Python"] = lambda work, steps: run_ours(work, steps, native=False)
    out["floor (numpy + Pinocchio)"] = run_floor
    try:
        import mujoco  # noqa: F401

        out["MuJoCo RK4"] = lambda work, steps: run_mujoco(work, steps, "mjINT_RK4")
        out["MuJoCo Euler"] = lambda work, steps: run_mujoco(work, steps, "mjINT_EULER")
    except ImportError:
        print("MuJoCo not installed: skipped")
    if drake_available():
        out["Drake RK3"] = run_drake
    else:
        print("Drake not installed: skipped")
    return out


def machine() -> dict[str, object]:
    """Where the run happened."""
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as handle:
            cpu = next(line.split(":", 1)[1].strip() for line in handle if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    packages = {}
    for name in ("puma-control", "pin", "numpy", "mujoco", "drake"):
        try:
            packages[name] = version(name)
        except PackageNotFoundError:
            packages[name] = None
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "system": platform.platform(),
        "load_average_at_start": list(os.getloadavg()),
        "plant_step": native_status(),
        "packages": packages,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=2.0, help="simulated seconds per run [s]")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--json", help="write the figures to this JSON file")
    parser.add_argument("--markdown", action="store_true", help="also print the table as Markdown")
    parser.add_argument("--robots", nargs="*", help="only these robots (default: all), e.g. 'puma 3-DOF'")
    parser.add_argument("--contenders", nargs="*", help="only these contenders besides ours (default: all)")
    args = parser.parse_args()

    steps = int(round(args.duration / DT))
    runs = {
        name: run
        for name, run in contenders().items()
        if name == "ours" or args.contenders is None or name in args.contenders
    }
    cases = [case for case in workloads() if args.robots is None or case.name in args.robots]
    for case in cases:  # warm-up: imports, model loading, caches; not timed
        for run in runs.values():
            run(case, 10)
    times: dict[str, dict[str, list[float]]] = {case.name: {name: [] for name in runs} for case in cases}
    trajectories: dict[str, dict[str, np.ndarray]] = {case.name: {} for case in cases}
    info = machine()
    for _ in range(args.rounds):
        for case in cases:
            for name, run in runs.items():
                started = time.perf_counter()
                q = run(case, steps)
                times[case.name][name].append(time.perf_counter() - started)
                trajectories[case.name][name] = q
    info["load_average_at_end"] = list(os.getloadavg())

    report: dict[str, object] = {"machine": info, "duration_s": args.duration, "rounds": args.rounds, "cases": {}}
    rows = []
    for case in cases:
        ours = float(np.median(times[case.name]["ours"]))
        reference_q = case.reference.sample(np.arange(steps + 1) * DT).position
        ours_q = trajectories[case.name]["ours"]
        entries = {}
        for name in runs:
            values = np.array(times[case.name][name])
            q = trajectories[case.name][name]
            entry = {
                "times_s": values.tolist(),
                "min_ms_per_simulated_s": 1e3 * float(values.min()) / args.duration,
                "median_ms_per_simulated_s": 1e3 * float(np.median(values)) / args.duration,
                "real_time_factor": args.duration / float(np.median(values)),
                "time_relative_to_ours": float(np.median(values)) / ours,
                "rms_tracking_error_rad": float(np.sqrt(np.mean((q - reference_q) ** 2))),
                "max_difference_to_ours_rad": float(np.abs(q - ours_q).max()),
            }
            entries[name] = entry
            rows.append((case.name, name, entry))
        report["cases"][case.name] = entries  # type: ignore[index]

    header = (
        "robot",
        "contender",
        "min [ms/sim s]",
        "median [ms/sim s]",
        "real time",
        "time / ours",
        "RMS err [rad]",
        "max |q - q_ours| [rad]",
    )
    lines = [header] + [
        (
            case,
            name,
            f"{e['min_ms_per_simulated_s']:.1f}",
            f"{e['median_ms_per_simulated_s']:.1f}",
            f"{e['real_time_factor']:.0f}x",
            f"{e['time_relative_to_ours']:.2f}",
            f"{e['rms_tracking_error_rad']:.2g}",
            f"{e['max_difference_to_ours_rad']:.1g}",
        )
        for case, name, e in rows
    ]
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    for line in lines:
        print("  ".join(cell.ljust(width) for cell, width in zip(line, widths, strict=True)))
    if args.markdown:
        print()
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for line in lines[1:]:
            print("| " + " | ".join(line) + " |")
    print(
        f"\n{info['cpu']}, {info['cores']} cores, load average {info['load_average_at_start']} -> {info['load_average_at_end']}"
    )
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as handle:
            json.dump(report, handle, indent=2)


if __name__ == "__main__":
    main()
