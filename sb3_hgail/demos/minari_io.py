"""
Demonstrations to and from Minari datasets, with the hidden sub-task infos (``pushing_right``, ``phase``) kept as
step infos.

A Minari episode of N steps holds N + 1 observations and N + 1 infos: the first info is the reset's. An imitation
trajectory keeps the N step infos only, so reading drops the reset's, and writing repeats the first step's info in
its place. Nothing is downloaded: datasets are read from and written to Minari's local folder
(``$MINARI_DATASETS_PATH``, else ``~/.minari/datasets``).
"""

from __future__ import annotations

import os
import shutil
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from imitation.data.types import Trajectory, TrajectoryWithRew

MINARI_EXTRA = "pip install 'sb3-hgail[minari]'"
# Minari's arrow storage cannot read back scalar info columns (pushing_right, phase) as 0.5.4 writes them.
DATA_FORMAT = "hdf5"


def _minari():
    try:
        import minari
    except ImportError as error:
        raise ImportError(f"reading or writing Minari datasets needs minari: {MINARI_EXTRA}") from error
    return minari


def is_minari_dataset(source: Any) -> bool:
    """Whether ``source`` is a ``minari.MinariDataset`` (false without importing minari if nothing imported it)."""
    minari = sys.modules.get("minari")
    return minari is not None and isinstance(source, minari.MinariDataset)


def datasets_root() -> Path:
    """
    Minari's local folder, found as Minari finds it but without its ``get_dataset_path``, which creates the
    folder: looking must not write.
    """
    root = os.environ.get("MINARI_DATASETS_PATH")
    return Path(os.path.join(os.path.expanduser("~"), ".minari", "datasets") if root is None else root)


def is_local_dataset_id(source: str) -> bool:
    """Whether ``source`` names a dataset in Minari's local folder."""
    return not os.path.isabs(source) and (datasets_root() / source / "data").is_dir()


def load_local_dataset(dataset_id: str) -> Any:
    """The local Minari dataset ``dataset_id``."""
    return _minari().load_dataset(dataset_id, download=False)


def from_minari(dataset: Any) -> list[TrajectoryWithRew]:
    """
    The episodes of a ``minari.MinariDataset`` as imitation trajectories with rewards, each step's info kept.

    :raises ValueError: if an episode's observations are not an array (a ``Dict`` space), or its infos are neither
        one per step nor one per observation
    """
    trajectories = []
    for episode in dataset.iterate_episodes():
        n_steps, label = len(episode.rewards), f"episode {episode.id} of Minari dataset {_name(dataset)}"
        if not isinstance(episode.observations, np.ndarray):
            kind = type(episode.observations).__name__
            raise ValueError(
                f"{label} has observations of type {kind} ({dataset.observation_space}), expected arrays: record the "
                "env under gymnasium.wrappers.FlattenObservation (or FetchPickAndPlaceFlat-v1 for Fetch)"
            )
        infos = _step_infos(episode.infos, n_steps, label)
        trajectories.append(
            TrajectoryWithRew(
                obs=episode.observations,
                acts=episode.actions,
                infos=infos,
                terminal=bool(n_steps and episode.terminations[-1]),
                rews=np.asarray(episode.rewards, dtype=np.float64),
            )
        )
    return trajectories


def to_minari(trajectories: Sequence[Trajectory], dataset_id: str, env_id: str, **metadata: Any) -> Any:
    """
    Write imitation trajectories as the local Minari dataset ``dataset_id`` of ``env_id`` (HDF5) and return it.

    :param metadata: passed to ``minari.create_dataset_from_buffers`` (``algorithm_name``, ``description``, ...)
    :raises ValueError: if a dataset of that id exists already (Minari never overwrites one)
    """
    minari = _minari()
    from minari.data_collector import EpisodeBuffer

    existed = (minari.storage.get_dataset_path(dataset_id)).exists()
    buffers = []
    for index, trajectory in enumerate(trajectories):
        n_steps = len(trajectory.acts)
        rews = trajectory.rews if isinstance(trajectory, TrajectoryWithRew) else np.zeros(n_steps)
        terminations = np.zeros(n_steps, dtype=bool)
        terminations[-1:] = trajectory.terminal
        buffers.append(
            EpisodeBuffer(
                id=index,
                observations=np.asarray(trajectory.obs),
                actions=np.asarray(trajectory.acts),
                rewards=np.asarray(rews, dtype=np.float64),
                terminations=terminations,
                truncations=~terminations & (np.arange(n_steps) == n_steps - 1),
                infos=_info_columns(trajectory.infos, n_steps),
            )
        )
    try:
        return minari.create_dataset_from_buffers(dataset_id, buffers, env=env_id, data_format=DATA_FORMAT, **metadata)
    except Exception:
        # Minari makes the dataset's folder first; a failed write would leave an unreadable dataset of that id.
        if not existed:
            shutil.rmtree(minari.storage.get_dataset_path(dataset_id), ignore_errors=True)
        raise


def _step_infos(infos: Mapping[str, Any], n_steps: int, label: str) -> np.ndarray | None:
    """Minari's info columns as one dict per step, the reset's dropped."""
    if not infos:
        return None
    lengths = {len(column) for column in _leaves(infos)}
    if lengths == {n_steps + 1}:
        first = 1
    elif lengths == {n_steps}:
        first = 0
    else:
        raise ValueError(f"{label} has infos of lengths {sorted(lengths)}, expected {n_steps + 1} (or {n_steps})")
    return np.array([_info_at(infos, first + step) for step in range(n_steps)], dtype=object)


def _leaves(infos: Mapping[str, Any]):
    for value in infos.values():
        yield from _leaves(value) if isinstance(value, Mapping) else [value]


def _info_at(infos: Mapping[str, Any], index: int) -> dict:
    return {
        key: _info_at(value, index) if isinstance(value, Mapping) else _python(value[index]) for key, value in infos.items()
    }


def _python(value: Any) -> Any:
    """numpy scalars back to the Python values an env puts in its infos."""
    return value.item() if isinstance(value, np.generic) else value


def _info_columns(infos: Sequence[dict] | None, n_steps: int) -> dict:
    """Step infos as Minari's columns, the first step's repeated in the reset's place."""
    if infos is None or not n_steps:
        return {}
    rows = [infos[0], *infos]
    return _columns(rows)


def _columns(rows: Sequence[Mapping[str, Any]]) -> dict:
    keys = set(rows[0])
    for step, row in enumerate(rows[1:]):
        if set(row) != keys:
            raise ValueError(f"step {step} has info keys {sorted(row)}, the first step {sorted(keys)}: Minari needs the same")
    columns = {key: [row[key] for row in rows] for key in rows[0]}
    return {key: _columns(c) if isinstance(c[0], Mapping) else np.asarray(c) for key, c in columns.items()}


def _name(dataset: Any) -> str:
    return str(getattr(dataset, "id", None) or "in memory")


def default_dataset_id(env_id: str) -> str:
    """The Minari id the bundled demonstrations of ``env_id`` are exported under."""
    return f"sb3-hgail/{env_id}/expert-v0"


def export_bundled(env_id: str, dataset_id: str | None = None) -> Any:
    """Write the bundled demonstrations of ``env_id`` as a local Minari dataset, described from their manifest."""
    from sb3_hgail.demos.load import bundled_demos_path, load
    from sb3_hgail.demos.manifest import read_manifest

    manifest = read_manifest(bundled_demos_path(env_id))
    return to_minari(
        load(env_id),
        dataset_id or default_dataset_id(env_id),
        env_id,
        algorithm_name=manifest["expert"]["algo"],
        description=(
            f"The sb3-hgail demonstrations of {env_id}, made by `{manifest['command']}`. Step infos keep the hidden "
            f"sub-task ({manifest['infos']}); the first info of an episode repeats its first step's."
        ),
    )
