"""MountainToyCar: gymnasium's MountainCar made a compound task by observing the position alone.

With the velocity hidden, the same position calls for pushing left (building momentum) or pushing
right (climbing), depending on the current sub-task. The dynamics and constants are gymnasium's
MountainCar-v0 (discrete) and MountainCarContinuous-v0 (continuous), step for step.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.classic_control.utils import maybe_parse_reset_bounds

OBSERVATIONS = ("position", "full")


class MountainToyCarEnv(gym.Env[np.ndarray, np.ndarray | int]):
    """
    The mountain car of gymnasium, observed by position only (or, for training experts, in full).

    Each ``info`` carries ``is_success`` (the goal was reached on this step), ``position``,
    ``velocity`` and ``pushing_right``: the true sub-task, the sign of the hidden velocity. An episode starts at
    rest, at a position drawn uniformly from [-0.6, -0.4]; ``reset(options={"low": x, "high": y})`` narrows that
    range, as in gymnasium's MountainCar.

    :param continuous: ``Box(-1, 1, (1,))`` actions as MountainCarContinuous-v0, else ``Discrete(3)``
    :param observe: ``"position"`` (observation ``(x,)``, the compound task) or ``"full"``
        (observation ``(x, v)``, the full-state twin on which stock experts are trained)
    :param render_mode: ``None`` or ``"rgb_array"``
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    min_position = -1.2
    max_position = 0.6
    max_speed = 0.07
    gravity = 0.0025

    def __init__(self, continuous: bool = False, observe: str = "position", render_mode: str | None = None):
        if observe not in OBSERVATIONS:
            raise ValueError(f"observe={observe!r} is not a MountainToyCar variant; expected one of {OBSERVATIONS}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not supported; expected None or 'rgb_array'")
        self.continuous = continuous
        self.observe = observe
        self.render_mode = render_mode
        if continuous:
            self.force, self.goal_position = 0.0015, 0.45
            self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        else:
            self.force, self.goal_position = 0.001, 0.5
            self.action_space = spaces.Discrete(3)
        low = np.array([self.min_position, -self.max_speed], dtype=np.float32)
        high = np.array([self.max_position, self.max_speed], dtype=np.float32)
        n = 1 if observe == "position" else 2
        self.observation_space = spaces.Box(low[:n], high[:n], dtype=np.float32)
        self.state = np.zeros(2)

    def _push(self, action: np.ndarray | int) -> float:
        """The force of ``action`` in units of ``self.force``, or a clear error if it is not in the action space."""
        if self.continuous:
            a = np.asarray(action, dtype=np.float64).reshape(-1)
            if a.shape != (1,) or not np.isfinite(a).all() or abs(a[0]) > 1.0 + 1e-6:
                raise ValueError(f"action {action!r} is outside the action space {self.action_space}")
            return float(np.clip(a[0], -1.0, 1.0))
        if not self.action_space.contains(np.int64(action) if np.ndim(action) == 0 else action):
            raise ValueError(f"action {action!r} is outside the action space {self.action_space}")
        return float(int(action) - 1)

    def _obs(self) -> np.ndarray:
        return np.array(self.state[: self.observation_space.shape[0]], dtype=np.float32)

    def _info(self, success: bool) -> dict[str, Any]:
        x, v = self.state
        return {"is_success": success, "position": float(x), "velocity": float(v), "pushing_right": bool(v >= 0)}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        # As gymnasium's MountainCar: options={"low": x, "high": y} narrows the start position's range.
        low, high = maybe_parse_reset_bounds(options, -0.6, -0.4)
        self.state = np.array([self.np_random.uniform(low=low, high=high), 0.0])
        return self._obs(), self._info(False)

    def step(self, action: np.ndarray | int):
        push = self._push(action)
        position, velocity = float(self.state[0]), float(self.state[1])
        velocity += push * self.force - self.gravity * math.cos(3 * position)
        velocity = min(max(velocity, -self.max_speed), self.max_speed)
        position += velocity
        position = min(max(position, self.min_position), self.max_position)
        if position == self.min_position and velocity < 0:
            velocity = 0.0
        terminated = bool(position >= self.goal_position and velocity >= 0)
        self.state = np.array([position, velocity])
        if self.continuous:
            reward = (100.0 if terminated else 0.0) - 0.1 * push**2
        else:
            reward = -1.0
        return self._obs(), reward, terminated, False, self._info(terminated)

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        return draw_mountain(float(self.state[0]), self.goal_position)


def _height(x: np.ndarray | float) -> np.ndarray | float:
    return np.sin(3 * x) * 0.45 + 0.55


def draw_mountain(position: float, goal_position: float, width: int = 600, height: int = 400) -> np.ndarray:
    """An RGB picture of the track, the flag and the car, drawn with numpy alone (no display needed)."""
    image = np.full((height, width, 3), 255, dtype=np.uint8)
    lo, hi = MountainToyCarEnv.min_position, MountainToyCarEnv.max_position
    scale = width / (hi - lo)

    def to_pixel(x: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        col = np.clip(((np.asarray(x) - lo) * scale).astype(int), 0, width - 1)
        row = np.clip((height - 1 - _height(np.asarray(x)) * scale).astype(int), 0, height - 1)
        return row, col

    xs = np.linspace(lo, hi, 4 * width)
    rows, cols = to_pixel(xs)
    for dr in range(-1, 2):
        image[np.clip(rows + dr, 0, height - 1), cols] = (0, 0, 0)
    flag_row, flag_col = to_pixel(goal_position)
    image[max(0, int(flag_row) - 40) : int(flag_row), int(flag_col) : int(flag_col) + 2] = (0, 0, 0)
    image[max(0, int(flag_row) - 40) : max(0, int(flag_row) - 28), int(flag_col) : int(flag_col) + 20] = (204, 204, 0)
    car_row, car_col = to_pixel(position)
    yy, xx = np.ogrid[:height, :width]
    car = (yy - (int(car_row) - 10)) ** 2 + (xx - int(car_col)) ** 2 <= 12**2
    image[car] = (200, 40, 40)
    return image
