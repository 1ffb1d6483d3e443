"""FetchPickAndPlace as in the paper: dense reward, one flat observation, success at 0.1 (and 0.05)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

PAPER_THRESHOLD = 0.1
STANDARD_THRESHOLD = 0.05

# The sub-tasks of pick-and-place, as a scripted controller runs them; ``info["phase"]`` is an index into this.
PHASES = ("reach", "descend", "grasp", "carry")
# Where the flat observation keeps what the phases are read from (gymnasium-robotics' Fetch layout).
GRIPPER, OBJECT, OBJECT_FROM_GRIPPER, FINGERS, GOAL_FROM_OBJECT = (
    slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 11), slice(25, 28)
)  # fmt: skip
# The cube is 5 cm wide: fingers closed on it are 2 to 7 cm apart in all, and fully closed ones hold nothing.
HELD_WIDTH = (0.02, 0.07)
HELD_DISTANCE = 0.02
ALIGNED_XY = 0.01
ABOVE_Z = 0.01


def pick_and_place_phase(observation: np.ndarray) -> int:
    """
    The sub-task of a flat pick-and-place observation, read from the state alone: ``carry`` while the object is
    held between the fingers, else ``reach`` until the gripper is over it, ``descend`` while above it, ``grasp`` at it.
    """
    object_from_gripper = observation[OBJECT_FROM_GRIPPER]
    width = float(np.sum(observation[FINGERS]))
    if np.linalg.norm(object_from_gripper) < HELD_DISTANCE and HELD_WIDTH[0] < width < HELD_WIDTH[1]:
        return PHASES.index("carry")
    if np.linalg.norm(object_from_gripper[:2]) > ALIGNED_XY:
        return PHASES.index("reach")
    if object_from_gripper[2] < -ABOVE_Z:
        return PHASES.index("descend")
    return PHASES.index("grasp")


class FlatGoalObservation(gym.Env):
    """
    Turns a goal-conditioned Fetch env into a flat one, as the paper uses it.

    It holds the goal env rather than wrapping it: the flat env is no longer a ``GoalEnv`` (its
    reward cannot be recomputed from goals in the observation), and checkers must not take it for one.

    The observation is ``observation`` followed by ``desired_goal - achieved_goal``.
    ``info["is_success"]`` is the paper's outcome (object-goal distance below ``threshold``) and
    ``info["is_success_standard"]`` the standard one of gymnasium-robotics (below 0.05). ``info["phase"]`` is the
    true sub-task (:data:`PHASES`, read by :func:`pick_and_place_phase`) of the state the action was taken in, for
    scoring a learned segmentation; nothing that learns reads it.

    :param env: a gymnasium-robotics ``GoalEnv`` with a ``Dict`` observation
    :param threshold: the object-goal distance below which an episode counts as a success
    """

    def __init__(self, env: gym.Env, threshold: float = PAPER_THRESHOLD):
        if not isinstance(env.observation_space, spaces.Dict) or "desired_goal" not in env.observation_space.spaces:
            raise ValueError(f"FlatGoalObservation needs a goal-conditioned env, got {env.observation_space}")
        size = env.observation_space["observation"].shape[0] + env.observation_space["desired_goal"].shape[0]
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(size,), dtype=np.float64)
        self.action_space = env.action_space
        self.threshold = threshold
        self.goal_env = env
        self.metadata = env.metadata
        self.render_mode = env.render_mode

    def _flatten(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        return np.concatenate([obs["observation"], obs["desired_goal"] - obs["achieved_goal"]])

    def _outcome(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> dict[str, Any]:
        distance = float(np.linalg.norm(obs["desired_goal"] - obs["achieved_goal"]))
        info = dict(info)
        info["phase"] = self._phase
        info["goal_distance"] = distance
        info["is_success"] = distance < self.threshold
        info["is_success_standard"] = distance < STANDARD_THRESHOLD
        return info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        obs, info = self.goal_env.reset(seed=seed, options=options)
        flat = self._flatten(obs)
        self._phase = pick_and_place_phase(flat)
        return flat, self._outcome(obs, info)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.goal_env.step(action)
        info = self._outcome(obs, info)  # the phase of the state the action was taken in
        flat = self._flatten(obs)
        self._phase = pick_and_place_phase(flat)
        return flat, float(reward), terminated, truncated, info

    def render(self):
        return self.goal_env.render()

    def close(self):
        self.goal_env.close()


def make_fetch_pick_and_place(threshold: float = PAPER_THRESHOLD, **kwargs: Any) -> gym.Env:
    """``FetchPickAndPlaceDense-v4`` of gymnasium-robotics, flattened, with the paper's success threshold."""
    import gymnasium_robotics

    gym.register_envs(gymnasium_robotics)
    return FlatGoalObservation(gym.make("FetchPickAndPlaceDense-v4", **kwargs).unwrapped, threshold=threshold)


def goal_observation(flat: np.ndarray) -> dict[str, np.ndarray]:
    """
    The goal env's ``Dict`` observation rebuilt from flat ones ``(..., 28)``: the achieved goal is the object's
    position, so nothing is lost in flattening, and an expert trained on the goal env (with HER) can act on them.
    """
    flat = np.asarray(flat)
    achieved = flat[..., OBJECT]
    return {
        "observation": flat[..., :25].copy(),
        "achieved_goal": achieved.copy(),
        "desired_goal": achieved + flat[..., GOAL_FROM_OBJECT],
    }
