"""
``python -m sb3_hgail.demos``: make the bundled demonstrations, look at demonstrations, or export them to Minari.

With no arguments it regenerates every bundled file from scratch (experts included) in ``demos/`` of the checkout
(or in ``$SB3_HGAIL_DEMOS``). An install from a wheel reads its bundled demonstrations from inside the package,
which is no place to write: there ``make`` needs ``--out``.
"""

from __future__ import annotations

import argparse
import json
import logging
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path

import torch

from sb3_hgail.demos.experts import ALGOS, SCRIPTED, default_expert_algo
from sb3_hgail.demos.load import BUNDLED_ENV_IDS, DEMOS_ENV_VAR, bundled_demos_root, load
from sb3_hgail.demos.minari_io import datasets_root, default_dataset_id, export_bundled
from sb3_hgail.demos.pipeline import make_demonstrations
from sb3_hgail.demos.summary import plot_demonstrations, summarize
from sb3_hgail.paths import is_installed_data

COMMANDS = ("make", "inspect", "export-minari")
# Episodes kept by `make` where it is not told: the number each bundled set has. A MuJoCo episode is 1,000 steps,
# so 25 of them weigh a few MB; Fetch's are 50 steps.
DEFAULT_EPISODES = 60
BUNDLED_EPISODES = {"FetchPickAndPlaceFlat-v1": 200, "Hopper-v5": 25, "HalfCheetah-v5": 25, "Walker2d-v5": 25}
# The default expert's budget where the shipped set came from a checkpoint before rl-zoo's budget (docs/demos.md).
BUNDLED_TIMESTEPS = {"HalfCheetah-v5": 800_000, "Hopper-v5": 300_000, "Walker2d-v5": 300_000}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m sb3_hgail.demos",
        description="Expert demonstrations for the compound tasks. Without a command, runs `make` "
        "(with no arguments at all: regenerate every bundled file, experts included).",
        epilog="Options without a command go to `make`; see `python -m sb3_hgail.demos make --help`. "
        "Format and provenance: docs/demos.md.",
    )
    commands = parser.add_subparsers(dest="command")
    make = commands.add_parser("make", help="train or load an expert, record demonstrations, write them with a manifest")
    make.add_argument(
        "--env",
        action="append",
        dest="envs",
        metavar="ENV_ID",
        help=f"task to make demonstrations for (repeatable; default: {', '.join(BUNDLED_ENV_IDS)})",
    )
    make.add_argument(
        "--algo",
        choices=[*sorted(ALGOS), SCRIPTED],
        help="expert algorithm (default: dqn for the discrete car, sac for the continuous one, "
        "the scripted controller for Fetch)",
    )
    make.add_argument("--expert", metavar="ZIP", help="use this SB3 model zip instead of training an expert")
    make.add_argument(
        "--timesteps",
        type=int,
        help="the expert's training budget (default: the shipped set's where it differs from rl-zoo's, "
        f"{', '.join(f'{env_id} {steps:,}' for env_id, steps in BUNDLED_TIMESTEPS.items())}; rl-zoo's elsewhere)",
    )
    make.add_argument(
        "--hyperparams",
        type=json.loads,
        help="JSON constructor arguments that replace the zoo's, e.g. '{\"batch_size\": 256}' (policy_kwargs as rl-zoo "
        "writes them, a string)",
    )
    make.add_argument(
        "--checkpoint-dir",
        type=Path,
        help="checkpoint the expert's training (model and replay buffer) there, and resume from it when run again",
    )
    make.add_argument(
        "--checkpoint-every", type=int, default=50_000, help="env steps between checkpoints (default: %(default)s)"
    )
    make.add_argument(
        "--episodes",
        type=int,
        help=f"successful episodes to keep (default: as many as the bundled set has, {DEFAULT_EPISODES} elsewhere)",
    )
    make.add_argument("--max-attempts", type=int, help="most episodes to record (default: 3 x --episodes)")
    make.add_argument("--seed", type=int, default=0, help="training seed; episode i is reset with seed + i (default: 0)")
    make.add_argument("--eval-episodes", type=int, default=100, help="expert evaluation episodes (default: 100)")
    make.add_argument("--out", type=Path, help=f"output folder (default: {default_out() or 'none, required here'})")
    make.add_argument("--no-progress", action="store_true", help="hide the progress bars")
    inspect = commands.add_parser("inspect", help="print a summary of demonstrations and plot them to a PNG")
    inspect.add_argument(
        "sources", nargs="*", help=f"demonstration folders or env ids (default: {', '.join(BUNDLED_ENV_IDS)})"
    )
    inspect.add_argument("--env", help="env id to check the folders against")
    inspect.add_argument("--plot", type=Path, default=Path("demos-inspection.png"), help="PNG to write (default: %(default)s)")
    inspect.add_argument("--episodes", type=int, default=5, help="episodes to list and trace (default: 5)")
    export = commands.add_parser(
        "export-minari", help="write bundled demonstrations as local Minari datasets, sub-task infos kept"
    )
    export.add_argument("envs", nargs="*", metavar="ENV_ID", help=f"default: {', '.join(BUNDLED_ENV_IDS)}")
    export.add_argument("--dataset-id", help=f"the Minari id to write (one env only; default: {default_dataset_id('ENV_ID')})")
    return parser


def default_out() -> Path | None:
    """The bundled folder, where ``make`` writes by default; ``None`` when that is the installed package's copy."""
    root = bundled_demos_root()
    return None if is_installed_data(root) else root


def run_make(args: argparse.Namespace, command: str) -> None:
    envs = args.envs or list(BUNDLED_ENV_IDS)
    if args.expert and len(envs) != 1:
        parser_error(f"--expert needs exactly one --env, got {envs}")
    out = args.out or default_out()
    if out is None:
        parser_error(
            f"the bundled demonstrations are those installed with the package ({bundled_demos_root()}), "
            "which are not to be written over: pass --out DIR (e.g. --out demos), "
            f"and load them with sb3_hgail.demos.load(DIR/ENV_ID) or by setting ${DEMOS_ENV_VAR}=DIR"
        )
    for env_id in envs:
        folder = make_demonstrations(
            env_id,
            out,
            expert_path=args.expert,
            algo=args.algo,
            n_timesteps=_budget(args, env_id),
            n_episodes=BUNDLED_EPISODES.get(env_id, DEFAULT_EPISODES) if args.episodes is None else args.episodes,
            seed=args.seed,
            eval_episodes=args.eval_episodes,
            max_attempts=args.max_attempts,
            overrides=_overrides(args.hyperparams),
            checkpoint_dir=args.checkpoint_dir,
            checkpoint_every=args.checkpoint_every,
            command=command,
            progress_bar=not args.no_progress,
        )
        print(summarize(load(folder, env_id), name=str(folder)))


def _budget(args: argparse.Namespace, env_id: str) -> int | None:
    """--timesteps, else the shipped set's budget when the expert is the default one, else None (rl-zoo's)."""
    if args.timesteps is not None or args.expert or args.algo not in (None, default_expert_algo(env_id)):
        return args.timesteps
    return BUNDLED_TIMESTEPS.get(env_id)


def _overrides(hyperparams: dict | None) -> dict | None:
    if hyperparams and isinstance(hyperparams.get("policy_kwargs"), str):
        hyperparams = {**hyperparams, "policy_kwargs": eval(hyperparams["policy_kwargs"], {"dict": dict, "nn": torch.nn})}
    return hyperparams


def run_inspect(args: argparse.Namespace) -> None:
    sources = args.sources or list(BUNDLED_ENV_IDS)
    groups = {source: load(source, args.env) for source in sources}
    for source, trajectories in groups.items():
        print(summarize(trajectories, name=source, n_episodes=args.episodes))
    plot_demonstrations(groups, args.plot, n_traces=args.episodes)
    print(f"plot written to {args.plot}")


def run_export(args: argparse.Namespace) -> None:
    envs = args.envs or list(BUNDLED_ENV_IDS)
    if args.dataset_id and len(envs) != 1:
        parser_error(f"--dataset-id needs exactly one env, got {envs}")
    for env_id in envs:
        dataset_id = args.dataset_id or default_dataset_id(env_id)
        if (datasets_root() / dataset_id).exists():  # Minari never writes over a dataset
            sys.exit(f"error: Minari dataset {dataset_id} exists already in {datasets_root()}; `minari delete {dataset_id}` "
                     "removes it, or pass another --dataset-id")  # fmt: skip
        dataset = export_bundled(env_id, dataset_id)
        print(f"{env_id}: {dataset.total_episodes} episodes, {dataset.total_steps} steps -> Minari dataset {dataset.id}")


def parser_error(message: str) -> None:
    build_parser().error(message)


def main(argv: Sequence[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    # Training and replay are small networks; one thread is fastest and leaves the other cores alone.
    torch.set_num_threads(1)
    logging.basicConfig(level=logging.WARNING, format="%(message)s")
    logging.getLogger("sb3_hgail").setLevel(logging.INFO)
    command = shlex.join(["python", "-m", "sb3_hgail.demos", *argv])
    if not argv or argv[0] not in (*COMMANDS, "-h", "--help"):
        argv = ["make", *argv]
    args = build_parser().parse_args(argv)
    if args.command == "inspect":
        run_inspect(args)
    elif args.command == "export-minari":
        run_export(args)
    else:
        run_make(args, command)


if __name__ == "__main__":
    main()
