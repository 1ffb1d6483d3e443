"""
HierGAIL in the RL Baselines3 Zoo: registration into rl-zoo3's algorithm and sampler tables, and the defaults
that ``python -m sb3_hgail.train`` and ``python -m sb3_hgail.enjoy`` add to rl-zoo3's own command lines.

rl-zoo3 looks algorithms up by name in one ``ALGOS`` dict (imported by ``rl_zoo3``, ``rl_zoo3.train``,
``rl_zoo3.exp_manager`` and ``rl_zoo3.enjoy``) and hyperparameter samplers in ``HYPERPARAMS_SAMPLER``, so adding
entries there before its ``train()`` or ``enjoy()`` parses the command line is what puts HierGAIL in the zoo;
the zoo's own algorithms stay where they are. One more piece, :class:`LatentExperimentManager`, lines rl-zoo's
evaluation envs up with HierGAIL's training env (see there).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any
from unittest import mock

import optuna
import rl_zoo3
import rl_zoo3.enjoy
import rl_zoo3.exp_manager
import rl_zoo3.hyperparams_opt
import rl_zoo3.train
import rl_zoo3.utils
import sqlalchemy.exc
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.vec_env import VecEnv

import sb3_hgail  # noqa: F401  (registers the compound-task envs, so --gym-packages is not needed)
from sb3_hgail.common.config import DEFAULT_CONFIG, zoo_schedules
from sb3_hgail.hgail import HierGAIL, LatentSlotVecEnv

ALGO_NAME = "hgail"
HEARTBEAT_ENV_VAR = "SB3_HGAIL_HEARTBEAT_INTERVAL"
DEFAULT_HEARTBEAT_INTERVAL = 60
# Where rl-zoo3's train writes runs by default, which its enjoy does not look in by default.
DEFAULT_LOG_FOLDER = "logs"

# The modules that import rl-zoo3's algorithm table by name.
_ALGO_TABLES = (rl_zoo3, rl_zoo3.utils, rl_zoo3.train, rl_zoo3.exp_manager, rl_zoo3.enjoy)


def sample_hgail_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """
    Optuna sampler for HierGAIL: its own coefficients and the PPO settings they interact with most.

    The names of the sampled parameters are the constructor's, so a trial's ``params`` are its hyperparameters.
    Everything not sampled keeps the value of the yaml entry.

    :param trial: the optuna trial to sample from
    :param n_actions: size of a continuous action (unused; part of rl-zoo3's sampler signature)
    :param n_envs: number of training envs (unused)
    :param additional_args: rl-zoo3's extra sampler arguments (unused)
    :return: keyword arguments for :class:`HierGAIL`
    """
    return {
        "mi_coef": trial.suggest_float("mi_coef", 0.01, 1.0, log=True),
        "kl_limit": trial.suggest_float("kl_limit", 0.1, 5.0, log=True),
        "learning_rate": trial.suggest_float("learning_rate", 1e-5, 3e-3, log=True),
        "n_steps": trial.suggest_categorical("n_steps", [64, 128, 256, 512, 1024]),
        "pretrain_kl_coef": trial.suggest_float("pretrain_kl_coef", 0.01, 1.0, log=True),
    }


def convert_hgail_params(sampled_params: dict[str, Any]) -> dict[str, Any]:
    """The hyperparameters of a stored trial (``--trial-id``): the sampler already uses the constructor's names."""
    return dict(sampled_params)


def register(name: str = ALGO_NAME, algo: type[BaseAlgorithm] = HierGAIL) -> None:
    """
    Make ``algo`` available to rl-zoo3 as ``--algo name``, with :func:`sample_hgail_params` for ``-optimize``,
    and put :class:`LatentExperimentManager` in the place of rl-zoo3 train's ``ExperimentManager`` (it behaves
    as the zoo's for every algorithm but HierGAIL).

    Registering again is harmless. The zoo's own algorithms are left as they are.

    :param name: the name to give on rl-zoo3's ``--algo``
    :param algo: the algorithm class
    """
    for module in _ALGO_TABLES:
        module.ALGOS[name] = algo
    rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER[name] = sample_hgail_params
    rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER[name] = convert_hgail_params
    if not issubclass(rl_zoo3.train.ExperimentManager, LatentExperimentManager):
        rl_zoo3.train.ExperimentManager = LatentExperimentManager


def is_latent_algo(name: str) -> bool:
    """Whether rl-zoo3's ``--algo name`` is HierGAIL or a subclass of it."""
    algo = rl_zoo3.utils.ALGOS.get(name)
    return isinstance(algo, type) and issubclass(algo, HierGAIL)


class LatentExperimentManager(rl_zoo3.exp_manager.ExperimentManager):
    """
    rl-zoo3's experiment manager, with evaluation envs that line up with HierGAIL's training env: each is made
    under a :class:`~sb3_hgail.hgail.wrapper.LatentSlotVecEnv`, as ``HierGAIL.learn`` would put it for any
    ``EvalCallback``, so that every env rl-zoo3 holds is the one its callbacks use.
    """

    def create_envs(self, n_envs: int, eval_env: bool = False, no_log: bool = False) -> VecEnv:
        env = super().create_envs(n_envs, eval_env=eval_env, no_log=no_log)
        if eval_env and is_latent_algo(self.algo):
            env = LatentSlotVecEnv(env)
        return env

    @staticmethod
    def _preprocess_schedules(hyperparams: dict[str, Any]) -> dict[str, Any]:
        # rl-zoo3 reads "lin_<start>" for learning_rate and the clip ranges; zoo_schedules then reads HierGAIL's mi_coef.
        return zoo_schedules(rl_zoo3.exp_manager.ExperimentManager._preprocess_schedules(hyperparams))

    def hyperparameters_optimization(self) -> None:
        """
        rl-zoo3's, with a database ``--storage`` opened with optuna's heartbeat: each worker marks its running trial
        alive every ``$SB3_HGAIL_HEARTBEAT_INTERVAL`` seconds (default 60), and a trial not marked for twice that
        long, whose worker was killed, is set to FAIL when a worker next opens the study or starts a trial on it.
        """
        if self.storage is None or "://" not in self.storage:  # in memory, or a journal file
            return super().hyperparameters_optimization()
        storage = database_storage(self.storage, heartbeat_interval())
        create_study = optuna.create_study

        def create_study_with_heartbeat(**kwargs: Any) -> optuna.Study:
            study = create_study(**{**kwargs, "storage": storage})
            # Before rl-zoo counts the running trials against --max-total-trials: a dead worker's trial is not one.
            optuna.storages.fail_stale_trials(study)
            return study

        # rl-zoo3 hands its --storage string to optuna.create_study; hand it the storage object instead. The patch
        # holds for this call only, in this process (rl-zoo's own trials run in threads of it, after the study is made).
        with mock.patch.object(optuna, "create_study", create_study_with_heartbeat):
            super().hyperparameters_optimization()


def heartbeat_interval() -> int:
    """``$SB3_HGAIL_HEARTBEAT_INTERVAL``, whole seconds >= 1, or the default."""
    value = os.environ.get(HEARTBEAT_ENV_VAR, str(DEFAULT_HEARTBEAT_INTERVAL))
    if not value.isdigit() or int(value) < 1:
        raise ValueError(f"${HEARTBEAT_ENV_VAR} must be a whole number of seconds >= 1, got {value!r}")
    return int(value)


def database_storage(url: str, heartbeat_interval: int, attempts: int = 10) -> optuna.storages.RDBStorage:
    """
    optuna's storage on the database at ``url``, with a heartbeat. Workers started together on a new database all
    create optuna's tables (and PostgreSQL's enum types); all but one fail on a duplicate, and find the tables made
    when they try again.
    """
    for attempt in range(attempts):
        try:
            return optuna.storages.RDBStorage(url, heartbeat_interval=heartbeat_interval, grace_period=2 * heartbeat_interval)
        except (sqlalchemy.exc.IntegrityError, sqlalchemy.exc.ProgrammingError):
            if attempt == attempts - 1:
                raise
            time.sleep(1.0)
    raise AssertionError("unreachable")


def _option(argv: Sequence[str], *names: str) -> str | None:
    """The value of the option ``names`` on ``argv`` as argparse reads it (abbreviations and ``--x=y`` included)."""
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument(*names, dest="value", default=None)
    return parser.parse_known_args(list(argv))[0].value


def train_argv(argv: Sequence[str]) -> list[str]:
    """rl-zoo3 train's command line with ``--conf-file zoo_configs/hgail.yml`` added for HierGAIL when none is given."""
    argv = list(argv)
    if is_latent_algo(_option(argv, "--algo") or "ppo") and _option(argv, "-conf", "--conf-file") is None:
        argv += ["--conf-file", str(DEFAULT_CONFIG)]
    return argv


def enjoy_argv(argv: Sequence[str]) -> list[str]:
    """
    rl-zoo3 enjoy's command line with ``-f logs`` added for HierGAIL when no folder is given: rl-zoo3 would look
    in ``rl-trained-agents`` and then on the Hugging Face hub, which holds no HierGAIL agents.
    """
    argv = list(argv)
    if is_latent_algo(_option(argv, "--algo") or "ppo") and _option(argv, "-f", "--folder") is None:
        argv += ["-f", DEFAULT_LOG_FOLDER]
    return argv


def run_zoo_command(command: Callable[[], Any], program: str, argv: Sequence[str]) -> None:
    """
    Run one of rl-zoo3's commands (``train``, ``enjoy``) with HierGAIL registered, on ``argv``.

    :param command: the rl-zoo3 function, which parses ``sys.argv`` itself
    :param program: the program name to show in its help and errors
    :param argv: the command's arguments, without the program name
    """
    register()
    # rl-zoo3's commands read sys.argv themselves; swap it in for the call only.
    saved, sys.argv = sys.argv, [program, *argv]
    try:
        command()
    finally:
        sys.argv = saved


def zoo_main(name: str) -> Callable[[Sequence[str] | None], None]:
    """
    The ``main`` of ``python -m sb3_hgail.<name>``, for rl-zoo3's ``train`` or ``enjoy``.

    :param name: ``"train"`` or ``"enjoy"``
    """
    prepare_argv = {"train": train_argv, "enjoy": enjoy_argv}[name]

    def main(argv: Sequence[str] | None = None) -> None:
        register()  # before the argv is prepared: its defaults depend on what is registered
        command = {"train": rl_zoo3.train.train, "enjoy": rl_zoo3.enjoy.enjoy}[name]
        run_zoo_command(command, f"python -m sb3_hgail.{name}", prepare_argv(sys.argv[1:] if argv is None else argv))

    return main
