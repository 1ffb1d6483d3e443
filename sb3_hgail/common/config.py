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


# rl-zoo's linear schedules, written "lin_<start>", for the keys its ExperimentManager reads them for, and HierGAIL's
# mi_coef (lambda_1), which takes a schedule as learning_rate does.
SCHEDULE_KEYS = ("learning_rate", "clip_range", "clip_range_vf", "mi_coef")


def zoo_schedules(hyperparameters: dict[str, Any]) -> dict[str, Any]:
    """``hyperparameters`` with each ``"lin_<start>"`` of :data:`SCHEDULE_KEYS` made a schedule from start to 0."""
    from stable_baselines3.common.utils import LinearSchedule

    scheduled = dict(hyperparameters)
    for key in SCHEDULE_KEYS:
        value = scheduled.get(key)
        if isinstance(value, str) and value.startswith("lin_"):
            try:
                start = float(value[len("lin_") :])
            except ValueError:
                raise ValueError(f"{key}={value!r} is not a linear schedule: expected lin_<start>, e.g. lin_3e-4") from None
            # progress_remaining runs from 1 to 0, so the value falls linearly from start at the first step to 0.
            scheduled[key] = LinearSchedule(start, 0.0, 1.0)
    return scheduled
