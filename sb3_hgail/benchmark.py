"""
Train, evaluate over 100 episodes as the paper does, and write the results with their provenance.

    python -m sb3_hgail.benchmark --task MountainToyCar-v1 --seeds 3

Each run is a separate process, so its wall-clock time and peak memory are its own. With ``--ppo``,
plain SB3 PPO is trained beside it on the same env, settings and budget, and the cost ratio is reported.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import resource
import shlex
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np

from sb3_hgail.baselines import METHODS
from sb3_hgail.common.config import ZOO_ONLY_KEYS, task_hyperparameters
from sb3_hgail.demos.manifest import package_versions


def make_task(task: str, seed: int, overrides: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
    """
    The task's vectorised env (``n_envs`` of the config, seeded) and the constructor arguments of its config entry
    (``policy`` included), with ``overrides`` applied and rl-zoo's own keys removed.
    """
    from stable_baselines3.common.env_util import make_vec_env

    hyperparameters = {**task_hyperparameters(task), **(overrides or {})}
    env = make_vec_env(task, n_envs=hyperparameters.pop("n_envs", 1), seed=seed)
    return env, {k: v for k, v in hyperparameters.items() if k not in ZOO_ONLY_KEYS}


def evaluate(model: Any, task: str, n_episodes: int, seed: int) -> dict[str, Any]:
    """Average return +- std and success rate over ``n_episodes`` deterministic episodes."""
    import gymnasium as gym
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor

    successes: list[bool] = []

    def record_success(local: dict[str, Any], _: dict[str, Any]) -> None:
        if local["done"]:
            successes.append(bool(local["info"].get("is_success", False)))

    env = Monitor(gym.make(task))
    env.reset(seed=seed)
    returns, lengths = evaluate_policy(
        model, env, n_eval_episodes=n_episodes, deterministic=True, return_episode_rewards=True, callback=record_success
    )
    return {
        "episodes": n_episodes,
        "return_mean": float(np.mean(returns)),
        "return_std": float(np.std(returns)),
        "length_mean": float(np.mean(lengths)),
        "success_rate": float(np.mean(successes)),
    }


def run(method: str, task: str, seed: int, timesteps: int, overrides: dict[str, Any], n_eval: int) -> dict[str, Any]:
    """One training run and its evaluation."""
    import torch as th

    from sb3_hgail.baselines import train_method

    th.set_num_threads(1)
    env, hyperparameters = make_task(task, seed, overrides)
    start = time.perf_counter()
    model = train_method(method, task, env, seed, timesteps, dict(hyperparameters))
    train_seconds = time.perf_counter() - start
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
        "steps_per_second": timesteps / train_seconds,
        "peak_memory_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        **evaluate(model, task, n_eval, seed=10_000 + seed),
        **(subtasks(model, task, n_eval, seed=20_000 + seed) if hasattr(model, "transition") else {}),
    }


def subtasks(model: Any, task: str, n_episodes: int, seed: int) -> dict[str, Any]:
    """Sub-task discovery scores of a latent model over ``n_episodes`` deterministic episodes (toy cars only)."""
    from sb3_hgail.common.subtasks import subtask_scores
    from sb3_hgail.plot_latent import latent_episode

    episodes = [latent_episode(model, task, seed + i) for i in range(n_episodes)]
    if "pushing_right" not in episodes[0] or np.isnan(episodes[0]["pushing_right"]).all():
        return {}
    return {"subtasks": subtask_scores(episodes)}


def summarize(runs: list[dict[str, Any]]) -> dict[str, Any]:
    summary: dict[str, Any] = {}
    for method in sorted({r["method"] for r in runs}):
        mine = [r for r in runs if r["method"] == method]
        summary[method] = {
            "seeds": [r["seed"] for r in mine],
            "success_rate_per_seed": [r["success_rate"] for r in mine],
            "return_mean_per_seed": [r["return_mean"] for r in mine],
            "success_rate_mean": float(np.mean([r["success_rate"] for r in mine])),
            "return_mean": float(np.mean([r["return_mean"] for r in mine])),
            "return_std_across_seeds": float(np.std([r["return_mean"] for r in mine])),
            "train_seconds_mean": float(np.mean([r["train_seconds"] for r in mine])),
            "peak_memory_mb_max": float(np.max([r["peak_memory_mb"] for r in mine])),
        }
        if all("subtasks" in r for r in mine):
            for key in ("threshold_accuracy", "nmi", "switches_per_episode"):
                summary[method][f"subtask_{key}_mean"] = float(np.mean([r["subtasks"][key] for r in mine]))
    if "hgail" in summary and "ppo" in summary:
        summary["hgail_over_ppo_time_ratio"] = summary["hgail"]["train_seconds_mean"] / summary["ppo"]["train_seconds_mean"]
    return summary


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.benchmark", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", required=True, help="env id with an entry in zoo_configs/hgail.yml")
    parser.add_argument("--seeds", type=int, default=3, help="number of seeds (0, 1, ...)")
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--timesteps", type=float, default=None, help="budget per run (default: the config's n_timesteps)")
    parser.add_argument("--method", nargs="+", default=["hgail"], choices=METHODS, help="methods to train and evaluate")
    parser.add_argument("--ppo", action="store_true", help="also train plain PPO on the same settings, for the cost ratio")
    parser.add_argument(
        "--hyperparams", type=json.loads, default={}, help="JSON overrides of the config, e.g. '{\"mi_coef\": 0.5}'"
    )
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2, help="runs in parallel (one core each)")
    parser.add_argument("--tag", default="", help="suffix of the results file name, written --tag=-name")
    parser.add_argument("--out", type=Path, default=Path("results"), help="folder for the results file")
    args = parser.parse_args(argv)
    timesteps = int(args.timesteps or task_hyperparameters(args.task)["n_timesteps"])
    methods = list(dict.fromkeys([*args.method, *(["ppo"] if args.ppo else [])]))
    # Seed-major order, so that HierGAIL and PPO of a seed run side by side under the same load.
    jobs = [(m, s) for s in range(args.first_seed, args.first_seed + args.seeds) for m in methods]
    runs: list[dict[str, Any]] = []
    # A fresh process per run, so that each run's time and peak memory are its own.
    with ProcessPoolExecutor(args.workers, mp_context=mp.get_context("spawn"), max_tasks_per_child=1) as pool:
        futures = [pool.submit(run, m, args.task, s, timesteps, args.hyperparams, args.eval_episodes) for m, s in jobs]
        for future in as_completed(futures):
            result = future.result()
            runs.append(result)
            print(
                f"[{len(runs)}/{len(jobs)}] {result['method']} seed {result['seed']}: success {result['success_rate']:.2f}, "
                f"return {result['return_mean']:.2f} +- {result['return_std']:.2f}, {result['train_seconds']:.0f} s",
                flush=True,
            )
    report = {
        "command": "python -m sb3_hgail.benchmark " + shlex.join(sys.argv[1:] if argv is None else argv),
        "task": args.task,
        "timesteps": timesteps,
        "eval_episodes": args.eval_episodes,
        "versions": package_versions(),
        "summary": summarize(runs),
        "runs": sorted(runs, key=lambda r: (r["method"], r["seed"])),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / f"{args.task}{args.tag}.json"
    path.write_text(json.dumps(report, indent=2))
    print(json.dumps(report["summary"], indent=2))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
