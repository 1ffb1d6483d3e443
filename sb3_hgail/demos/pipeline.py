"""From an expert to a demonstration folder with its manifest: the steps ``python -m sb3_hgail.demos`` runs."""

from __future__ import annotations

import datetime
import logging
import os
import shutil
from pathlib import Path
from typing import Any

from imitation.data import serialize
from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_hgail.demos.experts import (
    SCRIPTED,
    ExpertInfo,
    FlatGoalExpert,
    acting_expert,
    check_env_matches,
    continue_training,
    default_expert_algo,
    evaluate_expert,
    expert_env_id,
    expert_file_name,
    load_expert,
    save_expert,
    scripted_expert,
    sha256_file,
    train_expert,
    training_env_id,
    vec_normalize_path,
)
from sb3_hgail.demos.load import load
from sb3_hgail.demos.manifest import package_versions, trajectory_stats, verify_manifest, write_manifest
from sb3_hgail.demos.record import KEEP_RULE, Recording, observation_projection, record_demonstrations

logger = logging.getLogger(__name__)

# Evaluation episodes start from seeds far from the recording seeds, so the two sets of episodes are disjoint.
EVALUATION_SEED_OFFSET = 1_000_000
FORMAT = (
    "imitation.data.serialize.save of imitation.data.types.TrajectoryWithRew (a HuggingFace datasets folder); "
    "load with sb3_hgail.demos.load(path) or imitation.data.serialize.load(path)"
)


def solved_expert(
    env_id: str,
    algo: str | None = None,
    *,
    n_timesteps: int | None = None,
    seed: int = 0,
    eval_episodes: int = 100,
    extra_timesteps: int | None = None,
    max_timesteps: int | None = None,
    overrides: dict[str, Any] | None = None,
    checkpoint_dir: str | os.PathLike | None = None,
    checkpoint_every: int = 50_000,
    progress_bar: bool = True,
) -> tuple[BaseAlgorithm, ExpertInfo]:
    """
    Train an expert with rl-zoo's hyperparameters and, while it does not succeed in every evaluation episode,
    train it further (up to ``max_timesteps``); on an env that reports no success, train it for the budget only.

    :param env_id: the task (its expert acts in its full-state twin)
    :param algo: the algorithm; ``None`` takes the task's default
    :param n_timesteps: the first budget; ``None`` takes the zoo's
    :param seed: the training seed; evaluation uses ``seed + EVALUATION_SEED_OFFSET``
    :param eval_episodes: the number of deterministic evaluation episodes
    :param extra_timesteps: the steps added each time it is not yet solved; ``None`` is half the first budget
    :param max_timesteps: the most steps in all; ``None`` is four times the first budget
    :param overrides: constructor arguments that replace the zoo's
    :param checkpoint_dir: checkpoint the first training there, and resume it from there (see ``train_expert``)
    :param checkpoint_every: env steps between checkpoints
    :param progress_bar: show SB3's progress bar while training
    :return: the expert and its provenance, evaluation included (success rate may stay below 1 at the cap)
    """
    model, info = train_expert(
        env_id,
        algo,
        n_timesteps=n_timesteps,
        seed=seed,
        overrides=overrides,
        checkpoint_dir=checkpoint_dir,
        checkpoint_every=checkpoint_every,
        progress_bar=progress_bar,
    )
    first = info.timesteps
    extra_timesteps = extra_timesteps or max(1, first // 2)
    max_timesteps = max_timesteps or 4 * first
    history = []
    while True:
        info.evaluation = evaluate_expert(model, info.env_id, eval_episodes, seed + EVALUATION_SEED_OFFSET)
        success = info.evaluation.success_rate
        history.append({"timesteps": info.timesteps, "success_rate": success, "mean_return": info.evaluation.mean_return})
        logger.info(
            "expert %s after %d steps: success rate %s, return %.2f",
            info.algo,
            info.timesteps,
            success,
            info.evaluation.mean_return,
        )
        # An env without a success signal (the MuJoCo tasks) has nothing to train towards beyond the zoo's budget.
        if success is None or success == 1.0 or info.timesteps + extra_timesteps > max_timesteps:
            break
        continue_training(model, info, extra_timesteps, progress_bar)
    info.hyperparameters["evaluations_while_training"] = history
    return model, info


def make_demonstrations(
    env_id: str,
    out: str | os.PathLike,
    *,
    expert_path: str | os.PathLike | None = None,
    algo: str | None = None,
    n_timesteps: int | None = None,
    n_episodes: int = 60,
    seed: int = 0,
    eval_episodes: int = 100,
    max_attempts: int | None = None,
    overrides: dict[str, Any] | None = None,
    checkpoint_dir: str | os.PathLike | None = None,
    checkpoint_every: int = 50_000,
    command: str = "",
    progress_bar: bool = True,
) -> Path:
    """
    Get an expert (train one, or load ``expert_path``), evaluate it, record and save demonstrations with a manifest.

    Writes ``<out>/<env_id>/`` (the demonstrations), ``<out>/<env_id>.manifest.json`` and, for a trained expert,
    ``<out>/experts/<expert env id>-<algo>.zip`` with its provenance ``.json``.

    :param env_id: the task the demonstrations are for
    :param out: the folder to write to
    :param expert_path: an SB3 zip to use instead of training an expert
    :param algo: the expert's algorithm (to train, or of ``expert_path`` when its name does not tell);
        ``"scripted"`` records the scripted pick-and-place controller (Fetch's default)
    :param n_timesteps: the expert's first training budget; ``None`` takes the zoo's
    :param n_episodes: the number of successful episodes to keep
    :param seed: seeds the expert's training; episode ``i`` is reset with ``seed + i``
    :param eval_episodes: the number of deterministic evaluation episodes of the expert
    :param max_attempts: the most episodes to record; ``None`` is ``3 * n_episodes``
    :param overrides: constructor arguments of a trained expert that replace the zoo's
    :param checkpoint_dir: checkpoint a trained expert there and resume it from there
    :param checkpoint_every: env steps between its checkpoints (an earlier one is a weaker expert, ``expert_path``)
    :param command: the command line that asked for this, written in the manifest
    :param progress_bar: show progress bars while training and recording
    :return: the demonstration folder
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if expert_path is None and (algo or default_expert_algo(env_id)) == SCRIPTED:
        model, info = scripted_expert(env_id)
        info.evaluation = evaluate_expert(model, env_id, eval_episodes, seed + EVALUATION_SEED_OFFSET)
        zip_path = None
    elif expert_path is None:
        model, info = solved_expert(
            env_id,
            algo,
            n_timesteps=n_timesteps,
            seed=seed,
            eval_episodes=eval_episodes,
            overrides=overrides,
            checkpoint_dir=checkpoint_dir,
            checkpoint_every=checkpoint_every,
            progress_bar=progress_bar,
        )
        zip_path = save_expert(model, info, out / "experts" / expert_file_name(env_id, info.algo))
    else:
        model, info = load_expert(expert_path, algo)
        # A goal-env expert (Dict observations) is checked and evaluated where it was trained.
        goal_env = isinstance(acting_expert(model, env_id), FlatGoalExpert)
        trained_on = training_env_id(env_id) if goal_env else expert_env_id(env_id)
        check_env_matches(model, trained_on)
        info.env_id = trained_on if info.env_id == "unknown" else info.env_id
        info.evaluation = evaluate_expert(model, trained_on, eval_episodes, seed + EVALUATION_SEED_OFFSET)
        zip_path = Path(expert_path)
    recording = record_demonstrations(
        acting_expert(model, env_id), env_id, n_episodes, seed, max_attempts=max_attempts, progress_bar=progress_bar
    )
    folder = out / env_id.replace("/", "_")
    _clear_demo_folder(folder)
    serialize.save(folder, recording.trajectories)
    manifest = _manifest(env_id, info, zip_path, expert_path is None, recording, max_attempts or 3 * n_episodes, command, out)
    write_manifest(folder, manifest)
    # Read back what was written, through the same checks a user's load() makes.
    verify_manifest(folder, load(folder, env_id))
    return folder


def _manifest(
    env_id: str,
    info: ExpertInfo,
    zip_path: Path | None,
    trained_here: bool,
    recording: Recording,
    max_attempts: int,
    command: str,
    out: Path,
) -> dict[str, Any]:
    projection = observation_projection(env_id)
    if zip_path is None:  # the scripted controller has no weights
        expert = {**info.to_dict(), "zip": None, "trained_here": False}
    else:
        try:
            zip_name = zip_path.resolve().relative_to(out.resolve()).as_posix()
        except ValueError:
            zip_name = str(zip_path)
        expert = {
            **info.to_dict(),
            "zip": zip_name,
            "zip_sha256": sha256_file(zip_path),
            "zip_bytes": zip_path.stat().st_size,
            "trained_here": trained_here,
        }
        statistics = vec_normalize_path(zip_path)
        if statistics.is_file():  # the expert acts through them (NormalizedExpert)
            expert["vecnormalize"] = statistics.name
            expert["vecnormalize_sha256"] = sha256_file(statistics)
    return {
        "env_id": env_id,
        "expert_env_id": recording.expert_env_id,
        "format": FORMAT,
        "observation": (
            f"position only: sb3_hgail.envs.position_only of the {recording.expert_env_id} observation (x, v)"
            if projection is not None
            else f"as {env_id} observes"
        ),
        "infos": f"each step's info from the env ({', '.join(_info_keys(recording))}); wrapper keys removed",
        "expert": expert,
        "recording": {
            "tool": "imitation.data.rollout.rollout with RolloutInfoWrapper, deterministic expert, one episode per seed",
            "keep_rule": KEEP_RULE,
            "first_seed": recording.attempted_seeds[0],
            "max_attempts": max_attempts,
            "attempted": len(recording.attempted_seeds),
            "kept": len(recording.kept_seeds),
            "success_rate": recording.success_rate,
            "mean_return_attempted": sum(recording.returns) / len(recording.returns),
            "attempted_seeds": recording.attempted_seeds,
            "kept_seeds": recording.kept_seeds,
        },
        "demonstrations": trajectory_stats(recording.trajectories),
        "versions": package_versions(),
        "command": command,
        "created": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }


def _info_keys(recording: Recording) -> list[str]:
    return sorted({key for t in recording.trajectories for info in t.infos for key in info})


def _clear_demo_folder(folder: Path) -> None:
    """Remove an earlier demonstration folder before rewriting it, and refuse to remove anything else."""
    if not folder.exists():
        return
    if not (folder / "dataset_info.json").is_file():
        raise FileExistsError(f"{folder} exists and is not a demonstration folder; move it away or choose another --out")
    shutil.rmtree(folder)
