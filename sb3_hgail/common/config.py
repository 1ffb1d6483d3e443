"""The repository's rl-zoo style config, ``zoo_configs/hgail.yml``, read as the zoo reads it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from sb3_hgail.paths import data_path

# The repository's zoo_configs/hgail.yml in a checkout or an editable install; the copy in the package in a wheel.
DEFAULT_CONFIG = data_path("zoo_configs") / "hgail.yml"

# rl-zoo's own keys of an entry; the others are constructor arguments of the algorithm.
ZOO_ONLY_KEYS = (
    "n_timesteps", "n_envs", "normalize", "env_wrapper", "callback", "frame_stack",
    "monitor_kwargs", "vec_env_wrapper", "env_kwargs",
)  # fmt: skip


def task_hyperparameters(task: str, config: Path = DEFAULT_CONFIG) -> dict[str, Any]:
    """The task's entry of the rl-zoo style config, ``policy_kwargs`` evaluated as rl-zoo does."""
    entries = yaml.safe_load(config.read_text())
    if task not in entries:
        raise ValueError(f"no hyperparameters for {task!r} in {config}; it has {sorted(entries)}")
    hyperparameters = dict(entries[task])
    if isinstance(hyperparameters.get("policy_kwargs"), str):
        import torch

        # rl-zoo evaluates policy_kwargs with torch's nn in scope (activation_fn=nn.ReLU).
        hyperparameters["policy_kwargs"] = eval(hyperparameters["policy_kwargs"], {"nn": torch.nn, "th": torch})
    return hyperparameters
