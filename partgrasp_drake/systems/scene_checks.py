"""The checks of a ``SceneConfig`` beyond each field's own range: times and the scene's geometry.

A scene that cannot be simulated in bounded time and memory, or in which the cameras
cannot see the object, is a configuration error naming the field, not a hang, a
``MemoryError`` from deep inside Drake or a trial blamed on the planner:

- **times**: every duration at most ``MAX_DURATION`` s, every period at least
  ``MIN_PERIOD`` s; the whole trial at most ``MAX_STEPS`` plant steps (the sequencer
  tabulates its commands at every step) and ``MAX_SAMPLES`` monitor samples.
- **cameras**: at most ``MAX_IMAGE_SIDE`` pixels a side, a field of view of at most
  ``MAX_FOV_DEG``, above the table top and looking at the object's place on it.
- **places**: every object on the table inside the workspace (the perception crop box),
  which holds the space just above the table top; the gripper's home above the table.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.sensors import CameraConfig

from .perception import camera_pose

MAX_DURATION = 60.0      #: s: a phase, the latch, the snapshot, a camera's delays
MIN_PERIOD = 1e-4        #: s: the plant's step, the WSG controller's, the monitor's period
MAX_WSG_STEP = 0.05      #: s: SchunkWsgPositionController's own default
MAX_STEPS = 200_000      #: plant steps in one trial (the default trial: 1775)
MAX_SAMPLES = 100_000    #: monitor samples in one trial (the default trial: 355)
MAX_FPS = 1000.0         #: Hz: a camera's frame rate
MAX_RENDERS = 10_000     #: images an asynchronous camera (output_delay > 0) renders per trial
MAX_FOV_DEG = 150.0      #: degrees, horizontal or vertical
MAX_IMAGE_SIDE = 4096    #: pixels
#: The workspace must hold at least the space from the table top to this height above it.
ABOVE_TABLE = 0.02
#: How far outside its image (a fraction of the image's size) an object's place on the table
#: may project and still count as in view: the object rises above that place.
VIEW_MARGIN = 0.5


def check_times(config, where: str = "scene") -> None:
    """Raises ``ValueError`` naming the field for a duration or period out of its bounds."""
    _at_least(config.plant.time_step, MIN_PERIOD, f"{where}.plant.time_step",
              "a finer step never ends the trial")
    ts = config.wsg.time_step
    if not MIN_PERIOD <= ts <= MAX_WSG_STEP:
        raise ValueError(f"{where}.wsg.time_step: expected in [{MIN_PERIOD}, {MAX_WSG_STEP}] s, "
                         f"got {ts:g}")
    _at_least(config.monitor_period, MIN_PERIOD, f"{where}.monitor_period",
              "a finer period never ends the trial")
    seq = config.sequencer
    _at_most(seq.latch_time, f"{where}.sequencer.latch_time", low_open=False)
    for name in ("to_safe_height", "to_pregrasp", "approach", "close", "lift", "hold"):
        _at_most(getattr(seq.durations, name), f"{where}.sequencer.durations.{name}")
    _at_most(config.perception.snapshot_time, f"{where}.perception.snapshot_time",
             low_open=False)
    end = seq.end_time()
    steps = math.ceil(end / config.plant.time_step - 1e-6)
    if steps > MAX_STEPS:
        raise ValueError(f"{where}.sequencer.durations: the trial lasts {end:g} s, {steps} steps "
                         f"of plant.time_step {config.plant.time_step:g} s; expected at most "
                         f"{MAX_STEPS} (shorter phases or a longer time step)")
    samples = math.ceil(end / config.monitor_period - 1e-6)
    if samples > MAX_SAMPLES:
        raise ValueError(f"{where}.monitor_period: {samples} samples of {config.monitor_period:g}"
                         f" s over the {end:g} s trial; expected at most {MAX_SAMPLES}")
    for i, cam in enumerate(config.cameras):
        w = f"{where}.cameras[{i}]"
        if not 0 < cam.fps <= MAX_FPS:
            raise ValueError(f"{w}.fps: expected in (0, {MAX_FPS:g}] Hz, got {cam.fps:g}")
        _at_most(cam.capture_offset, f"{w}.capture_offset", low_open=False)
        _at_most(cam.output_delay, f"{w}.output_delay", low_open=False)
        if cam.output_delay > 0 and end * cam.fps > MAX_RENDERS:
            raise ValueError(f"{w}.fps: an asynchronous camera (output_delay > 0) renders "
                             f"{end * cam.fps:.0f} images over the {end:g} s trial; expected "
                             f"at most {MAX_RENDERS}")


def check_geometry(config, where: str = "scene") -> None:
    """Raises ``ValueError`` naming the field when the cameras cannot see the object on the
    table or a place lies off the workspace (see the module doc)."""
    top = config.table.top_z
    lo, hi = config.perception.crop_min, config.perception.crop_max
    for name, o in (("object", config.object),
                    *((f"objects[{i}]", o) for i, o in enumerate(config.objects))):
        for axis, v in (("x", o.x), ("y", o.y)):
            k = "xy".index(axis)
            if not lo[k] <= v <= hi[k]:
                raise ValueError(f"{where}.{name}.{axis}: expected a place in the workspace, "
                                 f"{axis} in [{lo[k]:g}, {hi[k]:g}] m (perception.crop_min/"
                                 f"crop_max), got {v:g}")
    target = np.array([config.object.x, config.object.y, top])
    for i, cam in enumerate(config.cameras):
        check_camera(cam, target, top, f"{where}.cameras[{i}]")
    home_z = config.sequencer.home_xyz[2]
    if not home_z > top:
        raise ValueError(f"{where}.sequencer.home_xyz: the gripper's home (z {home_z:g} m) is "
                         f"not above the table top (table.top_z {top:g} m)")
    if not lo[2] <= top + ABOVE_TABLE < hi[2]:
        raise ValueError(f"{where}.perception.crop_min/crop_max: the workspace (z from {lo[2]:g} "
                         f"to {hi[2]:g} m) must hold the space just above the table top "
                         f"(table.top_z {top:g} m)")


def check_camera(cam: CameraConfig, target, table_top_z: float, where: str) -> None:
    """A camera's image size and field of view, and that it looks, from above the table top,
    at ``target`` (the object's place on the table, in W)."""
    for name in ("width", "height"):
        if not getattr(cam, name) <= MAX_IMAGE_SIDE:
            raise ValueError(f"{where}.{name}: expected at most {MAX_IMAGE_SIDE} pixels, "
                             f"got {getattr(cam, name)}")
    if isinstance(cam.focal, CameraConfig.FovDegrees):
        for axis in ("x", "y"):
            given = getattr(cam.focal, axis)
            if given is not None and not given <= MAX_FOV_DEG:
                raise ValueError(f"{where}.focal.{axis}: expected a field of view in "
                                 f"(0, {MAX_FOV_DEG:g}] degrees, got {given:g}")
    for axis, size, f in (("x", cam.width, cam.focal_x()), ("y", cam.height, cam.focal_y())):
        fov = math.degrees(2 * math.atan2(size / 2, f))
        if not fov <= MAX_FOV_DEG:
            raise ValueError(f"{where}.focal: a field of view of {fov:.1f} degrees along {axis} "
                             f"(a {cam.width} x {cam.height} image); expected at most "
                             f"{MAX_FOV_DEG:g}")
    X_WC = camera_pose(cam).GetAsMatrix4()
    p = X_WC[:3, 3]
    if not p[2] > table_top_z:
        raise ValueError(f"{where}.X_PB.translation: the camera (z {p[2]:g} m) is not above "
                         f"the table top (table.top_z {table_top_z:g} m)")
    q = X_WC[:3, :3].T @ (np.asarray(target, float) - p)  # the target in the camera frame
    place = "(" + ", ".join(f"{v:g}" for v in target) + ") m"
    if not q[2] > 0:
        raise ValueError(f"{where}.X_PB.rotation: the camera looks away from the object's place "
                         f"on the table {place}, which lies behind it")
    (cx, cy), m = cam.principal_point(), VIEW_MARGIN
    u, v = cam.focal_x() * q[0] / q[2] + cx, cam.focal_y() * q[1] / q[2] + cy
    if not (-m * cam.width <= u <= (1 + m) * cam.width
            and -m * cam.height <= v <= (1 + m) * cam.height):
        off = math.degrees(math.acos(min(1.0, q[2] / np.linalg.norm(q))))
        raise ValueError(f"{where}.X_PB.rotation: the object's place on the table {place} is "
                         f"out of the camera's view ({off:.0f} degrees off its optical axis)")


def _at_least(v: float, low: float, where: str, why: str) -> None:
    if not v >= low:
        raise ValueError(f"{where}: expected at least {low:g} s ({why}), got {v:g}")


def _at_most(v: float, where: str, low_open: bool = True) -> None:
    """``v`` in (0, MAX_DURATION] s (``low_open``) or [0, MAX_DURATION] s."""
    if not ((v > 0 if low_open else v >= 0) and v <= MAX_DURATION):
        low = "(0" if low_open else "[0"
        raise ValueError(f"{where}: expected in {low}, {MAX_DURATION:g}] s, got {v:g}")
