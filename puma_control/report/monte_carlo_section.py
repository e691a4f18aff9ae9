"""The claims Monte Carlo as a section of the reproduction, and its table in a README.

``puma-control reproduce --monte-carlo N`` runs :func:`run_claims_monte_carlo` into
``OUT/monte_carlo/`` after the studies: the same sweep as ``puma-control sweep
claims-monte-carlo --samples N --seed 0`` (same evaluation, design and checkpoint file name,
so either resumes the other's finished plants when pointed at the same folder), and the
report gets :func:`monte_carlo_table` as a section. The folder is not one the reproduction
clears, so a second run with a larger ``N`` computes only the new plants.

A README holds a sweep's summary between ``<!-- sweep:TARGET:start ... -->`` and
``<!-- sweep:TARGET:end -->``; :func:`update_readme_section` replaces it with the summary of a
finished table (``puma-control sweep TARGET ... --readme README.md``), so no number in it is
typed by hand.
"""

from __future__ import annotations

from pathlib import Path

from puma_control.errors import InvalidInputError, ReportError
from puma_control.report.writer import Table
from puma_control.sweeps.table import SweepTable

TARGET = "claims-monte-carlo"
"""The sweep target's name (and the stem of its files)."""
FOLDER = "monte_carlo"
"""Sub-folder of the reproduction's output folder that holds the Monte Carlo's files."""


def run_claims_monte_carlo(
    samples: int, out_dir: str | Path, *, jobs: int | None = None, seed: int = 0, progress: bool = True
) -> SweepTable:
    """Run (or resume) the claims Monte Carlo over ``samples`` seeded plants and write its
    table (``claims-monte-carlo.csv`` + ``.json``), figure and summary (``.md``) into ``out_dir``.

    Args:
        samples: Number of drawn plants, >= 1.
        out_dir: Folder of the files and of the resume checkpoint.
        jobs: Worker processes (1: in this process; default: one per core).
        seed: The design's seed (0 is the published table's).
        progress: Show a progress bar.

    Raises:
        InvalidInputError: ``samples`` is not a positive integer.
    """
    from puma_control.report.sweep_targets import get_sweep_target
    from puma_control.sweeps import ProcessPoolBackend, RandomDesign, SerialBackend, run_sweep

    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise InvalidInputError(f"the Monte Carlo needs a positive number of plants, got {samples!r}")
    target = get_sweep_target(TARGET)
    out = Path(out_dir)
    backend = SerialBackend() if jobs == 1 else ProcessPoolBackend(jobs)
    table = run_sweep(
        target.evaluation,
        RandomDesign({}, samples, seed=seed),
        backend=backend,
        checkpoint=out / f"{TARGET}.checkpoint.jsonl",
        progress=progress,
        description=TARGET,
    )
    table.metadata["target"] = TARGET
    table.write(out / f"{TARGET}.csv")
    if table.count("ok") and target.figures is not None and target.report is not None:
        for stem, figure in target.figures(table).items():
            figure.savefig(out / f"{stem}.png", dpi=110)
        (out / f"{TARGET}.md").write_text(target.report(table) + "\n")
    return table


def monte_carlo_table(table: SweepTable) -> Table:
    """The report's Monte Carlo section: one row per claim, decided by the claim's check.

    Args:
        table: A finished claims Monte Carlo table.
    """
    from puma_control.report.monte_carlo import claim_fractions
    from puma_control.report.studies.claims_monte_carlo import DEFAULTS, MISMATCH_CLAIMS

    rows = []
    for item in claim_fractions(table, MISMATCH_CLAIMS):
        claim = item.claim.claim
        rows.append(
            [
                claim.key,
                claim.where,
                claim.statement,
                claim.report_value,
                item.condition,
                f"{item.held}/{item.plants}",
                f"{item.fraction:.2f}",
                f"{item.low:.2f}-{item.high:.2f}",
            ]
        )
    title = (
        f"Monte Carlo of the model-mismatch claims over {len(table.rows)} plants drawn around the true PUMA "
        f"(masses +-{100 * DEFAULTS['mass_spread']:g} %, inertias +-{100 * DEFAULTS['inertia_spread']:g} %, COM "
        f"offsets +-{100 * DEFAULTS['com_offset']:g} cm; {table.count('diverged')} diverged and "
        f"{table.count('error')} failed, counted as not holding; files in {FOLDER}/)"
    )
    header = ("#", "where", "claim", "report", "condition (the claim's check)", "holds on", "fraction", "95 % (Wilson)")
    return Table(title, header, rows)


def markers(target: str) -> tuple[str, str]:
    """The README's start and end marker lines of ``target``'s summary.

    Args:
        target: A sweep target's name.
    """
    return (
        f"<!-- sweep:{target}:start (written by `puma-control sweep {target} ... --readme README.md`) -->",
        f"<!-- sweep:{target}:end -->",
    )


def check_readme_markers(path: str | Path, target: str) -> str:
    """The README's text, checked to hold ``target``'s markers in order.

    Args:
        path: The README (Markdown).
        target: The sweep target's name.

    Raises:
        ReportError: The README cannot be read or lacks the markers.
    """
    readme = Path(path)
    try:
        content = readme.read_text(encoding="utf-8")
    except OSError as exc:
        raise ReportError(f"cannot read {readme}: {exc.strerror}") from None
    start_marker, end_marker = markers(target)
    start, end = content.find(start_marker), content.find(end_marker)
    if start < 0 or end < start:
        raise ReportError(f"{readme} has no {target} markers; add the lines {start_marker!r} and {end_marker!r}")
    return content


def update_readme_section(path: str | Path, target: str, text: str) -> Path:
    """Replace what lies between ``target``'s markers in the README at ``path`` with ``text``.

    Args:
        path: The README (Markdown).
        target: The sweep target's name.
        text: The summary (Markdown).

    Raises:
        ReportError: The README cannot be read or lacks the markers.
    """
    content = check_readme_markers(path, target)
    start_marker, end_marker = markers(target)
    start, end = content.index(start_marker) + len(start_marker), content.index(end_marker)
    readme = Path(path)
    readme.write_text(content[:start] + "\n" + text.strip("\n") + "\n" + content[end:], encoding="utf-8")
    return readme
