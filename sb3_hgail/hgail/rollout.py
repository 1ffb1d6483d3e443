"""HierGAIL's records of a rollout beyond PPO's: the buffer with c_{t-1} and log T, and the callback around the user's."""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.type_aliases import RolloutBufferSamples


class LatentRolloutBuffer(RolloutBuffer):
    """
    PPO's rollout buffer, with the latent before each step, c_{t-1}, and log T(c_t | c_{t-1}, s_t) as T was when it
    drew c_t, much as PPO keeps the acting policy's log-probabilities and sb3-contrib's ``RecurrentRolloutBuffer`` its
    LSTM states. The importance weight of eq. (3) is scored with that log T: the first step of a rollout was drawn
    before the last update of T.

    :param latent_dim: size of the sub-task latent; the other parameters are ``RolloutBuffer``'s
    """

    def __init__(
        self,
        buffer_size: int,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        device: Any = "auto",
        gae_lambda: float = 1,
        gamma: float = 0.99,
        n_envs: int = 1,
        latent_dim: int = 1,
    ):
        self.latent_dim = latent_dim
        super().__init__(buffer_size, observation_space, action_space, device, gae_lambda, gamma, n_envs)

    def reset(self) -> None:
        self.previous_latents = np.zeros((self.buffer_size, self.n_envs, self.latent_dim), dtype=np.float32)
        self.latent_log_probs = np.zeros((self.buffer_size, self.n_envs), dtype=np.float32)
        self._bootstrap: tuple[th.Tensor, np.ndarray] | None = None
        super().reset()

    def add_latents(self, previous_latents: np.ndarray, latent_log_probs: np.ndarray) -> None:
        """c_{t-1} and log T(c_t | c_{t-1}, s_t) of each env, for the step that the next ``add`` stores."""
        self.previous_latents[self.pos] = previous_latents
        self.latent_log_probs[self.pos] = latent_log_probs

    def compute_returns_and_advantage(self, last_values: th.Tensor, dones: np.ndarray) -> None:
        """
        Keep the last values and dones only: SB3's rollout loop calls this at a rollout's end, before HierGAIL has put
        the learned reward in the buffer, so the returns and advantages wait for :meth:`learned_returns_and_advantage`
        and GAE runs once a rollout.
        """
        self._bootstrap = (last_values, dones)

    def learned_returns_and_advantage(self) -> None:
        """GAE on the rewards now in the buffer, bootstrapped from the values and dones that SB3's loop passed."""
        if self._bootstrap is None:
            raise RuntimeError("no rollout has ended since the buffer was reset: compute_returns_and_advantage comes first")
        super().compute_returns_and_advantage(*self._bootstrap)

    def get(self, batch_size: int | None = None) -> Generator[RolloutBufferSamples, None, None]:
        # get() reorders PPO's arrays env by env on its first call; the latents keep row for row with them.
        if not self.generator_ready:
            self.previous_latents = self.swap_and_flatten(self.previous_latents)
            self.latent_log_probs = self.swap_and_flatten(self.latent_log_probs)
        yield from super().get(batch_size)


class LatentRolloutCallback(CallbackList):
    """
    Stands around the user's callback during ``learn``: passes every event through but ``on_rollout_end``, and
    records the c_{t-1} and log T that :class:`~sb3_hgail.hgail.wrapper.TaskTransitionVecEnv` reports for each step
    (its ``step_latents``, which its infos carry too).

    SB3 ends a rollout, callbacks included, before HierGAIL has trained D and Q and put the learned reward and its
    advantages in the buffer; HierGAIL calls :meth:`rollout_end` once they are there, so that a callback sees what
    PPO will train on.

    :param callback: the callback made and initialised by SB3's ``_init_callback`` from the one given to ``learn``
    """

    def __init__(self, callback: BaseCallback):
        super().__init__([callback])

    def _init_callback(self) -> None:
        pass  # the callback inside is initialised already; a second time would repeat its checks and warnings

    def _on_step(self) -> bool:
        # SB3 calls on_step between env.step and rollout_buffer.add, so this is the row that add() fills next.
        self.locals["rollout_buffer"].add_latents(*self.locals["env"].step_latents)
        return super()._on_step()

    def _on_rollout_end(self) -> None:
        pass  # held until rollout_end()

    def rollout_end(self) -> None:
        """Send ``on_rollout_end`` to the user's callback, now that the buffer holds the learned reward."""
        super()._on_rollout_end()
