"""Part candidates: ROIs in G, candidate extraction, ROI config."""

import logging

from importlib import resources

import numpy as np
import pytest
import yaml

from partgrasp_drake.learn.demos import load_demos
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.objects import load_object
from partgrasp_drake.learn.parts import (ROI, extract_candidates, load_roi_config, object_seed,
                                   parse_roi_config)
from partgrasp_drake.world.transforms import transform_points


def test_default_roi_sets_are_shaped_like_the_papers():
    cfg = load_roi_config()
    cyl, par, pin = (cfg[t].rois for t in ("cylindrical", "parallel", "pinch"))
    assert (len(cyl), len(par), len(pin)) == (3, 4, 6)
    # cylindrical: grow perpendicular to the palm (z) only; parallel: along the palm (y) only.
    assert len({r.half_extents[2] for r in cyl}) == 3 and len({r.half_extents[1] for r in cyl}) == 1
    assert len({r.half_extents[1] for r in par}) == 4 and len({r.half_extents[2] for r in par}) == 1


def test_roi_x_extent_is_bounded_by_the_opening():
    roi = ROI("r", (0, 0, 0), (0.055, 0.02, 0.05))
    b = roi.bounded(0.06)
    assert b.half_extents == (0.03, 0.02, 0.05)
    assert b.contains(np.array([[0.029, 0, 0], [0.031, 0, 0]])).tolist() == [True, False]


def test_candidates_are_object_surface_inside_the_roi_in_G(poc_demos_path):
    demos = load_demos(poc_demos_path)
    cands, whole = extract_candidates(demos, seed=0)
    assert len(cands) == 27
    models = {n: load_object(p, n) for n, p in demos.objects.items()}
    configured = {r.name: r for t in ("cylindrical", "parallel", "pinch")
                  for r in load_roi_config()[t].rois}
    for c in cands:
        # The candidate keeps its ROI clipped to its grasp's opening.
        assert c.roi == configured[c.roi.name].bounded(c.width)
        assert c.roi.half_extents[0] <= c.width / 2
        # Back in O, the points are samples of the object's surface ...
        p_OQ = transform_points(c.X_OG, c.points)
        cloud, _ = models[c.object].sample_surface(0.004, object_seed(0, c.object))
        d = np.min(np.linalg.norm(p_OQ[:50, None] - cloud[None], axis=2), axis=1)
        assert d.max() < 1e-7  # clouds are kept at float32 precision (~1e-8 m here)
        # ... and every surface point inside the ROI was taken.
        inside = c.roi.contains(whole[c.grasp_index].points)
        assert inside.sum() == len(c)


def test_small_candidates_are_dropped_with_a_warning(poc_demos_path, caplog, tmp_path):
    cfg = {"format_version": 1, "grasp_types": {
        t: {"default_width": 0.09, "rois": [
            {"name": "tiny", "center": [0, 0, 0.5], "half_extents": [0.01, 0.01, 0.01]},
            {"name": "big", "center": [0, 0, 0], "half_extents": [0.05, 0.05, 0.05]}]}
        for t in ("cylindrical", "parallel", "pinch")}}
    rois = parse_roi_config(cfg)
    with caplog.at_level(logging.WARNING):
        cands, _ = extract_candidates(load_demos(poc_demos_path), rois)
    assert {c.roi.name for c in cands} == {"big"} and len(cands) == 7
    assert "ROI tiny: only 0 surface points" in caplog.text


@pytest.mark.parametrize("mutate, message", [
    (lambda c: c.update(format_version=2), "format_version must be 1"),
    (lambda c: c["grasp_types"].update(power={}),
     r"grasp_types: unknown key 'power'; expected one of \['cylindrical', 'parallel', 'pinch'\]"),
    (lambda c: c["grasp_types"]["pinch"]["rois"][0].update(half_extents=[0.1, -1, 0.1]),
     r"pinch.rois\[0\].half_extents: expected a list of 3 positive numbers"),
    (lambda c: c["grasp_types"]["pinch"]["rois"][1].update(name="pin_y04_z05"),
     r"rois\[1\].name: expected a unique string"),
    (lambda c: c["grasp_types"]["parallel"].update(default_width=0.3),
     r"grasp_types.parallel.default_width: expected a number in \(0, 0.11\]"),
    (lambda c: c["grasp_types"]["pinch"]["rois"][0].update(center=[0, float("nan"), 0]),
     r"pinch.rois\[0\].center: expected a list of 3 finite numbers, got \[0, nan, 0\]"),
    (lambda c: c["grasp_types"]["pinch"]["rois"][0].update(name=["a"]),
     r"pinch.rois\[0\].name: expected a string, got \['a'\]"),
    (lambda c: c["grasp_types"]["pinch"]["rois"][0].pop("center"),
     r"pinch.rois\[0\]: missing field\(s\) center"),
    (lambda c: c["grasp_types"]["pinch"].update(rois=[]), r"pinch.rois: expected a non-empty list"),
])
def test_bad_roi_config(write_yaml, mutate, message):
    cfg = yaml.safe_load((resources.files("partgrasp_drake") / "rois.yaml").read_text())
    mutate(cfg)
    path = write_yaml(cfg, "rois.yaml")
    with pytest.raises(ConfigError, match=message) as e:
        load_roi_config(path)
    assert str(e.value).startswith(f"{path}: ") and "\n" not in str(e.value)
