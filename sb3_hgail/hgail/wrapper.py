"""The environment wrapper that steps the task transition model T alongside the env."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn

from sb3_hgail.common.normalize import StateNormalizer
from sb3_hgail.hgail.networks import TaskTransitionModel, initial_latents


def latent_observation_space(observation_space: spaces.Space, latent_dim: int) -> spaces.Box:
    """The state space with ``latent_dim`` unbounded latent dimensions appended."""
    if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 1:
        raise ValueError(f"HierGAIL needs a flat Box observation space, got {observation_space}")
    low = np.concatenate([observation_space.low, np.full(latent_dim, -np.inf)]).astype(np.float32)
    high = np.concatenate([observation_space.high, np.full(latent_dim, np.inf)]).astype(np.float32)
    return spaces.Box(low, high, dtype=np.float32)


class LatentSlotVecEnv(VecEnvWrapper):
    """
    A pass-through wrapper that stands, in an evaluation env, where :class:`TaskTransitionVecEnv` stands in the
    training env.

    HierGAIL's training env has the latent wrapper outside ``VecNormalize``; an evaluation env needs none, since
    ``HierGAIL.predict`` steps T itself. SB3's ``sync_envs_normalization`` walks the two envs' wrappers in step,
    so without this slot it compares ``VecNormalize`` with the bare env and fails. ``HierGAIL.learn`` puts the
    env of every ``EvalCallback`` under one; wrap an eval env yourself to call ``sync_envs_normalization``
    directly. As ``TaskTransitionVecEnv`` subclasses it, ``EvalCallback`` also finds the two envs of one type.
    """

    def reset(self) -> VecEnvObs:
        return self.venv.reset()

    def step_wait(self) -> VecEnvStepReturn:
        return self.venv.step_wait()


class TaskTransitionVecEnv(LatentSlotVecEnv):
    """
    Draws the sub-task latent c_t ~ T(. | c_{t-1}, s_t) at every step and appends it to the observation.

    Each env keeps its previous latent; at the start of an episode it is drawn afresh from the initial
    latent distribution. The env reward is hidden from the learner (reported as ``0``, and kept in
    ``info["env_reward"]``): HierGAIL's reward replaces it. Episode returns stay true in ``Monitor``.

    The info of a step also tells of the latent c_t that the step was taken with: ``info["previous_latent"]`` is the
    c_{t-1} that T read (a fresh c_{-1} at an episode's first step) and ``info["latent_log_prob"]`` is
    log T(c_t | c_{t-1}, s_t) as T was when it drew c_t, which HierGAIL scores the importance weight of eq. (3) with;
    after each step, ``step_latents`` holds the two for all envs, as arrays.

    :param venv: the vectorized env (``VecNormalize`` goes inside this wrapper, so the latent is never normalised)
    :param latent_dim: size of the sub-task latent
    :param initial_latent: distribution of c_{-1}, ``"uniform"`` on [-1, 1]^d, ``"normal"`` or ``"zero"``
    :param deterministic: take T's mean instead of sampling
    :param carry_mean: feed T its own mean of the step before as c_{t-1}, instead of the latent drawn there, so that
        the noise of the draws does not add up from step to step; HierGAIL sets it from its ``previous_latent``

    ``temperature`` scales the noise of each draw (c_t = mean + temperature * std * noise) and its log-density with
    it, one number for all envs or an array of one per env; HierGAIL sets it before each rollout from its
    ``latent_temperature``.

    With ``normalizer`` set (a :class:`~sb3_hgail.common.normalize.StateNormalizer`), the states are standardised
    before T and the policy see them.
    """

    def __init__(
        self,
        venv: VecEnv,
        latent_dim: int,
        initial_latent: str = "uniform",
        deterministic: bool = False,
        carry_mean: bool = False,
    ):
        super().__init__(venv, observation_space=latent_observation_space(venv.observation_space, latent_dim))
        initial_latents(1, latent_dim, initial_latent, np.random.default_rng())  # validates the name
        self.latent_dim = latent_dim
        self.initial_latent = initial_latent
        self.deterministic, self.carry_mean = deterministic, carry_mean
        self.temperature = 1.0
        self.transition: TaskTransitionModel | None = None
        self.normalizer: StateNormalizer | None = None
        self.rng = np.random.default_rng()
        self.latents = np.zeros((self.num_envs, latent_dim), dtype=np.float32)
        self.previous_latents = np.zeros_like(self.latents)
        self.carried = np.zeros_like(self.latents)  # the c_{t-1} that T reads at the next step
        self.latent_log_probs = np.zeros(self.num_envs, dtype=np.float32)
        self.step_latents = (self.previous_latents, self.latent_log_probs)  # c_{t-1} and log T of the last step

    def seed(self, seed: int | None = None):
        self.rng = np.random.default_rng(seed)
        return self.venv.seed(seed)

    def _initial(self, n: int) -> np.ndarray:
        return initial_latents(n, self.latent_dim, self.initial_latent, self.rng, self.deterministic)

    def _draw(
        self, previous_latents: np.ndarray, observations: np.ndarray, envs: slice = slice(None)
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        c_t ~ T(. | c_{t-1}, s_t) for the ``envs`` of the rows, its log T, and what T reads as c_{t-1} at the next
        step (c_t, or T's mean).
        """
        if self.transition is None:
            raise RuntimeError("TaskTransitionVecEnv has no task transition model yet; HierGAIL attaches it")
        temperature = self.temperature if np.ndim(self.temperature) == 0 else self.temperature[envs]
        latents, log_probs, means = self.transition.draw_latents(
            previous_latents, observations, self.deterministic, self.rng, temperature
        )
        return latents, log_probs, means if self.carry_mean else latents

    def _states(self, observations: np.ndarray) -> np.ndarray:
        return observations if self.normalizer is None else self.normalizer(observations)

    def reset(self) -> VecEnvObs:
        observations = self._states(self.venv.reset())
        self.previous_latents = self._initial(self.num_envs)
        self.latents, self.latent_log_probs, self.carried = self._draw(self.previous_latents, observations)
        return np.concatenate([observations, self.latents], axis=1)

    def step_wait(self) -> VecEnvStepReturn:
        observations, rewards, dones, infos = self.venv.step_wait()
        observations = self._states(observations)
        # What this step was taken with; HierGAIL's rollout buffer reads it here, the infos carry it per env.
        self.step_latents = (self.previous_latents, self.latent_log_probs)
        rows = zip(infos, rewards.tolist(), self.previous_latents, self.latent_log_probs.tolist(), strict=True)
        for info, reward, previous_latent, log_prob in rows:
            info["env_reward"], info["previous_latent"], info["latent_log_prob"] = reward, previous_latent, log_prob
        previous = self.carried.copy()
        for i in np.flatnonzero(dones):
            terminal = infos[i].get("terminal_observation")
            if terminal is not None:
                terminal = self._states(terminal)
                # SB3 bootstraps timeouts from the value of the terminal observation, which needs its latent.
                terminal_latent = self._draw(previous[i : i + 1], terminal[None], slice(i, i + 1))[0][0]
                infos[i]["terminal_observation"] = np.concatenate([terminal, terminal_latent])
            previous[i] = self._initial(1)[0]
        self.previous_latents = previous
        self.latents, self.latent_log_probs, self.carried = self._draw(previous, observations)
        return np.concatenate([observations, self.latents], axis=1), np.zeros_like(rewards), dones, infos
