"""What a person sees: the 3-D pages and report.html opened in a real (headless) Chromium.

The browser runs with every network request refused, so a page that draws proves it needs no
network. The robot's share of the view is measured by rendering the page twice, with and
without the robot, and counting the pixels that differ.

Without Chromium these tests skip; install it with ``apt-get install chromium`` (Debian,
Ubuntu: ``chromium-browser``) or set ``PUMA_CONTROL_CHROMIUM`` to a Chrome/Chromium binary.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from puma_control import load_puma
from puma_control.viz import MeshcatViewer, save_result_html

VIEW = (800, 600)  # [px] window of the screenshots
CHANGED = 40  # a pixel differs when a colour channel changes by more than this (of 255)
MIN_ROBOT_SHARE = 0.08  # of the view's pixels: a robot, not a speck in a corner (it was ~1 %)
MAX_ROBOT_SHARE = 0.6  # and not so close that it is cut off
MIN_ROBOT_HEIGHT = 0.45  # of the view's height, for the bounding box of the robot's pixels


def _chromium() -> str | None:
    named = os.environ.get("PUMA_CONTROL_CHROMIUM")
    if named:
        return named
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        if shutil.which(name):
            return shutil.which(name)
    return None


CHROMIUM = _chromium()
pytestmark = pytest.mark.skipif(
    CHROMIUM is None,
    reason="needs headless Chromium: apt-get install chromium (Ubuntu: chromium-browser), "
    "or set PUMA_CONTROL_CHROMIUM to a Chrome/Chromium binary",
)


BROWSER_TIMEOUT = 180  # [s] for one page; a page that never settles fails instead of hanging the suite


def _browser(page: Path, *arguments: str, budget_ms: int | None = 4000) -> subprocess.CompletedProcess:
    """Open ``page`` in headless Chromium with the network refused.

    ``budget_ms`` lets the page run that long in virtual time before the capture; ``None``
    captures after the load event in real time instead (an animated page's endless frame loop
    keeps virtual time from ever reaching its budget).
    """
    with tempfile.TemporaryDirectory(prefix="puma-control-chromium-") as profile:
        command = [
            str(CHROMIUM),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={profile}",
            "--host-resolver-rules=MAP * ~NOTFOUND",  # no name resolves: no network
            "--proxy-server=127.0.0.1:9",  # and nothing gets through a proxy either
            f"--window-size={VIEW[0]},{VIEW[1]}",
            *([f"--virtual-time-budget={budget_ms}"] if budget_ms is not None else []),
            *arguments,
            page.resolve().as_uri(),
        ]
        return subprocess.run(command, capture_output=True, text=True, timeout=BROWSER_TIMEOUT, check=False)


def screenshot(page: Path, out: Path, budget_ms: int | None = 4000) -> np.ndarray:
    """The page as Chromium draws it, RGB, shape (height, width, 3)."""
    done = _browser(page, f"--screenshot={out}", budget_ms=budget_ms)
    assert out.is_file(), done.stderr[-2000:]
    return np.asarray(Image.open(out).convert("RGB"), dtype=np.int16)


def robot_pixels(viewer: MeshcatViewer, folder: Path, name: str) -> tuple[float, float, Path]:
    """Share of the view the robot covers, height of its bounding box (share of the view's
    height), and the screenshot with the robot."""
    viewer.viewer["floor"].set_property("visible", False)
    viewer.viewer["/Axes"].set_property("visible", False)
    with_robot = screenshot(viewer.save_html(folder / f"{name}.html"), folder / f"{name}.png")
    viewer.viewer["robot"].set_property("visible", False)
    without = screenshot(viewer.save_html(folder / f"{name}_empty.html"), folder / f"{name}_empty.png")
    changed = (np.abs(with_robot - without) > CHANGED).any(axis=2)
    rows = np.flatnonzero(changed.any(axis=1))
    height = (rows[-1] - rows[0] + 1) / changed.shape[0] if len(rows) else 0.0
    return float(changed.mean()), float(height), folder / f"{name}.png"


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("browser")


@pytest.mark.parametrize("pose", ["qn", "qz"])
def test_the_puma_fills_a_sensible_share_of_the_view(folder, pose):
    puma = load_puma()
    q = puma.named_configurations[pose]
    viewer = MeshcatViewer(puma)
    viewer.display(q)
    viewer.frame_camera(viewer.robot_points(q))
    share, height, shot = robot_pixels(viewer, folder, f"puma_{pose}")
    print(f"PUMA at {pose}: {100 * share:.1f} % of the pixels, {100 * height:.0f} % of the height ({shot})")
    assert MIN_ROBOT_SHARE <= share <= MAX_ROBOT_SHARE
    assert height >= MIN_ROBOT_HEIGHT


def test_the_panda_draws_with_its_meshes(folder):
    from puma_control.robots.example_robots import load_example_robot

    panda = load_example_robot("panda")
    q = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8, 0.0, 0.0])[: panda.nq]
    viewer = MeshcatViewer(panda)
    viewer.display(q)
    viewer.frame_camera(viewer.robot_points(q))
    share, height, shot = robot_pixels(viewer, folder, "panda")
    print(f"Panda: {100 * share:.1f} % of the pixels, {100 * height:.0f} % of the height ({shot})")
    assert MIN_ROBOT_SHARE / 2 <= share <= MAX_ROBOT_SHARE  # a slender arm
    assert height >= MIN_ROBOT_HEIGHT


def test_a_result_page_draws_its_scene_offline(folder):
    from puma_control.report.studies import get_scenario

    result = next(iter(get_scenario("ct-matched").run(quick=True).results.values()))
    page = save_result_html(result, folder / "ct_matched.html")
    image = screenshot(page, folder / "ct_matched.png", budget_ms=None)  # animated: real time
    # The scene is drawn: well over a few percent of the pixels differ from the bare gradient,
    # whose rows are uniform (every row of the background has a single colour).
    rows_uniform = (np.abs(image - image[:, :1, :]) <= CHANGED).all(axis=2)
    assert 1.0 - rows_uniform.mean() > MIN_ROBOT_SHARE


@pytest.fixture(scope="module")
def report_folder(tmp_path_factory):
    from puma_control.cli import main

    out = tmp_path_factory.mktemp("reproduction")
    assert main(["reproduce", "--quick", "--out", str(out)]) == 0
    return out


def test_report_figures_load_in_the_browser(report_folder, folder):
    report = report_folder / "report.html"
    figures = sorted((report_folder / "figures").glob("*.png"))
    probe = report_folder / "report_probe.html"
    script = (
        "<script>window.addEventListener('load', () => {"
        " const images = [...document.images];"
        " const drawn = images.filter(i => i.complete && i.naturalWidth > 0).length;"
        " document.title = `images ${drawn}/${images.length}`; });</script>"
    )
    probe.write_text(report.read_text(encoding="utf-8").replace("</body>", script + "</body>"), encoding="utf-8")
    dom = _browser(probe, "--dump-dom").stdout
    drawn, total = map(int, re.search(r"<title>images (\d+)/(\d+)</title>", dom).groups())
    print(f"report.html: {drawn} of {total} images drawn; {len(figures)} figures written")
    assert total == len(figures) > 0
    assert drawn == total
    image = screenshot(report, folder / "report.png")
    assert (np.abs(image - 255) > CHANGED).any(axis=2).mean() > 0.02  # more than a blank page
