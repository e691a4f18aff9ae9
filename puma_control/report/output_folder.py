"""The reproduction's output folder: checked before any study runs, locked while one runs.

- A path that is a file, or a folder that cannot be written, is refused at once.
- A folder with content is used only if an earlier reproduction made it (it holds
  :data:`MARKER`); then its earlier report, results and figures are removed first, so no
  stale result stays beside the new ones. A folder with other content (a user's own
  ``report.md``, say) is refused: nothing of a user's is overwritten.
- :class:`FolderLock` holds ``.reproduce.lock`` (created exclusively, with the process id)
  for the run, so two reproductions into one folder at once are refused; a lock left by a
  process that no longer runs is taken over.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from puma_control.errors import ReportError
from puma_control.report.writer import REPORT_TITLE

MARKER = ".puma-control-reproduction"
"""File that marks a folder as written by ``puma-control reproduce``."""
LOCK = ".reproduce.lock"
"""Lock file of a reproduction under way."""
_OWNED = ("report.md", "report.html", "results", "figures", "timings.json", MARKER)


def prepare_output_folder(out_dir: str | Path) -> Path:
    """Check ``out_dir`` and make it ready for a new reproduction.

    Args:
        out_dir: The output folder (created if missing).

    Returns:
        The folder.

    Raises:
        ReportError: It is a file, cannot be written, or holds content that an earlier
            reproduction did not write.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ReportError(f"output folder {out} is a file; pass --out with a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ReportError(f"cannot create output folder {out}: {exc.strerror}; pass another --out") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise ReportError(f"output folder {out} is not writable; pass another --out")
    content = [p.name for p in out.iterdir() if p.name not in (LOCK,)]
    if content and not (out / MARKER).exists() and not _older_reproduction(out, content):
        shown = ", ".join(sorted(content)[:5])
        raise ReportError(
            f"output folder {out} holds files that puma-control reproduce did not write ({shown}); "
            "pass an empty or new folder with --out"
        )
    return out


def _older_reproduction(out: Path, content: list[str]) -> bool:
    """A folder written by a version before :data:`MARKER`: only the files reproduce
    writes, and a ``report.md`` with its title."""
    if not set(content) <= {*_OWNED, "durations.json"} or "report.md" not in content:
        return False
    try:
        with (out / "report.md").open(encoding="utf-8", errors="replace") as handle:
            return handle.readline().rstrip("\n") == f"# {REPORT_TITLE}"
    except OSError:
        return False


def clear_previous_reproduction(out: Path) -> None:
    """Remove an earlier reproduction's report, results and figures from ``out`` (kept:
    its durations record and the lock), and mark the folder as a reproduction's.

    Args:
        out: A folder that :func:`prepare_output_folder` accepted.
    """
    for name in _OWNED:
        path = out / name
        if path.is_dir():
            shutil.rmtree(path)
        elif path.exists():
            path.unlink()
    (out / MARKER).write_text("written by puma-control reproduce; its content is replaced by the next run\n")


def _process_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class FolderLock:
    """Exclusive lock of an output folder for the time of a ``with`` block.

    Args:
        out: The output folder.
    """

    def __init__(self, out: Path) -> None:
        self.path = out / LOCK

    def __enter__(self) -> FolderLock:
        for _ in range(2):
            try:
                descriptor = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                try:
                    pid = int(self.path.read_text().strip() or "0")
                except (OSError, ValueError):
                    pid = 0
                if pid and _process_alive(pid):
                    raise ReportError(
                        f"another reproduction (process {pid}) is writing into {self.path.parent}; "
                        "wait for it or pass another --out"
                    ) from None
                self.path.unlink(missing_ok=True)  # left by a process that no longer runs
                continue
            with os.fdopen(descriptor, "w") as handle:
                handle.write(str(os.getpid()))
            return self
        raise ReportError(f"cannot lock {self.path.parent}; remove {self.path} if no reproduction runs")

    def __exit__(self, *exc: object) -> None:
        self.path.unlink(missing_ok=True)
