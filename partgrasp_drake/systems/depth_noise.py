"""Seeded depth-image noise for the simulated cameras: ``DepthNoiseConfig`` and the
``DepthNoise`` system that ``perception.add_cameras`` puts between a camera's depth image
and its cloud conversion (per camera name, when its ``sigma`` or ``dropout`` is positive).
"""

# No ``from __future__ import annotations``: ``DepthNoiseConfig`` is loaded by
# ``pydrake.common.yaml.yaml_load_typed``, which needs its field types as real types.

from dataclasses import dataclass, replace

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem
from pydrake.systems.sensors import ImageDepth32F


@dataclass
class DepthNoiseConfig:
    """Per-pixel depth noise: Gaussian (``sigma``, metres) and dropout (``dropout``, a fraction
    of the pixels made invalid). The same ``seed`` gives the same noise on the same image."""

    sigma: float = 0.0
    dropout: float = 0.0
    seed: int = 0

    def validate(self, where: str) -> None:
        if not self.sigma >= 0:
            raise ValueError(f"{where}.sigma: expected >= 0 m, got {self.sigma}")
        if not 0 <= self.dropout < 1:
            raise ValueError(f"{where}.dropout: expected in [0, 1), got {self.dropout}")
        if not self.seed >= 0:  # numpy's generators take no negative seed
            raise ValueError(f"{where}.seed: expected >= 0, got {self.seed}")


def apply_depth_noise(depth: np.ndarray, config: DepthNoiseConfig) -> np.ndarray:
    """A noisy copy of a depth image (metres; inf/0 = no return). Deterministic in ``seed``."""
    rng = np.random.default_rng(config.seed)
    out = np.array(depth, dtype=np.float32, copy=True)
    valid = np.isfinite(out) & (out > 0)
    if config.sigma > 0:
        noise = rng.normal(0.0, config.sigma, size=out.shape).astype(np.float32)
        out[valid] += noise[valid]
    if config.dropout > 0:
        out[valid & (rng.uniform(size=out.shape) < config.dropout)] = np.inf
    return out


class DepthNoise(LeafSystem):
    """Adds seeded per-pixel Gaussian noise and dropout to a 32-bit depth image.

    .. pydrake_system::

        name: DepthNoise
        input_ports:
        - depth_image
        output_ports:
        - depth_image

    Dropped pixels become +inf ("no return"), as the camera reports them. The
    seed is a parameter of the context (``set_seed``), so one diagram serves
    trials with different noise.
    """

    def __init__(self, width: int, height: int, config: DepthNoiseConfig):
        super().__init__()
        config.validate("noise")
        self._config = config
        model = AbstractValue.Make(ImageDepth32F(width, height))
        self._in = self.DeclareAbstractInputPort("depth_image", model)
        self._seed = self.DeclareAbstractParameter(AbstractValue.Make(int(config.seed)))
        self.DeclareAbstractOutputPort("depth_image", lambda: model.Clone(), self._calc)

    def set_seed(self, context, seed: int) -> None:
        """Sets the noise seed in this system's ``context``."""
        context.get_mutable_abstract_parameter(self._seed).set_value(int(seed))

    def _calc(self, context, output):
        image = self._in.Eval(context)
        seed = context.get_abstract_parameter(self._seed).get_value()
        noisy = apply_depth_noise(image.data, replace(self._config, seed=seed))
        out = output.get_mutable_value()
        out.resize(image.width(), image.height())
        out.mutable_data[:] = noisy
