"""
How well the experts' own push tells the toy cars' sub-task (the sign of the hidden velocity) in demonstrations.

    python -m sb3_hgail.push_scores demos/MountainToyCarContinuous-v1 demos/weak/MountainToyCarContinuous-v1

Prints, as JSON per folder, the best accuracy of a threshold on the first action dimension as a predictor of
``pushing_right``, the score ``subtasks``' ``action_threshold_accuracy`` gives the agent's own episodes. A latent
that follows the push, as Q's labels of (s_t, a_t) do on the position-only cars, scores about this.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sb3_hgail.common.subtasks import push_threshold_accuracy
from sb3_hgail.demos import load
from sb3_hgail.diagnose import print_json


def push_scores(path: str | Path) -> dict[str, float | int]:
    """
    The push's threshold accuracy against ``pushing_right`` over the demonstrations in ``path``, and their steps.
    The discrete car's push is its action index (0 left, 1 idle, 2 right), so a threshold puts idling on one side.
    """
    trajectories = load(path)
    if any(t.infos is None or any("pushing_right" not in info for info in t.infos) for t in trajectories):
        raise ValueError(f"{path}: its steps' infos have no 'pushing_right'; expected a toy car's demonstrations")
    episodes = [
        {"action": t.acts, "pushing_right": np.array([info["pushing_right"] for info in t.infos])} for t in trajectories
    ]
    return {"action_threshold_accuracy": push_threshold_accuracy(episodes), "steps": sum(len(t.acts) for t in trajectories)}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.push_scores", description=__doc__.split("\n\n")[0])
    parser.add_argument("demonstrations", nargs="+", help="folders of toy-car demonstrations")
    parser.add_argument("--out", type=Path, help="also write the JSON to this file")
    args = parser.parse_args(argv)
    print_json({str(path): push_scores(path) for path in args.demonstrations}, args.out)


if __name__ == "__main__":
    main()
