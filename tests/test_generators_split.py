"""The geometric generators: one module each, sharing only public names of ``common``."""

import ast
from pathlib import Path

import pytest

import partgrasp_drake.plan.generators as G
from partgrasp_drake.plan.generators import LEARNED, METHODS, make_generator

MODULES = {"antipodal": "antipodal", "centroid": "centroid", "top-down": "top_down",
           "edge-pinch": "edge_pinch", "bar-pinch": "bar_pinch", "box": "box"}


def test_every_geometric_method_has_a_module():
    assert set(MODULES) == set(METHODS) - set(LEARNED)


@pytest.mark.parametrize("method", list(MODULES))
def test_the_registry_builds_each_method_from_its_own_module(method):
    g = make_generator(method)
    assert g.func.__module__ == f"{G.__name__}.{MODULES[method]}"
    assert isinstance(g.keywords["config"], G.BaselineConfig)


def test_no_generator_module_imports_another_modules_private_names():
    for path in Path(G.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, f"{path.name} imports {private} from {node.module}"
