"""
Where HierGAIL's wall-clock time goes, beside PPO's at the same settings and budget.

    python -m sb3_hgail.cost --task MountainToyCar-v1 --timesteps 3e5 --out results/cost

Trains HierGAIL, then PPO, in this process on one thread, and times the parts of each loop. A part named
``parent/child`` is inside ``parent``: HierGAIL's rollouts hold the env steps (with T's draws, and the bare VecEnv
under the wrapper: the wrapper's own work is the difference) and the updates of D and Q and the learned reward,
which come between the rollout and PPO's update; its updates hold T's. Writes ``<out>/<task>.json`` with the
command and the versions. The parts are timed by wrapping the methods of the trained objects, which adds about a
microsecond a call; ``python -m sb3_hgail.benchmark ... --ppo --workers 2`` is the cost measure without it.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

from sb3_hgail.benchmark import make_task
from sb3_hgail.demos.manifest import package_versions


class Stopwatch:
    """Seconds and calls per named part, from methods wrapped with :meth:`wrap`; ``running`` holds the parts in progress."""

    def __init__(self):
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self.running: set[str] = set()

    def wrap(self, owner: Any, method: str, part: str | Callable[[], str]) -> None:
        """Time each call of ``owner.method`` under ``part`` (a name, or a function that names the part of each call)."""
        inner = getattr(owner, method)
        name = part if callable(part) else lambda: part

        def timed(*args, **kwargs):
            key, start = name(), time.perf_counter()
            self.running.add(key)
            try:
                return inner(*args, **kwargs)
            finally:
                self.running.discard(key)
                self.seconds[key] += time.perf_counter() - start
                self.calls[key] += 1

        setattr(owner, method, timed)  # on the instance: the class, and other models, stay as they are


def profile(method: str, task: str, timesteps: int, seed: int, overrides: dict[str, Any]) -> dict[str, Any]:
    """Train ``method`` (``"hgail"`` or ``"ppo"``) for ``timesteps`` and return its total and per-part seconds."""
    import torch as th

    from sb3_hgail.baselines import build_learner

    threads = th.get_num_threads()
    th.set_num_threads(1)
    try:
        env, hyperparameters = make_task(task, seed, overrides, method=method)
        model = build_learner(method, env, seed, hyperparameters)
        watch = Stopwatch()
        watch.wrap(model, "collect_rollouts", "rollouts")
        watch.wrap(model, "train", "updates")
        if method == "hgail":
            watch.wrap(model, "pretrain", "pre-training")
            watch.wrap(model, "_train_discriminator", "rollouts/D update")
            watch.wrap(model, "_train_posterior", "rollouts/Q update")
            watch.wrap(model, "_learned_reward", "rollouts/learned reward")
            pretraining = lambda: "pre-training" in watch.running  # noqa: E731
            watch.wrap(model, "_train_transition", lambda: "pre-training/T" if pretraining() else "updates/T")
            watch.wrap(model.env, "step_wait", "rollouts/env steps")
            watch.wrap(model.env.venv, "step_wait", "rollouts/env steps/bare VecEnv")
            watch.wrap(model.env, "_draw", "rollouts/env steps/T's draws")  # resets included
        start = time.perf_counter()
        model.learn(timesteps)
        total = time.perf_counter() - start
    finally:
        th.set_num_threads(threads)
    parts = {part: {"seconds": watch.seconds[part], "calls": watch.calls[part]} for part in sorted(watch.seconds)}
    return {"method": method, "train_seconds": total, "parts": parts}


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", required=True)
    parser.add_argument("--timesteps", type=float, default=3e5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--hyperparams", type=json.loads, default={}, help="JSON overrides of the zoo entry")
    parser.add_argument("--out", type=Path, default=Path("results/cost"))
    args = parser.parse_args(argv)
    runs = [profile(m, args.task, int(args.timesteps), args.seed, args.hyperparams) for m in ("hgail", "ppo")]
    report = {
        "command": "python -m sb3_hgail.cost " + shlex.join(argv),
        "versions": package_versions(),
        "task": args.task,
        "timesteps": int(args.timesteps),
        "seed": args.seed,
        "runs": runs,
        "hgail_over_ppo_time_ratio": runs[0]["train_seconds"] / runs[1]["train_seconds"],
    }
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / f"{args.task}.json"
    path.write_text(json.dumps(report, indent=2))
    for run in runs:
        print(f"{run['method']}: {run['train_seconds']:.1f} s")
        for part, timing in run["parts"].items():  # sorted by name, so each part follows its parent
            label = "  " * part.count("/") + part.rsplit("/", 1)[-1]
            print(f"  {label:40s} {timing['seconds']:8.2f} s  {timing['calls']:6d} calls")
    print(f"HierGAIL / PPO: {report['hgail_over_ppo_time_ratio']:.2f}; wrote {path}")


if __name__ == "__main__":
    main()
