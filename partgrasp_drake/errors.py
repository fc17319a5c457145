"""Exceptions raised on bad user input.

Every message names the file (or object) and the field at fault and says what
was expected, so that a user never has to read a traceback from inside numpy
or Drake to find out what is wrong with their input.
"""


class PartGraspError(ValueError):
    """Base class of this package's input errors."""


class DemoFileError(PartGraspError):
    """A demonstrations or objects file is malformed."""


class ConfigError(PartGraspError):
    """A configuration (ROIs, scene, planner) is malformed."""


class ModelError(PartGraspError):
    """An object model cannot be loaded or sampled."""


class DictionaryFileError(PartGraspError):
    """A part-dictionary file is missing, corrupt or of another format version."""
