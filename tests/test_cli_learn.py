"""`partgrasp learn`: table on stdout, dictionary and figures on disk, clear errors."""

import subprocess
import sys

import numpy as np
import pytest

from partgrasp_drake import PartDictionary
from partgrasp_drake.cli import main


@pytest.mark.slow  # about 6-9 s on 2 cores
def test_learn_writes_dictionary_and_figures(poc_demos_path, tmp_path, capsys):
    out = tmp_path / "dict.npz"
    figs = tmp_path / "figs"
    assert main(["learn", str(poc_demos_path), "-o", str(out), "--figures", str(figs),
                 "--seed", "0"]) == 0
    text = capsys.readouterr().out
    assert "8 prototypes from 27 part candidates of 7 demonstrated grasps" in text
    assert "par_y04" in text and "members" in text
    d = PartDictionary.load(out)
    assert len(d) == 8
    names = sorted(p.name for p in figs.iterdir())
    assert names == ["fig5c_candidates.png", "fig7_embedding.png", "fig8_projections.png",
                     "fig9_prototypes.png"]
    for p in figs.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000


def test_learn_with_fixed_clusters(poc_demos_path, tmp_path, capsys):
    out = tmp_path / "d.npz"
    assert main(["learn", str(poc_demos_path), "-o", str(out), "--clusters", "4"]) == 0
    assert len(PartDictionary.load(out)) == 4
    assert np.unique(PartDictionary.load(out).labels).size == 4


def test_bad_input_exits_2_with_a_message(tmp_path):
    bad = tmp_path / "demos.yaml"
    bad.write_text("objects: {a: {model: nothere.sdf}}\ngrasps: []\n")
    r = subprocess.run([sys.executable, "-m", "partgrasp_drake.cli", "learn", str(bad), "-o",
                        str(tmp_path / "x.npz")], capture_output=True, text=True)
    assert r.returncode == 2
    assert "objects.a.model" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([sys.executable, "-m", "partgrasp_drake.cli", "learn", str(bad), "-o",
                        str(tmp_path / "x.npz"), "--clusters", "lots"], capture_output=True,
                       text=True)
    assert r.returncode == 2 and "--clusters" in r.stderr


@pytest.mark.parametrize("flags, name", [(["--spacing", "-0.004"], "spacing"),
                                         (["--seed", "-3"], "random_state")])
def test_bad_learner_parameters_exit_2_with_one_line(poc_demos_path, tmp_path, capsys, flags,
                                                     name):
    out = tmp_path / "d.npz"
    assert main(["learn", str(poc_demos_path), "-o", str(out), *flags]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"partgrasp learn: error: The '{name}' parameter of "
                          "PartDictionaryLearner must be")
    assert err.count("\n") == 1 and not out.exists()


@pytest.mark.parametrize("where, words", [
    ("a_dir", "is a directory"), ("a_file/dict.npz", "is not a directory"),
    ("dict.txt", "ending in .npz")])
def test_a_bad_output_path_fails_before_learning(poc_demos_path, tmp_path, capsys, where, words):
    (tmp_path / "a_dir").mkdir()
    (tmp_path / "a_file").write_text("x")
    import time
    t0 = time.perf_counter()
    assert main(["learn", str(poc_demos_path), "-o", str(tmp_path / where)]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1, err
    assert time.perf_counter() - t0 < 2.0  # no learning was done first


def test_an_unwritable_folder_fails_before_learning(poc_demos_path, tmp_path, capsys):
    import os
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):
            pytest.skip("running as a user that can write anywhere (root)")
        assert main(["learn", str(poc_demos_path), "-o", str(ro / "d.npz")]) == 2
        assert "not writable" in capsys.readouterr().err
    finally:
        ro.chmod(0o700)


def test_more_clusters_than_candidates_fails_before_the_distance_matrix(poc_demos_path,
                                                                        tmp_path, capsys):
    assert main(["learn", str(poc_demos_path), "-o", str(tmp_path / "d.npz"), "--clusters",
                 "99", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "n_clusters=99 but there are only 27 part candidates" in err
    assert "distance matrix" not in err and not (tmp_path / "d.npz").exists()
