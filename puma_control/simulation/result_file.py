"""Reading a saved :class:`~puma_control.simulation.result.SimulationResult` from an untrusted
``.npz`` file: bounded, without pickle, with its keys and shapes checked.

The archive's table of contents is read first: the declared sizes must add up to at most
``max_bytes`` (default :data:`MAX_RESULT_BYTES`), so a small file that decompresses to
gigabytes is refused before anything is decompressed. Each array's ``.npy`` header is then
checked (numeric data, no Python objects, no more data than the archive entry holds) before
its data is read. Every fault raises one :class:`~puma_control.errors.ResultFileError` that
names the file and the problem.
"""

from __future__ import annotations

import json
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from puma_control.errors import ResultFileError

MAX_RESULT_BYTES = 256 * 2**20
"""Largest decompressed size of a result file accepted by default, in [bytes] (256 MiB: a
6-DOF run of 100 s at 1 ms with telemetry takes about 100 MB)."""

RESULT_FORMAT = "puma-control-result-1"
"""The ``format`` entry of a result file's header."""

_REWRITE = (
    "pass a file written by SimulationResult.save, or run the simulation again (this file is damaged or not a result)"
)

ROW_ARRAYS = {
    "t": None,
    "q": "nq",
    "v": "nv",
    "tau": "nv",
    "tau_command": "nv",
    "ee_position": 3,
    "ee_velocity": 3,
    "external_wrench": 6,
    "contact_force": 3,
}
"""The arrays every result has: name -> its number of columns (``None``: a 1-D array)."""


def read_result_file(
    path: str | Path, max_bytes: int = MAX_RESULT_BYTES
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Read and check a result file.

    Args:
        path: The ``.npz`` file.
        max_bytes: Largest accepted decompressed size, in [bytes].

    Returns:
        ``(metadata, arrays)``: the header's metadata and every array by its archive name.

    Raises:
        ResultFileError: Not a file, not an ``.npz`` archive, too large once decompressed,
            damaged, holding Python objects, with a bad header, or with missing, unexpected or
            inconsistent arrays.
    """
    file = Path(path)

    def fail(problem: str) -> ResultFileError:
        remedy = "" if "; " in problem else f"; {_REWRITE}"
        return ResultFileError(f"cannot load result {file}: {problem}{remedy}")

    if not file.is_file():
        raise fail("no such file; check the path")
    try:
        archive = zipfile.ZipFile(file)
    except (zipfile.BadZipFile, OSError, ValueError) as exc:
        raise fail(f"not a result file written by SimulationResult.save (not an .npz archive: {exc})") from None
    with archive:
        entries = archive.infolist()
        total = sum(entry.file_size for entry in entries)
        if total > max_bytes:
            raise fail(
                f"it expands to {total} bytes, more than max_bytes={max_bytes}; "
                "pass a larger max_bytes if you trust the file"
            )
        arrays: dict[str, np.ndarray] = {}
        for entry in entries:
            if not entry.filename.endswith(".npy"):
                raise fail(f"entry {entry.filename!r} is not a .npy array")
            name = entry.filename[: -len(".npy")]
            if name in arrays:
                raise fail(f"array {name!r} appears twice")
            arrays[name] = _read_array(archive, entry, fail)
    if "__header__" not in arrays:
        raise fail("it has no header: not a result file written by SimulationResult.save")
    metadata = _read_header(arrays.pop("__header__"), fail)
    check_result_arrays(arrays, fail)
    return metadata, arrays


def _read_array(archive: zipfile.ZipFile, entry: zipfile.ZipInfo, fail) -> np.ndarray:
    name = entry.filename
    try:
        with archive.open(entry) as stream:
            version = np.lib.format.read_magic(stream)
            read_header = (
                np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
            )
            shape, fortran_order, dtype = read_header(stream)
            if dtype.hasobject or dtype.kind not in "biufU" or dtype.fields is not None:
                raise fail(f"array {name!r} has dtype {dtype}: result files hold numbers only (no pickled objects)")
            size = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
            if size > entry.file_size:
                raise fail(f"array {name!r} declares shape {shape} ({size} bytes) but its entry holds fewer bytes")
            data = stream.read(size)
    except ResultFileError:
        raise
    except (ValueError, OSError, EOFError, zipfile.BadZipFile, zlib.error) as exc:
        raise fail(f"array {name!r} is damaged ({type(exc).__name__}: {exc})") from None
    if len(data) != size:
        raise fail(f"array {name!r} is truncated ({len(data)} of {size} bytes)")
    return np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran_order else "C").copy()


def _read_header(header: np.ndarray, fail) -> dict[str, Any]:
    if header.shape != () or header.dtype.kind != "U":
        raise fail("its header is not a text entry")
    try:
        content = json.loads(str(header))
    except json.JSONDecodeError as exc:
        raise fail(f"its header is not valid JSON ({exc})") from None
    if not isinstance(content, dict):
        raise fail("its header is not a JSON object")
    if content.get("format") != RESULT_FORMAT:
        raise fail(f"it has format {content.get('format')!r}, expected {RESULT_FORMAT!r}")
    metadata = content.get("metadata")
    if not isinstance(metadata, dict):
        raise fail("its header's metadata is not a JSON object")
    return metadata


def check_result_arrays(arrays: dict[str, np.ndarray], fail) -> None:
    """Check that ``arrays`` are the arrays of one result: the fixed ones, then
    ``telemetry.<name>`` and ``environment.<name>``, numeric, with one row per time.

    Args:
        arrays: Archive name -> array.
        fail: Makes the error to raise from a problem's description.

    Raises:
        ResultFileError: A missing, unexpected, non-numeric or inconsistent array.
    """
    missing = [name for name in ROW_ARRAYS if name not in arrays]
    if missing:
        raise fail(f"arrays {missing} are missing")
    for name, array in arrays.items():
        if name not in ROW_ARRAYS and not name.startswith(("telemetry.", "environment.")):
            raise fail(f"unexpected array {name!r} (a result has {list(ROW_ARRAYS)}, telemetry.* and environment.*)")
        if array.dtype.kind not in "biuf":
            raise fail(f"array {name!r} has dtype {array.dtype}, expected numbers")
    t = arrays["t"]
    if t.ndim != 1:
        raise fail(f"t has shape {t.shape}, expected (N,)")
    if not np.isfinite(t).all():
        raise fail(f"t has NaN or inf at rows {np.flatnonzero(~np.isfinite(t))[:10].tolist()}")
    if t.shape[0] > 1 and not (np.diff(t) > 0).all():
        raise fail(f"t is not increasing (first at row {int(np.argmax(np.diff(t) <= 0)) + 1})")
    rows = t.shape[0]
    sizes: dict[str, int] = {}
    for name, columns in ROW_ARRAYS.items():
        array = arrays[name]
        if columns is None:
            continue
        if array.ndim != 2 or array.shape[0] != rows:
            raise fail(f"{name} has shape {array.shape}, expected ({rows}, {columns}) like t's {rows} rows")
        expected = sizes.setdefault(columns, array.shape[1]) if isinstance(columns, str) else columns
        if array.shape[1] != expected:
            raise fail(f"{name} has {array.shape[1]} columns, expected {expected}")
    for name, array in arrays.items():
        if name not in ROW_ARRAYS and (array.ndim == 0 or array.shape[0] != rows):
            raise fail(f"{name} has shape {array.shape}, expected {rows} rows like t")
