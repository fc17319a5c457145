"""Returns of the table that a noisy depth camera leaves just above the table margin are
not the object (``background.table_noise``, ``ObservationConfig.low_band``), while an
object's own low points (its bottom edge, a flat object) stay."""

import numpy as np
import pytest

import plan_reference as REF
from partgrasp_drake.plan.observation import ObservationConfig, observe, table_noise


def _grid(lo, hi, step=0.004):
    axes = [np.arange(a, b + 1e-9, step) if b > a else np.array([a]) for a, b in zip(lo, hi)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)


def _scene(rng):
    """A 6 x 6 x 8 cm box (its top and two sides, down to the table), a 5 x 5 cm slab 1 cm
    tall, and table returns 7-10 mm up in ones to fours, spread over the table."""
    box = np.vstack([_grid((-0.03, -0.03, 0.08), (0.03, 0.03, 0.08)),
                     _grid((0.03, -0.03, 0.0), (0.03, 0.03, 0.08)),
                     _grid((-0.03, -0.03, 0.0), (0.03, -0.03, 0.08))])
    slab = _grid((0.10, 0.10, 0.010), (0.15, 0.15, 0.010))
    centres = rng.uniform(-0.28, 0.28, (40, 2))
    centres = centres[np.linalg.norm(centres, axis=1) > 0.08]  # away from the box
    centres = centres[~np.all((centres > 0.08) & (centres < 0.17), axis=1)]  # and the slab
    stray = [np.column_stack([c + rng.uniform(-0.004, 0.004, (k, 2)),
                              rng.uniform(0.007, 0.010, k)])
             for c, k in zip(centres, rng.integers(1, 5, len(centres)))]
    return box, slab, np.vstack(stray)


def test_table_returns_go_and_the_objects_low_points_stay():
    box, slab, stray = _scene(np.random.default_rng(0))
    v = np.vstack([box, slab, stray])
    drop = table_noise(v, 0.012, 0.012, 0.015, 30)
    n_box, n_slab = len(box), len(slab)
    assert not drop[:n_box].any()               # the box's bottom rows: the wall above
    assert not drop[n_box:n_box + n_slab].any()  # the slab: a large flat group
    assert drop[n_box + n_slab:].all()           # every return of the table
    # A flat object is kept for its size: asked for a larger group, the slab would go too.
    assert table_noise(v, 0.012, 0.012, 0.015, n_slab + 1)[n_box:n_box + n_slab].all()


def test_a_noisier_cameras_layer_of_table_returns_goes_however_large():
    box, slab, stray = _scene(np.random.default_rng(0))
    rng = np.random.default_rng(1)
    layer = _grid((-0.25, -0.25, 0.0), (0.25, -0.06, 0.0), 0.005)  # beside the box, joined
    layer[:, 2] = 0.006 + np.abs(rng.normal(0, 0.001, len(layer)))  # hugging the 6 mm cut
    v = np.vstack([box, slab, layer])
    n_box, n_slab = len(box), len(slab)
    drop = table_noise(v, 0.012, 0.012, 0.015, 30, 0.006, 0.002)
    assert drop[n_box + n_slab:].all() and not drop[n_box:n_box + n_slab].any()
    assert not drop[:n_box][box[:, 2] >= 0.012].any()  # the box above the band stays
    # Without the layer test it stays: it is large and touches the box.
    assert not table_noise(v, 0.012, 0.012, 0.015, 30)[n_box + n_slab:].any()


@pytest.mark.parametrize("seed", [0, 1])
def test_observe_drops_table_returns_as_the_reference_does(seed):
    box, slab, stray = _scene(np.random.default_rng(seed))
    cloud = np.vstack([box, slab, stray]) + np.random.default_rng(seed).normal(0, 2e-4, (1, 3))
    cfg = ObservationConfig(outlier_min_points=1)  # the returns' own test here, not the outliers'
    a, ca = observe(cloud, cfg, table_z=0.0)
    b, cb = REF.observe(cloud, cfg, table_z=0.0)
    assert ca == cb and ca["table_noise"] > 0
    np.testing.assert_array_equal(a.points, b.points)
    # Without the test, the returns widen the object to the table's edge.
    off, _ = observe(cloud, ObservationConfig(outlier_min_points=1, table_noise_points=0),
                     table_z=0.0)
    width = lambda o: np.ptp(o.points[:, :2], axis=0).max()
    assert width(a) < 0.20 < width(off)


def test_table_noise_points_is_checked():
    from partgrasp_drake.errors import ConfigError
    from partgrasp_drake.plan.config import PlannerConfig

    with pytest.raises(ConfigError, match=r"observation\.table_noise_points: expected an "
                                          r"integer >= 0"):
        PlannerConfig(observation=ObservationConfig(table_noise_points=-1)).validate()
