"""--scheduler: learning and evaluation on a Dask cluster give what the local run gives."""

import pytest

distributed = pytest.importorskip("distributed")

from partgrasp_drake.learn.learning import learn_dictionary  # noqa: E402
from partgrasp_drake.sim.evaluate import evaluate  # noqa: E402

from conftest import without_timings  # noqa: E402

#: Fields of a trial record that measure time, not what happened.
TIMES = {"planning_ms", "sim_wall_s"}


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c


@pytest.mark.slow
def test_learn_on_a_cluster_writes_the_same_bytes(cluster, poc_demos_path, tmp_path):
    learn_dictionary(poc_demos_path, tmp_path / "local.npz", seed=0, distance="fast")
    learn_dictionary(poc_demos_path, tmp_path / "dask.npz", seed=0, distance="fast",
                     scheduler=cluster.scheduler_address)
    assert (tmp_path / "dask.npz").read_bytes() == (tmp_path / "local.npz").read_bytes()


@pytest.mark.sim
def test_evaluate_on_a_cluster_gives_the_same_trials(cluster, poc_learner, tmp_path,
                                                     write_yaml):
    d = poc_learner.dictionary_.save(tmp_path / "d.npz")
    objects = write_yaml({"objects": [
        {"name": "box", "model": "package://partgrasp_drake/objects/poc/box.sdf"},
        {"name": "lamp", "model": "package://partgrasp_drake/objects/novel/table_lamp.sdf"}]},
        "objects.yaml")
    local = evaluate(d, objects, 1, seed=3, output=tmp_path / "local.jsonl",
                     show_progress=False)
    dask = evaluate(d, objects, 1, seed=3, output=tmp_path / "dask.jsonl", show_progress=False,
                    scheduler=cluster.scheduler_address)
    from partgrasp_drake.sim.results import read_records

    def strip(r):
        return without_timings({k: v for k, v in r.items() if k not in TIMES})

    a = sorted(map(strip, read_records(tmp_path / "local.jsonl")), key=lambda r: r["object"])
    b = sorted(map(strip, read_records(tmp_path / "dask.jsonl")), key=lambda r: r["object"])
    assert a == b and len(a) == 2
    assert local["successes"] == dask["successes"]
