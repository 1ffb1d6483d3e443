import gymnasium as gym
import numpy as np
import pytest
import torch as th
from imitation.data.types import TrajectoryWithRew

import sb3_hgail  # noqa: F401  (registers the environments)

th.set_num_threads(1)

LEFT, RIGHT = -1.0, 1.0


def two_phase_push(position: float, phase: float) -> float:
    """
    The two-sub-task rule that solves MountainToyCar: push left until x < -0.7, then push right until
    x > -0.025, and repeat. Returns the next phase (-1 pushing left, +1 pushing right).
    """
    if phase <= 0:
        return RIGHT if position < -0.7 else LEFT
    return LEFT if position > -0.025 else RIGHT


def rule_demonstrations(env_id: str, n_episodes: int, seed: int = 0) -> list[TrajectoryWithRew]:
    """Demonstrations of the two-phase rule, with the true phase in each step's info."""
    env = gym.make(env_id)
    continuous = env.unwrapped.continuous
    trajectories = []
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=seed + episode)
        observations, actions, rewards, infos = [obs], [], [], []
        phase, done = LEFT, False
        while not done:
            phase = two_phase_push(float(obs[0]), phase)
            action = np.array([phase], dtype=np.float32) if continuous else int(phase + 1)
            obs, reward, terminated, truncated, _info = env.step(action)
            observations.append(obs)
            actions.append(action)
            rewards.append(reward)
            infos.append({"phase": phase})
            done = terminated or truncated
        trajectories.append(
            TrajectoryWithRew(
                obs=np.array(observations),
                acts=np.array(actions),
                infos=np.array(infos),
                terminal=True,
                rews=np.array(rewards, dtype=np.float32),
            )
        )
    return trajectories


@pytest.fixture(scope="session")
def toy_car_demos():
    return rule_demonstrations("MountainToyCar-v1", 8)


@pytest.fixture(scope="session")
def toy_car_continuous_demos():
    return rule_demonstrations("MountainToyCarContinuous-v1", 8)


def pytest_collection_modifyitems(config, items):
    """Run the wheel test (minutes, mostly pip) first, so that under ``pytest -n 2`` the other worker runs the rest."""
    items.sort(key=lambda item: item.get_closest_marker("wheel") is None)
