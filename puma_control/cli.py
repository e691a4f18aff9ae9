"""The ``puma-control`` command.

Sub-commands:
    info    the PUMA 560 models: sizes, joints and limits, masses and COMs, frames, H(qn)
    urdf    write the PUMA 560 URDF files generated from the parameter table
    list    the registered scenarios (the source report's studies)
    run     run scenarios, save their results and metrics (and figures with --plot)
    reproduce  every study of the source report, its figures and the claims table
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from puma_control.errors import PumaControlError


def _format_model(model) -> str:
    lines = [f"== {model.name}: nq = {model.nq}, end-effector frame {model.ee_frame!r}"]
    lines.append("   joints and position limits [deg]:")
    for name, low, high in zip(model.joint_names, model.lower_position_limit, model.upper_position_limit):
        lines.append(f"     {name:8s} {np.degrees(low):8.1f} .. {np.degrees(high):7.1f}")
    lines.append("   bodies (lumped links included): mass [kg], COM in the joint frame [m]:")
    for name, mass, com in zip(model.joint_names, model.body_masses, model.body_coms):
        lines.append(f"     {name:8s} {mass:7.3f}   [{com[0]:+.5f} {com[1]:+.5f} {com[2]:+.5f}]")
    named = [name for name in model.frame_names if name in ("ee", "wrist_center")]
    lines.append(f"   named frames: {', '.join(named)}; all frames: {len(model.frame_names)}")
    qn = model.named_configurations["qn"]
    position = model.frame_position(qn)
    lines.append(f"   ee position at qn [m]: [{position[0]:+.5f} {position[1]:+.5f} {position[2]:+.5f}]")
    lines.append("   mass matrix H(qn) [kg m^2]:")
    with np.printoptions(precision=5, suppress=True, linewidth=120):
        lines.extend("     " + row for row in str(model.mass_matrix(qn)).splitlines())
    return "\n".join(lines)


def _cmd_info(args: argparse.Namespace) -> int:
    from puma_control import __version__
    from puma_control.robots import load_puma, urdf_directory

    print(f"puma-control {__version__}; URDF files in {urdf_directory()}")
    for variant in ("true", "planar"):
        for wrist in ("locked", "free"):
            print(_format_model(load_puma(variant, wrist)))
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from puma_control.robots.puma_urdf import write_puma_urdfs

    for path in write_puma_urdfs(args.out):
        print(path)
    return 0


def _cmd_list(args: argparse.Namespace) -> int:
    from puma_control.report.studies import scenarios

    registered = scenarios()
    width = max(len(name) for name in registered)
    for name, entry in registered.items():
        print(f"{name:{width}s}  {entry.summary}")
    return 0


def _format_metric(value: float) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _cmd_run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from puma_control.report.studies import get_scenario

    selected = [get_scenario(name) for name in args.names]  # fail early on a typo
    for entry in selected:
        run = entry.run(quick=args.quick)
        out = Path(args.out) / entry.name
        written = run.save(out, figures=args.plot)
        if args.view:
            from puma_control.viz import save_result_html

            written += [save_result_html(result, out / f"{entry.name}__{label}_3d.html") for label, result in run.results.items()]
        print(f"== {entry.name}: {entry.summary}")
        print(f"   wall time {run.wall_time:.2f} s; wrote {len(written)} files to {out}")
        for key, value in run.metrics.items():
            print(f"   {key:40s} {_format_metric(value)}")
        for note in run.notes:
            print(f"   - {note}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from puma_control.report import reproduce

    reproduction = reproduce(args.out, quick=args.quick, jobs=args.jobs)
    print("Claims of the source report:")
    for result in reproduction.claims:
        verdict = result.verdict
        ours = verdict.ours if verdict else result.problem
        flag = " [guaranteed]" if result.claim.guaranteed else ""
        print(f"  {result.claim.key} {result.status.upper():13s} {result.claim.where:10s} {result.claim.statement}{flag}")
        print(f"      report: {result.claim.report_value}; ours: {ours}")
    print(f"wrote {reproduction.markdown} and {reproduction.html} (figures in {reproduction.html.parent / 'figures'})")
    print(f"total time {reproduction.wall_time:.1f} s")
    failed = reproduction.failed_guarantees
    if failed:
        print(f"puma-control: error: {len(failed)} guaranteed claim(s) failed: {', '.join(r.claim.key for r in failed)}", file=sys.stderr)
        return 1
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``puma-control`` command."""
    parser = argparse.ArgumentParser(prog="puma-control", description="Model-based control of the PUMA 560 on Pinocchio.")
    sub = parser.add_subparsers(dest="command", required=True)
    info = sub.add_parser("info", help="print the PUMA 560 models (both variants, 3 and 6 DOF)")
    info.set_defaults(handler=_cmd_info)
    urdf = sub.add_parser("urdf", help="write the PUMA 560 URDF files generated from the parameter table")
    urdf.add_argument("--out", default="urdf", help="output folder (default: ./urdf)")
    urdf.set_defaults(handler=_cmd_urdf)
    listing = sub.add_parser("list", help="list the scenarios")
    listing.set_defaults(handler=_cmd_list)
    run = sub.add_parser("run", help="run scenarios and save results, metrics (and figures with --plot)")
    run.add_argument("names", nargs="+", metavar="NAME", help="scenario names (see `puma-control list`)")
    run.add_argument("--out", default="results", help="output folder; each scenario writes into OUT/NAME (default: ./results)")
    run.add_argument("--plot", action="store_true", help="also write the scenario's figures as PNG")
    run.add_argument("--quick", action="store_true", help="shortened runs (for tests and a first look)")
    run.add_argument("--view", action="store_true", help="also write a 3-D animation of each result (Meshcat, self-contained HTML)")
    run.set_defaults(handler=_cmd_run)
    repro = sub.add_parser("reproduce", help="run every study of the source report; write figures, results and the claims table")
    repro.add_argument("--out", default="reproduction", help="output folder (default: ./reproduction)")
    repro.add_argument("--quick", action="store_true", help="shortened runs (for tests)")
    repro.add_argument("--jobs", type=int, default=None, help="worker processes (default: one per core)")
    repro.set_defaults(handler=_cmd_reproduce)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``puma-control`` command; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args))
    except PumaControlError as exc:
        print(f"puma-control: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
