"""``partgrasp demo --clutter``: one cluttered scene cleared, as a Meshcat replay.

The scene is drawn and cleared as ``evaluate-clutter`` does (same seed, same
scene: same attempts); every attempt is recorded after the one before in a
single Meshcat animation, written as standalone HTML (``Meshcat.StaticHtml``),
with the attempts' records beside it as JSON.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from .._io import write_json_atomic, write_text_atomic

log = logging.getLogger(__name__)


def run_clutter_demo(output, objects_path=None, layout: str = "packed", k: int = 5,
                     seed: int = 0, scene: int = 0, method: str = "part",
                     dictionary_path=None) -> str:
    """Clears one scene with a Meshcat recording; returns a printable summary."""
    from pydrake.geometry import Meshcat

    from ..errors import ConfigError
    from ..world.object_sets import load_objects_file
    from ..systems.visualization import frame_workspace
    from .clutter_eval import PRESET, run_scene
    from .clutter_scenes import LAYOUTS, check_objects
    from .evaluate import Protocol, make_planner

    t0 = time.perf_counter()
    if layout not in LAYOUTS:
        raise ConfigError(f"demo --layout: expected one of {list(LAYOUTS)}, got {layout!r}")
    objects_path = objects_path or default_clutter_objects()
    objects = load_objects_file(objects_path)
    # In the demo's own terms: it has no --objects-per-scene, it places k objects.
    if len(objects) < k:
        raise ConfigError(f"demo --clutter: the demo places {k} objects, but --objects "
                          f"{objects_path} has only {len(objects)}: give a file of at least "
                          f"{k} objects")
    check_objects(objects, layout, str(objects_path))
    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    planner = make_planner(dictionary_path, method, False, preset=PRESET)
    meshcat = Meshcat()
    frame_workspace(meshcat, 0.0, np.eye(4), distance=0.75, elevation_deg=40.0,
                    target_height=0.05)
    started = []

    def start_once(world):
        if not started:
            world.scene.visualizer.StartRecording(set_transforms_while_recording=False)
            started.append(True)

    rows, world = run_scene(objects, layout, k, seed, scene, planner,
                            Protocol(camera="random", pad_friction=0.5), meshcat=meshcat,
                            before_attempt=start_once)
    world.scene.visualizer.StopRecording()
    world.scene.visualizer.PublishRecording()
    html = output / "clutter.html"
    write_text_atomic(html, meshcat.StaticHtml())
    write_json_atomic(output / "clutter.json", rows)
    last = rows[-1]
    lines = [f"clutter ({layout}, {k} objects: {', '.join(last['scene_objects'])})"]
    for r in rows:
        lines.append(f"  attempt {r['attempt']}: " + (
            f"took {r['object']}" if r["success"] else f"failed ({r['failure_reason']})"))
    lines += [f"removed {last['objects_removed']}/{last['objects_placed']} "
              f"({last['scene_end']}); records -> {output / 'clutter.json'}",
              f"replay: {html} ({world.recorded_time:.1f} s of simulation; open in a "
              "browser, works offline)",
              f"total {time.perf_counter() - t0:.1f} s"]
    return "\n".join(lines)


def default_clutter_objects() -> Path:
    """The clutter objects file of a checkout (examples/clutter/objects.yaml)."""
    p = Path(__file__).resolve().parents[2] / "examples" / "clutter" / "objects.yaml"
    if not p.is_file():
        from ..errors import ConfigError
        raise ConfigError("demo --clutter: examples/clutter/objects.yaml is not here "
                          "(not a checkout); give --objects")
    return p
