"""Catalogue: bad result files given to ``SimulationResult.load`` (and an unwritable path
given to ``save``)."""

from __future__ import annotations

import io
import json
import warnings
import zipfile
from pathlib import Path

import numpy as np
import pytest
from test_hardening_catalogue import Case, case_ids, check_case

from puma_control.errors import InvalidInputError, ResultFileError
from puma_control.simulation.result import SimulationResult

ROWS, NQ = 5, 3


def valid_arrays() -> dict[str, np.ndarray]:
    """The arrays of a small valid result (5 rows, 3 joints)."""
    rng = np.random.default_rng(0)
    return {
        "t": np.linspace(0.0, 0.004, ROWS),
        **{name: rng.normal(size=(ROWS, NQ)) for name in ("q", "v", "tau", "tau_command")},
        "ee_position": rng.normal(size=(ROWS, 3)),
        "ee_velocity": rng.normal(size=(ROWS, 3)),
        "external_wrench": np.zeros((ROWS, 6)),
        "contact_force": np.zeros((ROWS, 3)),
        "telemetry.s": rng.normal(size=(ROWS, NQ)),
    }


HEADER = json.dumps({"format": "puma-control-result-1", "metadata": {"status": "completed"}})


def npz(tmp_path: Path, header: object = HEADER, **changes) -> Path:
    """Write an ``.npz`` with the valid arrays, ``changes`` applied (None removes an array)."""
    arrays = valid_arrays()
    for key, value in changes.items():
        key = key.replace("__", ".") if key.startswith("telemetry__") else key
        if value is None:
            arrays.pop(key, None)
        else:
            arrays[key] = value
    if header is not None:
        arrays["__header__"] = np.array(header)
    path = tmp_path / "result.npz"
    np.savez_compressed(path, **arrays)
    return path


def load(make):
    """An action that loads the file that ``make(tmp_path)`` writes."""
    return lambda tmp_path: SimulationResult.load(make(tmp_path))


def raw(content: bytes):
    """An action that loads a file of exactly ``content``."""

    def make(tmp_path: Path) -> Path:
        path = tmp_path / "result.npz"
        path.write_bytes(content)
        return path

    return load(make)


def zip_of(entries: dict[str, bytes]):
    """An action that loads a zip archive of ``entries`` (name -> bytes)."""

    def make(tmp_path: Path) -> Path:
        path = tmp_path / "result.npz"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # zipfile warns on duplicate names
            with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
                for name, content in entries.items():
                    archive.writestr(name.split("#")[0], content)
        return path

    return load(make)


def npy(array: np.ndarray, *, allow_pickle: bool = False) -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=allow_pickle)
    return buffer.getvalue()


def lying_header() -> bytes:
    """A .npy entry whose header declares 8 GB of data but which holds 80 bytes."""
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(buffer, {"descr": "<f8", "fortran_order": False, "shape": (10**9,)})
    return buffer.getvalue() + bytes(80)


def zip_bomb(tmp_path: Path) -> Path:
    """A file of about 1.4 MB that expands to 300 MB of zeros in one array."""
    path = npz(tmp_path)
    chunk = bytes(2**20)
    with (
        zipfile.ZipFile(path, "a", zipfile.ZIP_DEFLATED, compresslevel=1) as archive,
        archive.open("telemetry.zeros.npy", "w") as out,
    ):
        np.lib.format.write_array_header_1_0(out, {"descr": "<f8", "fortran_order": False, "shape": (300 * 2**17,)})
        for _ in range(300):
            out.write(chunk)
    return path


def corrupted(tmp_path: Path) -> Path:
    """A valid file with bytes in the middle of its compressed data overwritten."""
    path = npz(tmp_path, q=np.random.default_rng(1).normal(size=(ROWS, NQ)))
    data = bytearray(path.read_bytes())
    middle = len(data) // 3
    data[middle : middle + 40] = bytes(40)
    path.write_bytes(bytes(data))
    return path


def truncated(tmp_path: Path) -> Path:
    path = npz(tmp_path)
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    return path


def save_under_a_file(tmp_path: Path):
    (tmp_path / "taken").write_text("a file, not a folder")
    result = SimulationResult(**{k: v for k, v in valid_arrays().items() if "." not in k})
    return result.save(tmp_path / "taken" / "run.npz")


def built(**changes):
    """An action that builds a ``SimulationResult`` directly from the valid arrays with
    ``changes`` applied (``telemetry``, ``environment``, ``metadata`` as keywords too)."""

    def action(tmp_path: Path) -> SimulationResult:
        arrays = {k: v for k, v in valid_arrays().items() if "." not in k}
        arrays.update(changes)
        return SimulationResult(**arrays)

    return action


GOOD = {name + ".npy": npy(array) for name, array in valid_arrays().items()}
GOOD_HEADER = npy(np.array(HEADER))

CASES = [
    Case(
        "file does not exist",
        lambda p: SimulationResult.load(p / "nope.npz"),
        ResultFileError,
        "no such file",
        remedy="check the path",
    ),
    Case(
        "path is a folder", lambda p: SimulationResult.load(p), ResultFileError, "no such file", remedy="check the path"
    ),
    Case(
        "empty file",
        raw(b""),
        ResultFileError,
        "not an .npz archive",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "text file",
        raw(b"t,q\n0,1\n"),
        ResultFileError,
        "not an .npz archive",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "random bytes",
        raw(bytes(np.random.default_rng(2).integers(0, 256, 4096, dtype=np.uint8))),
        ResultFileError,
        "not an .npz archive",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "file cut in half",
        load(truncated),
        ResultFileError,
        "not an .npz archive",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "compressed data overwritten",
        load(corrupted),
        ResultFileError,
        "is damaged",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "zip entry that is not an array",
        zip_of({**GOOD, "__header__.npy": GOOD_HEADER, "notes.txt": b"hi"}),
        ResultFileError,
        "entry 'notes.txt' is not a .npy array",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "an array twice",
        zip_of({**GOOD, "__header__.npy": GOOD_HEADER, "q.npy#2": GOOD["q.npy"]}),
        ResultFileError,
        "array 'q' appears twice",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "plain .npz without a header",
        load(lambda p: npz(p, header=None)),
        ResultFileError,
        "has no header",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "header that is not JSON",
        load(lambda p: npz(p, header="{format: 1")),
        ResultFileError,
        "header is not valid JSON",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "header that is a JSON list",
        load(lambda p: npz(p, header="[1, 2]")),
        ResultFileError,
        "header is not a JSON object",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "header that is a number array",
        zip_of({**GOOD, "__header__.npy": npy(np.zeros(3))}),
        ResultFileError,
        "header is not a text entry",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "another format",
        load(lambda p: npz(p, header=json.dumps({"format": "other-2", "metadata": {}}))),
        ResultFileError,
        "has format 'other-2'",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "metadata that is not an object",
        load(lambda p: npz(p, header=json.dumps({"format": "puma-control-result-1", "metadata": 3}))),
        ResultFileError,
        "metadata is not a JSON object",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "array t missing",
        load(lambda p: npz(p, t=None)),
        ResultFileError,
        "arrays ['t'] are missing",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "array tau missing",
        load(lambda p: npz(p, tau=None)),
        ResultFileError,
        "arrays ['tau'] are missing",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "unexpected array",
        load(lambda p: npz(p, foo=np.zeros(ROWS))),
        ResultFileError,
        "unexpected array 'foo'",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "q with fewer rows than t",
        load(lambda p: npz(p, q=np.zeros((ROWS - 1, NQ)))),
        ResultFileError,
        "q has shape (4, 3), expected (5, nq)",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "q one-dimensional",
        load(lambda p: npz(p, q=np.zeros(ROWS))),
        ResultFileError,
        "q has shape (5,)",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "t two-dimensional",
        load(lambda p: npz(p, t=np.zeros((ROWS, 1)))),
        ResultFileError,
        "t has shape (5, 1), expected (N,)",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "tau with other columns than v",
        load(lambda p: npz(p, tau=np.zeros((ROWS, 2)))),
        ResultFileError,
        "tau has 2 columns, expected 3",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "ee_position with 2 columns",
        load(lambda p: npz(p, ee_position=np.zeros((ROWS, 2)))),
        ResultFileError,
        "ee_position has 2 columns, expected 3",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "telemetry with other rows than t",
        load(lambda p: npz(p, telemetry__s=np.zeros((ROWS + 2, NQ)))),
        ResultFileError,
        "telemetry.s has shape (7, 3), expected 5 rows",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "telemetry that is a scalar",
        load(lambda p: npz(p, telemetry__s=np.float64(1.0))),
        ResultFileError,
        "telemetry.s has shape ()",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "pickled Python objects",
        zip_of(
            {
                **GOOD,
                "__header__.npy": GOOD_HEADER,
                "q.npy": npy(np.array([{"a": 1}] * ROWS, dtype=object), allow_pickle=True),
            }
        ),
        ResultFileError,
        "no pickled objects",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "text array as q",
        load(lambda p: npz(p, q=np.full((ROWS, NQ), "x"))),
        ResultFileError,
        "array 'q' has dtype <U1, expected numbers",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "complex array as q",
        load(lambda p: npz(p, q=np.zeros((ROWS, NQ), complex))),
        ResultFileError,
        "result files hold numbers only",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "array header declaring 8 GB",
        zip_of({**GOOD, "__header__.npy": GOOD_HEADER, "telemetry.big.npy": lying_header()}),
        ResultFileError,
        "declares shape (1000000000,)",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "1.4 MB file expanding to 300 MB",
        load(zip_bomb),
        ResultFileError,
        "more than max_bytes=268435456",
        remedy="pass a larger max_bytes if you trust the file",
    ),
    Case(
        "file larger than a given max_bytes",
        lambda p: SimulationResult.load(npz(p), max_bytes=1000),
        ResultFileError,
        "more than max_bytes=1000",
        remedy="pass a larger max_bytes if you trust the file",
    ),
    Case(
        "save into a path under a regular file",
        save_under_a_file,
        ResultFileError,
        "cannot write result",
        remedy="choose another path",
    ),
    Case(
        "save of metadata holding a Python object",
        lambda p: SimulationResult(
            **{k: v for k, v in valid_arrays().items() if "." not in k}, metadata={"controller": object()}
        ).save(p / "run.npz"),
        ResultFileError,
        "is not JSON-compatible",
        remedy="keep numbers, strings, lists, dicts and arrays in metadata",
    ),
    Case(
        "NaN time in a saved file",
        load(lambda p: npz(p, t=np.array([0.0, 1e-3, np.nan, 3e-3, 4e-3]))),
        ResultFileError,
        "t has NaN or inf at rows [2]",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "times not increasing in a saved file",
        load(lambda p: npz(p, t=np.array([0.0, 2e-3, 1e-3, 3e-3, 4e-3]))),
        ResultFileError,
        "t is not increasing (first at row 2)",
        remedy="pass a file written by SimulationResult.save, or run the simulation again",
    ),
    Case(
        "built result: q with fewer rows than t",
        built(q=np.zeros((ROWS - 1, NQ))),
        InvalidInputError,
        "SimulationResult: q has shape (4, 3), expected (5, nq)",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: NaN time",
        built(t=np.array([0.0, np.nan, 2e-3, 3e-3, 4e-3])),
        InvalidInputError,
        "SimulationResult: t has NaN or inf at rows [1]",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: repeated time",
        built(t=np.array([0.0, 1e-3, 1e-3, 3e-3, 4e-3])),
        InvalidInputError,
        "t is not increasing (first at row 2)",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: t two-dimensional",
        built(t=np.zeros((ROWS, 1))),
        InvalidInputError,
        "t has shape (5, 1), expected (N,)",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: tau with other columns than v",
        built(tau=np.zeros((ROWS, 2))),
        InvalidInputError,
        "tau has 2 columns, expected 3",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: external_wrench with 3 columns",
        built(external_wrench=np.zeros((ROWS, 3))),
        InvalidInputError,
        "external_wrench has 3 columns, expected 6",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: q as text",
        built(q=np.full((ROWS, NQ), "x")),
        InvalidInputError,
        "array 'q' has dtype <U1, expected numbers",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: telemetry with other rows than t",
        built(telemetry={"s": np.zeros((ROWS + 1, NQ))}),
        InvalidInputError,
        "telemetry.s has shape (6, 3), expected 5 rows",
        remedy="pass arrays of one row per time, as the Simulator records them",
    ),
    Case(
        "built result: telemetry that is not a dict",
        built(telemetry=[np.zeros(ROWS)]),
        InvalidInputError,
        "telemetry must be a dict",
        remedy="pass a dict",
    ),
    Case(
        "built result: metadata that is not a dict",
        built(metadata="completed"),
        InvalidInputError,
        "metadata must be a dict, got str",
        remedy="pass a dict",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_result_file(case, tmp_path):
    check_case(case, tmp_path)


def test_a_saved_result_loads_back_equal(tmp_path):
    arrays = valid_arrays()
    result = SimulationResult(
        **{k: v for k, v in arrays.items() if "." not in k},
        telemetry={"s": arrays["telemetry.s"]},
        metadata={"status": "completed", "dt": 1e-3},
    )
    loaded = SimulationResult.load(result.save(tmp_path / "run"))
    assert loaded.metadata == result.metadata and loaded.completed
    for name, array in result.to_dict().items():
        np.testing.assert_array_equal(loaded.to_dict()[name], array)


def test_an_uncompressed_result_loads_back_equal_and_is_stored_not_deflated(tmp_path):
    arrays = valid_arrays()
    result = SimulationResult(
        **{k: v for k, v in arrays.items() if "." not in k},
        telemetry={"s": arrays["telemetry.s"]},
        metadata={"status": "completed", "dt": 1e-3},
    )
    stored = result.save(tmp_path / "stored", compress=False)
    deflated = result.save(tmp_path / "deflated")
    with zipfile.ZipFile(stored) as archive:
        assert {entry.compress_type for entry in archive.infolist()} == {zipfile.ZIP_STORED}
    with zipfile.ZipFile(deflated) as archive:
        assert {entry.compress_type for entry in archive.infolist()} == {zipfile.ZIP_DEFLATED}
    for file in (stored, deflated):
        loaded = SimulationResult.load(file)
        assert loaded.metadata == result.metadata
        for name, array in result.to_dict().items():
            np.testing.assert_array_equal(loaded.to_dict()[name], array)
