"""
Which start positions of a toy car a model reaches the goal from, acting deterministically.

    python -m sb3_hgail.start_positions --env MountainToyCar-v1 demos/weak/experts/MountainToyCarFullState-v1-dqn.zip \
        results/models/MountainToyCar-v1-300k-weak-hgail-seed0.zip

The toy cars start at rest, at a position drawn uniformly from [-0.6, -0.4]. Each model runs one deterministic
episode from each of ``--points`` evenly spaced starts over that range: a HierGAIL zip on the task itself, any other
SB3 zip as an expert (``demos.experts.load_expert``) on the task's full-state twin. Prints, as JSON per model, the
share of starts it succeeds from and the starts it fails from. Demonstrations keep only an expert's successful
episodes, so the starts its expert fails from are starts no demonstration shows the way from.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th

from sb3_hgail.diagnose import print_json

LOW, HIGH = -0.6, -0.4  # MountainToyCarEnv's start range


def successes_by_start(model: Any, env_id: str, starts: np.ndarray) -> list[bool]:
    """One deterministic episode of ``model`` from each position in ``starts``; whether each reached the goal."""
    env = gym.make(env_id)
    reached = []
    for x in starts:
        observation, _ = env.reset(seed=0, options={"low": float(x), "high": float(x)})
        state, episode_start, done = None, np.ones(1, dtype=bool), False
        while not done:
            action, state = model.predict(observation, state=state, episode_start=episode_start, deterministic=True)
            observation, _, terminated, truncated, info = env.step(action)
            episode_start, done = np.zeros(1, dtype=bool), terminated or truncated
        reached.append(bool(info["is_success"]))
    env.close()
    return reached


def start_positions(path: str | Path, env_id: str, points: int = 41) -> dict[str, Any]:
    """The starts ``points`` apart over the range, and which of them the model at ``path`` fails from."""
    from sb3_hgail import HierGAIL
    from sb3_hgail.demos.experts import load_expert, on_raw_observations
    from sb3_hgail.envs import FULL_STATE_TWINS

    if env_id not in FULL_STATE_TWINS:
        raise ValueError(f"--env {env_id!r} is not a toy car; expected one of {sorted(FULL_STATE_TWINS)}")
    try:
        model, acting_env = HierGAIL.load(path, device="cpu"), env_id
    except ValueError:  # another algorithm's zip: an expert, on the full state
        model, acting_env = on_raw_observations(load_expert(path)[0]), FULL_STATE_TWINS[env_id]
    starts = np.linspace(LOW, HIGH, points)
    reached = successes_by_start(model, acting_env, starts)
    return {
        "env": acting_env,
        "success_rate": float(np.mean(reached)),
        "failed_starts": [round(float(x), 4) for x, ok in zip(starts, reached, strict=True) if not ok],
        "starts": points,
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.start_positions", description=__doc__.split("\n\n")[0])
    parser.add_argument("models", nargs="+", help="expert zips (provenance .json beside) or HierGAIL zips")
    parser.add_argument("--env", required=True, help="the toy car: MountainToyCar-v1 or MountainToyCarContinuous-v1")
    parser.add_argument("--points", type=int, default=41, help="evenly spaced starts over [-0.6, -0.4] (default: %(default)s)")
    parser.add_argument("--out", type=Path, help="also write the JSON to this file")
    args = parser.parse_args(argv)
    if args.points < 2:
        parser.error(f"--points {args.points}: expected at least 2")
    th.set_num_threads(1)
    print_json({str(path): start_positions(path, args.env, args.points) for path in args.models}, args.out)


if __name__ == "__main__":
    main()
