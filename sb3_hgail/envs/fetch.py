"""FetchPickAndPlace as in the paper: dense reward, one flat observation, success at 0.1 (and 0.05)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

PAPER_THRESHOLD = 0.1
STANDARD_THRESHOLD = 0.05


class FlatGoalObservation(gym.Env):
    """
    Turns a goal-conditioned Fetch env into a flat one, as the paper uses it.

    It holds the goal env rather than wrapping it: the flat env is no longer a ``GoalEnv`` (its
    reward cannot be recomputed from goals in the observation), and checkers must not take it for one.

    The observation is ``observation`` followed by ``desired_goal - achieved_goal``.
    ``info["is_success"]`` is the paper's outcome (object-goal distance below ``threshold``) and
    ``info["is_success_standard"]`` the standard one of gymnasium-robotics (below 0.05).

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
        info["goal_distance"] = distance
        info["is_success"] = distance < self.threshold
        info["is_success_standard"] = distance < STANDARD_THRESHOLD
        return info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        obs, info = self.goal_env.reset(seed=seed, options=options)
        return self._flatten(obs), self._outcome(obs, info)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.goal_env.step(action)
        return self._flatten(obs), float(reward), terminated, truncated, self._outcome(obs, info)

    def render(self):
        return self.goal_env.render()

    def close(self):
        self.goal_env.close()


def make_fetch_pick_and_place(threshold: float = PAPER_THRESHOLD, **kwargs: Any) -> gym.Env:
    """``FetchPickAndPlaceDense-v4`` of gymnasium-robotics, flattened, with the paper's success threshold."""
    import gymnasium_robotics

    gym.register_envs(gymnasium_robotics)
    return FlatGoalObservation(gym.make("FetchPickAndPlaceDense-v4", **kwargs).unwrapped, threshold=threshold)
