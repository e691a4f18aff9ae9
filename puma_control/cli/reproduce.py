"""``puma-control reproduce``: every study of the source report, its figures and the claims
table; ``--beyond`` adds the studies beyond the report, ``--monte-carlo N`` the claims Monte
Carlo's section; ``--readme-table`` rewrites the README's claims table from a run."""

from __future__ import annotations

import argparse
import sys

INTERRUPTED_EXIT = 130
"""Exit code after Ctrl-C (128 + SIGINT), as shells use."""


def _print_claims(reproduction) -> None:
    """Print each claim's status, the report's value and ours."""
    print("Claims of the source report:")
    for result in reproduction.claims:
        verdict = result.verdict
        ours = verdict.ours if verdict else result.problem
        flag = " [guaranteed]" if result.claim.guaranteed else ""
        print(
            f"  {result.claim.key} {result.status.upper():13s} {result.claim.where:10s} {result.claim.statement}{flag}"
        )
        print(f"      report: {result.claim.report_value}; ours: {ours}")


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from puma_control.report import reproduce
    from puma_control.report.readme_table import update_readme

    reproduction = reproduce(
        args.out, quick=args.quick, jobs=args.jobs, beyond=args.beyond, monte_carlo=args.monte_carlo
    )
    _print_claims(reproduction)
    print(f"wrote {reproduction.markdown} and {reproduction.html} (figures in {reproduction.html.parent / 'figures'})")
    print(f"total time {reproduction.wall_time:.1f} s")
    if reproduction.interrupted:
        print("puma-control: interrupted; the report is marked incomplete", file=sys.stderr)
        return INTERRUPTED_EXIT
    if args.readme_table:
        print(f"updated the claims table of {update_readme(args.readme_table, reproduction.claims)}")
    failed, missing = reproduction.failed_guarantees, reproduction.unevaluated
    if failed:
        keys = ", ".join(r.claim.key for r in failed)
        print(f"puma-control: error: {len(failed)} guaranteed claim(s) failed: {keys}", file=sys.stderr)
    if missing:
        keys = ", ".join(r.claim.key for r in missing)
        print(f"puma-control: error: {len(missing)} claim(s) not evaluated: {keys}", file=sys.stderr)
    return 1 if failed or missing else 0


def register(sub) -> None:
    """Add the ``reproduce`` command to the sub-parsers ``sub``.

    Args:
        sub: The ``add_subparsers`` object of the ``puma-control`` parser.
    """
    repro = sub.add_parser(
        "reproduce", help="run every study of the source report; write figures, results and the claims table"
    )
    repro.add_argument("--out", default="reproduction", help="output folder (default: ./reproduction)")
    repro.add_argument("--quick", action="store_true", help="shortened runs (for tests)")
    repro.add_argument("--jobs", type=int, default=None, help="worker processes, at least 1 (default: one per core)")
    repro.add_argument(
        "--beyond",
        action="store_true",
        help="also run the studies beyond the source report (maps, identification, adaptive convergence)",
    )
    repro.add_argument(
        "--monte-carlo",
        type=int,
        default=0,
        metavar="N",
        help="after the studies, the claims Monte Carlo over N seeded plants (resumable, in OUT/monte_carlo/) "
        "as a section of the report",
    )
    repro.add_argument(
        "--readme-table",
        metavar="README",
        default=None,
        help="after the run, rewrite the claims table between the markers of this README.md",
    )
    repro.set_defaults(handler=_cmd_reproduce)
