"""``puma-control list`` and ``puma-control run NAME``: the registered studies."""

from __future__ import annotations

import argparse
from pathlib import Path

from puma_control.cli.output_checks import check_output_folder


def _cmd_list(args: argparse.Namespace) -> int:
    from puma_control.report.studies import scenarios

    registered = scenarios(beyond=True)
    width = max(len(name) for name in registered)
    for name, entry in registered.items():
        mark = "[beyond the report] " if entry.beyond_report else ""
        print(f"{name:{width}s}  {mark}{entry.summary}")
    return 0


def _format_metric(value: float) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _cmd_run(args: argparse.Namespace) -> int:
    from puma_control.cli.progress import simulation_progress
    from puma_control.report.studies import get_scenario

    selected = [get_scenario(name) for name in args.names]  # fail early on a typo
    check_output_folder(args.out)  # before any simulation runs
    if args.view:
        from puma_control.viz.view_checks import meshcat_available

        meshcat_available()
    for entry in selected:
        with simulation_progress(entry.name, quiet=args.quiet):
            run = entry.run(quick=args.quick)
        out = Path(args.out) / entry.name
        written = run.save(out, figures=args.plot)
        if args.view:
            from puma_control.viz import save_result_html

            written += [
                save_result_html(result, out / f"{entry.name}__{label}_3d.html")
                for label, result in run.results.items()
            ]
        print(f"== {entry.name}: {entry.summary}")
        print(f"   wall time {run.wall_time:.2f} s; wrote {len(written)} files to {out}")
        for key, value in run.metrics.items():
            print(f"   {key:40s} {_format_metric(value)}")
        for note in run.notes:
            print(f"   - {note}")
    return 0


def register(sub) -> None:
    """Add the ``list`` and ``run`` commands to the sub-parsers ``sub``.

    Args:
        sub: The ``add_subparsers`` object of the ``puma-control`` parser.
    """
    listing = sub.add_parser("list", help="list the scenarios")
    listing.set_defaults(handler=_cmd_list)
    run = sub.add_parser("run", help="run scenarios and save results, metrics (and figures with --plot)")
    run.add_argument("names", nargs="+", metavar="NAME", help="scenario names (see `puma-control list`)")
    run.add_argument(
        "--out", default="results", help="output folder; each scenario writes into OUT/NAME (default: ./results)"
    )
    run.add_argument("--plot", action="store_true", help="also write the scenario's figures as PNG")
    run.add_argument("--quick", action="store_true", help="shortened runs (for tests and a first look)")
    run.add_argument(
        "--view",
        action="store_true",
        help="also write a 3-D animation of each result (self-contained HTML; no server); see also `replay`",
    )
    run.add_argument("--quiet", action="store_true", help="no progress bars")
    run.set_defaults(handler=_cmd_run)
