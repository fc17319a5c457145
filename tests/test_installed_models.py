"""The models load through package://partgrasp_drake/ from an installed wheel, not the checkout."""

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

CHECK = r"""
import json, sys
from pathlib import Path
import partgrasp_drake
from partgrasp_drake.world import models
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
plant = MultibodyPlant(0.0)
parser = Parser(plant)
models.add_package(parser)
for url in (models.GRIPPER_URI, models.TABLE_URI,
            "package://partgrasp_drake/objects/poc/box.sdf",
            "package://partgrasp_drake/objects/library/mug_00.sdf"):
    parser.AddModels(url=url)
plant.Finalize()
from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
d = PartDictionary.default()
print(json.dumps({
    "default_dictionary": str(DEFAULT_DICTIONARY), "prototypes": len(d),
    "module": partgrasp_drake.__file__,
    "package_path": parser.package_map().GetPath("partgrasp_drake"),
    "models_dir": str(models.models_dir()),
    "resolved": str(models.resolve_uri(models.GRIPPER_URI)),
    "bodies": plant.num_bodies(),
}))
"""


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("installed")
    wheel_dir, site = tmp / "wheel", tmp / "site"
    cmd = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(wheel_dir)]
    if importlib.util.find_spec("hatchling") is not None:
        cmd.append("--no-build-isolation")  # else pip fetches the build backend
    subprocess.run(cmd + [str(ROOT)], check=True, timeout=300)
    (wheel,) = wheel_dir.glob("partgrasp_drake-*.whl")
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--quiet",
                    "--target", str(site), str(wheel)], check=True, timeout=300)
    return tmp, site


@pytest.mark.packaging
def test_models_resolve_inside_the_installed_package(installed):
    tmp, site = installed
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    proc = subprocess.run([sys.executable, "-c", CHECK], cwd=tmp, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    site = site.resolve()
    assert out["prototypes"] > 20
    for key in ("module", "package_path", "models_dir", "resolved", "default_dictionary"):
        path = Path(out[key]).resolve()
        assert path.is_relative_to(site), f"{key} = {path} is not inside {site}"
    assert Path(out["resolved"]).is_file()
    assert out["bodies"] > 4
