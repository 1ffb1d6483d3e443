"""The compound tasks of the paper, registered with gymnasium when ``sb3_hgail`` is imported."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from sb3_hgail.envs.fetch import FlatGoalObservation, make_fetch_pick_and_place
from sb3_hgail.envs.toy_car import MountainToyCarEnv

TOY_CAR_MAX_STEPS = 400

# Compound task id -> its full-state twin, on which a stock expert can be trained.
FULL_STATE_TWINS = {
    "MountainToyCar-v1": "MountainToyCarFullState-v1",
    "MountainToyCarContinuous-v1": "MountainToyCarContinuousFullState-v1",
}


def position_only(observations: np.ndarray) -> np.ndarray:
    """
    Turn full-state toy-car observations ``(..., 2)`` (position, velocity) into position-only
    ones ``(..., 1)``, as the compound tasks observe them.
    """
    observations = np.asarray(observations)
    if observations.shape[-1] != 2:
        raise ValueError(f"expected full-state observations of shape (..., 2), got {observations.shape}")
    return observations[..., :1].copy()


def register_envs() -> None:
    for env_id, continuous, observe in [
        ("MountainToyCar-v1", False, "position"),
        ("MountainToyCarContinuous-v1", True, "position"),
        ("MountainToyCarFullState-v1", False, "full"),
        ("MountainToyCarContinuousFullState-v1", True, "full"),
    ]:
        if env_id not in gym.registry:
            gym.register(
                env_id,
                # Entry points as strings, so that the env spec serialises (Minari datasets store it as JSON).
                entry_point="sb3_hgail.envs.toy_car:MountainToyCarEnv",
                max_episode_steps=TOY_CAR_MAX_STEPS,
                kwargs={"continuous": continuous, "observe": observe},
            )
    if "FetchPickAndPlaceFlat-v1" not in gym.registry:
        gym.register(
            "FetchPickAndPlaceFlat-v1", entry_point="sb3_hgail.envs.fetch:make_fetch_pick_and_place", max_episode_steps=50
        )


__all__ = [
    "FULL_STATE_TWINS",
    "FlatGoalObservation",
    "MountainToyCarEnv",
    "make_fetch_pick_and_place",
    "position_only",
    "register_envs",
]
