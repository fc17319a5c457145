"""Where our Drake models are, and how to make ``package://partgrasp_drake/...`` resolve.

The models ship inside the installed package (``partgrasp_drake/_models``);
in a source checkout or an editable install they are read from the top-level
``models/`` folder. Nothing is fetched from the internet.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

PACKAGE_NAME = "partgrasp_drake"
PACKAGE_PREFIX = f"package://{PACKAGE_NAME}/"


def models_dir() -> Path:
    """The folder holding ``package.xml`` and the model files."""
    here = Path(__file__).resolve().parents[1]  # the package folder
    for candidate in (here / "_models", here.parent / "models"):
        if (candidate / "package.xml").is_file():
            return candidate
    raise FileNotFoundError(
        f"partgrasp_drake models not found (looked in {here / '_models'} and "
        f"{here.parent / 'models'}); the installation is incomplete")


def package_xml() -> Path:
    return models_dir() / "package.xml"


def add_package(parser_or_package_map) -> None:
    """Registers our models with a Drake ``Parser`` (or a ``PackageMap``).

    Afterwards ``package://partgrasp_drake/gripper/wsg50_style.sdf`` and the
    like resolve. Calling it twice is harmless.
    """
    package_map = (parser_or_package_map.package_map()
                   if hasattr(parser_or_package_map, "package_map") else parser_or_package_map)
    if package_map.Contains(PACKAGE_NAME):
        return
    package_map.AddPackageXml(str(package_xml()))


def resolve_uri(uri: str | Path, base_dir: Path | None = None) -> Path:
    """A file path for ``package://partgrasp_drake/...``, an absolute path, or a
    path relative to ``base_dir`` (the folder of the file that mentions it)."""
    s = str(uri)
    if s.startswith(PACKAGE_PREFIX):
        return models_dir() / s[len(PACKAGE_PREFIX):]
    if s.startswith("package://"):
        raise FileNotFoundError(
            f"{s}: only package://{PACKAGE_NAME}/ URIs can be resolved offline")
    p = Path(s).expanduser()
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    return p


def add_static_model(parser, url: str, X_WM, name: str = "static_model") -> list:
    """Adds the model at ``url`` (SDF/URDF URL or path) welded to the world with its model
    frame at ``X_WM`` (4x4); returns its model instances (one: named ``name``).

    A static model is welded to the world where its own file puts it, so it is
    merged into a static wrapper model that includes it at ``X_WM``. A planner can
    load the scene's ``static_models`` the same way.
    """
    from pydrake.math import RollPitchYaw, RotationMatrix

    from ..errors import ModelError

    try:
        file = url if str(url).startswith("package://") else str(resolve_uri(url).resolve())
    except FileNotFoundError as e:
        raise ModelError(str(e)) from None
    X = np.asarray(X_WM, float)
    rpy = RollPitchYaw(RotationMatrix(X[:3, :3])).vector()
    pose = " ".join(f"{v:.17g}" for v in (*X[:3, 3], *rpy))
    sdf = (f'<?xml version="1.0"?><sdf version="1.9"><model name="{name}"><static>true</static>'
           f'<include merge="true"><uri>{file}</uri><pose>{pose}</pose></include>'
           f'</model></sdf>')
    try:
        return list(parser.AddModelsFromString(sdf, "sdf"))
    except (RuntimeError, ValueError, SystemExit) as e:  # Drake may raise SystemExit
        raise ModelError(f"{url}: Drake could not parse the model: {e}") from None


GRIPPER_URI = PACKAGE_PREFIX + "gripper/wsg50_style.sdf"
TABLE_URI = PACKAGE_PREFIX + "scene/table.sdf"
#: The table's hydroelastic modulus by default (Pa; ``systems.table_contact``): a hard
#: top; a face resting on it sinks under 0.1 mm, our objects' 3 mm sphere feet 0.3 mm
#: (median; 1.1 mm at most for 1.5 kg). 1e7 Pa let the feet sink their whole 1.5 mm.
TABLE_MODULUS = 1e9
ARM_URI = PACKAGE_PREFIX + "arm/iiwa14_style.sdf"
