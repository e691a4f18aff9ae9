"""The check of a command's ``--out`` folder, done before any work so that a bad path costs
nothing: a file, a folder that cannot be created, or one that cannot be written is refused
with one line and exit code 2 (``puma-control reproduce`` has its own, stricter check in
:mod:`puma_control.report.output_folder`)."""

from __future__ import annotations

import os
from pathlib import Path

from puma_control.errors import InvalidInputError


def check_output_folder(out: str | Path) -> Path:
    """Create ``out`` if needed and check that files can be written into it.

    Args:
        out: The ``--out`` folder.

    Returns:
        The folder, as a ``Path``.

    Raises:
        InvalidInputError: ``out`` is a file, cannot be created, or is not writable.
    """
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise InvalidInputError(f"--out {folder} is a file; pass a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InvalidInputError(
            f"cannot create the --out folder {folder}: {exc.strerror}; pass another folder"
        ) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InvalidInputError(f"the --out folder {folder} is not writable; pass another folder")
    return folder
