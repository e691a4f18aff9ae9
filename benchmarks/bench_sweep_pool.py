"""Speed-up of the sweep's local process pool over one process, through the public API.

    python benchmarks/bench_sweep_pool.py                 # 16 points, pool of os.cpu_count()
    python benchmarks/bench_sweep_pool.py --points 24 --workers 2 --json out.json

The same random design (computed torque on plants drawn around the true PUMA, 2 s runs) is
run serially and on the pool, alternating, ``--repeats`` times; the speed-up is the ratio of
the median wall times, and both tables must be equal. The machine's load average at the start
and the end is printed, since on a shared machine the ratio is only as good as the idle cores.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from puma_control.report.studies.tracking_sweep import computed_torque_point
from puma_control.sweeps import ProcessPoolBackend, RandomDesign, SerialBackend, Uniform, run_sweep


def main() -> None:
    """Run the benchmark and print (or write) the ratio."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=16)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    design = RandomDesign(
        {"mass_spread": Uniform(0.0, 0.2), "com_offset": Uniform(0.0, 0.02)},
        args.points,
        seed=1,
        fixed={"duration": 2.0},
    )
    pool = ProcessPoolBackend(args.workers)
    load_before = os.getloadavg()
    serial_times: list[float] = []
    pool_times: list[float] = []
    tables: list[list] = []
    for _ in range(args.repeats):
        for backend, times in ((SerialBackend(), serial_times), (pool, pool_times)):
            started = time.perf_counter()
            tables.append(run_sweep(computed_torque_point, design, backend=backend, progress=False).records())
            times.append(time.perf_counter() - started)
    load_after = os.getloadavg()
    if any(table != tables[0] for table in tables):
        raise SystemExit("the serial and pool tables differ")
    serial, parallel = float(np.median(serial_times)), float(np.median(pool_times))
    numbers = {
        "points": args.points,
        "workers": pool.workers,
        "cores": os.cpu_count(),
        "serial_median_s": serial,
        "pool_median_s": parallel,
        "speed_up_ratio": serial / parallel,
        "serial_s": serial_times,
        "pool_s": pool_times,
        "load_average_1_5_15_before": list(load_before),
        "load_average_1_5_15_after": list(load_after),
    }
    print(json.dumps(numbers, indent=2))
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(numbers, handle, indent=2)


if __name__ == "__main__":
    main()
