"""
HierGAIL: GAIL with a task transition model over a continuous sub-task latent.

Lee & Seo, "Learning Compound Tasks without Task-specific Knowledge via Imitation and Self-supervised
Learning", ICML 2020. Phase 1 (eq. 3-4) trains D, Q and the policy with T fixed; phase 2 (eq. 5-7)
trains T on demonstrations labelled by Q, under an information bottleneck with dual variable beta.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
import torch.nn.functional as F
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.base_class import maybe_make_env
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, EvalCallback, EventCallback
from stable_baselines3.common.policies import ActorCriticPolicy, BasePolicy
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.save_util import load_from_zip_file, recursive_setattr
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from stable_baselines3.common.utils import FloatSchedule, check_for_correct_spaces, polyak_update
from stable_baselines3.common.vec_env import VecEnv

from sb3_hgail.common.expert import ExpertData, demonstrations_source, env_id_of, expert_data, reread_expert_data
from sb3_hgail.common.normalize import StateNormalizer
from sb3_hgail.common.optim import LeanAdam
from sb3_hgail.common.validation import (
    Range,
    check_choice,
    check_hyperparameters,
    check_layer_sizes,
    check_range,
    check_schedule,
)
from sb3_hgail.hgail.cvae import train_cvae
from sb3_hgail.hgail.losses import (
    DISC_REWARDS,
    TransitionStats,
    discriminator_loss,
    discriminator_reward,
    gradient_penalty,
    importance_weights,
    posterior_loss,
    transition_loss,
    update_beta,
)
from sb3_hgail.hgail.networks import (
    Discriminator,
    Posterior,
    TaskTransitionModel,
    diagonal_gaussian,
    initial_latents,
    marginal,
)
from sb3_hgail.hgail.rollout import LatentRolloutBuffer, LatentRolloutCallback
from sb3_hgail.hgail.wrapper import LatentSlotVecEnv, TaskTransitionVecEnv

SelfHierGAIL = TypeVar("SelfHierGAIL", bound="HierGAIL")
POSTERIOR_WEIGHTINGS = ("none", "importance")
TRANSITION_LABELS = ("mean", "sample")
PREVIOUS_LATENTS = ("draw", "mean")

POSITIVE, NON_NEGATIVE = Range(0, open_low=True), Range(0)
AT_LEAST_ONE, COUNT = Range(1, integer=True), Range(0, integer=True)
BATCH_SIZE = Range(1, integer=True, optional=True)
# What each numeric argument of HierGAIL accepts; PPO checks its own.
HYPERPARAMETER_RANGES = {
    "latent_dim": AT_LEAST_ONE,
    "mi_coef": NON_NEGATIVE,
    "kl_limit": NON_NEGATIVE,  # finite: an infinite I_c turns the Lagrangian into 0 * inf = NaN
    "beta_init": NON_NEGATIVE,
    "beta_lr": NON_NEGATIVE,
    "max_importance_weight": POSITIVE,  # a clip at 0 would zero the MI reward, below 0 flip it
    "disc_lr": POSITIVE,
    "disc_gradient_penalty": NON_NEGATIVE,
    "disc_input_noise": NON_NEGATIVE,
    "posterior_lr": POSITIVE,
    "transition_lr": POSITIVE,
    "transition_std_floor": POSITIVE,
    "previous_latent_noise": NON_NEGATIVE,
    "disc_epochs": AT_LEAST_ONE,
    "posterior_epochs": AT_LEAST_ONE,
    "transition_steps": AT_LEAST_ONE,
    "transition_horizon": AT_LEAST_ONE,
    "transition_chain_coef": NON_NEGATIVE,
    "transition_batch_size": BATCH_SIZE,
    "aux_batch_size": AT_LEAST_ONE,
    "pretrain_epochs": COUNT,
    "pretrain_transition_steps": COUNT,
    "pretrain_transition_batch_size": BATCH_SIZE,
    "pretrain_transition_horizon": Range(1, integer=True, optional=True),
    "pretrain_kl_coef": NON_NEGATIVE,
    "critic_warmup_steps": COUNT,
    "label_tau": Range(0, open_low=True, high=1),
    "latent_temperature": POSITIVE,
}


# The hyperparameters that may also be a schedule of progress_remaining, as PPO's learning_rate may.
SCHEDULES = ("mi_coef", "latent_temperature")


PRETRAIN_DRIFT_WARNING = (
    "pre-training under a VecNormalize that updates its observation statistics: they move towards the agent's "
    "states as it trains, and so the pre-trained policy's inputs move under it, which can undo the pre-training "
    "before PPO changes anything (docs/benchmarks.md, HalfCheetah-v5). "
    "Standardise with the demonstrations' fixed statistics instead: normalize_states=True on an env without "
    "VecNormalize's norm_obs"
)


class HierGAIL(PPO):
    """
    Hierarchical GAIL with a task transition model (Lee & Seo, ICML 2020), on top of SB3's PPO.

    The policy pi(a_t | s_t, c_t) is PPO's, on the state with the latent appended; the env is wrapped in
    :class:`TaskTransitionVecEnv`, which draws c_t ~ T(. | c_{t-1}, s_t). After each rollout the env
    reward is replaced by r_t = r_D(s_t, a_t) + lambda_1 * w_t * log Q(c_t | s_t, a_t) before advantages
    are computed; after each PPO update T is trained on the Q-labelled demonstrations.

    :param policy: the policy model to use (``"MlpPolicy"``), as in PPO
    :param env: the environment to learn from (an id registered with gymnasium, an env or a VecEnv)
    :param demonstrations: a path, an env id or imitation trajectories; ``None`` takes the bundled
        demonstrations of the env's id (see :func:`sb3_hgail.demos.load`)
    :param save_demonstrations: keep the demonstrations in the saved zip (and so in checkpoints); ``False`` keeps
        only where they came from, the path or env id given as ``demonstrations``, and a loaded model reads them
        again from there when it learns
    :param latent_dim: size of the sub-task latent c_t (the paper: 1 for the toy cars, 4 for Fetch)
    :param initial_latent: distribution of c_{-1} at episode start, ``"uniform"`` on [-1, 1]^d (the paper), ``"normal"``,
        or ``"zero"``, where deterministic acting starts
    :param mi_coef: lambda_1 of eq. (4), the weight of the mutual-information reward: a number, or a schedule of
        SB3's ``progress_remaining`` (1 at the start of training, 0 at the end) as PPO's ``learning_rate`` takes,
        to anneal it (rl-zoo's ``"lin_0.1"`` in the benchmark's and the zoo's configs)
    :param kl_limit: I_c of eq. (6) per latent dimension: the bound on E[KL(T || r)] (the information bottleneck)
        is ``kl_limit * latent_dim``, since the KL of a diagonal Gaussian sums over dimensions
    :param beta_init: initial value of the dual variable beta
    :param beta_lr: alpha_beta of eq. (7), the dual variable's step size
    :param max_importance_weight: clip of the self-normalised importance weights w_t of eq. (3)
    :param posterior_weighting: how Q's log-likelihood is weighted over the rollout: ``"importance"`` by w_t, as
        the L_I of eq. (3)-(4) that Q maximises, or ``"none"``, a plain mean
    :param transition_labels: the sub-task labels c_hat_t that T learns from in eq. (5): ``"sample"`` draws them from
        Q(. | s_t, a_t), the expectation of eq. (5), afresh each iteration, or ``"mean"``, Q's mean
    :param transition_std_floor: the least std of T, and so the least noise of each latent drawn in training; Q's
        floor stays exp(-2), which bounds the MI reward
    :param previous_latent: the c_{t-1} that T reads in acting: ``"draw"``, the latent drawn at the step before (the
        paper), or ``"mean"``, T's mean there, so that the noise of each draw reaches the policy but does not add up
        from step to step as a random walk; T learns from Q's labels either way (``transition_labels``)
    :param previous_latent_noise: std of the Gaussian noise added to each c_hat_{t-1} that T learns from (eq. 5), as
        in acting T reads its own draws, each off by at least ``transition_std_floor``; 0 gives T Q's labels as they are
    :param disc_reward: the form of r_D (:func:`~sb3_hgail.hgail.losses.discriminator_reward`): ``"logit"``,
        log D - log(1 - D), for tasks that end at a goal, or ``"gail"``, -log(1 - D) as eq. (4), for tasks that end in
        a fall
    :param disc_lr: learning rate of the discriminator D
    :param disc_gradient_penalty: weight of D's gradient penalty (:func:`~sb3_hgail.hgail.losses.gradient_penalty`);
        0 trains D on eq. (1) alone
    :param disc_input_noise: std of the Gaussian noise added to D's inputs (state and encoded action) while D trains;
        the rewards see the inputs as they are
    :param posterior_lr: learning rate of the posterior Q
    :param transition_lr: learning rate of the task transition model T
    :param disc_epochs: passes over each rollout to train D
    :param posterior_epochs: passes over each rollout to train Q
    :param transition_steps: gradient steps on T per iteration (phase 2)
    :param transition_batch_size: demonstration steps per gradient step on T; ``None`` uses them all (the
        benchmarked default; minibatches are faster but were less reliable across seeds in our runs)
    :param transition_horizon: steps of T's own mean chain that T is also fitted along: 1 is eq. (5) alone, where T
        reads each c_hat_{t-1} from Q; above 1, T's loss adds the NLL of Q's labels along windows of that many
        demonstration steps, each step past a window's first reading T's mean of the step before, as deterministic
        acting reads it, or at an episode start the fresh c_{-1} that eq. (5)'s term reads (this term reaches T
        through its mean only). With ``transition_batch_size=None`` the windows tile the demonstrations from a
        random offset, so each gradient step sees every demonstration step, once each but for fewer than
        ``transition_horizon`` where the last window wraps round, as eq. (5)'s full batch does; with a batch size
        they are ``transition_batch_size // transition_horizon`` windows drawn at random
    :param transition_chain_coef: the weight of that chain term beside eq. (5)'s (with ``transition_horizon`` above 1)
    :param aux_batch_size: minibatch size for D and Q
    :param aux_net_arch: hidden layers of T, Q and D
    :param pretrain_epochs: epochs of CVAE pre-training of Q and the policy on the demonstrations before the
        first rollout (the paper's set-up for FetchPickAndPlace); 0 starts from scratch
    :param pretrain_transition_steps: gradient steps on T after the CVAE pre-training
    :param pretrain_transition_batch_size: demonstration steps per gradient step on T in pre-training (``None``: all)
    :param pretrain_transition_horizon: ``transition_horizon`` for T's pre-training alone (``None``: the same)
    :param pretrain_kl_coef: weight of KL(Q || N(0, I)) in the CVAE loss
    :param pretrain_log_std: let the CVAE fit the policy's log std too (a Gaussian policy's); ``False`` fits the
        mean alone and keeps ``log_std_init``, so that PPO starts from the pre-trained mean with the std it would
        have from scratch (a std fitted to a deterministic expert can shrink far below it, and then an update of
        the same size in the parameters changes the action probabilities much more)
    :param normalize_states: standardise the states that the policy, T, Q and D see with the demonstrations' mean
        and std (:class:`~sb3_hgail.common.normalize.StateNormalizer`), fixed for the run and saved with the model
    :param critic_warmup_steps: env steps (counted by ``num_timesteps``) at the start of training in which PPO trains
        only the value function (D, Q and T learn as usual); the actor keeps its pre-training until then (a features
        extractor with weights, shared with the critic, would train with it)
    :param label_tau: the Polyak step of the copy of Q that labels the demonstrations for T (1: Q itself, the paper);
        below 1, T's labels follow Q's updates slowly, as a SAC target network follows its critic
    :param mi_reward_labeller: the MI reward reads the Q that labels the demonstrations for T (Q_bar, when
        ``label_tau`` < 1) instead of Q itself, so that the policy is paid for the same reading of the latent that T
        is fitted to (with ``label_tau`` = 1 the two are one network)
    :param latent_temperature: the scale of the noise of the latents drawn in the training rollouts, c_t = mean +
        temperature * std * noise, with its log-density recorded for w_t (1: draws from T itself, the paper; below 1,
        training acts closer to T's mean chain, which deterministic acting follows); a number, a schedule, or a list
        of numbers spread over the envs in blocks as equal as their number allows (``[0.5, 0.1]`` on 8 envs: 0.5 in the
        first four, 0.1 in the others; on one env, 0.5 alone, with a warning), a spread of noise levels, so that the
        policy also trains on latents close to T's mean chain; set on the wrapper before each rollout (the latents of
        the reset before the first one, and ``predict``'s stochastic acting, draw from T itself)
    :param normalize_learned_reward: divide the learned reward by the running std of all learned rewards so far
        (SB3's ``RunningMeanStd``, saved with the model), so that the value function's targets keep one scale while
        D and Q move; the mean is not taken off, since the reward's sign is what makes an episode's length pay or cost
    :param kwargs: PPO's own arguments (``n_steps``, ``learning_rate``, ``ent_coef`` which is lambda_2, ...)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": ActorCriticPolicy}
    env: TaskTransitionVecEnv

    def __init__(
        self,
        policy: str | type[ActorCriticPolicy],
        env: GymEnv | str,
        demonstrations: Any = None,
        save_demonstrations: bool = True,
        latent_dim: int = 1,
        initial_latent: str = "uniform",
        mi_coef: float | Schedule = 0.1,
        kl_limit: float = 2.0,
        beta_init: float = 0.0,
        beta_lr: float = 0.01,
        max_importance_weight: float = 10.0,
        posterior_weighting: str = "none",
        disc_reward: str = "logit",
        transition_labels: str = "mean",
        transition_std_floor: float = float(np.exp(-2)),
        previous_latent: str = "draw",
        previous_latent_noise: float = 0.0,
        disc_lr: float = 3e-4,
        disc_gradient_penalty: float = 0.0,
        disc_input_noise: float = 0.0,
        posterior_lr: float = 1e-3,
        transition_lr: float = 1e-3,
        disc_epochs: int = 1,
        posterior_epochs: int = 2,
        transition_steps: int = 5,
        transition_batch_size: int | None = None,
        transition_horizon: int = 1,
        transition_chain_coef: float = 1.0,
        aux_batch_size: int = 256,
        aux_net_arch: list[int] | None = None,
        pretrain_epochs: int = 50,
        pretrain_transition_steps: int = 1000,
        pretrain_transition_batch_size: int | None = 512,
        pretrain_transition_horizon: int | None = None,
        pretrain_kl_coef: float = 0.1,
        pretrain_log_std: bool = True,
        normalize_states: bool = False,
        critic_warmup_steps: int = 0,
        label_tau: float = 1.0,
        mi_reward_labeller: bool = False,
        latent_temperature: float | Schedule | list[float] = 1.0,
        normalize_learned_reward: bool = False,
        _init_setup_model: bool = True,
        **kwargs: Any,
    ):
        # All arguments are in locals() here, before anything else is defined; a schedule is checked by its values.
        arguments = dict(locals())
        scheduled = [name for name in SCHEDULES if callable(arguments[name])]
        listed = isinstance(latent_temperature, list | tuple)  # one temperature per block of envs, checked one by one
        skipped = scheduled + (["latent_temperature"] if listed else [])
        check_hyperparameters(arguments, {k: v for k, v in HYPERPARAMETER_RANGES.items() if k not in skipped})
        for name in scheduled:
            check_schedule(name, arguments[name], HYPERPARAMETER_RANGES[name])
        if listed:
            if not latent_temperature:
                raise ValueError(
                    f"latent_temperature must be a number, a schedule or a list of numbers, got {latent_temperature!r}"
                )
            for i, value in enumerate(latent_temperature):
                check_range(f"latent_temperature[{i}]", value, HYPERPARAMETER_RANGES["latent_temperature"])
        if aux_net_arch is not None:
            check_layer_sizes("aux_net_arch", aux_net_arch)
        self.latent_dim = int(latent_dim)
        self.initial_latent = initial_latent
        env_id = env_id_of(env)
        if env is not None and not isinstance(env, TaskTransitionVecEnv):
            env = self.wrap_latent_env(env, self.latent_dim, initial_latent, kwargs.get("verbose", 0))
        buffer_class = kwargs.get("rollout_buffer_class") or LatentRolloutBuffer
        if not issubclass(buffer_class, LatentRolloutBuffer):
            raise ValueError(f"rollout_buffer_class must be a subclass of LatentRolloutBuffer, got {buffer_class.__name__}")
        kwargs["rollout_buffer_class"] = buffer_class
        kwargs["rollout_buffer_kwargs"] = {**(kwargs.get("rollout_buffer_kwargs") or {}), "latent_dim": self.latent_dim}
        super().__init__(policy, env, _init_setup_model=False, **kwargs)
        self.mi_coef = mi_coef
        self.kl_limit = kl_limit
        self.beta = beta_init
        self.beta_lr = beta_lr
        self.max_importance_weight = max_importance_weight
        check_choice("posterior_weighting", posterior_weighting, POSTERIOR_WEIGHTINGS)
        check_choice("transition_labels", transition_labels, TRANSITION_LABELS)
        check_choice("disc_reward", disc_reward, DISC_REWARDS)
        check_choice("previous_latent", previous_latent, PREVIOUS_LATENTS)
        self.previous_latent = previous_latent
        self.posterior_weighting, self.transition_labels, self.disc_reward = (
            posterior_weighting,
            transition_labels,
            disc_reward,
        )
        self.transition_std_floor, self.previous_latent_noise = transition_std_floor, previous_latent_noise
        self.disc_lr, self.posterior_lr, self.transition_lr = disc_lr, posterior_lr, transition_lr
        self.disc_gradient_penalty, self.disc_input_noise = disc_gradient_penalty, disc_input_noise
        self.disc_epochs, self.posterior_epochs, self.transition_steps = disc_epochs, posterior_epochs, transition_steps
        self.aux_batch_size, self.transition_batch_size = aux_batch_size, transition_batch_size
        self.transition_horizon, self.transition_chain_coef = transition_horizon, transition_chain_coef
        self.aux_net_arch = [64, 64] if aux_net_arch is None else list(aux_net_arch)
        self.pretrain_epochs, self.pretrain_transition_steps = pretrain_epochs, pretrain_transition_steps
        self.pretrain_transition_batch_size = pretrain_transition_batch_size
        self.pretrain_transition_horizon = pretrain_transition_horizon
        self.pretrain_kl_coef = pretrain_kl_coef
        self.pretrain_log_std = bool(pretrain_log_std)
        self.normalize_states = normalize_states
        self.critic_warmup_steps = critic_warmup_steps
        self.label_tau = label_tau
        self.mi_reward_labeller = bool(mi_reward_labeller)
        self.latent_temperature = latent_temperature
        self.normalize_learned_reward = bool(normalize_learned_reward)
        self.learned_reward_rms: RunningMeanStd | None = None  # made at the first learned reward it scales
        self.pretrained = False
        self.save_demonstrations = bool(save_demonstrations)
        self.demonstrations_source = demonstrations_source(demonstrations, env_id)
        # On load, the demonstrations come back from the zip, or from their source when they were not saved.
        self.expert: ExpertData | None = None
        self._expert_cache: tuple | None = None
        self.state_normalizer: StateNormalizer | None = None
        if _init_setup_model:
            if not self.save_demonstrations and self.demonstrations_source is None:
                raise ValueError(
                    "save_demonstrations=False keeps only where the demonstrations came from, so it needs them given "
                    "as a path or an env id, not as trajectories in memory"
                )
            self.expert = expert_data(demonstrations, env_id, self.state_space, self.action_space)
            if normalize_states:
                self.state_normalizer = StateNormalizer.from_states(self.expert.observations)
            self._setup_model()

    @staticmethod
    def wrap_latent_env(env: GymEnv | str, latent_dim: int, initial_latent: str, verbose: int = 0) -> TaskTransitionVecEnv:
        """Make ``env`` a VecEnv with ``Monitor`` as SB3 does, then wrap it in the task-transition wrapper."""
        venv = PPO._wrap_env(maybe_make_env(env, verbose), verbose)
        return TaskTransitionVecEnv(venv, latent_dim, initial_latent)

    @property
    def state_space(self) -> spaces.Box:
        """The env's own observation space, without the latent."""
        low, high = self.observation_space.low[: -self.latent_dim], self.observation_space.high[: -self.latent_dim]
        return spaces.Box(low, high, dtype=np.float32)

    def _setup_model(self) -> None:
        super()._setup_model()
        state_dim = self.state_space.shape[0]
        self.transition = TaskTransitionModel(
            state_dim, self.latent_dim, self.aux_net_arch, np.log(self.transition_std_floor)
        ).to(self.device)
        self.posterior = Posterior(state_dim, self.action_space, self.latent_dim, self.aux_net_arch).to(self.device)
        # Q_bar, the labelling copy of Q; only with label_tau < 1, so that zips saved without one load as they were.
        self.posterior_target = copy.deepcopy(self.posterior).requires_grad_(False) if self.label_tau < 1 else None
        self.discriminator = Discriminator(state_dim, self.action_space, self.aux_net_arch).to(self.device)
        self.transition.optimizer = LeanAdam(self.transition.parameters(), lr=self.transition_lr)
        self.posterior.optimizer = LeanAdam(self.posterior.parameters(), lr=self.posterior_lr)
        self.discriminator.optimizer = LeanAdam(self.discriminator.parameters(), lr=self.disc_lr)
        if self.env is not None:
            self._attach(self.env)

    def _attach(self, env: TaskTransitionVecEnv) -> None:
        """Give the wrapper T and the state normaliser, which must not stack on VecNormalize's (fitted on raw states)."""
        vec_normalize = self.get_vec_normalize_env()
        if self.state_normalizer is not None and vec_normalize is not None and vec_normalize.norm_obs:
            raise ValueError(
                "normalize_states=True standardises the raw states with the demonstrations' statistics; the env is also "
                "under VecNormalize with norm_obs=True, which would normalise them first: use one of the two"
            )
        env.transition = self.transition
        env.normalizer = self.state_normalizer
        env.carry_mean = self.previous_latent == "mean"

    def set_random_seed(self, seed: int | None = None) -> None:
        super().set_random_seed(seed)
        self.latent_rng = np.random.default_rng(seed)

    def set_env(self, env: GymEnv, force_reset: bool = True) -> None:
        if not isinstance(env, TaskTransitionVecEnv):
            env = self.wrap_latent_env(env, self.latent_dim, self.initial_latent, self.verbose)
        super().set_env(env, force_reset)
        self._attach(env)
        env.seed(self.seed)

    def _setup_learn(self, total_timesteps: int, *args, **kwargs) -> tuple[int, BaseCallback]:
        total_timesteps, callback = super()._setup_learn(total_timesteps, *args, **kwargs)
        if self.expert is None:  # loaded from a zip saved without them
            self.expert = reread_expert_data(self.demonstrations_source, self.state_space, self.action_space)
        for name in ("transition_horizon", "pretrain_transition_horizon"):
            horizon = getattr(self, name)
            if horizon is not None and horizon > len(self.expert.observations):
                raise ValueError(
                    f"{name}={horizon} is longer than the demonstrations "
                    f"({len(self.expert.observations)} steps): T cannot be unrolled over them; pass at most that many"
                )
        if isinstance(self.latent_temperature, list | tuple) and self.n_envs < len(self.latent_temperature):
            warnings.warn(
                f"latent_temperature has {len(self.latent_temperature)} values but there are only {self.n_envs} envs: "
                f"they draw at {self._rollout_temperature().tolist()}",
                stacklevel=5,
            )
        if self.pretrain_epochs > 0 and not self.pretrained:
            vec_normalize = self.get_vec_normalize_env()
            if vec_normalize is not None and vec_normalize.training and vec_normalize.norm_obs:
                # Before the first rollout VecNormalize has no statistics; the demonstrations give the first ones.
                vec_normalize.obs_rms.update(self.expert.observations)
                if total_timesteps > self.num_timesteps:  # not for pre-training alone (the CVAE baselines)
                    warnings.warn(PRETRAIN_DRIFT_WARNING, stacklevel=5)  # at the call of learn()
            self.pretrain()
            self._last_obs = self.env.reset()  # the first latents come from the pre-trained T
        return total_timesteps, callback

    def pretrain(self) -> None:
        """CVAE pre-training: Q as the encoder, the policy as the decoder, then T on the Q-labelled demonstrations."""
        expert = ExpertData(self._expert_tensors()[0].cpu().numpy(), self.expert.actions, self.expert.episode_starts)
        log_std = getattr(self.policy, "log_std", None)  # a Gaussian policy's; discrete ones have none
        fixed_std = isinstance(log_std, th.nn.Parameter) and log_std.requires_grad and not self.pretrain_log_std
        if fixed_std:
            log_std.requires_grad_(False)  # no gradient, so the CVAE's Adam leaves it as it is
        try:
            losses = train_cvae(
                self.policy,
                self.posterior,
                expert,
                self.pretrain_epochs,
                self.aux_batch_size,
                self.posterior_lr,
                self.pretrain_kl_coef,
            )
        finally:
            if fixed_std:
                log_std.requires_grad_(True)
        self.logger.record("pretrain/cvae_loss_first", losses[0])
        self.logger.record("pretrain/cvae_loss_last", losses[-1])
        if self.posterior_target is not None:
            self.posterior_target.load_state_dict(self.posterior.state_dict())  # Q_bar starts as the CVAE's Q
        # In rounds of transition_steps, each with its dual step on beta, as in training; the last may be shorter.
        # Q does not change meanwhile, so its mean labels are computed once (its draws come afresh each round).
        labels = self._transition_labels() if self.transition_labels == "mean" else None
        for done in range(0, self.pretrain_transition_steps, self.transition_steps):
            steps = min(self.transition_steps, self.pretrain_transition_steps - done)
            self._train_transition(self.pretrain_transition_batch_size, steps, labels, self.pretrain_transition_horizon)
        self.pretrained = True

    def learn(
        self: SelfHierGAIL,
        total_timesteps: int,
        callback=None,
        log_interval: int = 1,
        tb_log_name: str = "HierGAIL",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfHierGAIL:
        return super().learn(total_timesteps, callback, log_interval, tb_log_name, reset_num_timesteps, progress_bar)

    # Phase 1: D, Q and the learned reward, between the rollout and the PPO update.

    def _init_callback(self, callback: MaybeCallback, progress_bar: bool = False) -> BaseCallback:
        # An EvalCallback's env lines up with the training env's wrappers (see LatentSlotVecEnv).
        for eval_callback in _eval_callbacks(callback):
            eval_callback.eval_env = _eval_env_slot(eval_callback.eval_env)
        # Around the user's callback, so that it hears of the rollout's end once the learned reward is in the buffer.
        callback = LatentRolloutCallback(super()._init_callback(callback, progress_bar))
        callback.init_callback(self)
        return callback

    def collect_rollouts(
        self, env: VecEnv, callback: LatentRolloutCallback, rollout_buffer: LatentRolloutBuffer, n_rollout_steps: int
    ) -> bool:
        self.env.temperature = self._rollout_temperature()
        self.logger.record("rollout/latent_temperature", float(np.mean(self.env.temperature)))
        if not super().collect_rollouts(env, callback, rollout_buffer, n_rollout_steps):
            return False
        rollout = self._rollout_data(rollout_buffer)
        self._train_discriminator(rollout)
        self._train_posterior(rollout)
        # The wrapper reported a zero env reward, so the buffer holds only SB3's timeout bootstraps.
        rollout_buffer.rewards += self._learned_reward(rollout).reshape(rollout_buffer.rewards.shape)
        rollout_buffer.learned_returns_and_advantage()
        callback.rollout_end()
        return True

    def _rollout_data(self, rollout_buffer: LatentRolloutBuffer) -> dict[str, th.Tensor]:
        """
        States, actions (clipped as the env received them), latents, previous latents and the importance weights
        w_t of eq. (3) of the rollout, scored with the log T of each latent when it was drawn.
        """
        observations = rollout_buffer.observations.reshape(-1, self.observation_space.shape[0])
        actions = rollout_buffer.actions.reshape(len(observations), -1)
        if isinstance(self.action_space, spaces.Box):
            actions = np.clip(actions, self.action_space.low, self.action_space.high)
        as_tensor = lambda x: th.as_tensor(x, dtype=th.float32, device=self.device)  # noqa: E731
        latents = as_tensor(observations[:, -self.latent_dim :])
        weights = importance_weights(
            marginal(self.latent_dim, self.device).log_prob(latents),
            as_tensor(rollout_buffer.latent_log_probs.reshape(-1)),
            self.max_importance_weight,
        )
        self.logger.record("train/importance_weight_mean", weights.weights.mean().item())
        self.logger.record("train/importance_weight_max", weights.max_raw.item())
        self.logger.record("train/importance_weight_clipped_share", weights.clipped_share.item())
        return {
            "states": as_tensor(observations[:, : -self.latent_dim]),
            "latents": latents,
            "actions": as_tensor(actions),
            "previous_latents": as_tensor(rollout_buffer.previous_latents.reshape(-1, self.latent_dim)),
            "weights": weights.weights,
        }

    def _expert_tensors(self) -> tuple[th.Tensor, th.Tensor]:
        """
        Demonstration states, normalised as the agent's are (``VecNormalize``, then ``normalize_states``), and actions,
        on the device. Kept between calls and made again only when the demonstrations, the device or the statistics change.
        """
        vec_normalize = self.get_vec_normalize_env()
        statistics = None
        if vec_normalize is not None and vec_normalize.norm_obs:  # without norm_obs it has no obs_rms
            rms = vec_normalize.obs_rms
            statistics = (rms.mean.tobytes(), rms.var.tobytes(), vec_normalize.clip_obs)
        # The cache holds the demonstrations it was made from, so their id cannot be reused by other ones.
        key = (id(self.expert), str(self.device), statistics)
        if self._expert_cache is None or self._expert_cache[0] != key:
            states = (
                self.expert.observations if vec_normalize is None else vec_normalize.normalize_obs(self.expert.observations)
            )
            if self.state_normalizer is not None:  # fixed for the run, so it needs no place in the key
                states = self.state_normalizer(states)
            self._expert_cache = (
                key,
                self.expert,
                th.as_tensor(states, dtype=th.float32, device=self.device),
                th.as_tensor(self.expert.actions, device=self.device),
            )
        return self._expert_cache[2], self._expert_cache[3]

    def _minibatches(self, n: int, epochs: int):
        for _ in range(epochs):
            order = th.randperm(n, device=self.device)
            yield from order.split(self.aux_batch_size)

    def _train_discriminator(self, rollout: dict[str, th.Tensor]) -> None:
        expert_states, expert_actions = self._expert_tensors()
        noisy = lambda x: x + self.disc_input_noise * th.randn_like(x) if self.disc_input_noise > 0 else x  # noqa: E731
        for batch in self._minibatches(len(rollout["states"]), self.disc_epochs):
            expert = th.randint(len(expert_states), (len(batch),), device=self.device)
            expert_inputs = noisy(self.discriminator.inputs(expert_states[expert], expert_actions[expert]))
            gen_inputs = noisy(self.discriminator.inputs(rollout["states"][batch], rollout["actions"][batch]))
            stats = discriminator_loss(self.discriminator.logits(expert_inputs), self.discriminator.logits(gen_inputs))
            loss = stats.loss
            if self.disc_gradient_penalty > 0:
                penalty = gradient_penalty(self.discriminator.logits, expert_inputs, gen_inputs)
                loss = loss + self.disc_gradient_penalty * penalty
                self.logger.record("train/disc_gradient_penalty", penalty.item())
            self.discriminator.optimizer.zero_grad()
            loss.backward()
            self.discriminator.optimizer.step()
        self.logger.record("train/disc_loss", stats.loss.item())
        self.logger.record("train/disc_acc_expert", stats.acc_expert.item())
        self.logger.record("train/disc_acc_gen", stats.acc_gen.item())

    def _train_posterior(self, rollout: dict[str, th.Tensor]) -> None:
        weighted = self.posterior_weighting == "importance"
        for batch in self._minibatches(len(rollout["states"]), self.posterior_epochs):
            loss = posterior_loss(
                self.posterior(rollout["states"][batch], rollout["actions"][batch]),
                rollout["latents"][batch],
                rollout["weights"][batch] if weighted else None,
            )
            self.posterior.optimizer.zero_grad()
            loss.backward()
            self.posterior.optimizer.step()
        if self.posterior_target is not None:
            polyak_update(self.posterior.parameters(), self.posterior_target.parameters(), self.label_tau)
        self.logger.record("train/posterior_loss", loss.item())
        self.logger.record("train/posterior_log_likelihood", -loss.item())

    @th.no_grad()
    def _learned_reward(self, rollout: dict[str, th.Tensor]) -> np.ndarray:
        """
        r_t = r_D(s_t, a_t) + lambda_1 * w_t * log Q(c_t | s_t, a_t), eq. (3)-(4); Q_bar in place of Q with
        ``mi_reward_labeller``, and over the running std of the learned rewards with ``normalize_learned_reward``.
        """
        states, actions, latents = rollout["states"], rollout["actions"], rollout["latents"]
        reward_d = discriminator_reward(self.discriminator(states, actions), self.disc_reward)
        posterior = self.labeller if self.mi_reward_labeller else self.posterior
        reward_mi = rollout["weights"] * posterior(states, actions).log_prob(latents)
        lambda_1 = self.current("mi_coef")
        reward = reward_d + lambda_1 * reward_mi
        self.logger.record("train/mi_coef", lambda_1)
        self.logger.record("rollout/learned_reward_mean", reward.mean().item())
        self.logger.record("rollout/disc_reward_mean", reward_d.mean().item())
        self.logger.record("rollout/mi_reward_mean", reward_mi.mean().item())
        reward = reward.cpu().numpy()
        if self.normalize_learned_reward:
            if self.learned_reward_rms is None:
                self.learned_reward_rms = RunningMeanStd(shape=())
            self.learned_reward_rms.update(reward)
            scale = np.sqrt(self.learned_reward_rms.var + 1e-8)
            reward = reward / scale
            self.logger.record("rollout/learned_reward_scale", float(scale))
        return reward

    def _rollout_temperature(self) -> float | np.ndarray:
        """The temperature of this rollout's draws: ``latent_temperature`` now, or one value per env from its list."""
        if not isinstance(self.latent_temperature, list | tuple):
            return self.current("latent_temperature")
        values = np.asarray(self.latent_temperature, dtype=np.float32)
        return values[np.arange(self.n_envs) * len(values) // self.n_envs]

    def current(self, name: str) -> float:
        """A hyperparameter of :data:`SCHEDULES` at this point of training: its value, or its schedule's at the
        current ``progress_remaining``."""
        # SB3's progress_remaining as its own schedules read it, updated after each rollout; kept in [0, 1], since
        # a run resumed past its budget starts from a value below 0.
        return FloatSchedule(getattr(self, name))(min(max(self._current_progress_remaining, 0.0), 1.0))

    # Phase 2: T by self-supervision on the demonstrations, under the information bottleneck.

    def train(self) -> None:
        if self.num_timesteps <= self.critic_warmup_steps:
            self._train_critic()
        else:
            super().train()
        self._train_transition(self.transition_batch_size)

    def _train_critic(self) -> None:
        """
        The value loss alone (PPO's MSE to the returns, without ``vf_coef``), for the first ``critic_warmup_steps``:
        the pre-trained policy waits while the value function, which the CVAE leaves untrained, learns the values of
        the learned reward. Set beyond the budget, it keeps the policy fixed, so that a change in training success is
        D's, Q's and T's doing, not PPO's.
        """
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        losses = []
        for _ in range(self.n_epochs):
            for data in self.rollout_buffer.get(self.batch_size):
                loss = F.mse_loss(data.returns, self.policy.predict_values(data.observations).flatten())
                self.policy.optimizer.zero_grad()  # the actor's gradients stay None, so Adam leaves it as it is
                loss.backward()
                th.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()
                losses.append(loss.item())
        self.logger.record("train/value_loss", float(np.mean(losses)))

    def _transition_inputs(self, labels: th.Tensor | None = None) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        """Demonstration states, their labels c_hat_t (``labels``, or Q's now) and c_hat_{t-1} in each episode."""
        labels = self._transition_labels() if labels is None else labels
        return self._expert_tensors()[0], labels, self._previous_labels(labels)

    @property
    def labeller(self) -> Posterior:
        """The Q that labels the demonstrations for T: Q itself, or its slow copy Q_bar when ``label_tau`` < 1."""
        return self.posterior if self.posterior_target is None else self.posterior_target

    def _transition_labels(self) -> th.Tensor:
        """The labels c_hat_t of the demonstration steps, from Q or its copy Q_bar (``transition_labels``, ``label_tau``)."""
        states, actions = self._expert_tensors()
        with th.no_grad():
            posterior = self.labeller(states, actions)
            return posterior.sample() if self.transition_labels == "sample" else posterior.mean

    def _previous_labels(self, labels: th.Tensor) -> th.Tensor:
        """c_hat_{t-1} of each demonstration step: the label before it in its episode, off by ``previous_latent_noise``."""
        previous = labels.roll(1, dims=0)
        if self.previous_latent_noise > 0:
            previous = previous + self.previous_latent_noise * th.randn_like(previous)
        # The label before an episode's first step is a fresh c_{-1}, never the end of the episode before.
        starts = th.as_tensor(self.expert.episode_starts, device=self.device)
        fresh = initial_latents(int(starts.sum()), self.latent_dim, self.initial_latent, self.latent_rng)
        previous[starts] = th.as_tensor(fresh, device=self.device)
        return previous

    @property
    def information_limit(self) -> float:
        """
        I_c, the bound on E[KL(T || r)]: ``kl_limit`` per latent dimension. The KL of a diagonal Gaussian sums over
        dimensions, and at the std floor each costs at least 1.5 nats, so one total would bind harder as d grows.
        """
        return self.kl_limit * self.latent_dim

    def _train_transition(
        self, batch_size: int | None, steps: int | None = None, labels: th.Tensor | None = None, horizon: int | None = None
    ) -> None:
        """
        ``steps`` (default ``transition_steps``) gradient steps on T's Lagrangian, then one dual step on beta, on
        ``labels`` of the demonstrations if given, else on Q's now, along windows of ``horizon`` steps (default
        ``transition_horizon``).
        """
        states, labels, previous = self._transition_inputs(labels)
        r = marginal(self.latent_dim, self.device)
        i_c = self.information_limit
        for _ in range(self.transition_steps if steps is None else steps):
            stats, chain_nll = self._transition_chain_loss(states, labels, previous, batch_size, r, i_c, horizon)
            self.transition.optimizer.zero_grad()
            stats.loss.backward()
            self.transition.optimizer.step()
        self.beta = update_beta(self.beta, stats.kl.item(), i_c, self.beta_lr)
        self.logger.record("train/transition_nll", stats.nll.item())
        self.logger.record("train/transition_kl", stats.kl.item())
        if chain_nll is not None:
            self.logger.record("train/transition_chain_nll", chain_nll.item())
        self.logger.record("train/beta", self.beta)
        self.logger.record("train/I_c", i_c)

    def _transition_chain_loss(
        self, states, labels, previous, batch_size: int | None, r, i_c: float, horizon: int | None = None
    ) -> tuple[TransitionStats, th.Tensor | None]:
        """
        T's Lagrangian of eq. (6)-(7) on windows of ``horizon`` (default ``transition_horizon``) demonstration steps,
        each step reading c_hat_{t-1}, and above one step the chain term, returned apart as well: the NLL of the labels
        along T's own mean chain, where each step past a window's first reads T's mean of the step before, as
        deterministic acting reads it (where an episode starts, the fresh c_{-1} of eq. (5)'s term), so that its
        gradient runs back through the chain. That term reaches T through its mean alone (its std detached): the draws
        of training read latents like c_hat_{t-1}, and eq. (5)'s term fits the std to those.
        """
        horizon, n = self.transition_horizon if horizon is None else horizon, len(states)
        if horizon == 1 and batch_size is None:
            return transition_loss(self.transition(previous, states), labels, r, self.beta, i_c), None
        if batch_size is None:  # windows tile the demonstrations from a random offset, each step once but the wrap
            offset = th.randint(horizon, (), device=self.device)
            first = offset + horizon * th.arange(-(-n // horizon), device=self.device)
        else:
            first = th.randint(n - horizon + 1, (max(1, min(batch_size, n) // horizon),), device=self.device)
        # (windows, horizon) steps; past the last step comes step 0, an episode start
        rows = (first[:, None] + th.arange(horizon, device=self.device)) % n
        one_step = self.transition(previous[rows], states[rows])
        stats = transition_loss(one_step, labels[rows], r, self.beta, i_c)
        if horizon == 1:
            return stats, None
        starts = th.as_tensor(self.expert.episode_starts, device=self.device)
        mean, chain_nll = one_step.mean[:, 0], 0.0
        for k in range(1, horizon):
            step = rows[:, k]
            dist = self.transition(th.where(starts[step, None], previous[step], mean), states[step])
            chain_nll = chain_nll - diagonal_gaussian(dist.mean, dist.stddev.detach()).log_prob(labels[step]).mean()
            mean = dist.mean
        chain_nll = chain_nll / (horizon - 1)
        return stats._replace(loss=stats.loss + self.transition_chain_coef * chain_nll), chain_nll

    # Acting: the latent is the recurrent state, carried across calls as in sb3-contrib's RecurrentPPO.

    def predict(
        self,
        observation: np.ndarray,
        state: np.ndarray | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
        deterministic_latent: bool | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """
        Act on env observations s_t and return ``(actions, latents)``; pass the latents back as ``state``.

        The latent is the recurrent state: each call draws c_t ~ T(. | c_{t-1}, s_t) (T's mean when deterministic)
        and acts with pi(a_t | s_t, c_t). ``observation`` is always what the env itself returns, without a latent.
        The observations of ``model.get_env()`` are not: its wrapper has drawn c_t and appended it already, so act
        on those with ``model.policy.predict(observation)``.

        :param observation: s_t, of shape ``(state_dim,)`` or ``(n_envs, state_dim)``
        :param state: c_{t-1} of each env as the last call returned it, of shape ``(n_envs, latent_dim)`` (or
            ``(latent_dim,)`` with a single observation); ``None`` draws a fresh c_{-1} for each
        :param episode_start: ``(n_envs,)`` flags of the envs whose episode begins with this observation; they
            start from a fresh c_{-1} whatever ``state`` says
        :param deterministic: act with T's mean latent (from c_{-1} = 0) and the policy's mode
        :param deterministic_latent: for the latent alone, T's mean (``True``) or a draw as in training (``False``),
            whatever ``deterministic`` says of the actions; ``None`` follows ``deterministic``
        :return: the actions and the latents c_t (T's means with ``previous_latent="mean"``), the ``state`` to pass to the
            next call
        :raises ValueError: if an argument does not fit the env's states or the batch, or holds NaN
        """
        states, single = self._env_states(observation)
        if self.state_normalizer is not None:
            states = self.state_normalizer(states)
        n = len(states)
        mean_latent = deterministic if deterministic_latent is None else deterministic_latent
        previous = self._previous_latents(state, n, single, mean_latent)
        if episode_start is not None:
            starts = _episode_starts(episode_start, n, single)
            previous[starts] = initial_latents(
                int(starts.sum()), self.latent_dim, self.initial_latent, self.latent_rng, mean_latent
            )
        if self.previous_latent == "mean":  # act on the draw, carry T's mean: what T reads at the next step
            latents, _, carried = self.transition.draw_latents(previous, states, mean_latent, self.latent_rng)
        else:
            latents = carried = self.transition.next_latents(previous, states, mean_latent, self.latent_rng)
        actions, _ = self.policy.predict(np.concatenate([states, latents], axis=1), deterministic=deterministic)
        return (actions[0], carried[0]) if single else (actions, carried)

    def _env_states(self, observation: Any) -> tuple[np.ndarray, bool]:
        """``observation`` as a batch of env states, and whether it was a single one."""
        state_dim = self.state_space.shape[0]
        expected = f"({state_dim},) or (n_envs, {state_dim})"
        try:
            observation = np.asarray(observation, dtype=np.float32)
        except (TypeError, ValueError) as error:
            raise ValueError(f"observation must be an array of shape {expected}, got {observation!r}") from error
        if observation.ndim == 0:
            raise ValueError(f"observation is a scalar, {observation}; expected an array of shape {expected}")
        if observation.size == 0:
            raise ValueError(f"observation of shape {observation.shape} is empty; expected shape {expected}")
        if observation.ndim > 2 or observation.shape[-1] != state_dim:
            hint = ""
            if observation.ndim <= 2 and observation.shape[-1] == state_dim + self.latent_dim:
                hint = (
                    " (without the latent: observations of model.get_env() carry c_t already, "
                    "and model.policy.predict acts on them)"
                )
            raise ValueError(f"observation of shape {observation.shape} does not fit the env's, {expected}{hint}")
        if not np.isfinite(observation).all():
            raise ValueError("observation holds NaN or infinite values")
        return observation.reshape(-1, state_dim), observation.ndim == 1

    def _previous_latents(self, state: Any, n: int, single: bool, deterministic: bool) -> np.ndarray:
        """c_{t-1} for a batch of ``n``: ``state`` checked against it, or fresh latents if ``state`` is None."""
        if state is None:
            return initial_latents(n, self.latent_dim, self.initial_latent, self.latent_rng, deterministic)
        previous = np.array(state, dtype=np.float32)  # a copy: the episode starts are written into it
        accepted = [(n, self.latent_dim), *([(self.latent_dim,)] if single else [])]
        if previous.shape not in accepted:
            raise ValueError(
                f"state of shape {previous.shape} does not fit {n} observation(s): expected "
                f"{' or '.join(map(str, accepted))}, the latents that predict returned"
            )
        if not np.isfinite(previous).all():
            raise ValueError("state holds NaN or infinite latents")
        return previous.reshape(n, self.latent_dim)

    # Save and load: the networks, their optimisers, beta and the demonstrations (or their source) travel in the zip.

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        modules = ["policy", "transition", "posterior", "discriminator"]
        target = [] if self.posterior_target is None else ["posterior_target"]
        return [name for module in modules for name in (module, f"{module}.optimizer")] + target, []

    def _excluded_save_params(self) -> list[str]:
        return [
            *super()._excluded_save_params(),
            "latent_rng",
            "_expert_cache",
            *([] if self.save_demonstrations else ["expert"]),
        ]

    @classmethod
    def load(
        cls: type[SelfHierGAIL],
        path,
        env: GymEnv | None = None,
        device: th.device | str = "auto",
        custom_objects: dict[str, Any] | None = None,
        print_system_info: bool = False,
        force_reset: bool = True,
        **kwargs,
    ) -> SelfHierGAIL:
        """
        Load a model saved by :meth:`save`, as SB3's ``load`` does, reading the zip once.

        ``env`` may be a plain env: it is wrapped in :class:`TaskTransitionVecEnv` with the saved ``latent_dim``.

        :raises ValueError: if the file is not a HierGAIL model (another algorithm's zip, or a truncated file)
        """
        data, params, pytorch_variables = _read_model_zip(path, device, custom_objects, print_system_info)
        data.setdefault("policy_kwargs", {}).pop("device", None)
        if "policy_kwargs" in kwargs and kwargs["policy_kwargs"] != data["policy_kwargs"]:
            raise ValueError(f"policy_kwargs {kwargs['policy_kwargs']} differ from the saved {data['policy_kwargs']}")
        if env is not None:
            if not isinstance(env, TaskTransitionVecEnv):
                env = cls.wrap_latent_env(env, data["latent_dim"], data["initial_latent"], data.get("verbose", 0))
            check_for_correct_spaces(env, data["observation_space"], data["action_space"])
            if force_reset:
                data["_last_obs"] = None  # reset before training, as SB3 does
            data["n_envs"] = env.num_envs
        model = cls(policy=data["policy_class"], env=env, device=device, _init_setup_model=False)
        model.__dict__.update(data)
        model.__dict__.update(kwargs)
        model._setup_model()
        # A label_tau passed here may add Q_bar to a zip saved without one (it starts as Q), or drop it.
        if model.posterior_target is None:
            params.pop("posterior_target", None)
        elif "posterior_target" not in params:
            params["posterior_target"] = params["posterior"]
        model.set_parameters(params, exact_match=True, device=device)
        for name, value in (pytorch_variables or {}).items():
            if value is not None:
                recursive_setattr(model, f"{name}.data", value.data)
        if model.use_sde:
            model.policy.reset_noise()
        return model


def _episode_starts(episode_start: Any, n: int, single: bool) -> np.ndarray:
    """``episode_start`` checked against a batch of ``n`` observations, as booleans."""
    starts = np.asarray(episode_start)
    accepted = [(n,), *([()] if single else [])]
    if starts.shape not in accepted:
        raise ValueError(f"episode_start of shape {starts.shape} does not fit {n} observation(s): expected {(n,)}")
    return starts.astype(bool).reshape(n)


def _eval_callbacks(callback: MaybeCallback) -> Iterator[EvalCallback]:
    """The EvalCallbacks among ``callback``, a callback, a list of them, or a CallbackList, and their children."""
    if isinstance(callback, list | tuple | CallbackList):
        for child in callback.callbacks if isinstance(callback, CallbackList) else callback:
            yield from _eval_callbacks(child)
        return
    if isinstance(callback, EvalCallback):
        yield callback
    if isinstance(callback, EventCallback) and callback.callback is not None:
        yield from _eval_callbacks(callback.callback)


def _eval_env_slot(eval_env: VecEnv) -> VecEnv:
    """
    ``eval_env`` under a :class:`LatentSlotVecEnv`, in the place of the training env's latent wrapper, so that SB3's
    ``sync_envs_normalization`` finds each ``VecNormalize`` at the same depth in both, and its type check passes.
    """
    if isinstance(eval_env, TaskTransitionVecEnv):
        raise ValueError(
            "EvalCallback's eval env is wrapped in TaskTransitionVecEnv, so its observations carry a latent; "
            "pass the plain env (under VecNormalize if the training env is): HierGAIL.predict draws the latent itself"
        )
    return eval_env if isinstance(eval_env, LatentSlotVecEnv) else LatentSlotVecEnv(eval_env)


def _read_model_zip(path, device, custom_objects, print_system_info) -> tuple[dict, dict, dict | None]:
    """What SB3's ``save`` wrote, checked to be a HierGAIL model; a ValueError says what the file is otherwise."""
    name = str(path) if isinstance(path, str | Path) else "the given file"
    try:
        data, params, pytorch_variables = load_from_zip_file(
            path, device=device, custom_objects=custom_objects, print_system_info=print_system_info
        )
    except FileNotFoundError:
        raise
    except Exception as error:
        raise ValueError(
            f"{name} is not a HierGAIL model: it cannot be read as a Stable-Baselines3 zip "
            f"(truncated or not written by save()): {type(error).__name__}: {error}"
        ) from error
    if data is None or not params:
        missing = "its data" if data is None else "its network parameters"
        raise ValueError(f"{name} is not a HierGAIL model: the zip lacks {missing} (truncated, or not written by save())")
    lacking = [key for key in ("latent_dim", "initial_latent") if key not in data]
    lacking += [key for key in ("transition", "posterior", "discriminator") if key not in params]
    if lacking:
        raise ValueError(
            f"{name} is not a HierGAIL model: it is a Stable-Baselines3 zip with policy "
            f"{getattr(data.get('policy_class'), '__name__', '?')} but without HierGAIL's {', '.join(lacking)}. "
            f"Another algorithm saved it; load it with that algorithm, e.g. PPO.load"
        )
    return data, params, pytorch_variables
