"""Demonstrations as flat arrays of (state, action) pairs with their episode boundaries."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv


class ExpertData(NamedTuple):
    """Every step of every demonstration; ``episode_starts[i]`` is True where an episode begins."""

    observations: np.ndarray
    actions: np.ndarray
    episode_starts: np.ndarray


def env_id_of(env: Any) -> str | None:
    """The registered id of an env given as an id, an env or a VecEnv, or None if it has none."""
    if isinstance(env, str):
        return env
    if isinstance(env, VecEnv):
        spec = env.get_attr("spec", [0])[0]
    elif isinstance(env, gym.Env):
        spec = env.spec
    else:
        spec = None
    return None if spec is None else spec.id


def check_action_space(action_space: spaces.Space) -> None:
    """Q and D read actions one-hot (``Discrete`` from 0) or as floats (``Box``): refuse any other space."""
    if isinstance(action_space, spaces.Box) or (isinstance(action_space, spaces.Discrete) and action_space.start == 0):
        return
    raise ValueError(
        f"HierGAIL takes Discrete (starting at 0) or Box actions, got {action_space}: "
        "its posterior and discriminator have no encoding for other action spaces"
    )


def expert_data(
    demonstrations: Any, env_id: str | None, observation_space: spaces.Space, action_space: spaces.Space
) -> ExpertData:
    """
    Load and check ``demonstrations`` (a path, an env id, imitation trajectories, or None for the bundled
    demonstrations of ``env_id``) against the env's spaces, and flatten them.
    """
    from sb3_hgail.demos import load

    check_action_space(action_space)
    if demonstrations is None and env_id is None:
        raise ValueError("the env has no registered id, so there are no bundled demonstrations for it: pass demonstrations=")
    trajectories = load(demonstrations, env_id, observation_space=observation_space, action_space=action_space)
    observations = np.concatenate([np.asarray(t.obs)[:-1] for t in trajectories]).astype(np.float32)
    actions = np.concatenate([np.asarray(t.acts) for t in trajectories])
    starts = np.concatenate([np.arange(len(t.acts)) == 0 for t in trajectories])
    if isinstance(action_space, spaces.Discrete):
        actions = actions.astype(np.int64).reshape(-1)
    else:
        actions = actions.astype(np.float32).reshape(len(actions), -1)
    return ExpertData(observations.reshape(len(observations), -1), actions, starts)


def demonstrations_source(demonstrations: Any, env_id: str | None) -> str | None:
    """
    Where ``demonstrations`` can be read again from: an absolute path, or an env id (``None`` given: the bundled
    demonstrations of ``env_id``); ``None`` for trajectories in memory.
    """
    if demonstrations is None:
        return env_id
    if isinstance(demonstrations, str | os.PathLike):
        path = Path(demonstrations)
        return str(path.resolve()) if path.exists() else str(demonstrations)
    return None


def reread_expert_data(source: str, observation_space: spaces.Space, action_space: spaces.Space) -> ExpertData:
    """:func:`expert_data` of a model saved without its demonstrations, from the ``source`` it keeps instead."""
    try:
        return expert_data(source, None, observation_space, action_space)
    except (FileNotFoundError, ValueError) as error:
        raise type(error)(
            f"this model was saved without its demonstrations (save_demonstrations=False) and reads them again from "
            f"{source!r}, which failed: {error}"
        ) from error
