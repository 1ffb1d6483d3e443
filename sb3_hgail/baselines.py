"""
The methods the benchmark compares, each built from the library that provides it: HierGAIL and the CVAE
baselines from this package, PPO from SB3, BC and GAIL from imitation.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv

from sb3_hgail.hgail import HierGAIL
from sb3_hgail.hgail.networks import initial_latents

METHODS = ("hgail", "ppo", "bc", "gail", "cvae", "cvae_t2m")
LEARNERS = {"hgail": HierGAIL, "ppo": PPO}  # the methods that are SB3 algorithms, saved and resumed as such
RESUMABLE = (*LEARNERS, "gail")  # the methods that the benchmark can checkpoint and resume
OFFLINE_METHODS = ("bc", "cvae", "cvae_t2m")  # trained on the demonstrations alone, with no env steps


class MarginalLatents:
    """Stands in for T to act as the CVAE does: c_t drawn afresh from r = N(0, I) each step (its mean, 0, if deterministic)."""

    def __init__(self, latent_dim: int):
        self.latent_dim = latent_dim

    def next_latents(self, previous_latents: np.ndarray, observations: np.ndarray, deterministic: bool, rng) -> np.ndarray:
        return initial_latents(len(observations), self.latent_dim, "normal", rng, deterministic)


def _ppo_arguments(hyperparameters: dict[str, Any]) -> dict[str, Any]:
    ppo_keys = set(PPO.__init__.__code__.co_varnames) - {"self", "policy", "env", "seed"}  # given on their own
    return {k: v for k, v in hyperparameters.items() if k in ppo_keys}


def build_learner(method: str, env: VecEnv, seed: int, hyperparameters: dict[str, Any]) -> Any:
    """The untrained SB3 algorithm of a method in ``LEARNERS`` (HierGAIL, or PPO on the env reward)."""
    hyperparameters = {k: v for k, v in hyperparameters.items() if k not in ("bc_epochs", "gail_bc_epochs")}
    policy = hyperparameters.pop("policy", "MlpPolicy")
    if method == "ppo":
        return PPO(policy, env, seed=seed, **_ppo_arguments(hyperparameters))
    return LEARNERS[method](policy, env, seed=seed, **hyperparameters)


def log_to_csv(model: Any, folder: str | None) -> Any:
    """``model`` with SB3's logger writing every iteration's values to ``folder/progress.csv`` (nothing if ``None``)."""
    if folder is not None:
        from stable_baselines3.common.logger import configure

        model.set_logger(configure(str(folder), ["csv"]))
    return model


def train_method(
    method: str,
    task: str,
    env: VecEnv,
    seed: int,
    timesteps: int,
    hyperparameters: dict[str, Any],
    log_dir: str | None = None,
) -> Any:
    """
    Train ``method`` on ``env`` for ``timesteps`` env steps; returns an object with SB3's ``predict``. An SB3 method
    logs each iteration (losses, D/Q/T statistics, beta) to ``log_dir/progress.csv`` when it is given.
    """
    if method in LEARNERS:
        return log_to_csv(build_learner(method, env, seed, hyperparameters), log_dir).learn(timesteps)
    policy = hyperparameters.pop("policy", "MlpPolicy")
    bc_epochs = hyperparameters.pop("bc_epochs", 50)
    # GAIL starts from a BC policy with this many epochs (the paper's Fetch set-up); 0 starts it from scratch.
    gail_bc_epochs = hyperparameters.pop("gail_bc_epochs", 0)
    if method in ("cvae", "cvae_t2m"):
        # The CVAE pre-training of HierGAIL alone (no env steps): Q encodes, the policy decodes, T is fitted after.
        if hyperparameters.get("pretrain_epochs", 1) < 1:  # the MuJoCo entries train HierGAIL without it
            raise ValueError(
                f"{method} is HierGAIL's CVAE pre-training alone: it needs pretrain_epochs >= 1, got "
                f"{hyperparameters['pretrain_epochs']!r} (override it, e.g. --hyperparams '{{\"pretrain_epochs\": 50}}')"
            )
        model = HierGAIL(policy, env, seed=seed, **hyperparameters).learn(0)
        if method == "cvae":
            model.transition = MarginalLatents(model.latent_dim)
        return model
    if method in ("bc", "gail"):
        epochs = bc_epochs if method == "bc" else gail_bc_epochs
        if method == "bc" and epochs < 1:
            raise ValueError(f"bc_epochs must be an integer >= 1 for BC, got {epochs!r}")
        return _train_imitation(method, task, env, seed, timesteps, epochs, hyperparameters)
    raise ValueError(f"unknown method {method!r}; expected one of {METHODS}")


def _bc_policy(env: VecEnv, policy_kwargs: dict[str, Any]) -> Any:
    """
    BC's policy: imitation's default (``FeedForward32Policy``), normalising its inputs when the task's entry
    normalises (``make_task`` puts ``NormalizeFeaturesExtractor`` in ``policy_kwargs``); ``None`` lets BC build it.
    """
    if "features_extractor_class" not in policy_kwargs:
        return None
    from imitation.policies.base import FeedForward32Policy

    return FeedForward32Policy(
        observation_space=env.observation_space,
        action_space=env.action_space,
        lr_schedule=lambda _: th.finfo(th.float32).max,  # as imitation's BC builds its default policy
        features_extractor_class=policy_kwargs["features_extractor_class"],
    )


def _train_imitation(
    method: str, task: str, env: VecEnv, seed: int, timesteps: int, bc_epochs: int, hyperparameters: dict[str, Any]
) -> Any:
    if method == "gail":
        return GAILRun(task, env, seed, hyperparameters, bc_epochs).learn(timesteps).learner
    return _bc(
        env, _demonstrations(task, hyperparameters), seed, bc_epochs, policy=None, hyperparameters=hyperparameters
    ).policy


def _demonstrations(task: str, hyperparameters: dict[str, Any]) -> Any:
    from sb3_hgail.demos import load

    return load(hyperparameters.get("demonstrations"), task)


def _bc(env: VecEnv, demonstrations: Any, seed: int, epochs: int, policy: Any, hyperparameters: dict[str, Any]) -> Any:
    """imitation's BC, trained for ``epochs`` on ``policy`` (``None``: BC's own, see :func:`_bc_policy`)."""
    from imitation.algorithms import bc
    from imitation.data import rollout

    policy = policy if policy is not None else _bc_policy(env, hyperparameters.get("policy_kwargs", {}))
    trainer = bc.BC(
        observation_space=env.observation_space,
        action_space=env.action_space,
        demonstrations=rollout.flatten_trajectories(demonstrations),
        rng=np.random.default_rng(seed),
        **({} if policy is None else {"policy": policy}),
    )
    trainer.train(n_epochs=epochs, progress_bar=False)
    return trainer


class GAILRun:
    """
    imitation's GAIL and its PPO learner, trained in calls to :meth:`learn` and saved whole between them (the
    learner's zip, and D's weights and optimiser beside it), so that a long run resumes where it was saved.

    :param bc_epochs: epochs of BC on the learner's policy before the first round (0: from scratch)
    """

    def __init__(self, task: str, env: VecEnv, seed: int, hyperparameters: dict[str, Any], bc_epochs: int = 0):
        from imitation.algorithms.adversarial.gail import GAIL
        from imitation.rewards.reward_nets import BasicRewardNet
        from imitation.util import logger as imitation_logger
        from imitation.util.networks import RunningNorm

        demonstrations = _demonstrations(task, hyperparameters)
        self.learner = PPO("MlpPolicy", env, seed=seed, **_ppo_arguments(hyperparameters))
        if bc_epochs > 0:
            _bc(env, demonstrations, seed, bc_epochs, self.learner.policy, hyperparameters)  # GAIL's start, from BC
        self.reward_net = BasicRewardNet(env.observation_space, env.action_space, normalize_input_layer=RunningNorm)
        self.trainer = GAIL(
            demonstrations=demonstrations,
            demo_batch_size=self.learner.n_steps * env.num_envs // 4,
            gen_replay_buffer_capacity=self.learner.n_steps * env.num_envs,
            n_disc_updates_per_round=4,
            venv=env,
            gen_algo=self.learner,
            reward_net=self.reward_net,
            # The toy cars end at the goal; imitation refuses variable horizons unless told, as its docs explain.
            allow_variable_horizon=True,
            # Its logs go to files in a temporary folder, not to the benchmark's progress output.
            custom_logger=imitation_logger.configure(format_strs=["log", "csv"]),
        )

    @property
    def num_timesteps(self) -> int:
        return self.learner.num_timesteps

    @property
    def steps_per_round(self) -> int:
        """GAIL moves in whole rounds of ``n_steps * n_envs`` env steps."""
        return self.trainer.gen_train_timesteps

    def learn(self, timesteps: int, **_: Any) -> GAILRun:
        """``timesteps`` more env steps, in whole rounds (a remainder is not run; less than one round is an error)."""
        self.trainer.train(timesteps)
        return self

    def predict(self, *args: Any, **kwargs: Any) -> Any:
        return self.learner.predict(*args, **kwargs)

    def save(self, path: str | Path) -> None:
        """The learner to ``path`` (SB3's zip), D and its optimiser to ``<path stem>-discriminator.pt`` beside it."""
        self.learner.save(path)
        state = {"reward_net": self.reward_net.state_dict(), "optimizer": self.trainer._disc_opt.state_dict()}
        th.save({**state, "num_timesteps": self.learner.num_timesteps}, _discriminator_path(path))

    def load(self, path: str | Path) -> GAILRun:
        """The learner, D and its optimiser as :meth:`save` left them; training goes on from there."""
        self.learner.set_parameters(str(path), exact_match=True)
        state = th.load(_discriminator_path(path), weights_only=True)
        self.reward_net.load_state_dict(state["reward_net"])
        self.trainer._disc_opt.load_state_dict(state["optimizer"])
        self.learner.num_timesteps = state["num_timesteps"]
        return self


def _discriminator_path(path: str | Path) -> Path:
    path = Path(path)
    return path.with_name(f"{path.stem}-discriminator.pt")
