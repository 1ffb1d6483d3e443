"""
Expert demonstrations for the compound tasks: made with stock SB3 experts, stored in imitation's format.

``load("MountainToyCar-v1")`` gives the bundled demonstrations as imitation trajectories, checked against the
env's spaces; ``python -m sb3_hgail.demos`` regenerates them, ``python -m sb3_hgail.demos inspect`` shows them.
See ``docs/demos.md`` for the format and the provenance recorded in each manifest.
"""

from sb3_hgail.demos.experts import (
    DEFAULT_EXPERT_ALGOS,
    ExpertEvaluation,
    ExpertInfo,
    evaluate_expert,
    expert_env_id,
    load_expert,
    save_expert,
    train_expert,
    zoo_hyperparams,
)
from sb3_hgail.demos.load import BUNDLED_ENV_IDS, bundled_demos_path, bundled_demos_root, check_trajectory, load
from sb3_hgail.demos.manifest import manifest_path, read_manifest, verify_manifest
from sb3_hgail.demos.pipeline import make_demonstrations, solved_expert
from sb3_hgail.demos.record import KEEP_RULE, Recording, observation_projection, record_demonstrations
from sb3_hgail.demos.summary import plot_demonstrations, reversal_positions, summarize

__all__ = [
    "BUNDLED_ENV_IDS",
    "DEFAULT_EXPERT_ALGOS",
    "KEEP_RULE",
    "ExpertEvaluation",
    "ExpertInfo",
    "Recording",
    "bundled_demos_path",
    "bundled_demos_root",
    "check_trajectory",
    "evaluate_expert",
    "expert_env_id",
    "load",
    "load_expert",
    "make_demonstrations",
    "manifest_path",
    "observation_projection",
    "plot_demonstrations",
    "read_manifest",
    "record_demonstrations",
    "reversal_positions",
    "save_expert",
    "solved_expert",
    "summarize",
    "train_expert",
    "verify_manifest",
    "zoo_hyperparams",
]
