"""The proof of concept (paper Sec. V) and the dictionary file."""

import json
import zipfile

import numpy as np
import pytest
from sklearn.base import clone

from partgrasp_drake import PartDictionary, PartDictionaryLearner
from partgrasp_drake.learn.clustering import normalized_affinity_spectrum
from partgrasp_drake.learn.dictionary import FORMAT_VERSION
from partgrasp_drake.learn.learning import InvalidParameterError
from partgrasp_drake.errors import DictionaryFileError


def _cluster_of(learner, grasp_index, roi_name):
    for i, c in enumerate(learner.candidates_):
        if c.grasp_index == grasp_index and c.roi.name == roi_name:
            return learner.labels_[i]
    raise KeyError((grasp_index, roi_name))


SIDE = (3, 4, 5)   # grasp indices of the side grasps on the small, medium, large cylinder
TOP = (0, 1, 2)    # top-down grasps on the same cylinders


def test_small_roi_side_candidates_of_the_three_cylinders_share_a_cluster(poc_learner):
    assert len({_cluster_of(poc_learner, g, "par_y04") for g in SIDE}) == 1
    assert len({_cluster_of(poc_learner, g, "cyl_z08") for g in TOP}) == 1


def test_large_side_rois_that_reach_the_ends_differ_across_cylinders(poc_learner):
    # par_y22 reaches both ends of the 10 cm and the 16 cm cylinder, not of the 24 cm one.
    assert _cluster_of(poc_learner, 3, "par_y22") != _cluster_of(poc_learner, 5, "par_y22")
    assert _cluster_of(poc_learner, 3, "par_y22") != _cluster_of(poc_learner, 3, "par_y04")


def test_side_and_top_grasps_on_one_cylinder_never_share_a_cluster(poc_learner):
    for side, top in zip(SIDE, TOP):
        side_clusters = {poc_learner.labels_[i] for i, c in enumerate(poc_learner.candidates_)
                         if c.grasp_index == side}
        top_clusters = {poc_learner.labels_[i] for i, c in enumerate(poc_learner.candidates_)
                        if c.grasp_index == top}
        assert not side_clusters & top_clusters


def test_dictionary_is_much_smaller_than_the_candidate_set(poc_learner):
    d = poc_learner.dictionary_
    assert len(poc_learner.candidates_) == 27
    assert 2 <= len(d) <= len(poc_learner.candidates_) // 3
    # Every prototype is its cluster's medoid and keeps its grasp and support.
    for p in d:
        members = np.flatnonzero(poc_learner.labels_ == p.index)
        D = poc_learner.distance_matrix_[np.ix_(members, members)]
        assert p.candidate_index == members[np.argmin(D.sum(axis=1))]
        assert p.cluster_size == len(members)
        assert p.grasp_type == d.grasps[p.source_grasp].grasp_type
        assert p.width == d.grasps[p.source_grasp].width
    # Ordered by support: the first prototype is shared by the most objects.
    assert [p.n_objects for p in d] == sorted((p.n_objects for p in d), reverse=True)


def test_auto_cluster_count_matches_inspection(poc_learner):
    # By inspection of the PoC embedding (README, Fig. 7) the candidates form 8 groups:
    # the short side ROIs (all three cylinders), the shallow top ROIs (all three), the deep
    # top ROIs of the medium and large cylinders, the box's pinch ROIs, and, one object
    # each, the long side ROIs of the small, of the medium and of the large cylinder and
    # the deep top ROIs of the small one (which hold all of it).
    assert poc_learner.n_clusters_ == 8
    from sklearn.metrics import adjusted_rand_score
    groups = [{(3, "par_y04"), (4, "par_y04"), (4, "par_y08"), (5, "par_y04"), (5, "par_y08")},
              {(0, "cyl_z08"), (1, "cyl_z08"), (2, "cyl_z08")},
              {(1, "cyl_z14"), (1, "cyl_z22"), (2, "cyl_z14"), (2, "cyl_z22")},
              {(6, r) for r in ("pin_y04_z05", "pin_y04_z08", "pin_y04_z14", "pin_y10_z05",
                                "pin_y10_z08", "pin_y10_z14")},
              {(3, "par_y08"), (3, "par_y14"), (3, "par_y22")},
              {(0, "cyl_z14"), (0, "cyl_z22")},
              {(4, "par_y14"), (4, "par_y22")},
              {(5, "par_y14"), (5, "par_y22")}]
    expected = [next(i for i, g in enumerate(groups) if (c.grasp_index, c.roi.name) in g)
                for c in poc_learner.candidates_]
    assert adjusted_rand_score(expected, poc_learner.labels_) > 0.8
    # The eigengap is clear, not a near-tie with another count.
    spec = normalized_affinity_spectrum(poc_learner.gram_)
    gaps = spec[1:13] - spec[2:14]
    assert np.argmax(gaps) + 2 == 8 and np.sort(gaps)[-1] > 1.5 * np.sort(gaps)[-2]


def test_a_clone_fits_to_the_same_dictionary_and_a_fixed_k_is_honoured(poc_demos_path,
                                                                       poc_learner):
    again = clone(poc_learner)
    assert not hasattr(again, "dictionary_")  # a clone is unfitted: same parameters only
    again.fit(poc_demos_path)
    np.testing.assert_array_equal(again.labels_, poc_learner.labels_)
    np.testing.assert_array_equal(again.distance_matrix_, poc_learner.distance_matrix_)
    for a, b in zip(again.dictionary_, poc_learner.dictionary_, strict=True):
        assert a.candidate_index == b.candidate_index
        np.testing.assert_array_equal(a.points, b.points)
    # An int seed is used as is; a RandomState draws one, recorded with the dictionary.
    assert poc_learner.seed_ == 0 and poc_learner.dictionary_.params["random_state"] == 0
    other = PartDictionaryLearner(random_state=np.random.RandomState(5), n_clusters=5)
    other.fit(poc_demos_path)
    assert other.n_clusters_ == 5 and len(other.dictionary_) == 5
    assert other.dictionary_.params["random_state"] == other.seed_ != 0
    assert not np.array_equal(other.candidates_[0].points, poc_learner.candidates_[0].points)


def test_get_params_and_set_params_round_trip():
    learner = PartDictionaryLearner(n_clusters=5, spacing=0.005, distance="fast", random_state=3)
    params = learner.get_params()
    assert set(params) == {"rois", "spacing", "T", "sigma", "n_components", "n_clusters",
                           "max_clusters", "min_points", "distance", "n_jobs", "random_state",
                           "progress", "dissimilarity"}
    assert (params["n_clusters"], params["spacing"], params["distance"],
            params["random_state"]) == (5, 0.005, "fast", 3)
    other = PartDictionaryLearner().set_params(**params)
    assert other.get_params() == params
    assert other.set_params(n_clusters="auto").n_clusters == "auto"
    with pytest.raises(ValueError, match="Invalid parameter 'clusters'"):
        learner.set_params(clusters=3)


def test_save_and_load_round_trip(poc_learner, tmp_path):
    d = poc_learner.dictionary_
    path = d.save(tmp_path / "dict.npz")
    e = PartDictionary.load(path)
    assert len(e) == len(d) and e.params == d.params
    for a, b in zip(d, e):
        np.testing.assert_array_equal(a.points, b.points)
        np.testing.assert_array_equal(a.normals, b.normals)
        assert (a.grasp_type, a.width, a.roi, a.cluster_size, a.n_objects, a.source_object) == \
            (b.grasp_type, b.width, b.roi, b.cluster_size, b.n_objects, b.source_object)
    for a, b in zip(d.grasps, e.grasps):
        np.testing.assert_array_equal(a.X_OG, b.X_OG)
        np.testing.assert_array_equal(a.whole_object, b.whole_object)
    np.testing.assert_array_equal(d.labels, e.labels)
    assert e.summary_table() == d.summary_table()
    # No pickle anywhere in the file: every array loads with allow_pickle=False.
    with np.load(path, allow_pickle=False) as z:
        assert all(z[k].dtype != object for k in z.files)


def _rewrite(path, out, **changes):
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays["metadata"]))
    for k, v in changes.items():
        if k == "metadata":
            meta.update(v)
        elif v is None:
            arrays.pop(k)
        else:
            arrays[k] = v
    arrays["metadata"] = np.array(json.dumps(meta))
    np.savez(out, **arrays)
    return out


def test_bad_dictionary_files_give_clear_errors(poc_learner, tmp_path):
    good = poc_learner.dictionary_.save(tmp_path / "good.npz")
    with pytest.raises(DictionaryFileError, match="not found"):
        PartDictionary.load(tmp_path / "none.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip at all")
    with pytest.raises(DictionaryFileError, match="not a readable .npz"):
        PartDictionary.load(tmp_path / "junk.npz")
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[:5000])
    with pytest.raises(DictionaryFileError, match="truncated.npz"):
        PartDictionary.load(truncated)
    newer = _rewrite(good, tmp_path / "v3.npz", metadata={"format_version": FORMAT_VERSION + 1})
    with pytest.raises(DictionaryFileError, match=r"format version 3.*reads versions \[1, 2\]"):
        PartDictionary.load(newer)
    other = _rewrite(good, tmp_path / "other.npz", metadata={"format": "something.else"})
    with pytest.raises(DictionaryFileError, match="not a partgrasp_drake dictionary"):
        PartDictionary.load(other)
    missing = _rewrite(good, tmp_path / "missing.npz", labels=None)
    with pytest.raises(DictionaryFileError, match=r"missing array\(s\) \['labels'\]"):
        PartDictionary.load(missing)
    bad_off = _rewrite(good, tmp_path / "off.npz", candidate_offsets=np.array([0, 5, 3]))
    with pytest.raises(DictionaryFileError, match="candidate_offsets"):
        PartDictionary.load(bad_off)
    with pytest.raises(DictionaryFileError, match=".npz"):
        poc_learner.dictionary_.save(tmp_path / "dict.pkl")
    assert zipfile.is_zipfile(good)


@pytest.mark.parametrize("params, name", [
    ({"spacing": -1}, "spacing"), ({"T": float("nan")}, "T"), ({"n_clusters": 2.5}, "n_clusters"),
    ({"n_components": 0}, "n_components"), ({"sigma": "median"}, "sigma"),
    ({"distance": "cosine"}, "distance"), ({"random_state": -1}, "random_state"),
    ({"random_state": "zero"}, "random_state"), ({"rois": 3}, "rois"),
    ({"max_clusters": 1}, "max_clusters"), ({"min_points": 0}, "min_points"),
])
def test_bad_parameters_are_named_before_any_work(params, name):
    # The demonstrations file does not exist: validation must fail first.
    with pytest.raises(InvalidParameterError,
                       match=rf"The '{name}' parameter of PartDictionaryLearner must be"):
        PartDictionaryLearner(**params).fit("no-such-demos.yaml")


def test_more_clusters_than_candidates(poc_demos_path):
    with pytest.raises(ValueError, match="n_clusters=40 but there are only 27 part candidates"):
        PartDictionaryLearner(n_clusters=40).fit(poc_demos_path)


def test_saving_is_byte_identical_and_compact_drops_only_the_distance_matrix(poc_learner,
                                                                            tmp_path):
    d = poc_learner.dictionary_
    a, b = d.save(tmp_path / "a.npz"), d.save(tmp_path / "b.npz")
    assert a.read_bytes() == b.read_bytes()
    c = PartDictionary.load(d.save(tmp_path / "c.npz", compact=True))
    assert c.distance_matrix is None and PartDictionary.load(a).distance_matrix is not None
    np.testing.assert_array_equal(c.labels, d.labels)
    for x, y in zip(c.candidates, d.candidates):
        np.testing.assert_array_equal(x.points, y.points)
        np.testing.assert_array_equal(x.normals, y.normals)
        np.testing.assert_array_equal(x.point_indices, y.point_indices)
    assert (tmp_path / "c.npz").stat().st_size < a.stat().st_size


def test_version_1_files_still_load(poc_learner, tmp_path):
    """The old layout: every cloud in G, float64, the distance matrix always."""
    d = poc_learner.dictionary_
    meta = json.loads(str(np.load(d.save(tmp_path / "v2.npz"))["metadata"]))
    meta["format_version"] = 1
    def pack(clouds):
        return np.vstack(clouds), np.cumsum([0] + [len(c) for c in clouds])
    cp, co = pack([c.points for c in d.candidates])
    cn, _ = pack([c.normals for c in d.candidates])
    wp, wo = pack([g.whole_object for g in d.grasps])
    wn, _ = pack([g.whole_object_normals for g in d.grasps])
    np.savez_compressed(tmp_path / "v1.npz", metadata=np.array(json.dumps(meta)),
                        candidate_points=cp, candidate_normals=cn, candidate_offsets=co,
                        whole_object_points=wp, whole_object_normals=wn, whole_object_offsets=wo,
                        labels=d.labels, embedding=d.embedding, distance_matrix=d.distance_matrix)
    e = PartDictionary.load(tmp_path / "v1.npz")
    assert e.summary_table() == d.summary_table()
    np.testing.assert_array_equal(e[0].points, d[0].points)


def _meta_change(good, tmp_path, edit):
    with np.load(good, allow_pickle=False) as z:
        meta = json.loads(str(z["metadata"]))
    edit(meta)
    return _rewrite(good, tmp_path / "bad.npz", metadata=meta)


def _set(path, value):
    def edit(meta):
        node = meta
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return edit


@pytest.mark.parametrize("edit, words", [
    (_set(["prototypes"], []), "metadata.prototypes: the dictionary has no prototype"),
    (_set(["grasps", 0, "X_OG"], [[1, 0, 0], [0, 1, 0]]), r"metadata.grasps\[0\].X_OG"),
    (_set(["grasps", 0, "X_OG", 0, 3], float("nan")), r"metadata.grasps\[0\].X_OG"),
    (_set(["grasps", 1, "width"], 5.0), r"metadata.grasps\[1\].width"),
    (_set(["grasps", 1, "width"], float("nan")), r"metadata.grasps\[1\].width"),
    (_set(["grasps", 2, "grasp_type"], "power"), r"metadata.grasps\[2\].grasp_type"),
    (_set(["prototypes", 0, "candidate_index"], -1), r"prototypes\[0\].candidate_index"),
    (_set(["candidates", 3, "grasp_index"], 99), r"candidates\[3\].grasp_index"),
    (_set(["candidates", 3, "roi", "half_extents"], [0.1, -0.2, 0.1]), r"candidates\[3\].roi"),
    (_set(["objects"], ["a"]), "metadata.objects"),
])
def test_bad_metadata_values_are_named_at_load(poc_learner, tmp_path, edit, words):
    good = poc_learner.dictionary_.save(tmp_path / "good.npz")
    with pytest.raises(DictionaryFileError, match=words):
        PartDictionary.load(_meta_change(good, tmp_path, edit))


@pytest.mark.parametrize("array, value, words", [
    ("labels", lambda a: a + 100, "labels: expected values"),
    ("labels", lambda a: a[:-1], "labels: expected"),
    ("embedding", lambda a: a[:, :1].T, "embedding: expected"),
    ("embedding", lambda a: np.where(a == a[0, 0], np.nan, a), "embedding: expected finite"),
    ("distance_matrix", lambda a: np.where(a == a[0, 1], np.inf, a), "distance_matrix"),
    ("object_points", lambda a: np.where(a == a[0, 0], np.nan, a), "object_points"),
    ("candidate_point_indices", lambda a: a + 10 ** 6, "indexes outside its object"),
])
def test_bad_arrays_are_named_at_load(poc_learner, tmp_path, array, value, words):
    good = poc_learner.dictionary_.save(tmp_path / "good.npz")
    with np.load(good, allow_pickle=False) as z:
        bad = value(z[array])
    with pytest.raises(DictionaryFileError, match=words):
        PartDictionary.load(_rewrite(good, tmp_path / "bad.npz", **{array: bad}))


def test_a_corrupted_compressed_member_is_a_dictionary_error(poc_learner, tmp_path):
    good = poc_learner.dictionary_.save(tmp_path / "good.npz")
    data = bytearray(good.read_bytes())
    with zipfile.ZipFile(good) as zf:
        info = zf.getinfo("candidate_point_indices.npy")
    start = info.header_offset + 30 + len(info.filename) + len(info.extra)
    for k in range(start + 20, start + min(info.compress_size, 400)):
        data[k] ^= 0xA5  # flip bits inside the deflate stream
    bad = tmp_path / "flipped.npz"
    bad.write_bytes(bytes(data))
    with pytest.raises(DictionaryFileError, match="flipped.npz"):
        PartDictionary.load(bad)
