"""``puma-control sweep TARGET``: a target over a grid or seeded random samples of its
parameters, on a local process pool (default), serially, or on Dask.

Examples::

    puma-control sweep computed-torque --grid kd=10,20,40 --grid control_period=0.001:0.02:5
    puma-control sweep computed-torque --random mass_spread=uniform:0:0.3 --samples 100 --seed 1
    puma-control sweep computed-torque --grid kp=100,400 --local-cluster 2
    puma-control sweep computed-torque --grid kp=100,400 --scheduler tcp://10.0.0.5:8786
    puma-control sweep claims-monte-carlo --samples 200 --seed 0      # 200 seeded plants

Running the same command again resumes from ``OUT/TARGET.checkpoint.jsonl``: finished points
are read back, not recomputed.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from puma_control.errors import InvalidInputError


def _split(option: str, text: str) -> tuple[str, str]:
    name, sep, rest = text.partition("=")
    if not sep or not name or not rest:
        raise InvalidInputError(f"{option} takes NAME=VALUES, got {text!r}")
    return name, rest


def _grid_values(target, name: str, text: str) -> list[Any]:
    """``a,b,c`` or ``start:stop:count`` (evenly spaced, both ends included)."""
    if text.count(":") == 2:
        start, stop, count = text.split(":")
        try:
            values = np.linspace(float(start), float(stop), int(count))
        except ValueError:
            raise InvalidInputError(f"--grid {name}= takes START:STOP:COUNT with numbers, got {text!r}") from None
        return [target.convert(name, repr(float(v))) for v in values]
    return [target.convert(name, item) for item in text.split(",")]


def _distribution(name: str, text: str):
    from puma_control.sweeps import Choice, IntegerRange, LogUniform, Uniform

    kind, _, rest = text.partition(":")
    try:
        if kind in ("uniform", "loguniform"):
            low, high = (float(v) for v in rest.split(":"))
            return (Uniform if kind == "uniform" else LogUniform)(low, high)
        if kind == "int":
            low_i, high_i = (int(v) for v in rest.split(":"))
            return IntegerRange(low_i, high_i)
    except ValueError:
        pass
    else:
        if kind == "choice" and rest:
            return Choice(tuple(rest.split(",")))
    raise InvalidInputError(
        f"--random {name}= takes uniform:LOW:HIGH, loguniform:LOW:HIGH, int:LOW:HIGH or choice:A,B,..., got {text!r}"
    )


def _design(args: argparse.Namespace, target):
    from puma_control.sweeps import Choice, Grid, RandomDesign

    fixed = dict(_split("--set", text) for text in args.set)
    fixed_values = {name: target.convert(name, value) for name, value in fixed.items()}
    if args.grid and args.random:
        raise InvalidInputError("use either --grid or --random (with --samples), not both")
    if args.random:
        distributions = {}
        for text in args.random:
            name, rest = _split("--random", text)
            target.convert(name, "0" if not isinstance(target.defaults.get(name), str) else "x")
            dist = _distribution(name, rest)
            if isinstance(dist, Choice):
                dist = Choice(tuple(target.convert(name, option) for option in dist.options))
            distributions[name] = dist
        return RandomDesign(distributions, args.samples, seed=args.seed, fixed=fixed_values)
    if not args.grid:  # only --set (and --samples): seeded repetitions, a Monte Carlo
        return RandomDesign({}, args.samples, seed=args.seed, fixed=fixed_values)
    axes = {}
    for text in args.grid:
        name, rest = _split("--grid", text)
        axes[name] = _grid_values(target, name, rest)
    axes.update({name: [value] for name, value in fixed_values.items() if name not in axes})
    return Grid(axes, seed=args.seed)


def _backend(args: argparse.Namespace):
    from puma_control.sweeps import DaskBackend, ProcessPoolBackend, SerialBackend

    if args.scheduler or args.local_cluster:
        return DaskBackend(args.scheduler, local_workers=args.local_cluster)
    if args.serial:
        return SerialBackend()
    return ProcessPoolBackend(args.jobs)


def _cmd_sweep(args: argparse.Namespace) -> int:
    from puma_control.report.sweep_targets import get_sweep_target, sweep_targets
    from puma_control.sweeps import run_sweep
    from puma_control.sweeps.figures import sweep_figure

    if args.list or args.target is None:
        for name, entry in sweep_targets().items():
            defaults = ", ".join(f"{k}={v!r}" for k, v in entry.defaults.items())
            print(f"{name}  {entry.summary}\n    parameters: {defaults}")
        return 0
    target = get_sweep_target(args.target)
    design = _design(args, target)  # every input is checked before anything runs
    if args.readme:
        from puma_control.report.monte_carlo_section import check_readme_markers

        check_readme_markers(args.readme, target.name)
    backend = _backend(args)
    out = Path(args.out)
    checkpoint = Path(args.checkpoint) if args.checkpoint else out / f"{target.name}.checkpoint.jsonl"
    table = run_sweep(
        target.evaluation,
        design,
        backend=backend,
        checkpoint=checkpoint,
        progress=not args.no_progress,
        description=target.name,
    )
    table.metadata["target"] = target.name
    csv_path, json_path = table.write(out / f"{target.name}.csv")
    print(
        f"{len(table.rows)} points: {table.count('ok')} ok, {table.count('diverged')} diverged, {table.count('error')} failed"
    )
    print(
        f"wall time {table.metadata['wall_time_s']:.1f} s on {backend.describe()}; resumed {table.metadata['resumed_points']}"
    )
    print(f"wrote {csv_path} and {json_path}")
    numeric = [
        name
        for name in design.parameters
        if len(set(table.column(name).tolist())) > 1 and table.column(name).dtype.kind in "biuf"
    ]
    metric = args.metric or target.default_metric
    if numeric and metric in table.metric_names:
        figure = sweep_figure(table, numeric[0], metric, y=numeric[1] if len(numeric) > 1 else None)
        figure_path = out / f"{target.name}.png"
        figure.savefig(figure_path, dpi=110)
        print(f"wrote {figure_path}")
    if target.figures is not None and table.count("ok"):
        for stem, own in target.figures(table).items():
            own.savefig(out / f"{stem}.png", dpi=110)
            print(f"wrote {out / f'{stem}.png'}")
    if target.report is not None and table.count("ok"):
        text = target.report(table)
        (out / f"{target.name}.md").write_text(text + "\n")
        print(text)
        if args.readme:
            from puma_control.report.monte_carlo_section import update_readme_section

            print(f"updated the {target.name} section of {update_readme_section(args.readme, target.name, text)}")
    return 0


def register(sub) -> None:
    """Add the ``sweep`` command to the sub-parsers ``sub``.

    Args:
        sub: The ``argparse`` sub-parsers object of the ``puma-control`` parser.
    """
    sweep = sub.add_parser("sweep", help="run a target over a grid or random samples of its parameters")
    sweep.add_argument("target", nargs="?", help="sweep target (see --list)")
    sweep.add_argument("--list", action="store_true", help="list the sweep targets and their parameters")
    sweep.add_argument(
        "--readme",
        metavar="README",
        default=None,
        help="write the target's summary between its sweep:TARGET markers in this README.md",
    )
    sweep.add_argument(
        "--grid", action="append", default=[], metavar="NAME=VALUES", help="grid axis: a,b,c or START:STOP:COUNT"
    )
    sweep.add_argument(
        "--random",
        action="append",
        default=[],
        metavar="NAME=DIST",
        help="random parameter: uniform:LOW:HIGH, loguniform:LOW:HIGH, int:LOW:HIGH or choice:A,B",
    )
    sweep.add_argument("--samples", type=int, default=20, help="number of random points (default 20)")
    sweep.add_argument(
        "--set", action="append", default=[], metavar="NAME=VALUE", help="fix a parameter for every point"
    )
    sweep.add_argument(
        "--seed", type=int, default=0, help="design seed; the same seed gives the same table (default 0)"
    )
    where = sweep.add_mutually_exclusive_group()
    where.add_argument("--jobs", type=int, default=None, help="local worker processes (default: one per core)")
    where.add_argument("--serial", action="store_true", help="run in this process, one point after the other")
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this Dask scheduler")
    where.add_argument(
        "--local-cluster", type=int, metavar="N", help="start a Dask LocalCluster of N workers on 127.0.0.1"
    )
    sweep.add_argument("--out", default="sweeps", help="output folder (default ./sweeps)")
    sweep.add_argument("--checkpoint", help="resume file (default OUT/TARGET.checkpoint.jsonl)")
    sweep.add_argument("--metric", help="metric of the figure (default: the target's)")
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    sweep.set_defaults(handler=_cmd_sweep)
