"""``puma-control reproduce``: every study of the source report, its figures and the claims table."""

from __future__ import annotations

import argparse
import sys


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from puma_control.report import reproduce

    reproduction = reproduce(args.out, quick=args.quick, jobs=args.jobs)
    print("Claims of the source report:")
    for result in reproduction.claims:
        verdict = result.verdict
        ours = verdict.ours if verdict else result.problem
        flag = " [guaranteed]" if result.claim.guaranteed else ""
        print(
            f"  {result.claim.key} {result.status.upper():13s} {result.claim.where:10s} {result.claim.statement}{flag}"
        )
        print(f"      report: {result.claim.report_value}; ours: {ours}")
    print(f"wrote {reproduction.markdown} and {reproduction.html} (figures in {reproduction.html.parent / 'figures'})")
    print(f"total time {reproduction.wall_time:.1f} s")
    failed = reproduction.failed_guarantees
    if failed:
        print(
            f"puma-control: error: {len(failed)} guaranteed claim(s) failed: {', '.join(r.claim.key for r in failed)}",
            file=sys.stderr,
        )
        return 1
    return 0


def register(sub) -> None:
    """Add the ``reproduce`` command to the sub-parsers ``sub``."""
    repro = sub.add_parser(
        "reproduce", help="run every study of the source report; write figures, results and the claims table"
    )
    repro.add_argument("--out", default="reproduction", help="output folder (default: ./reproduction)")
    repro.add_argument("--quick", action="store_true", help="shortened runs (for tests)")
    repro.add_argument("--jobs", type=int, default=None, help="worker processes (default: one per core)")
    repro.set_defaults(handler=_cmd_reproduce)
