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
