"""Ctrl-C stops `puma-control reproduce` within about 2 s: the workers are cancelled, no
process is left behind, and the report written from the finished studies is marked
incomplete. Tested with a real SIGINT to a subprocess, to its process group (a terminal's
Ctrl-C) and to the main process alone."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

STOP_WITHIN_S = 2.0
"""How soon after SIGINT the command must have exited, in [s]."""
START_TIMEOUT_S = 240.0
"""How long to wait for the first study to finish (a loaded 2-core machine), in [s]."""


def _group_members(pgid: int) -> list[int]:
    """Process ids whose process group is ``pgid`` (read from /proc)."""
    members = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            members.append(int(entry.name))
    return members


def _default_sigint() -> None:
    """In the child before it runs: Ctrl-C does what it does in a terminal. A test run started
    as a background job (``pytest &``) has SIGINT ignored, and its children would inherit
    that: Python then installs no KeyboardInterrupt handler and SIGINT does nothing."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out: Path) -> tuple[subprocess.Popen, list[str]]:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    process = subprocess.Popen(
        [sys.executable, "-m", "puma_control.cli", "reproduce", "--quick", "--jobs", "2", "--out", str(out)],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        env=env,
        start_new_session=True,  # its own process group, as a terminal's foreground job
        preexec_fn=_default_sigint,
    )
    lines = []
    deadline = time.monotonic() + START_TIMEOUT_S
    assert process.stderr is not None
    while time.monotonic() < deadline:
        line = process.stderr.readline()
        lines.append(line)
        if line.startswith("[ 1/"):
            return process, lines
    process.kill()
    pytest.fail("no study finished in time: " + "".join(lines))


@pytest.mark.skipif(sys.platform != "linux", reason="reads /proc")
@pytest.mark.parametrize("target", ["group", "main"])
def test_ctrl_c_stops_within_two_seconds_and_writes_an_incomplete_report(tmp_path, target):
    process, _ = _start(tmp_path)
    pgid = process.pid
    sent = time.monotonic()
    if target == "group":
        os.killpg(pgid, signal.SIGINT)
    else:
        os.kill(process.pid, signal.SIGINT)
    try:
        code = process.wait(timeout=30)
    finally:
        if process.poll() is None:
            os.killpg(pgid, signal.SIGKILL)
    elapsed = time.monotonic() - sent
    rest = process.stderr.read() if process.stderr else ""
    assert code == 130, rest
    assert elapsed < STOP_WITHIN_S, f"took {elapsed:.2f} s"
    time.sleep(0.2)
    assert _group_members(pgid) == [], "worker processes left behind"
    report = (tmp_path / "report.md").read_text()
    assert "INCOMPLETE: interrupted" in report
    assert "NOT EVALUATED" in report
    assert not (tmp_path / ".reproduce.lock").exists()
    print(f"SIGINT to the {target}: exited after {elapsed:.2f} s")
