"""The Drake side of ``objects.load_object``: parse an object model and refuse what it cannot be.

``parse_model(path)`` resolves the path, parses the file with Drake's ``Parser`` and
refuses, with a one-line ``ModelError`` naming the file, a model that is not one body:
several links not welded or jointed to one another are several free bodies in the
simulation, and only the first would be placed on the table, so
``load_object`` (which every command goes through) refuses them.

Loaded models are remembered per process by file (path, modification time and size of
the model file and of every mesh it names): a loader that checks each model of an
objects or demonstrations file at load time costs nothing more when the model is
loaded again to be used.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ModelError
from .models import resolve_uri

#: Free bodies named in a message, at most.
_NAMED = 6
_CACHE_SIZE = 512
_LOADED: dict = {}


def parse_model(path) -> tuple[Path, object, object, list]:
    """``(file, plant, scene_graph, model instances)`` of the model at ``path`` (a file path or
    a ``package://partgrasp_drake/...`` URI), finalized; ``ModelError`` if it cannot be
    parsed or holds more than one free body."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    from .models import add_package

    try:
        file = resolve_uri(path)
    except FileNotFoundError as e:
        raise ModelError(str(e)) from None
    if not file.is_file():
        raise ModelError(f"{path}: model file not found")
    if file.suffix.lower() not in (".sdf", ".urdf"):
        raise ModelError(f"{path}: expected an SDFormat (.sdf) or URDF (.urdf) file")
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    parser = Parser(plant)
    add_package(parser)
    parser.SetAutoRenaming(True)
    try:
        instances = parser.AddModels(str(file))
        plant.Finalize()
    except (RuntimeError, ValueError, SystemExit) as e:  # Drake's checks may raise SystemExit
        raise ModelError(f"{path}: Drake could not parse the model: "
                         f"{_one_line(str(e))}") from None
    check_one_body(plant, path)
    return file, plant, scene_graph, instances


def check_one_body(plant, path) -> None:
    """Refuses a finalized plant with more than one free (floating) body."""
    free = sorted(plant.GetFloatingBaseBodies())
    if len(free) > 1:
        named = [repr(plant.get_body(i).name()) for i in free[:_NAMED]]
        more = f" and {len(free) - _NAMED} more" if len(free) > _NAMED else ""
        raise ModelError(f"{path}: {len(free)} bodies not joined to each other "
                         f"({', '.join(named)}{more}); expected one rigid object: weld or "
                         "joint its links to one another, or put all of its geometry in one link")


def _one_line(text: str) -> str:
    line = " ".join(text.split())
    return line if len(line) <= 300 else line[:297] + "..."


def resolve_file(path) -> Path:
    """The model file of ``path`` (a path or our ``package://`` URI), unchecked."""
    try:
        return resolve_uri(path)
    except FileNotFoundError:
        return Path(str(path))


# --- remembered models --------------------------------------------------------------------------

def file_key(path) -> tuple:
    p = Path(path)
    try:
        st = p.stat()
    except OSError:
        return (str(p), None, None)
    return (str(p.resolve()), st.st_mtime_ns, st.st_size)


def remembered(file: Path):
    """The (shapes, name) loaded from ``file`` if neither it nor a mesh it names changed."""
    entry = _LOADED.get(file_key(file))
    if entry is None:
        return None
    meshes, shapes, name = entry
    if any(file_key(m) != key for m, key in meshes):
        return None
    return shapes, name


def remember(file: Path, meshes, shapes, name: str) -> None:
    if len(_LOADED) >= _CACHE_SIZE:
        _LOADED.clear()
    _LOADED[file_key(file)] = (tuple((m, file_key(m)) for m in meshes), tuple(shapes), name)
