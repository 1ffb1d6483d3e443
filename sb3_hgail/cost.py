"""
Where HierGAIL's wall-clock time goes, beside PPO's at the same settings and budget.

    python -m sb3_hgail.cost --task MountainToyCar-v1 --timesteps 3e5 --out results/cost

Trains HierGAIL, then PPO, in this process on one thread, and times each part of HierGAIL's loop that PPO does not
have: the CVAE pre-training, the task-transition wrapper's work at every env step (T's draws and the bookkeeping of
c_{t-1} and log T), the updates of D, Q and T, and the learned reward. Writes ``<out>/<task>.json`` with the command
and the versions. The parts are timed by wrapping the methods of the trained objects, which adds a few microseconds
a call; ``python -m sb3_hgail.benchmark ... --ppo --workers 2`` is the cost measure without it.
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
    """Seconds and calls per named part, from methods wrapped with :meth:`wrap`."""

    def __init__(self):
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)

    def wrap(self, owner: Any, method: str, part: str | Callable[[], str]) -> None:
        """Time each call of ``owner.method`` under ``part`` (a name, or a function that names the part of each call)."""
        inner = getattr(owner, method)
        name = part if callable(part) else lambda: part

        def timed(*args, **kwargs):
            key, start = name(), time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.seconds[key] += time.perf_counter() - start
                self.calls[key] += 1

        setattr(owner, method, timed)  # on the instance: the class, and other models, stay as they are


def profile(method: str, task: str, timesteps: int, seed: int, overrides: dict[str, Any]) -> dict[str, Any]:
    """Train ``method`` (``"hgail"`` or ``"ppo"``) for ``timesteps`` and return its total and per-part seconds."""
    import torch as th

    from sb3_hgail.baselines import build_learner

    th.set_num_threads(1)
    env, hyperparameters = make_task(task, seed, overrides, method=method)
    model = build_learner(method, env, seed, hyperparameters)
    watch = Stopwatch()
    watch.wrap(model, "collect_rollouts", "rollouts, with HierGAIL's D, Q and reward")
    watch.wrap(model, "train", "updates: PPO's, and HierGAIL's T")
    if method == "hgail":
        watch.wrap(model, "pretrain", "CVAE pre-training (Q, policy, then T)")
        watch.wrap(model, "_train_discriminator", "D update")
        watch.wrap(model, "_train_posterior", "Q update")
        watch.wrap(model, "_learned_reward", "learned reward")
        # pretrain() fits T too, in its own rounds, before it sets `pretrained`.
        watch.wrap(model, "_train_transition", lambda: "T update" if model.pretrained else "T in pre-training")
        watch.wrap(model.env, "step_wait", "env steps, with the wrapper")
        watch.wrap(model.env.venv, "step_wait", "env steps, without the wrapper")
        watch.wrap(model.env, "_draw", "T's draws in the wrapper")
    start = time.perf_counter()
    model.learn(timesteps)
    total = time.perf_counter() - start
    parts = {part: {"seconds": watch.seconds[part], "calls": watch.calls[part]} for part in watch.seconds}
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
        for part, timing in sorted(run["parts"].items(), key=lambda item: -item[1]["seconds"]):
            print(f"  {part:45s} {timing['seconds']:8.2f} s  {timing['calls']:6d} calls")
    print(f"HierGAIL / PPO: {report['hgail_over_ppo_time_ratio']:.2f}; wrote {path}")


if __name__ == "__main__":
    main()
