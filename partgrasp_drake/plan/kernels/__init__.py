"""Compiled inner loops of planning (numba): the loops over points of ``observation``,
``unseen``, ``point_tables``, ``scoring``, ``matching``, ``filtering`` and the geometric
generators, in eight parts by concern:

- ``voxels``: the raw cloud cropped and voxel-averaged in one pass;
- ``grid``: point grids (the other kernels' KD-tree: exact neighbours within a radius,
  one walk over growing shells of cells for all of them) and the compile settings;
- ``observation``: local frames, depth buffers and occlusion, outlier counts;
- ``cloud``: the unseen space, RANSAC inlier counts, the truncated distance
  transform, seeds;
- ``scoring``: the coarse view's neighbourhoods, the pre-score, the
  matcher's collision check, the exact score with the grasp contacts;
- ``matching``: many templates at once (a bank of their arrays) and ICP;
- ``filter``: the filter's point counts and the scene's box pre-check;
- ``generators``: the raised runs of height profiles (``bar_pinch``), the
  antipodal pair search and the edge pinch's columns.

Callers import this module (``import partgrasp_drake.plan.kernels as K``) and call
``K.<kernel>``.

Each kernel computes what the numpy code it stands for computes, term by term
and in the same precision (the pre-score's float32 steps stay float32), so
results agree with it to float rounding: sums run in another order and
products of three terms are not done by BLAS. ``tests/test_plan_kernels.py``
checks every kernel against the numpy code it replaced
(``tests/plan_reference.py``) on random inputs. No fastmath anywhere.

Kernels are compiled on first use and cached on disk; ``warm_up()`` compiles
them all (the planner calls it once per process, so that no plan pays for
compilation). numba checks a cached kernel against its own file only, and
kernels call into the other parts: ``_drop_stale_caches`` stamps the parts
together, so that editing one part recompiles all.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


#: The kernel modules, stamped together (``_drop_stale_caches``).
_PARTS = ("cloud", "filter", "fit", "generators", "grid", "matching", "observation", "posed",
          "scoring", "voxels")


def _drop_stale_caches() -> None:
    """Removes every part's numba cache when any part's source changed since it was cached
    (numba's default cache directory, next to the sources; a custom one is left alone)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    here = Path(__file__).resolve().parent
    parts = [here / f"{n}.py" for n in _PARTS]
    stamp = hashlib.sha1(b"".join(p.read_bytes() for p in parts)).hexdigest()
    cache = here / "__pycache__"
    mark = cache / "kernels.stamp"
    try:
        if mark.read_text() == stamp:
            return
    except OSError:
        pass  # not stamped yet
    try:
        for p in parts:
            for f in cache.glob(f"{p.stem}.*.nb[ic]"):
                f.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        mark.write_text(stamp)
    except OSError:
        pass  # a read-only install: numba caches elsewhere, or not at all


_drop_stale_caches()

import partgrasp_drake.plan.kernels.cloud as _C  # noqa: E402
import partgrasp_drake.plan.kernels.filter as _F  # noqa: E402
import partgrasp_drake.plan.kernels.fit as _Fit  # noqa: E402
import partgrasp_drake.plan.kernels.generators as _Gen  # noqa: E402
import partgrasp_drake.plan.kernels.grid as _G  # noqa: E402
import partgrasp_drake.plan.kernels.matching as _M  # noqa: E402
import partgrasp_drake.plan.kernels.observation as _O  # noqa: E402
import partgrasp_drake.plan.kernels.scoring as _S  # noqa: E402
import partgrasp_drake.plan.kernels.voxels as _V  # noqa: E402

MAX_CELLS = _G.MAX_CELLS

# Voxels, grids.
crop_voxelize = _V.crop_voxelize
grid_cell, build_grid, cell_lower_bounds = _G.grid_cell, _G.build_grid, _G.cell_lower_bounds
# Observation.
knn_frames, depth_buffer, occluded = _O.knn_frames, _O.depth_buffer, _O.occluded
count_within, plane_inlier_counts = _O.count_within, _C.plane_inlier_counts
neighbourhood_covariances, shadow_depths = _C.neighbourhood_covariances, _C.shadow_depths
truncated_edt, farthest_points, shift_seeds = _C.truncated_edt, _C.farthest_points, _C.shift_seeds
# Scoring.
sorted_neighbourhoods, prescore = _S.sorted_neighbourhoods, _S.prescore
prescore_visible_all, collision_free = _S.prescore_visible_all, _S.collision_free
fit_pose = _Fit.fit_pose
# Many templates at once, ICP.
prescore_templates, fit_templates = _M.prescore_templates, _M.fit_templates
refine_templates, refine_icp = _M.refine_templates, _M.refine_icp
# Filtering.
count_in_boxes, count_in_swept_boxes, boxes_clear = (_F.count_in_boxes, _F.count_in_swept_boxes,
                                                     _F.boxes_clear)
# Geometric generators.
bar_runs, spread_max = _Gen.bar_runs, _Gen.spread_max
antipodal_pairs, column_extents = _Gen.antipodal_pairs, _Gen.column_extents
