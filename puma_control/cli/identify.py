"""``puma-control identify``: the identification study: an exciting trajectory for the 3-DOF
PUMA, a closed-loop run on it, least-squares base parameters from noisy torques, and their
errors against the true plant (see :mod:`puma_control.report.studies.identification_run`)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def _cmd_identify(args: argparse.Namespace) -> int:
    from puma_control.report.studies.identification_run import identification_figures, identification_run

    outcome = identification_run(quick=args.quick)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    excitation = outcome.excitation
    numbers = {
        "condition_number_optimised": excitation.condition_number,
        "condition_number_start": excitation.initial_condition_number,
        "condition_number_report_path": outcome.condition_number_report_path,
        "excitation_feasible": excitation.feasible,
        "optimiser_iterations": excitation.iterations,
        "relative_errors": outcome.errors,
        "true_base_parameters": outcome.true_parameters.tolist(),
        "estimated_base_parameters": outcome.estimate.tolist(),
        "estimated_standard_deviations": outcome.standard_deviation.tolist(),
    }
    (out / "identification.json").write_text(json.dumps(numbers, indent=2))
    outcome.run.save(out / "identification_run.npz")
    for stem, figure in identification_figures(outcome).items():
        figure.savefig(out / f"{stem}.png", dpi=110)
    print(
        f"condition number of the stacked base regressor: {excitation.condition_number:.1f} optimised "
        f"(start {excitation.initial_condition_number:.1f}; the report's joint path {outcome.condition_number_report_path:.0f})"
    )
    for name, value in outcome.errors.items():
        print(f"  relative base-parameter error, {name.replace('_', ' ')}: {value:.3g}")
    print(f"wrote {out}/identification.json, the run and the figures")
    return 0


def register(sub) -> None:
    """Add the ``identify`` command to the sub-parsers ``sub``.

    Args:
        sub: The ``argparse`` sub-parsers object of the ``puma-control`` parser.
    """
    command = sub.add_parser("identify", help="identification: exciting trajectory, least-squares base parameters")
    command.add_argument("--out", default="identification", help="output folder (default ./identification)")
    command.add_argument("--quick", action="store_true", help="fewer harmonics and iterations, one period")
    command.set_defaults(handler=_cmd_identify)
