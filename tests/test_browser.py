"""The Meshcat recording of ``partgrasp simulate --record`` in a real browser.

The HTML is opened in headless Chromium (Debian's ``chromium``; skipped with a reason when it
is not installed), screenshotted after load, and the screenshot must show the scene: the
fraction of pixels that are not Meshcat's background is at least ``SCENE_FRACTION``.

Meshcat's background (its gradient and floor grid) is grey with a faint blue tint: r == g
(within 3 of 255) and 0 <= b - r <= 12 everywhere in it. Anything else is the scene: the
table (diffuse 0.62 0.5 0.38, r > g > b), the yellow box, the gripper's blue-grey (its
r and g differ by 5-6). Measured at 1280x800 (pydrake 1.51, Chromium 156, SwiftShader):
the recording framed by ``frame_workspace`` opens at 0.27 (table and box 0.26, gripper
0.007); Meshcat's default far-away view of the same scene at 0.011 (the ~1 % of the
issue). The threshold, 0.10, is 9x the default view and 2.7x below the framed one.

No ``--virtual-time-budget``: on this machine it stalls Chromium on pages that play a
Meshcat animation (a recording autoplays its replay) -- 15 s to over 60 s, or for ever,
for a page that loads in 5 s -- while a screenshot at load is stable (the recording's
commands are inline ``data:`` fetches; 5 runs gave 0.2679-0.2688).
"""

from __future__ import annotations

import shutil
import subprocess
import time

import numpy as np
import pytest

pytestmark = pytest.mark.sim

BOX = "package://partgrasp_drake/objects/poc/box.sdf"
GRASP = "0 0 0.04 180 0 0"  # x y z roll pitch yaw of G in the box's frame
WIDTH = 0.08
SCENE_FRACTION = 0.10  # see the module doc
BROWSER_TIMEOUT = 60.0  # s


@pytest.fixture(scope="module")
def chromium():
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.skip("chromium not installed: no `chromium` or `chromium-browser` on PATH "
                    "(Debian: apt-get install -y chromium)")
    return path


def screenshot(chromium: str, html, png, profile) -> float:
    """Opens ``html`` in headless Chromium and writes a 1280x800 screenshot to ``png``
    after load; returns the browser's wall time (s)."""
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           f"--user-data-dir={profile}", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
           "--window-size=1280,800", f"--screenshot={png}", html.resolve().as_uri()]
    t = time.perf_counter()
    try:
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=BROWSER_TIMEOUT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"chromium did not finish within {BROWSER_TIMEOUT:.0f} s on {html}")
    wall = time.perf_counter() - t
    assert png.is_file(), (f"chromium wrote no screenshot (exit {run.returncode}):\n"
                           + run.stderr[-2000:])
    return wall


def pixels(png) -> np.ndarray:
    """(H, W, 3) int RGB in 0..255."""
    from matplotlib.image import imread

    return np.rint(imread(png)[..., :3] * 255).astype(int)


def background_mask(rgb: np.ndarray) -> np.ndarray:
    """Meshcat's background colours: grey, faintly blue (see the module doc)."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (np.abs(r - g) <= 3) & (b - r >= -2) & (b - r <= 14)


def table_mask(rgb: np.ndarray) -> np.ndarray:
    """The table's wood (and the yellow box): r > g > b, clearly not grey."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (r > g) & (g > b) & (r - b > 40)


def gripper_mask(rgb: np.ndarray) -> np.ndarray:
    """The gripper's blue-grey: a little more blue than the background's tint."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (np.abs(r - g) <= 10) & (b - r > 14) & (b - r <= 30)


@pytest.fixture(scope="module")
def framed_recording(tmp_path_factory):
    """What ``partgrasp simulate --record`` writes (framed by ``frame_workspace``)."""
    from partgrasp_drake.cli import main

    out = tmp_path_factory.mktemp("browser") / "OUT.html"
    assert main(["simulate", "--object", BOX, f"--grasp={GRASP}", "--width", str(WIDTH),
                 "--record", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def default_view(tmp_path_factory):
    """The same scene published to a Meshcat whose camera is left at Drake's default."""
    import math

    from pydrake.geometry import Meshcat

    from partgrasp_drake.systems.scene import SceneConfig, build_scene
    from partgrasp_drake.world.transforms import make_pose

    config = SceneConfig()
    config.object.model = BOX
    x, y, z, *rpy = (float(v) for v in GRASP.split())
    meshcat = Meshcat()
    scene = build_scene(config, X_OG=make_pose((x, y, z), rpy=[math.radians(a) for a in rpy]),
                        grasp_width=WIDTH, meshcat=meshcat)
    scene.diagram.ForcedPublish(scene.diagram.CreateDefaultContext())
    out = tmp_path_factory.mktemp("browser") / "default_view.html"
    out.write_text(meshcat.StaticHtml())
    return out


@pytest.mark.parametrize("case", ["framed_recording", "default_view"])
def test_recording_opens_framed_on_the_scene(case, chromium, request, tmp_path):
    html = request.getfixturevalue(case)
    png = tmp_path / f"{case}.png"
    wall = screenshot(chromium, html, png, tmp_path / "profile")
    rgb = pixels(png)
    assert rgb.shape[:2] == (800, 1280)
    assert rgb.reshape(-1, 3).std(axis=0).max() > 10, "the screenshot is blank"
    scene = 1.0 - background_mask(rgb).mean()
    table, gripper = table_mask(rgb).mean(), gripper_mask(rgb).mean()
    print(f"{case}: scene {scene:.3f} (table+box {table:.3f}, gripper {gripper:.4f}); "
          f"browser {wall:.1f} s")
    if case == "framed_recording":
        assert scene >= SCENE_FRACTION, (f"the recording opens with the scene on only "
                                         f"{scene:.1%} of the view ({png})")
        assert table > 0.05 and gripper > 0.002, (
            f"the table ({table:.1%}) or the gripper ({gripper:.2%}) is not in view ({png})")
    else:  # the measure can fail: Meshcat's default view is below the threshold
        assert scene < SCENE_FRACTION, f"default view: {scene:.1%}"
