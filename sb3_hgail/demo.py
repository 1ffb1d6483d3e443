"""
``make demo``: train HierGAIL on MountainToyCar-v1 from the shipped demonstrations, then print its success rate
over 100 evaluation episodes and plot the sub-task latent of one episode.

    python -m sb3_hgail.demo [--timesteps N] [--seed S]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch as th

TASK = "MountainToyCar-v1"
# The reliability runs' budget: 300k steps solve the task on seed 0 at the zoo entry's setting (results/runs/,
# MountainToyCar-v1-300k-label-tau-0.03-chain-4-beta-lr-0.1-temperature-0.5-0.1-pretrain-chain-16-lean-t-hgail-seed0.json).
DEMO_TIMESTEPS = 300_000


def main(argv: list[str] | None = None) -> None:
    from sb3_hgail import HierGAIL
    from sb3_hgail.benchmark import evaluate, make_task
    from sb3_hgail.plot_latent import plot_latent

    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.demo", description=__doc__.split("\n\n")[0])
    parser.add_argument("--timesteps", type=float, default=DEMO_TIMESTEPS, help="training budget")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="where the model and the latent plot go")
    args = parser.parse_args(argv)
    th.set_num_threads(1)
    timesteps = int(args.timesteps)
    env, hyperparameters = make_task(TASK, args.seed)
    policy = hyperparameters.pop("policy")
    model = HierGAIL(policy, env, seed=args.seed, verbose=0, tensorboard_log=str(args.out / "tb"), **hyperparameters)
    print(f"training HierGAIL on {TASK} from the shipped demonstrations for {timesteps} steps (seed {args.seed})")
    model.learn(timesteps, progress_bar=True)
    model.save(args.out / "hgail_toycar.zip")
    result = evaluate(model, TASK, n_episodes=100, seed=10_000 + args.seed)
    plot_latent(model, TASK, args.out / "latent.png", seed=args.seed)
    print(
        f"{TASK}: success rate {result['success_rate']:.2f} over 100 episodes, "
        f"return {result['return_mean']:.2f} +- {result['return_std']:.2f}"
    )
    print(f"model: {args.out / 'hgail_toycar.zip'}, latent plot: {args.out / 'latent.png'}, tensorboard: {args.out / 'tb'}")


if __name__ == "__main__":
    main()
