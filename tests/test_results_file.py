"""Results files: resume only the same run, keep complete records, drop torn ones."""

import json

import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.sim.results import ResultsFile, read_records

RUN = {"seed": 0, "planner": "part", "dictionary_sha256": "ab"}


def test_append_and_resume_the_same_run(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsFile(path, RUN) as f:
        f.append({"trial": 0})
        f.append({"trial": 1})
    with pytest.raises(ConfigError, match="pass --resume"):
        ResultsFile(path, RUN)
    with ResultsFile(path, RUN, resume=True) as f:
        assert [r["trial"] for r in f.records] == [0, 1]
        f.append({"trial": 2})
    assert [r["trial"] for r in read_records(path)] == [0, 1, 2]
    assert all(r["run"] == RUN for r in read_records(path))


@pytest.mark.parametrize("change", [{"seed": 5}, {"planner": "antipodal"},
                                    {"dictionary_sha256": "cd"}])
def test_resume_refuses_other_parameters(tmp_path, change):
    path = tmp_path / "r.jsonl"
    with ResultsFile(path, RUN) as f:
        f.append({"trial": 0})
    key = next(iter(change))
    with pytest.raises(ConfigError, match=f"other parameters.*{key}"):
        ResultsFile(path, {**RUN, **change}, resume=True)


def test_a_complete_last_record_without_newline_is_kept(tmp_path):
    path = tmp_path / "r.jsonl"
    lines = [json.dumps({"trial": i, "run": RUN}) for i in range(4)]
    path.write_text("\n".join(lines))  # no newline after the 4th
    with ResultsFile(path, RUN, resume=True) as f:
        assert len(f.records) == 4
        f.append({"trial": 4})
    assert [r["trial"] for r in read_records(path)] == [0, 1, 2, 3, 4]


def test_a_torn_last_line_is_dropped_and_overwritten(tmp_path):
    path = tmp_path / "r.jsonl"
    path.write_text(json.dumps({"trial": 0, "run": RUN}) + "\n" + '{"trial": 1, "ru')
    with ResultsFile(path, RUN, resume=True) as f:
        assert len(f.records) == 1
        f.append({"trial": 1})
    assert [r["trial"] for r in read_records(path)] == [0, 1]


@pytest.mark.parametrize("content, words", [("[1, 2]\n", "expected a JSON object"),
                                            ("nonsense\n{}\n", "not a JSON line"),
                                            ('{"trial": 0}\n', "does not say which run")])
def test_foreign_files_give_one_line_errors(tmp_path, content, words):
    path = tmp_path / "r.jsonl"
    path.write_text(content)
    with pytest.raises(ConfigError, match=words):
        ResultsFile(path, RUN, resume=True)
