"""
A scripted pick-and-place controller for ``FetchPickAndPlaceFlat-v1``, the usual source of Fetch demonstrations.

It is an SB3 ``BasePolicy``, so the same recording code (imitation's rollout) runs it as it runs a trained expert.
Each step it reads the phase from the state (:func:`sb3_hgail.envs.fetch.pick_and_place_phase`): reach above the
object with the gripper open, descend to it, close the gripper, then carry the object to the goal.
"""

from __future__ import annotations

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy

from sb3_hgail.envs.fetch import GOAL_FROM_OBJECT, GRIPPER, OBJECT, PHASES, pick_and_place_phase

OPEN, CLOSED = 1.0, -1.0
# An action of 1 moves the gripper 5 cm: a gain of 10 moves it half the gap to its target each step.
GAIN = 10.0
HOVER = 0.05  # how far above the object the gripper first goes, so that it does not push it while reaching


def pick_and_place_action(observation: np.ndarray) -> np.ndarray:
    """The controller's action (dx, dy, dz, gripper) for one flat observation."""
    gripper, obj = observation[GRIPPER], observation[OBJECT]
    phase = PHASES[pick_and_place_phase(observation)]
    targets = {
        "reach": obj + np.array([0.0, 0.0, HOVER]),
        "descend": obj,
        "grasp": obj,
        "carry": obj + observation[GOAL_FROM_OBJECT],
    }
    move = np.clip(GAIN * (targets[phase] - gripper), -1.0, 1.0)
    if phase == "reach" and abs(obj[2] - gripper[2]) < HOVER / 2 and np.linalg.norm(obj[:2] - gripper[:2]) < HOVER:
        move = np.array([0.0, 0.0, 1.0])  # low beside the object (a missed grasp): rise before moving over it
    grip = OPEN if phase in ("reach", "descend") else CLOSED
    return np.append(move, grip).astype(np.float32)


class PickAndPlaceController(BasePolicy):
    """
    The scripted controller as an SB3 policy: deterministic, with no parameters to train.

    :param observation_space: the flat observation space of ``FetchPickAndPlaceFlat-v1``
    :param action_space: its action space, ``Box(-1, 1, (4,))``
    """

    def __init__(self, observation_space: spaces.Box, action_space: spaces.Box):
        if observation_space.shape != (28,) or action_space.shape != (4,):
            raise ValueError(
                "PickAndPlaceController acts on FetchPickAndPlaceFlat-v1 (observations (28,), actions (4,)), got "
                f"{observation_space} and {action_space}"
            )
        super().__init__(observation_space, action_space)

    def _predict(self, observation: th.Tensor, deterministic: bool = True) -> th.Tensor:
        actions = [pick_and_place_action(row) for row in observation.cpu().numpy().astype(np.float64)]
        return th.as_tensor(np.stack(actions), device=observation.device)
