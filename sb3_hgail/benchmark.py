"""
Train, evaluate over 100 episodes as the paper does, and write the results with their provenance.

    python -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3            # the grid, two runs at a time
    python -m sb3_hgail.benchmark run --task T --method hgail --seed 0       # one run, its own results file
    python -m sb3_hgail.benchmark merge --task T                             # the runs of T into one results file

Each run is a separate process, so its wall-clock time and peak memory are its own. With ``--ppo``,
plain SB3 PPO is trained beside it on the same env, settings and budget, and the cost ratio is reported.
Beside the results file go the learning curves (``-curves.png``) and the latent plots of the best and the
median HierGAIL run (``-latent-best.png``, ``-latent-median.png``; their models in ``models/``).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import resource
import shlex
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np

from sb3_hgail.baselines import METHODS, OFFLINE_METHODS
from sb3_hgail.common.config import ZOO_ONLY_KEYS, task_hyperparameters, zoo_schedules
from sb3_hgail.demos.manifest import package_versions


def make_task(
    task: str, seed: int, overrides: dict[str, Any] | None = None, monitor_dir: str | None = None, method: str = "hgail"
) -> tuple[Any, dict[str, Any]]:
    """
    The task's vectorised env (``n_envs`` of the config, seeded) and the constructor arguments of its config entry
    (``policy`` included), with ``overrides`` applied and rl-zoo's own keys removed. With ``monitor_dir``, each
    env's ``Monitor`` writes its episodes (return, length, success) there, as SB3's ``results_plotter`` reads them.

    The entry's ``normalize`` applies as rl-zoo applies it: ``method``'s env is wrapped in ``VecNormalize`` (the
    entry's ``gamma`` added). imitation's BC and GAIL normalise inside their policy instead (imitation's
    ``NormalizeFeaturesExtractor``), because their discriminator and demonstrations see the env's raw observations.
    """
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from sb3_hgail.demos.experts import vec_normalize_kwargs

    hyperparameters = zoo_schedules({**task_hyperparameters(task), **(overrides or {})})
    normalize = vec_normalize_kwargs(hyperparameters)
    monitor = {"monitor_dir": monitor_dir, "monitor_kwargs": {"info_keywords": success_keys(task)}} if monitor_dir else {}
    env = make_vec_env(task, n_envs=hyperparameters.pop("n_envs", 1), seed=seed, **monitor)
    hyperparameters = {k: v for k, v in hyperparameters.items() if k not in ZOO_ONLY_KEYS}
    if normalize is not None and method in ("bc", "gail"):
        if not normalize.get("norm_obs", True):  # their rewards are the discriminator's: nothing else to normalise
            return env, hyperparameters
        from imitation.policies.base import NormalizeFeaturesExtractor

        extractor = {"features_extractor_class": NormalizeFeaturesExtractor}
        hyperparameters["policy_kwargs"] = {**hyperparameters.get("policy_kwargs", {}), **extractor}
    elif normalize is not None:
        env = VecNormalize(env, **normalize)
    return env, hyperparameters


def success_keys(task: str) -> tuple[str, ...]:
    """``("is_success",)`` if ``task``'s step info reports success (the toy cars, Fetch), ``()`` if not (MuJoCo)."""
    import gymnasium as gym

    env = gym.make(task)
    env.reset(seed=0)
    info = env.step(env.action_space.sample())[-1]
    env.close()
    return ("is_success",) if "is_success" in info else ()


def evaluate(model: Any, task: str, n_episodes: int, seed: int) -> dict[str, Any]:
    """
    Return +- std and success rate (Fetch's at both thresholds) over ``n_episodes`` deterministic episodes, on the
    env's raw observations (a model trained under ``VecNormalize`` normalises them with its frozen statistics). The
    success rate is ``None`` where the env reports no success (MuJoCo): there the return is the outcome.
    """
    import gymnasium as gym
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor

    from sb3_hgail.demos.experts import on_raw_observations

    successes: list[bool] = []
    standard: list[bool] = []  # Fetch's success at the standard threshold, beside the paper's

    def record_success(local: dict[str, Any], _: dict[str, Any]) -> None:
        if local["done"] and "is_success" in local["info"]:
            successes.append(bool(local["info"]["is_success"]))
            if "is_success_standard" in local["info"]:
                standard.append(bool(local["info"]["is_success_standard"]))

    env = Monitor(gym.make(task))
    env.reset(seed=seed)
    returns, lengths = evaluate_policy(
        on_raw_observations(model),
        env,
        n_eval_episodes=n_episodes,
        deterministic=True,
        return_episode_rewards=True,
        callback=record_success,
    )
    return {
        "episodes": n_episodes,
        "return_mean": float(np.mean(returns)),
        "return_std": float(np.std(returns)),
        "length_mean": float(np.mean(lengths)),
        "success_rate": float(np.mean(successes)) if successes else None,
        **({"success_rate_standard": float(np.mean(standard))} if standard else {}),
    }


def learning_curve(
    monitor_dir: str, timesteps: int, n_points: int = 25, parts: list[dict[str, Any]] | None = None
) -> dict[str, list]:
    """
    Return and success of the training episodes (SB3's ``results_plotter`` reading of the Monitor files), averaged
    over each of ``n_points`` equal spans of env steps; ``None`` where no episode ended in a span, and for success
    throughout where the env reports none.

    A run resumed from checkpoints wrote one Monitor folder per process: ``parts`` lists them (``monitor_dir``
    inside ``monitor_dir``, and the env steps ``from_timesteps`` and ``until_timesteps`` each one covers).
    """
    from stable_baselines3.common.results_plotter import X_TIMESTEPS, load_results, ts2xy

    steps, returns, success = [], [], []
    for part in parts or [{"monitor_dir": ".", "from_timesteps": 0, "until_timesteps": timesteps}]:
        episodes = load_results(str(Path(monitor_dir) / part["monitor_dir"]))
        x, y = ts2xy(episodes, X_TIMESTEPS)
        x = part["from_timesteps"] + np.asarray(x)
        keep = x <= part["until_timesteps"]  # episodes after the last checkpoint of a killed process were replayed
        steps.append(x[keep])
        returns.append(np.asarray(y)[keep])
        reported = "is_success" in episodes and len(episodes)
        success.append(episodes["is_success"].to_numpy(dtype=float)[keep] if reported else np.full(keep.sum(), np.nan))
    steps, returns, success = np.concatenate(steps), np.concatenate(returns), np.concatenate(success)
    edges = np.linspace(0, timesteps, n_points + 1)
    span = np.digitize(steps, edges[1:-1], right=True)  # an episode ending at a span's last step is in it

    def mean(x: np.ndarray, i: int) -> float | None:
        values = x[span == i]
        return float(np.mean(values)) if len(values) and not np.isnan(values).any() else None

    return {
        "timesteps": [int(e) for e in edges[1:]],
        "return_mean": [mean(returns, i) for i in range(n_points)],
        "success_rate": [mean(success, i) for i in range(n_points)],
        **({} if np.isnan(success).any() else {"stability": success_stability(steps, success)}),
    }


def success_stability(
    steps: np.ndarray, success: np.ndarray, window: int = 20_000, reached: float = 0.95
) -> dict[str, float | int | None]:
    """
    Whether learning holds once it has succeeded: the training success over the ``window`` env steps before each
    episode's end; the first episode end where it reaches ``reached`` (a full window in), and the lowest it falls
    to at any episode end after that. ``None`` where it never reaches ``reached``.
    """
    order = np.argsort(steps, kind="stable")
    steps, success = steps[order], success[order]
    first = np.searchsorted(steps, steps - window, side="right")  # each window holds episodes first..i
    sums = np.concatenate([[0.0], np.cumsum(success)])
    rates = (sums[1:] - sums[first]) / (np.arange(len(steps)) + 1 - first)
    full = steps >= window
    hits = np.flatnonzero(full & (rates >= reached))
    if not len(hits):
        return {"window": window, "reached": reached, "first_reached_at": None, "lowest_after": None}
    return {
        "window": window,
        "reached": reached,
        "first_reached_at": int(steps[hits[0]]),
        "lowest_after": float(rates[hits[0] :].min()),
    }


# What the training log keeps of SB3's per-iteration values: D, Q, T, beta, the weights, the rewards, the critic.
TRAINING_LOG_KEYS = (
    "train/disc_acc_expert", "train/disc_acc_gen", "train/disc_gradient_penalty", "train/posterior_log_likelihood",
    "train/transition_nll", "train/transition_chain_nll", "train/transition_kl", "train/beta",
    "train/importance_weight_mean",
    "train/importance_weight_clipped_share", "rollout/disc_reward_mean", "rollout/mi_reward_mean", "train/value_loss",
    "train/explained_variance",
)  # fmt: skip


def training_log(monitor_dir: str, parts: list[dict[str, Any]] | None = None) -> dict[str, list]:
    """
    SB3's values of each training iteration (``progress.csv`` of each process, ``TRAINING_LOG_KEYS``) against the
    env steps done, for finding what the loop did around a dip in the learning curve; ``{}`` if none were logged.
    """
    import pandas as pd

    frames = []
    for part in parts or [{"monitor_dir": ".", "until_timesteps": float("inf")}]:
        path = Path(monitor_dir) / part["monitor_dir"] / "progress.csv"
        if path.is_file() and path.stat().st_size:
            frame = pd.read_csv(path)
            frames.append(frame[frame["time/total_timesteps"] <= part["until_timesteps"]])
    if not frames:
        return {}
    log = pd.concat(frames).sort_values("time/total_timesteps")
    keys = [key for key in TRAINING_LOG_KEYS if key in log]
    rounded = lambda column: [None if pd.isna(v) else round(float(v), 5) for v in log[column]]  # noqa: E731
    return {"timesteps": [int(t) for t in log["time/total_timesteps"]], **{key: rounded(key) for key in keys}}


def train_with_checkpoints(
    method: str, task: str, seed: int, timesteps: int, overrides: dict[str, Any], folder: Path, every: int
) -> tuple[Any, Any, dict[str, Any], dict[str, Any]]:
    """
    Train a resumable method (``RESUMABLE``: the SB3 algorithms, and GAIL as a :class:`~sb3_hgail.baselines.GAILRun`)
    in chunks of ``every`` env steps, saving the model and the progress to ``folder`` after each chunk; called again
    with the same folder, it resumes from the last one (SB3's ``load``, ``reset_num_timesteps=False``). Each process
    writes its episodes to a Monitor folder of its own.

    :return: the model, its env, the constructor arguments and the progress (timesteps, train seconds, parts)
    """
    from stable_baselines3.common.vec_env import VecNormalize

    from sb3_hgail.baselines import LEARNERS, GAILRun, build_learner, log_to_csv

    folder.mkdir(parents=True, exist_ok=True)
    progress_path, model_path = folder / "progress.json", folder / "model.zip"
    fresh = {"timesteps": 0, "train_seconds": 0.0, "train_cpu_seconds": 0.0}
    progress = json.loads(progress_path.read_text()) if progress_path.is_file() else fresh
    progress.setdefault("train_cpu_seconds", None)  # unknown: a checkpoint from before the CPU time was kept
    parts = progress.setdefault("parts", [])
    part = {"monitor_dir": f"monitor-{len(parts)}", "from_timesteps": progress["timesteps"]}
    env, hyperparameters = make_task(task, seed, overrides, str(folder / part["monitor_dir"]), method)
    statistics_path = folder / "vecnormalize.pkl"  # VecNormalize's statistics, where the task normalises
    if method == "gail":
        bc_epochs = 0 if progress["timesteps"] else hyperparameters.get("gail_bc_epochs", 0)
        model = GAILRun(task, env, seed, dict(hyperparameters), bc_epochs)
        if progress["timesteps"]:
            model.load(model_path)
    elif progress["timesteps"] == 0:
        model = build_learner(method, env, seed, dict(hyperparameters))
    else:
        if isinstance(env, VecNormalize):
            env = VecNormalize.load(str(statistics_path), env.venv)
        model = LEARNERS[method].load(model_path, env=env)
    if method in LEARNERS:
        log_to_csv(model, str(folder / part["monitor_dir"]))
    # GAIL moves in whole rounds: it stops at the last whole round of the budget, as one call would.
    step = getattr(model, "steps_per_round", 1)
    while progress["timesteps"] < timesteps // step * step:
        start, cpu_start = time.perf_counter(), time.process_time()
        chunk = max(step, min(every, timesteps - progress["timesteps"]) // step * step)
        model.learn(chunk, reset_num_timesteps=model.num_timesteps == 0)
        progress["train_seconds"] += time.perf_counter() - start
        if progress["train_cpu_seconds"] is not None:
            progress["train_cpu_seconds"] += time.process_time() - cpu_start
        progress["timesteps"] = part["until_timesteps"] = int(model.num_timesteps)
        # HierGAIL reads its demonstrations again from their source on resume, so a checkpoint need not copy them.
        model.save(model_path, **({"exclude": ["expert"]} if method == "hgail" else {}))
        if isinstance(env, VecNormalize):
            env.save(str(statistics_path))
        if part not in parts:
            parts.append(part)
        progress_path.write_text(json.dumps(progress, indent=2))
    return model, env, hyperparameters, progress


def run(
    method: str,
    task: str,
    seed: int,
    timesteps: int,
    overrides: dict[str, Any],
    n_eval: int,
    model_path: Path | None,
    checkpoint: tuple[Path, int] | None = None,
) -> dict[str, Any]:
    """
    One training run and its evaluation; a HierGAIL model is saved to ``model_path``. With ``checkpoint``, a
    (folder, every) pair, an SB3 method trains through ``train_with_checkpoints`` and resumes from that folder.
    """
    import torch as th

    from sb3_hgail.baselines import LEARNERS, RESUMABLE, train_method
    from sb3_hgail.demos.experts import save_statistics

    th.set_num_threads(1)
    with tempfile.TemporaryDirectory(prefix=f"{method}-{seed}-") as monitor_dir:
        if checkpoint is not None and method in RESUMABLE:
            model, env, hyperparameters, progress = train_with_checkpoints(
                method, task, seed, timesteps, overrides, *checkpoint
            )
            train_seconds, monitor_dir, parts = progress["train_seconds"], str(checkpoint[0]), progress["parts"]
            cpu_seconds = progress["train_cpu_seconds"]
        else:
            env, hyperparameters = make_task(task, seed, overrides, monitor_dir, method)
            start, cpu_start = time.perf_counter(), time.process_time()
            model = train_method(method, task, env, seed, timesteps, dict(hyperparameters), log_dir=monitor_dir)
            train_seconds, cpu_seconds, parts = time.perf_counter() - start, time.process_time() - cpu_start, None
        saved = method == "hgail" and model_path is not None
        if saved:
            model.save(model_path)
            save_statistics(model, model_path)  # a VecNormalize model acts through them (the latent plots)
        peak_memory_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # before reading the curve
        curve = None if method in OFFLINE_METHODS else learning_curve(monitor_dir, timesteps, parts=parts)
        log = training_log(monitor_dir, parts) if method in LEARNERS else None
    return {
        "method": method,
        "task": task,
        "seed": seed,
        "timesteps": timesteps,
        "n_envs": env.num_envs,
        "hyperparameters": {
            k: repr(v) if not isinstance(v, int | float | str | bool) else v for k, v in hyperparameters.items()
        },
        "train_seconds": train_seconds,
        # CPU time of this process, beside the wall-clock time: it leaves out the time spent waiting off the CPU
        "train_cpu_seconds": cpu_seconds,
        "steps_per_second": timesteps / train_seconds,
        "peak_memory_mb": peak_memory_mb,
        **evaluate(model, task, n_eval, seed=10_000 + seed),
        **(subtasks(model, task, n_eval, seed=20_000 + seed) if hasattr(model, "transition") else {}),
        **({} if curve is None else {"curve": curve}),
        **({} if not log else {"training_log": log}),
        **({"model": str(model_path)} if saved else {}),
        **({"expert": expert} if (expert := demonstrations_expert(task, hyperparameters)) else {}),
    }


def subtasks(model: Any, task: str, n_episodes: int, seed: int) -> dict[str, Any]:
    """Sub-task discovery scores of a latent model over ``n_episodes`` deterministic episodes (toy cars and Fetch)."""
    from sb3_hgail.common.subtasks import phase_scores, subtask_scores
    from sb3_hgail.envs.fetch import PHASES
    from sb3_hgail.plot_latent import latent_episode

    first = latent_episode(model, task, seed)
    has_subtasks, has_phases = (not np.isnan(first[key]).all() for key in ("pushing_right", "phase"))
    if not (has_subtasks or has_phases):  # a task without hidden sub-tasks (MuJoCo): nothing to score
        return {}
    episodes = [first, *(latent_episode(model, task, seed + i) for i in range(1, n_episodes))]
    return {"subtasks": subtask_scores(episodes) if has_subtasks else phase_scores(episodes, len(PHASES))}


def demonstrations_expert(task: str, hyperparameters: dict[str, Any]) -> dict[str, Any] | None:
    """
    The expert behind the bundled demonstrations a run trains on (its 100-episode evaluation and the checksums of
    the demonstration files, from their manifest), where the run takes the bundled ones and the expert acted on the
    task itself; else ``None``. Each run keeps it, so that a merge compares runs with the expert they imitated.
    """
    from sb3_hgail.demos.load import bundled_demos_path
    from sb3_hgail.demos.manifest import manifest_path, read_manifest

    folder = bundled_demos_path(task)
    if hyperparameters.get("demonstrations") is not None or not manifest_path(folder).is_file():
        return None
    manifest = read_manifest(folder)
    if manifest["expert"].get("env_id") != task:
        return None
    return {"evaluation": manifest["expert"]["evaluation"], "files": manifest["files"]}


def expert_evaluation(runs: list[dict[str, Any]]) -> dict[str, Any] | None:
    """
    The expert's evaluation to measure the runs' returns against: where the return is the outcome (the task reports
    no success) and every run imitated the same expert on the same demonstrations; else ``None``.
    """
    experts = [r.get("expert") for r in runs]
    if any(r["success_rate"] is not None for r in runs) or experts[0] is None or any(e != experts[0] for e in experts):
        return None
    return experts[0]["evaluation"]


def summarize(runs: list[dict[str, Any]], expert: dict[str, Any] | None = None) -> dict[str, Any]:
    """Per method: success and return per seed and their means, time and memory; with ``expert``, the return's share of it."""
    summary: dict[str, Any] = {}
    for method in sorted({r["method"] for r in runs}):
        mine = [r for r in runs if r["method"] == method]
        summary[method] = {
            "seeds": [r["seed"] for r in mine],
            "success_rate_per_seed": [r["success_rate"] for r in mine],
            "return_mean_per_seed": [r["return_mean"] for r in mine],
            "success_rate_mean": _mean_or_none([r["success_rate"] for r in mine]),
            **_standard_success(mine),
            "return_mean": float(np.mean([r["return_mean"] for r in mine])),
            "return_std_across_seeds": float(np.std([r["return_mean"] for r in mine])),
            "train_seconds_mean": float(np.mean([r["train_seconds"] for r in mine])),
            "peak_memory_mb_max": float(np.max([r["peak_memory_mb"] for r in mine])),
        }
        if expert is not None:
            summary[method]["return_share_of_expert"] = summary[method]["return_mean"] / expert["mean_return"]
        if all("subtasks" in r for r in mine):
            for key in ("threshold_accuracy", "cluster_accuracy", "nmi", "switches_per_episode"):
                if key in mine[0]["subtasks"]:
                    summary[method][f"subtask_{key}_mean"] = float(np.mean([r["subtasks"][key] for r in mine]))
        if all(r.get("train_cpu_seconds") is not None for r in mine):
            summary[method]["train_cpu_seconds_mean"] = float(np.mean([r["train_cpu_seconds"] for r in mine]))
    for method in ("hgail", "gail"):
        if method in summary and "ppo" in summary:
            ratio = summary[method]["train_seconds_mean"] / summary["ppo"]["train_seconds_mean"]
            summary[f"{method}_over_ppo_time_ratio"] = ratio
            if "train_cpu_seconds_mean" in summary[method] and "train_cpu_seconds_mean" in summary["ppo"]:
                cpu = summary[method]["train_cpu_seconds_mean"] / summary["ppo"]["train_cpu_seconds_mean"]
                summary[f"{method}_over_ppo_cpu_time_ratio"] = cpu
    return summary


def _mean_or_none(values: list[float | None]) -> float | None:
    """The mean, or ``None`` where a run has no value (a success rate where the env reports no success)."""
    return None if any(v is None for v in values) else float(np.mean(values))


def _standard_success(runs: list[dict[str, Any]]) -> dict[str, Any]:
    if not all("success_rate_standard" in r for r in runs):
        return {}
    return {
        "success_rate_standard_per_seed": [r["success_rate_standard"] for r in runs],
        "success_rate_standard_mean": float(np.mean([r["success_rate_standard"] for r in runs])),
    }


def best_and_median(runs: list[dict[str, Any]], method: str = "hgail") -> dict[str, dict[str, Any]]:
    """The best and the median run of ``method``, ranked by success rate (where the env reports it), then return."""
    ranked = sorted((r for r in runs if r["method"] == method), key=lambda r: (r["success_rate"] or 0, r["return_mean"]))
    return {"best": ranked[-1], "median": ranked[(len(ranked) - 1) // 2]} if ranked else {}


def write_figures(report: dict[str, Any], stem: Path) -> list[Path]:
    """The learning curves and the latent plots of the best and the median HierGAIL run, beside the results file."""
    from sb3_hgail import HierGAIL
    from sb3_hgail.demos.experts import saved_statistics
    from sb3_hgail.plot_curves import plot_curves
    from sb3_hgail.plot_latent import plot_latent

    paths = [stem.with_name(stem.name + "-curves.png")]
    plot_curves(report, paths[0])
    for rank, r in best_and_median(report["runs"]).items():
        if not Path(r["model"]).is_file():  # models are not committed: a merge elsewhere has the numbers, not the plots
            print(f"no latent plot of the {rank} HierGAIL run: its model {r['model']} is not here")
            continue
        paths.append(stem.with_name(f"{stem.name}-latent-{rank}.png"))
        model = HierGAIL.load(r["model"], env=saved_statistics(r["model"], report["task"]))
        plot_latent(model, report["task"], paths[-1], seed=20_000 + r["seed"])
    return paths


def unit_path(out: Path, task: str, tag: str, method: str, seed: int) -> Path:
    """Where the results file of one (task, method, seed) run goes: ``<out>/runs/<task><tag>-<method>-seed<seed>.json``."""
    return out / "runs" / f"{task}{tag}-{method}-seed{seed}.json"


def run_unit(
    method: str,
    task: str,
    seed: int,
    timesteps: int,
    overrides: dict[str, Any],
    n_eval: int,
    out: Path,
    tag: str,
    command: str,
    checkpoint_every: int | None = None,
) -> dict[str, Any]:
    """
    One run as a unit: trains, evaluates and writes its own self-contained results file (``unit_path``). With
    ``checkpoint_every``, HierGAIL and PPO checkpoint to ``<out>/checkpoints/<task><tag>-<method>-seed<seed>/`` and
    the same command resumes there.
    """
    model_path = out / "models" / f"{task}{tag}-{method}-seed{seed}.zip" if method == "hgail" else None
    if model_path is not None:
        model_path.parent.mkdir(parents=True, exist_ok=True)
    unit = {"command": command, "versions": package_versions(), "tag": tag, "overrides": overrides}
    name = unit_path(out, task, tag, method, seed).stem
    checkpoint = None if checkpoint_every is None else (out / "checkpoints" / name, checkpoint_every)
    unit |= run(method, task, seed, timesteps, overrides, n_eval, model_path, checkpoint)
    path = unit_path(out, task, tag, method, seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(unit, indent=2))
    return unit


def merge(task: str, tag: str, out: Path, unit_files: list[Path], command: str) -> Path:
    """Merge the results files of single runs into ``<out>/<task><tag>.json``, with its curves and latent plots."""
    runs = [json.loads(Path(f).read_text()) for f in unit_files]
    if not runs:
        raise ValueError(f"no results files of single runs to merge for {task}{tag} (looked in {out / 'runs'})")
    first = runs[0]
    for r in runs:
        if (r["task"], r["timesteps"], r["episodes"]) != (task, first["timesteps"], first["episodes"]):
            raise ValueError(f"{r['task']} {r['method']} seed {r['seed']}: not the task, budget or evaluation of the others")
    runs.sort(key=lambda r: (r["method"], r["seed"]))
    report = {
        "command": command,
        "run_commands": sorted({r.pop("command") for r in runs}),
        "task": task,
        "timesteps": first["timesteps"],
        "eval_episodes": first["episodes"],
        "versions": first["versions"],
        **({"expert": expert} if (expert := expert_evaluation(runs)) else {}),
        "summary": summarize(runs, expert),
        "runs": runs,
    }
    stem = out / f"{task}{tag}"
    path = stem.with_name(stem.name + ".json")
    path.write_text(json.dumps(report, indent=2))
    print(json.dumps(report["summary"], indent=2))
    print(f"wrote {path}", *write_figures(report, stem), sep="\n")
    return path


def _add_run_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--task", required=True, help="env id with an entry in zoo_configs/hgail.yml")
    parser.add_argument("--timesteps", type=float, default=None, help="budget per run (default: the config's n_timesteps)")
    parser.add_argument(
        "--hyperparams", type=json.loads, default={}, help="JSON overrides of the config, e.g. '{\"mi_coef\": 0.5}'"
    )
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--tag", default="", help="suffix of the results file name, written --tag=-name")
    parser.add_argument("--out", type=Path, default=Path("results"), help="folder for the results files")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m sb3_hgail.benchmark",
        description=__doc__.split("\n\n")[0],
        epilog="Commands: `run` trains one (task, method, seed) and writes its own results file; `merge` turns such "
        "files into the results file, curves and latent plots. Without a command, runs the grid below locally "
        "(--workers at a time) and merges it.",
    )
    _add_run_arguments(parser)
    parser.add_argument("--seeds", type=int, default=3, help="number of seeds (0, 1, ...)")
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--method", nargs="+", default=["hgail"], choices=METHODS, help="methods to train and evaluate")
    parser.add_argument("--ppo", action="store_true", help="also train plain PPO on the same settings, for the cost ratio")
    parser.add_argument("--workers", type=int, default=2, help="runs in parallel (one core each)")
    return parser


def build_unit_parsers() -> tuple[argparse.ArgumentParser, argparse.ArgumentParser]:
    run_parser = argparse.ArgumentParser(prog="python -m sb3_hgail.benchmark run", description=run_unit.__doc__)
    _add_run_arguments(run_parser)
    run_parser.add_argument("--method", required=True, choices=METHODS)
    run_parser.add_argument("--seed", type=int, required=True)
    run_parser.add_argument(
        "--checkpoint-every",
        type=int,
        help="save HierGAIL, PPO or GAIL every N env steps under OUT/checkpoints/, and resume from there when run again",
    )
    merge_parser = argparse.ArgumentParser(prog="python -m sb3_hgail.benchmark merge", description=merge.__doc__)
    merge_parser.add_argument("--task", required=True)
    merge_parser.add_argument("--tag", default="")
    merge_parser.add_argument("--out", type=Path, default=Path("results"))
    merge_parser.add_argument("files", nargs="*", type=Path, help="results files of single runs (default: all of task+tag)")
    return run_parser, merge_parser


def unit_files(out: Path, task: str, tag: str) -> list[Path]:
    """Every results file of a single run of ``task`` with ``tag`` under ``out/runs``."""
    return sorted(f for m in METHODS for f in (out / "runs").glob(f"{task}{tag}-{m}-seed*.json"))


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    command = "python -m sb3_hgail.benchmark " + shlex.join(argv)
    run_parser, merge_parser = build_unit_parsers()
    if argv[:1] == ["run"]:
        args = run_parser.parse_args(argv[1:])
        timesteps = int(args.timesteps or task_hyperparameters(args.task)["n_timesteps"])
        spec = (args.task, args.seed, timesteps, args.hyperparams, args.eval_episodes, args.out, args.tag, command)
        r = run_unit(args.method, *spec, checkpoint_every=args.checkpoint_every)
        print(f"{r['method']} seed {r['seed']}: {_outcome(r)}; wrote the results file of the run")
        return
    if argv[:1] == ["merge"]:
        args = merge_parser.parse_args(argv[1:])
        merge(args.task, args.tag, args.out, args.files or unit_files(args.out, args.task, args.tag), command)
        return
    args = build_parser().parse_args(argv)
    timesteps = int(args.timesteps or task_hyperparameters(args.task)["n_timesteps"])
    methods = list(dict.fromkeys([*args.method, *(["ppo"] if args.ppo else [])]))
    # Seed-major order, so that HierGAIL and PPO of a seed run side by side under the same load.
    jobs = [(m, s) for s in range(args.first_seed, args.first_seed + args.seeds) for m in methods]
    files = []
    # A fresh process per run, so that each run's time and peak memory are its own.
    with ProcessPoolExecutor(args.workers, mp_context=mp.get_context("spawn"), max_tasks_per_child=1) as pool:
        futures = [
            pool.submit(
                run_unit, m, args.task, s, timesteps, args.hyperparams, args.eval_episodes, args.out, args.tag, command
            )
            for m, s in jobs
        ]
        for future in as_completed(futures):
            r = future.result()
            files.append(unit_path(args.out, args.task, args.tag, r["method"], r["seed"]))
            print(f"[{len(files)}/{len(jobs)}] {r['method']} seed {r['seed']}: {_outcome(r)}", flush=True)
    merge(args.task, args.tag, args.out, files, command)


def _outcome(r: dict[str, Any]) -> str:
    standard = f" (standard {r['success_rate_standard']:.2f})" if "success_rate_standard" in r else ""
    success = "" if r["success_rate"] is None else f"success {r['success_rate']:.2f}{standard}, "
    return f"{success}return {r['return_mean']:.2f} +- {r['return_std']:.2f}, {r['train_seconds']:.0f} s"


if __name__ == "__main__":
    main()
