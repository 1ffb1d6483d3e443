"""
What D, Q and T did in a benchmark's HierGAIL runs: each ``training_log`` key averaged over a stretch of training.

    python -m sb3_hgail.log_means results/MountainToyCarContinuous-v1-300k-beta-lr-0.1.json --from 2e5

Prints, as JSON per results file, the mean of each logged value (D's accuracies, Q's log-likelihood, T's NLL and
KL, beta, the MI reward, ...) over the iterations logged at ``--from`` env steps or later, first per seed, then
over the seeds. Values a run did not log at an iteration (``null``) are left out of its mean, and a seed that never
logged a key is left out of that key's mean over the seeds. Runs without a ``training_log`` (other methods) are skipped.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from sb3_hgail.diagnose import print_json


def log_means(runs: list[dict[str, Any]], start: float = 0.0) -> dict[str, Any]:
    """Per seed and over the seeds, the mean of each ``training_log`` key over the iterations from ``start`` steps on."""
    per_seed: dict[int, dict[str, float]] = {}
    for run in runs:
        log = run.get("training_log")
        if not log:
            continue
        if run["seed"] in per_seed:
            raise ValueError(f"seed {run['seed']} appears twice; expected one run per seed")
        steps = np.asarray(log["timesteps"], dtype=float)
        if not (steps >= start).any():
            last = f"its last: {steps[-1]:g}" if steps.size else "it logged none"
            raise ValueError(f"seed {run['seed']}: no iteration logged at {start:g} steps or later ({last})")
        means = {}
        for key, values in log.items():
            if key == "timesteps":
                continue
            kept = [v for v, step in zip(values, steps, strict=True) if step >= start and v is not None]
            if kept:
                means[key] = float(np.mean(kept))
        per_seed[run["seed"]] = means
    if not per_seed:
        raise ValueError("no run has a training_log; expected the results of HierGAIL runs of sb3_hgail.benchmark")
    keys = sorted({key for means in per_seed.values() for key in means})
    over_seeds = {key: float(np.mean([m[key] for m in per_seed.values() if key in m])) for key in keys}
    return {"from_timesteps": start, "seeds": sorted(per_seed), "mean": over_seeds, "per_seed": per_seed}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.log_means", description=__doc__.split("\n\n")[0])
    parser.add_argument("results", nargs="+", type=Path, help="results files of sb3_hgail.benchmark")
    parser.add_argument("--from", dest="start", type=float, default=0.0, help="first env step to average from")
    parser.add_argument("--out", type=Path, help="also write the JSON to this file")
    args = parser.parse_args(argv)
    report = {}
    for path in args.results:
        results = json.loads(path.read_text())
        if "runs" not in results:
            raise ValueError(f"{path}: no 'runs'; expected a results file that sb3_hgail.benchmark writes or merges")
        try:
            report[str(path)] = log_means([r for r in results["runs"] if r.get("method") == "hgail"], args.start)
        except ValueError as error:
            raise ValueError(f"{path}: {error}") from error
    print_json(report, args.out)


if __name__ == "__main__":
    main()
