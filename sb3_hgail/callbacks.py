"""
Tensorboard callbacks: the sub-task latent over an evaluation episode as an image, and the run's hyperparameters.

Both work from Python (``model.learn(..., callback=[LatentImageCallback(), HParamCallback()])``) and from an
rl-zoo yaml entry::

    callback:
      - sb3_hgail.callbacks.LatentImageCallback:
          every_n_rollouts: 10
      - sb3_hgail.callbacks.HParamCallback
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import HParam, Image, TensorBoardOutputFormat
from stable_baselines3.common.vec_env import VecNormalize

from sb3_hgail.common.expert import env_id_of
from sb3_hgail.plot_latent import plot_latent

# Images and hyperparameters only make sense in tensorboard; the text formats would reject them.
NOT_TEXT = ("stdout", "log", "json", "csv")

# The constructor arguments of HierGAIL and PPO worth comparing between runs; missing ones are skipped,
# so the callback works for any SB3 algorithm.
DEFAULT_HPARAMS = (
    "learning_rate",
    "n_steps",
    "batch_size",
    "n_epochs",
    "gamma",
    "gae_lambda",
    "clip_range",
    "ent_coef",
    "vf_coef",
    "max_grad_norm",
    "latent_dim",
    "initial_latent",
    "mi_coef",
    "kl_limit",
    "beta_lr",
    "max_importance_weight",
    "disc_lr",
    "disc_gradient_penalty",
    "disc_input_noise",
    "posterior_lr",
    "transition_lr",
    "disc_epochs",
    "posterior_epochs",
    "transition_steps",
    "transition_batch_size",
    "transition_horizon",
    "transition_chain_coef",
    "aux_batch_size",
    "aux_net_arch",
    "pretrain_epochs",
    "pretrain_transition_steps",
    "pretrain_transition_batch_size",
    "pretrain_transition_horizon",
    "pretrain_kl_coef",
    "label_tau",
    "mi_reward_labeller",
    "latent_temperature",
    "normalize_learned_reward",
    "critic_warmup_steps",
    "policy_kwargs",
    "seed",
)
DEFAULT_METRICS = ("rollout/ep_rew_mean", "rollout/ep_len_mean", "rollout/success_rate", "eval/mean_reward")


class _NormalizedActor:
    """``model.predict`` on raw env observations, normalised first when the model trains under ``VecNormalize``."""

    def __init__(self, model: Any, vec_normalize: VecNormalize | None):
        self.model = model
        self.vec_normalize = vec_normalize

    def predict(self, observation: np.ndarray, state=None, episode_start=None, deterministic: bool = False):
        if self.vec_normalize is not None and self.vec_normalize.norm_obs:
            observation = self.vec_normalize.normalize_obs(observation)
        return self.model.predict(observation, state=state, episode_start=episode_start, deterministic=deterministic)


class LatentImageCallback(BaseCallback):
    """
    Every ``every_n_rollouts`` rollouts (the first included), run one episode with the model's ``predict``
    and log the figure of :func:`sb3_hgail.plot_latent.plot_latent` (state, sub-task latent and action over
    time) as a tensorboard image under ``key``, with the episode's length and success beside it.

    The episode runs in a fresh ``gymnasium.make(eval_env_id)`` reset with ``seed``, so the images of one run
    are comparable from one iteration to the next. Acting deterministically draws no random numbers, so the
    callback leaves training unchanged. Nothing is drawn when the logger writes no tensorboard file (for
    instance during rl-zoo's ``-optimize``).

    :param eval_env_id: the env to run the episode in; ``None`` takes the training env's registered id
    :param every_n_rollouts: log an image every this many rollouts (PPO iterations)
    :param seed: the reset seed of the episode
    :param deterministic: act with T's mean latent and the policy's mean action
    :param key: the tensorboard tag of the image; the length and success go under the same family
    :param verbose: 1 prints a line per image
    """

    def __init__(
        self,
        eval_env_id: str | None = None,
        every_n_rollouts: int = 10,
        seed: int = 0,
        deterministic: bool = True,
        key: str = "eval/latent",
        verbose: int = 0,
    ):
        super().__init__(verbose)
        if every_n_rollouts < 1:
            raise ValueError(f"every_n_rollouts must be >= 1, got {every_n_rollouts}")
        self.eval_env_id = eval_env_id
        self.every_n_rollouts = every_n_rollouts
        self.seed = seed
        self.deterministic = deterministic
        self.key = key
        self.n_rollouts = 0

    def _init_callback(self) -> None:
        if not hasattr(self.model, "latent_dim"):
            raise ValueError(
                f"LatentImageCallback needs a model whose predict returns the sub-task latent (HierGAIL), "
                f"got {type(self.model).__name__}"
            )
        if self.eval_env_id is None:
            self.eval_env_id = env_id_of(self.training_env)
            if self.eval_env_id is None:
                raise ValueError("the training env has no registered id: pass LatentImageCallback(eval_env_id=...)")

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.n_rollouts += 1
        if (self.n_rollouts - 1) % self.every_n_rollouts != 0:
            return
        if not any(isinstance(f, TensorBoardOutputFormat) for f in self.logger.output_formats):
            return
        image, episode = self.latent_image()
        self.logger.record(self.key, Image(image, "HWC"), exclude=NOT_TEXT)
        self.logger.record(f"{self.key}_episode_length", len(episode["latent"]))
        self.logger.record(f"{self.key}_episode_success", float(episode["success"]))
        if self.verbose > 0:
            print(f"{self.key}: {len(episode['latent'])} steps, success {bool(episode['success'])}")

    def latent_image(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The figure of one episode as an ``(H, W, 3)`` array in [0, 1], and the recorded episode."""
        import matplotlib.image

        actor = _NormalizedActor(self.model, self.model.get_vec_normalize_env())
        # plot_latent writes a file; reading it back keeps the image the same as the command line's.
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "latent.png"
            episode = plot_latent(actor, self.eval_env_id, path, self.seed, self.deterministic)
            image = matplotlib.image.imread(path)[..., :3]
        return image, episode


def _loggable(value: Any) -> bool | str | float | int:
    """A value tensorboard's hyperparameter table takes: numbers, strings and booleans as they are, else text."""
    if callable(value) and not isinstance(value, type):
        # SB3 and rl-zoo schedules: log the value they start from.
        try:
            value = value(1.0)
        except TypeError:
            return str(value)
    if isinstance(value, bool | str):
        return value
    if isinstance(value, int | float | np.integer | np.floating):
        return value.item() if isinstance(value, np.generic) else value
    return str(value)


class HParamCallback(BaseCallback):
    """
    Log the run's hyperparameters to tensorboard's HPARAMS tab at the start of training, as in SB3's docs.

    :param hparams: the model attributes to log (missing ones are skipped); default: HierGAIL's and PPO's arguments
    :param metrics: the scalar tags the HPARAMS tab shows beside them (they fill in as training logs them)
    :param verbose: verbosity, as for any SB3 callback
    """

    def __init__(self, hparams: Sequence[str] | None = None, metrics: Sequence[str] | None = None, verbose: int = 0):
        super().__init__(verbose)
        self.hparams = tuple(DEFAULT_HPARAMS if hparams is None else hparams)
        self.metrics = tuple(DEFAULT_METRICS if metrics is None else metrics)
        if not self.metrics:
            raise ValueError("HParamCallback needs at least one metric for tensorboard's HPARAMS tab")

    def hparam_dict(self) -> dict[str, bool | str | float | int]:
        """The logged hyperparameters: the algorithm, the env and the model's attributes named in ``hparams``."""
        values: dict[str, bool | str | float | int] = {
            "algorithm": type(self.model).__name__,
            "env": str(env_id_of(self.training_env)),
            "n_envs": self.training_env.num_envs,
        }
        for name in self.hparams:
            if hasattr(self.model, name):
                values[name] = _loggable(getattr(self.model, name))
        return values

    def _on_training_start(self) -> None:
        metric_dict = dict.fromkeys(self.metrics, 0.0)
        self.logger.record("hparams", HParam(self.hparam_dict(), metric_dict), exclude=NOT_TEXT)

    def _on_step(self) -> bool:
        return True
