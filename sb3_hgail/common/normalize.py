"""Standardising states with the demonstrations' statistics, fixed for a whole run and kept with the model."""

from __future__ import annotations

import numpy as np

# A floor on each dimension's std: a dimension that barely moves in the demonstrations (a velocity of the object
# at rest) would otherwise turn the agent's small deviations into huge inputs. Values are clipped as VecNormalize does.
MIN_STD = 1e-3
CLIP = 10.0


class StateNormalizer:
    """
    ``(s - mean) / max(std, MIN_STD)``, clipped to ``[-CLIP, CLIP]``, with the mean and std of the demonstration
    states. Unlike ``VecNormalize`` its statistics do not drift with the agent's data, so the pre-trained policy, D,
    Q and T keep reading states on the same scale, and a saved model acts on raw env observations by itself.

    :param mean: the per-dimension mean of the states
    :param std: the per-dimension std of the states (floored at ``MIN_STD``)
    """

    def __init__(self, mean: np.ndarray, std: np.ndarray):
        self.mean = np.asarray(mean, dtype=np.float32)
        self.std = np.maximum(np.asarray(std, dtype=np.float32), MIN_STD)

    @classmethod
    def from_states(cls, states: np.ndarray) -> StateNormalizer:
        states = np.asarray(states, dtype=np.float64)
        return cls(states.mean(axis=0), states.std(axis=0))

    def __call__(self, states: np.ndarray) -> np.ndarray:
        return np.clip((np.asarray(states, dtype=np.float32) - self.mean) / self.std, -CLIP, CLIP)
