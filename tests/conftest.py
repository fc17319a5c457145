"""Shared fixtures. Everything here is headless."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
POC_DEMOS = ROOT / "examples" / "poc" / "demos.yaml"


@pytest.fixture(scope="session")
def poc_demos_path():
    return POC_DEMOS


@pytest.fixture(scope="session")
def poc_learner():
    """The proof-of-concept dictionary, learned once per test session (about 2 s)."""
    from partgrasp_drake import PartDictionaryLearner

    return PartDictionaryLearner(random_state=0).fit(POC_DEMOS)


@pytest.fixture
def write_yaml(tmp_path):
    """``write_yaml(data, name)``: ``data`` (a mapping, or raw text) as a YAML file in tmp_path."""
    import yaml

    def write(data, name="file.yaml"):
        path = tmp_path / name
        path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
        return path

    return write
