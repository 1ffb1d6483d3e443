"""Loading demonstrations (bundled, from a folder, or in memory) and checking them against an env's spaces."""

from __future__ import annotations

import dataclasses
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from imitation.data import serialize
from imitation.data.types import Trajectory, TrajectoryWithRew

from sb3_hgail.demos.minari_io import from_minari, is_local_dataset_id, is_minari_dataset, load_local_dataset
from sb3_hgail.paths import data_path

# The env ids whose demonstrations ship in the repository's demos/ folder.
BUNDLED_ENV_IDS = (
    "MountainToyCar-v1",
    "MountainToyCarContinuous-v1",
    "FetchPickAndPlaceFlat-v1",
    "HalfCheetah-v5",
    "Hopper-v5",
    "Walker2d-v5",
)
DEMOS_ENV_VAR = "SB3_HGAIL_DEMOS"
# The action spaces whose demonstrations the loader can check value by value.
CHECKED_ACTION_SPACES = (spaces.Discrete, spaces.Box, spaces.MultiDiscrete, spaces.MultiBinary)

logger = logging.getLogger(__name__)


def bundled_demos_root() -> Path:
    """
    The folder of bundled demonstrations: ``$SB3_HGAIL_DEMOS`` if set, else ``demos/`` at the repository root
    (a checkout or an editable install), or its copy inside the package (an install from a wheel).
    """
    override = os.environ.get(DEMOS_ENV_VAR)
    return Path(override) if override else data_path("demos")


def bundled_demos_path(env_id: str) -> Path:
    """The folder that holds (or would hold) the bundled demonstrations of ``env_id``."""
    return bundled_demos_root() / env_id.replace("/", "_")


def available_bundled_env_ids() -> list[str]:
    """The env ids that have a demonstration folder in the bundled folder now."""
    root = bundled_demos_root()
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if p.is_dir() and (root / f"{p.name}.manifest.json").is_file())


def load(
    source: str | os.PathLike | Sequence[Trajectory] | Any | None = None,
    env_id: str | None = None,
    *,
    observation_space: spaces.Space | None = None,
    action_space: spaces.Space | None = None,
) -> list[Trajectory]:
    """
    Load demonstrations and check them against an env's spaces, so that bad data fails here and not inside training.

    Files saved with rewards (all bundled ones) give ``TrajectoryWithRew``; trajectories given in memory are
    returned as they are, but for ``Box`` actions outside the bounds: those are clipped to them, in a copy, with a
    logged warning, as SB3 clips an agent's actions before the env sees them.

    :param source: ``None`` or an env id (the bundled demonstrations of that env), a folder saved with
        ``imitation.data.serialize.save``, a sequence of imitation ``Trajectory`` objects, or a Minari dataset:
        a ``minari.MinariDataset`` or the id of one in Minari's local folder (see :mod:`sb3_hgail.demos.minari_io`)
    :param env_id: the env the demonstrations are for; its spaces are checked unless given below.
        Defaults to ``source`` when that is an env id.
    :param observation_space: the observation space to check against (overrides ``env_id``'s)
    :param action_space: the action space to check against (overrides ``env_id``'s)
    :raises FileNotFoundError: if a path does not exist
    :raises ValueError: on anything else that is wrong, naming the source and what was expected and found
    """
    if source is None or (isinstance(source, str) and _is_env_id(source)):
        source_env_id = source or env_id
        if source_env_id is None:
            raise ValueError(
                "load() needs demonstrations: pass a path, an env id with bundled demonstrations, or trajectories"
            )
        env_id = env_id or source_env_id
        trajectories, where = _read_bundled(source_env_id)
    elif (dataset := _minari_dataset(source)) is not None:
        trajectories, where = from_minari(dataset), f"Minari dataset {dataset.id}"
        # Without an env, the spaces the dataset records are the ones to check against.
        observation_space = observation_space or (None if env_id else dataset.observation_space)
        action_space = action_space or (None if env_id else dataset.action_space)
    elif isinstance(source, str | os.PathLike):
        trajectories, where = _read_folder(Path(source)), f"the demonstrations in {source}"
    elif isinstance(source, Sequence):
        trajectories, where = list(source), "the given list"
    else:
        raise ValueError(
            f"cannot load demonstrations from a {type(source).__name__}; "
            "pass a path, an env id, trajectories or a Minari dataset"
        )
    if env_id is not None and (observation_space is None or action_space is None):
        env = gym.make(env_id)
        observation_space = env.observation_space if observation_space is None else observation_space
        action_space = env.action_space if action_space is None else action_space
        env.close()
    expects = f"env {env_id}" if env_id else "the given space"
    if not trajectories:
        raise ValueError(f"no trajectories in {where}")
    for index, trajectory in enumerate(trajectories):
        check_trajectory(trajectory, f"trajectory {index} of {where}", observation_space, action_space, expects)
    if isinstance(action_space, spaces.Box):
        trajectories = [clip_actions(t, f"trajectory {i} of {where}", action_space) for i, t in enumerate(trajectories)]
    return trajectories


def clip_actions(trajectory: Trajectory, label: str, action_space: spaces.Box) -> Trajectory:
    """
    ``trajectory`` with its actions clipped to the bounds of ``action_space`` (a copy, if any lay outside them).

    HierGAIL's discriminator compares expert actions with the agent's as the env received them, clipped by SB3;
    an expert action beyond the bounds would tell the two apart by a value no agent can produce.
    """
    acts = np.asarray(trajectory.acts)
    clipped = np.clip(acts, action_space.low, action_space.high).astype(acts.dtype)
    outside = (clipped != acts).reshape(len(acts), -1).any(axis=1)
    if not outside.any():
        return trajectory
    logger.warning(
        "%s has %d of %d actions outside %s, by up to %.3g: clipped to the bounds",
        label,
        int(outside.sum()),
        len(acts),
        action_space,
        float(np.abs(acts - clipped).max()),
    )
    return dataclasses.replace(trajectory, acts=clipped)


def _minari_dataset(source: Any) -> Any:
    """``source`` as a Minari dataset: itself if it is one, the local dataset it names, else ``None``."""
    if is_minari_dataset(source):
        return source
    if isinstance(source, str) and not os.path.exists(source) and is_local_dataset_id(source):
        return load_local_dataset(source)
    return None


def _is_env_id(source: str) -> bool:
    """A string names an env (not a path) if it is a registered env id and no file or folder of that name exists."""
    return not os.path.exists(source) and (source in gym.registry or source in BUNDLED_ENV_IDS)


def _read_bundled(env_id: str) -> tuple[list[Trajectory], str]:
    path = bundled_demos_path(env_id)
    if not path.exists():
        available = available_bundled_env_ids()
        if env_id in BUNDLED_ENV_IDS:
            raise FileNotFoundError(
                f"the bundled demonstrations of {env_id} are missing from {path}; make them with "
                f"`python -m sb3_hgail.demos --env {env_id}` or set ${DEMOS_ENV_VAR} to the folder that holds them"
            )
        raise ValueError(
            f"no bundled demonstrations for {env_id}: bundled demonstrations exist for {available or 'no env'} "
            f"(in {bundled_demos_root()}); pass a path to your own demonstrations, e.g. made with "
            f"`python -m sb3_hgail.demos --env {env_id} --out DIR`"
        )
    return _read_folder(path), f"the demonstrations in {path}"


def _read_folder(path: Path) -> list[Trajectory]:
    """Read what ``imitation.data.serialize.save`` wrote, materialised as plain arrays, with errors that name ``path``."""
    if not path.exists():
        # A bare name is more likely a mistyped env id than a missing folder.
        hint = " (nor a local Minari dataset id)" if len(path.parts) > 1 else " (nor a registered env id)"
        raise FileNotFoundError(f"no demonstrations at {path}: no such file or folder{hint}")
    if path.is_file() and path.stat().st_size == 0:
        raise ValueError(
            f"demonstrations in {path}: the file is empty; expected a folder saved by imitation.data.serialize.save"
        )
    if path.is_dir() and not any(path.iterdir()):
        raise ValueError(f"demonstrations in {path}: the folder is empty; expected one saved by imitation.data.serialize.save")
    try:
        # A dataset of no trajectories is saved without data files and cannot be read back; report it as empty instead.
        if path.is_dir() and (path / "dataset_info.json").is_file() and not any(path.glob("*.arrow")):
            return []
        stored = serialize.load(path)
        # The dataset gives nested lists back as float64; restore the dtypes it stored.
        dtypes = _stored_dtypes(stored.dataset.features) if hasattr(stored, "dataset") else {}
        trajectories = []
        for index in range(len(stored)):
            trajectory = stored[index]
            arrays = {key: np.asarray(getattr(trajectory, key), dtype=dtype) for key, dtype in dtypes.items()}
            infos = None if trajectory.infos is None else np.array(list(trajectory.infos), dtype=object)
            trajectories.append(dataclasses.replace(trajectory, infos=infos, **arrays))
    except Exception as error:
        raise ValueError(
            f"demonstrations in {path} cannot be read as imitation trajectories "
            f"(expected a folder saved by imitation.data.serialize.save): {type(error).__name__}: {error}"
        ) from error
    return trajectories


def _stored_dtypes(features: dict) -> dict[str, np.dtype]:
    """The numpy dtype of the numeric columns of a trajectory dataset, from its (nested) features."""
    dtypes = {}
    for key in ("obs", "acts", "rews"):
        if key not in features:
            continue
        feature = features[key]
        while hasattr(feature, "feature"):
            feature = feature.feature
        if getattr(feature, "dtype", None) not in (None, "string"):
            dtypes[key] = np.dtype(feature.dtype)
    return dtypes


def check_trajectory(
    trajectory: Trajectory,
    label: str,
    observation_space: spaces.Space | None,
    action_space: spaces.Space | None,
    expects: str = "the env",
) -> None:
    """
    Raise a ValueError naming ``label`` if ``trajectory`` does not fit the spaces or holds NaN or infinite values.

    :param trajectory: the trajectory to check
    :param label: how the error names it, e.g. ``"trajectory 3 of the given list"``
    :param observation_space: the expected observation space, or ``None`` to skip the check
    :param action_space: the expected action space, or ``None`` to skip the check
    :param expects: who expects the spaces, e.g. ``"env MountainToyCar-v1"``
    """
    if not isinstance(trajectory, Trajectory):
        raise ValueError(f"{label} is a {type(trajectory).__name__}, expected an imitation.data.types.Trajectory")
    obs, acts = trajectory.obs, np.asarray(trajectory.acts)
    if not isinstance(obs, np.ndarray):
        raise ValueError(f"{label} has observations of type {type(obs).__name__}, expected a numpy array")
    if len(obs) != len(acts) + 1:
        raise ValueError(f"{label} has {len(obs)} observations for {len(acts)} actions, expected one more observation")
    if observation_space is not None and obs.shape[1:] != observation_space.shape:
        raise ValueError(f"{label} has observations of shape {obs.shape[1:]}, {expects} expects {observation_space.shape}")
    if action_space is not None:
        _check_actions(acts, label, action_space, expects)
    arrays = {"observations": obs, "actions": acts}
    if isinstance(trajectory, TrajectoryWithRew):
        arrays["rewards"] = np.asarray(trajectory.rews)
    for name, array in arrays.items():
        if not (np.issubdtype(array.dtype, np.number) or array.dtype == np.bool_):
            raise ValueError(f"{label} has {name} of dtype {array.dtype}, expected numbers")
        bad = ~np.isfinite(array)
        if bad.any():
            step = int(np.argwhere(bad)[0][0])
            raise ValueError(f"{label} has NaN or infinite {name} (first at step {step})")


def _check_actions(acts: np.ndarray, label: str, action_space: spaces.Space, expects: str) -> None:
    """Shape and, for the integer spaces, dtype and range; ``Box`` bounds are clipped by :func:`load` instead."""
    if not isinstance(action_space, CHECKED_ACTION_SPACES):
        names = ", ".join(space.__name__ for space in CHECKED_ACTION_SPACES)
        raise ValueError(f"cannot check actions against {action_space}: the loader knows {names} spaces")
    if acts.shape[1:] != action_space.shape:
        raise ValueError(f"{label} has actions of shape {acts.shape[1:]}, {expects} expects {action_space.shape}")
    if isinstance(action_space, spaces.Box):
        return
    kind = type(action_space).__name__
    if not np.issubdtype(acts.dtype, np.integer):
        raise ValueError(f"{label} has actions of dtype {acts.dtype}, {expects} expects integers ({kind})")
    low, high = _integer_bounds(action_space)
    outside = ((acts < low) | (acts > high)).reshape(len(acts), -1).any(axis=1)
    if outside.any():
        step = int(np.argmax(outside))
        action = acts[step].tolist()
        allowed = f"integers in [{low}, {high}]" if isinstance(action_space, spaces.Discrete) else str(action_space)
        raise ValueError(f"{label} has action {action} at step {step}, {expects} expects {allowed}")


def _integer_bounds(action_space: spaces.Space) -> tuple:
    """The smallest and largest action of a Discrete, MultiDiscrete or MultiBinary space (per component)."""
    if isinstance(action_space, spaces.MultiBinary):
        return 0, 1
    start = np.asarray(action_space.start)
    n = action_space.n if isinstance(action_space, spaces.Discrete) else action_space.nvec
    high = start + np.asarray(n) - 1
    return (int(start), int(high)) if isinstance(action_space, spaces.Discrete) else (start, high)
