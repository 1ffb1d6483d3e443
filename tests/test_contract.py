"""
The SB3 contract and the inputs HierGAIL refuses (predict, EvalCallback with VecNormalize, hyperparameters, load,
demonstrations outside the spaces), and the algorithm's own update steps checked against hand-worked values.
"""

import copy
import logging
import math
import re
import warnings
import zipfile

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from imitation.data.types import Trajectory
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import VecNormalize, sync_envs_normalization
from test_hgail import tiny_model
from torch import nn
from torch.distributions import Independent, Normal

from sb3_hgail import HierGAIL, LatentSlotVecEnv
from sb3_hgail.common.expert import expert_data
from sb3_hgail.demos import load
from sb3_hgail.diagnose import mean_chain_agreement
from sb3_hgail.hgail.losses import importance_weights
from sb3_hgail.hgail.networks import LOG_STD_MIN, Discriminator, Posterior, TaskTransitionModel, marginal

TOY_CAR_STATES = spaces.Box(-1.2, 0.6, (1,), dtype=np.float32)


def quiet(model: HierGAIL) -> HierGAIL:
    """A logger that keeps what is recorded in memory, so that the update steps can run outside learn()."""
    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


# predict: env observations s_t only, with the latent carried as the recurrent state.


@pytest.mark.parametrize(
    "observation, message",
    [
        (np.float32(-0.5), "a scalar"),
        (np.zeros((0, 1), dtype=np.float32), "empty"),
        (np.array([np.nan], dtype=np.float32), "NaN or infinite"),
        (np.array([[-0.5], [np.inf]], dtype=np.float32), "NaN or infinite"),
        (np.zeros((2, 1, 1), dtype=np.float32), r"shape \(2, 1, 1\)"),
        (np.zeros((2, 3), dtype=np.float32), r"shape \(2, 3\)"),
    ],
)
def test_predict_refuses_observations_it_cannot_read(toy_car_demos, observation, message):
    model = tiny_model(demos=toy_car_demos)
    with pytest.raises(ValueError, match=f"^observation .*{message}"):
        model.predict(observation)


def test_predict_takes_env_observations_and_the_latent_env_goes_through_the_policy(toy_car_demos):
    """An observation of model.get_env() carries c_t already: predict refuses it and names the path that acts on it."""
    model = tiny_model(demos=toy_car_demos)
    env = model.get_env()
    obs = env.reset()
    assert obs.shape == (1, 2)
    with pytest.raises(ValueError, match=r"model\.get_env\(\).*model\.policy\.predict"):
        model.predict(obs)
    actions, _ = model.policy.predict(obs, deterministic=True)
    expected = model.policy.predict(obs.copy(), deterministic=True)[0]
    np.testing.assert_array_equal(actions, expected)
    env.step(actions)


def test_deterministic_latent_sets_the_latent_apart_from_the_action(toy_car_demos):
    """deterministic_latent=False draws c_t from T as training does, while deterministic=True keeps the policy's mode."""
    model = tiny_model(demos=toy_car_demos, seed=0)
    obs, state = np.full((64, 1), -0.5, dtype=np.float32), np.zeros((64, 1), dtype=np.float32)
    mean = model.transition.next_latents(state, obs, True, np.random.default_rng(0))
    actions, drawn = model.predict(obs, state, deterministic=True, deterministic_latent=False)
    assert drawn.std() > 0.05 and not np.allclose(drawn, mean)
    np.testing.assert_array_equal(actions, model.policy.predict(np.concatenate([obs, drawn], 1), deterministic=True)[0])
    _, at_mean = model.predict(obs, state, deterministic=False, deterministic_latent=True)
    np.testing.assert_allclose(at_mean, mean)
    np.testing.assert_allclose(model.predict(obs, state, deterministic=True)[1], mean)
    starts = np.ones(64, dtype=bool)  # fresh c_{-1}: drawn too, not its mean 0
    assert model.predict(obs, state, episode_start=starts, deterministic=True, deterministic_latent=False)[1].std() > 0.3


def test_full_state_observations_are_refused_by_a_position_only_model(toy_car_demos):
    """(x, v) has the size of (x, c): it must not be read as a position with its latent."""
    model = tiny_model(demos=toy_car_demos)
    with pytest.raises(ValueError, match=r"shape \(1, 2\)"):
        evaluate_policy(model, gym.make("MountainToyCarFullState-v1"), n_eval_episodes=1)


def test_predict_checks_state_and_episode_start_against_the_batch(toy_car_demos):
    model = tiny_model(demos=toy_car_demos)
    obs = np.full((3, 1), -0.5, dtype=np.float32)
    with pytest.raises(ValueError, match=r"^state of shape \(2, 1\) .*\(3, 1\)"):
        model.predict(obs, state=np.zeros((2, 1), dtype=np.float32))
    with pytest.raises(ValueError, match=r"^state of shape \(3,\)"):
        model.predict(obs, state=np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match=r"^state .*NaN"):
        model.predict(obs, state=np.full((3, 1), np.nan, dtype=np.float32))
    with pytest.raises(ValueError, match=r"^episode_start of shape \(2,\) .*\(3,\)"):
        model.predict(obs, episode_start=np.array([True, False]))
    # A single observation takes a single latent and one flag, as plot_latent and rl-zoo's enjoy pass them.
    action, latent = model.predict(obs[0], state=np.zeros(1, dtype=np.float32), episode_start=np.ones(1, dtype=bool))
    assert np.ndim(action) == 0 and latent.shape == (1,)
    with pytest.raises(ValueError, match=r"^state of shape \(2,\)"):
        model.predict(obs[0], state=np.zeros(2, dtype=np.float32))


# EvalCallback on a VecNormalize eval env, from Python.


def test_eval_callback_with_vec_normalize_through_the_python_api(toy_car_continuous_demos):
    env = VecNormalize(make_vec_env("MountainToyCarContinuous-v1", n_envs=1, seed=0), norm_reward=False)
    eval_env = VecNormalize(make_vec_env("MountainToyCarContinuous-v1", n_envs=1, seed=1), training=False, norm_reward=False)
    model = tiny_model(env, toy_car_continuous_demos, pretrain_epochs=1, pretrain_transition_steps=1)
    callback = EvalCallback(eval_env, eval_freq=64, n_eval_episodes=1, warn=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.learn(64, callback=callback)
    assert not [w for w in caught if "not of the same type" in str(w.message)], [str(w.message) for w in caught]
    assert np.isfinite(callback.last_mean_reward), "the evaluation ran"
    # The eval env got the training statistics, and is the user's env still, behind the slot.
    np.testing.assert_array_equal(eval_env.obs_rms.mean, env.obs_rms.mean)
    assert isinstance(callback.eval_env, LatentSlotVecEnv) and callback.eval_env.venv is eval_env


def test_latent_slot_lines_a_users_eval_env_up_with_the_training_env(toy_car_continuous_demos):
    env = VecNormalize(make_vec_env("MountainToyCarContinuous-v1", n_envs=1, seed=0))
    model = tiny_model(env, toy_car_continuous_demos)
    model.get_env().reset()
    eval_env = VecNormalize(make_vec_env("MountainToyCarContinuous-v1", n_envs=1, seed=1), training=False)
    sync_envs_normalization(model.get_env(), LatentSlotVecEnv(eval_env))
    np.testing.assert_array_equal(eval_env.obs_rms.mean, env.obs_rms.mean)


def test_eval_callback_on_a_latent_env_is_refused(toy_car_demos):
    model = tiny_model(demos=toy_car_demos)
    eval_env = HierGAIL.wrap_latent_env("MountainToyCar-v1", 1, "uniform")
    with pytest.raises(ValueError, match=r"EvalCallback's eval env .*TaskTransitionVecEnv"):
        model.learn(64, callback=EvalCallback(eval_env, eval_freq=64, n_eval_episodes=1))


# Hyperparameters, checked at construction.


BAD_HYPERPARAMETERS = [
    ("latent_dim", True, "an integer >= 1"),
    ("latent_dim", 1.5, "an integer >= 1"),
    ("mi_coef", math.nan, "a finite number >= 0"),
    ("mi_coef", math.inf, "a finite number >= 0"),
    ("mi_coef", -0.1, "a finite number >= 0"),
    ("kl_limit", -1.0, "a finite number >= 0"),
    ("kl_limit", math.nan, "a finite number >= 0"),
    ("kl_limit", math.inf, "a finite number >= 0"),
    ("beta_init", -0.5, "a finite number >= 0"),
    ("beta_lr", -0.01, "a finite number >= 0"),
    ("max_importance_weight", 0.0, "a finite number > 0"),
    ("max_importance_weight", -2.0, "a finite number > 0"),
    ("disc_lr", 0.0, "a finite number > 0"),
    ("posterior_lr", -1e-3, "a finite number > 0"),
    ("transition_lr", math.nan, "a finite number > 0"),
    ("disc_epochs", 0, "an integer >= 1"),
    ("posterior_epochs", 0, "an integer >= 1"),
    ("transition_steps", 0, "an integer >= 1"),
    ("transition_steps", 2.0, "an integer >= 1"),
    ("transition_batch_size", 0, "None or an integer >= 1"),
    ("aux_batch_size", 0, "an integer >= 1"),
    ("aux_batch_size", "32", "an integer >= 1"),
    ("aux_net_arch", [0], "a list of integers >= 1"),
    ("aux_net_arch", [16, -4], "a list of integers >= 1"),
    ("aux_net_arch", 16, "a list of integers >= 1"),
    ("pretrain_epochs", -1, "an integer >= 0"),
    ("pretrain_transition_steps", -1, "an integer >= 0"),
    ("pretrain_transition_batch_size", 0, "None or an integer >= 1"),
    ("pretrain_transition_horizon", 0, "None or an integer >= 1"),
    ("pretrain_kl_coef", -0.1, "a finite number >= 0"),
    ("critic_warmup_steps", -1, "an integer >= 0"),
    ("label_tau", 0.0, "a finite number > 0 and <= 1"),
    ("label_tau", 1.5, "a finite number > 0 and <= 1"),
    ("transition_chain_coef", -0.5, "a finite number >= 0"),
]


@pytest.mark.parametrize("name, value, accepted", BAD_HYPERPARAMETERS)
def test_bad_hyperparameters_are_refused_at_construction(toy_car_demos, name, value, accepted):
    with pytest.raises(ValueError, match=f"^{name} must be {re.escape(accepted)}, got {re.escape(repr(value))}$"):
        tiny_model(demos=toy_car_demos, **{name: value})


def test_edge_hyperparameters_are_accepted(toy_car_demos):
    model = tiny_model(demos=toy_car_demos, kl_limit=0.0, mi_coef=0.0, beta_lr=0.0, pretrain_epochs=0, aux_net_arch=[])
    assert model.kl_limit == 0.0 and model.aux_net_arch == []
    assert tiny_model(demos=toy_car_demos, latent_dim=np.int64(2), transition_steps=np.int64(3)).latent_dim == 2


@pytest.mark.parametrize("steps, expected", [(0, 0), (3, 3), (4, 4)])
def test_pretrain_takes_exactly_pretrain_transition_steps_on_t(toy_car_demos, steps, expected):
    model = tiny_model(demos=toy_car_demos, pretrain_epochs=1, pretrain_transition_steps=steps, transition_steps=2)
    before = [p.detach().clone() for p in model.transition.parameters()]
    model.learn(0)
    state = model.transition.optimizer.state_dict()["state"]
    assert (int(state[0]["step"]) if state else 0) == expected
    unchanged = all(th.equal(a, b) for a, b in zip(before, model.transition.parameters(), strict=True))
    assert unchanged == (expected == 0)


def test_pretrain_transition_horizon_unrolls_t_in_pre_training_alone(toy_car_demos):
    """Each gradient step on T runs T once for eq. (5)'s term and once per chain step past a window's first."""
    model = tiny_model(
        demos=toy_car_demos, pretrain_epochs=1, pretrain_transition_steps=4, transition_steps=2, pretrain_transition_horizon=5
    )
    passes = []
    model.transition.register_forward_hook(lambda *_: passes.append(1))
    model.learn(0)
    assert len(passes) == 4 * 5  # pre-training: windows of 5
    passes.clear()
    model._train_transition(None)
    assert len(passes) == 2 * 1  # training: transition_horizon=1, eq. (5) alone
    model = tiny_model(demos=toy_car_demos, pretrain_transition_horizon=10**6, pretrain_epochs=1)
    with pytest.raises(ValueError, match="pretrain_transition_horizon=1000000 is longer than the demonstrations"):
        model.learn(0)


@pytest.mark.parametrize("fit_std", [True, False])
def test_pretrain_log_std_false_fits_the_mean_and_keeps_log_std_init(toy_car_continuous_demos, fit_std):
    model = tiny_model(
        "MountainToyCarContinuous-v1",
        toy_car_continuous_demos,
        pretrain_epochs=2,
        pretrain_log_std=fit_std,
        policy_kwargs={"log_std_init": -0.5},
    )
    log_std = model.policy.log_std.detach().clone()
    mean_head = model.policy.action_net.weight.detach().clone()
    model.learn(0)
    assert not th.equal(model.policy.action_net.weight, mean_head)
    assert th.equal(model.policy.log_std, log_std) != fit_std
    assert model.policy.log_std.requires_grad  # PPO trains it afterwards


@pytest.mark.parametrize("norm_obs, training, warned", [(True, True, True), (False, True, False), (True, False, False)])
def test_pretraining_warns_when_vecnormalize_statistics_would_drift(toy_car_continuous_demos, norm_obs, training, warned):
    env = VecNormalize(make_vec_env("MountainToyCarContinuous-v1", n_envs=1, seed=0), norm_obs=norm_obs)
    env.training = training
    model = tiny_model(env, toy_car_continuous_demos, pretrain_epochs=1)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.learn(64)
    drift = [w for w in caught if "pre-training under a VecNormalize" in str(w.message)]
    assert len(drift) == int(warned)
    assert all(w.filename == __file__ for w in drift)  # it points at the call of learn()
    with warnings.catch_warnings(record=True) as caught:  # pre-training alone (learn(0), the CVAE baselines): no steps
        warnings.simplefilter("always")
        tiny_model(env, toy_car_continuous_demos, pretrain_epochs=1).learn(0)
    assert not [w for w in caught if "pre-training under a VecNormalize" in str(w.message)]


# Loading a file that is not a HierGAIL model.


def count_zip_opens(monkeypatch) -> list[int]:
    opened = []
    original = zipfile.ZipFile.__init__

    def counting_init(self, *args, **kwargs):
        opened.append(1)
        original(self, *args, **kwargs)

    monkeypatch.setattr(zipfile.ZipFile, "__init__", counting_init)
    return opened


@pytest.mark.parametrize("with_env", [False, True])
def test_load_says_a_ppo_zip_is_not_a_hierGAIL_model(tmp_path, with_env):
    PPO("MlpPolicy", "MountainToyCar-v1", n_steps=16, batch_size=16).save(tmp_path / "ppo.zip")
    env = gym.make("MountainToyCar-v1") if with_env else None
    with pytest.raises(ValueError, match=r"ppo\.zip is not a HierGAIL model: .*latent_dim.*PPO\.load"):
        HierGAIL.load(tmp_path / "ppo.zip", env=env)


@pytest.mark.parametrize("with_env", [False, True])
def test_load_says_a_truncated_zip_is_not_a_hierGAIL_model(tmp_path, toy_car_demos, with_env):
    tiny_model(demos=toy_car_demos).save(tmp_path / "model.zip")
    saved = (tmp_path / "model.zip").read_bytes()
    for cut, name in ((len(saved) // 2, "half.zip"), (len(saved) - 100, "tail.zip"), (10, "head.zip")):
        (tmp_path / name).write_bytes(saved[:cut])
        env = gym.make("MountainToyCar-v1") if with_env else None
        with pytest.raises(ValueError, match=rf"{name} is not a HierGAIL model: "):
            HierGAIL.load(tmp_path / name, env=env)


def test_load_reads_the_zip_once(tmp_path, toy_car_demos, monkeypatch):
    tiny_model(demos=toy_car_demos).save(tmp_path / "model.zip")
    opened = count_zip_opens(monkeypatch)
    loaded = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1"))
    assert len(opened) == 1 and loaded.latent_dim == 1


def test_optimisers_of_every_network_travel_in_the_zip(tmp_path, toy_car_demos):
    model = tiny_model(demos=toy_car_demos).learn(128)
    model.save(tmp_path / "model.zip")
    loaded = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1"))
    for name in ("policy", "transition", "posterior", "discriminator"):
        saved, restored = getattr(model, name).optimizer.state_dict(), getattr(loaded, name).optimizer.state_dict()
        assert saved["state"], f"{name}'s optimiser has taken steps"
        assert saved["param_groups"] == restored["param_groups"], name
        assert saved["state"].keys() == restored["state"].keys(), name
        for key, value in saved["state"].items():
            for field, tensor in value.items():
                th.testing.assert_close(restored["state"][key][field], tensor, msg=f"{name} {key} {field}")


# Demonstrations outside the spaces.


def continuous_trajectory(actions) -> Trajectory:
    actions = np.asarray(actions, dtype=np.float32).reshape(-1, 1)
    obs = np.full((len(actions) + 1, 1), -0.5, dtype=np.float32)
    return Trajectory(obs=obs, acts=actions, infos=None, terminal=True)


def test_out_of_bound_box_actions_are_clipped_with_a_warning(caplog):
    trajectory = continuous_trajectory([0.5, 1.5, -3.0, 1.0])
    with caplog.at_level(logging.WARNING, logger="sb3_hgail"):
        (clipped,) = load([trajectory], "MountainToyCarContinuous-v1")
    np.testing.assert_array_equal(clipped.acts[:, 0], [0.5, 1.0, -1.0, 1.0])
    message = caplog.text
    assert "trajectory 0 of the given list" in message and "2 of 4 actions" in message and "clipped" in message
    np.testing.assert_array_equal(trajectory.acts[:, 0], [0.5, 1.5, -3.0, 1.0], err_msg="the caller's arrays stay as given")
    box = spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)
    with caplog.at_level(logging.WARNING, logger="sb3_hgail"):
        expert = expert_data([trajectory], None, TOY_CAR_STATES, box)
    assert expert.actions.min() == -1.0 and expert.actions.max() == 1.0


def test_actions_inside_the_bounds_give_no_warning(caplog):
    with caplog.at_level(logging.WARNING, logger="sb3_hgail"):
        (kept,) = load([continuous_trajectory([0.5, 1.0, -1.0])], "MountainToyCarContinuous-v1")
    assert not caplog.records and kept.acts.max() == 1.0


def integer_trajectory(actions) -> Trajectory:
    actions = np.asarray(actions, dtype=np.int64)
    return Trajectory(obs=np.zeros((len(actions) + 1, 1), dtype=np.float32), acts=actions, infos=None, terminal=True)


def test_multi_discrete_and_multi_binary_demonstrations_are_checked_by_the_loader():
    multi = spaces.MultiDiscrete([3, 2])
    (kept,) = load([integer_trajectory([[2, 1], [0, 0]])], observation_space=TOY_CAR_STATES, action_space=multi)
    assert kept.acts.shape == (2, 2)
    with pytest.raises(ValueError, match=r"action \[0, 2\] at step 1, the given space expects .*MultiDiscrete"):
        load([integer_trajectory([[2, 1], [0, 2]])], observation_space=TOY_CAR_STATES, action_space=multi)
    with pytest.raises(ValueError, match=r"action \[1, 3\] at step 0.*MultiBinary"):
        load([integer_trajectory([[1, 3]])], observation_space=TOY_CAR_STATES, action_space=spaces.MultiBinary(2))
    with pytest.raises(ValueError, match="cannot check actions against Tuple"):
        tuple_space = spaces.Tuple([spaces.Discrete(2)])
        load([integer_trajectory([0])], observation_space=TOY_CAR_STATES, action_space=tuple_space)


@pytest.mark.parametrize("action_space", [spaces.MultiDiscrete([3, 2]), spaces.MultiBinary(2), spaces.Discrete(3, start=1)])
def test_hierGAIL_refuses_action_spaces_it_cannot_encode(action_space):
    demos = [integer_trajectory([[1, 1], [0, 1]] if action_space.shape else [1, 2])]
    with pytest.raises(ValueError, match=f"HierGAIL takes Discrete .* or Box actions, got {re.escape(str(action_space))}"):
        expert_data(demos, None, TOY_CAR_STATES, action_space)


def test_hierGAIL_refuses_a_multi_discrete_env_at_construction():
    class TwoKnobs(gym.Env):
        observation_space = TOY_CAR_STATES
        action_space = spaces.MultiDiscrete([3, 3])

        def reset(self, seed=None, options=None):
            return np.zeros(1, dtype=np.float32), {}

        def step(self, action):
            return np.zeros(1, dtype=np.float32), 0.0, True, False, {}

    demos = [integer_trajectory([[1, 1], [0, 2]])]
    with pytest.raises(ValueError, match=r"MultiDiscrete\(\[3 3\]\)"):
        HierGAIL("MlpPolicy", TwoKnobs(), demonstrations=demos, n_steps=16, batch_size=16)


def test_transition_std_floor_bounds_the_noise_of_each_drawn_latent_and_survives_save_load(toy_car_demos, tmp_path):
    model = tiny_model(demos=toy_car_demos, transition_std_floor=0.05)
    last = [layer for layer in model.transition.net if isinstance(layer, nn.Linear)][-1]
    with th.no_grad():  # a T that asks for a far sharper draw than any floor allows
        last.weight.zero_()
        last.bias.copy_(th.tensor([0.3, -10.0]))
    states, previous = np.zeros((4000, 1), dtype=np.float32), np.zeros((4000, 1), dtype=np.float32)
    assert model.transition(th.as_tensor(previous), th.as_tensor(states)).stddev[0].item() == pytest.approx(0.05)
    drawn = model.transition.next_latents(previous, states, False, np.random.default_rng(0))
    assert drawn.dtype == np.float32 and model.get_env().reset().dtype == np.float32
    assert drawn.mean() == pytest.approx(0.3, abs=0.01) and drawn.std() == pytest.approx(0.05, rel=0.05)
    model.save(tmp_path / "model.zip")
    assert HierGAIL.load(tmp_path / "model.zip").transition.log_std_min == pytest.approx(math.log(0.05))
    assert tiny_model(demos=toy_car_demos).transition.log_std_min == LOG_STD_MIN  # the default, exp(-2)
    with pytest.raises(ValueError, match="transition_std_floor"):
        tiny_model(demos=toy_car_demos, transition_std_floor=0.0)


# The information bottleneck: kl_limit is per latent dimension.


def test_a_sharp_transition_model_costs_about_one_and_a_half_nats_per_dimension():
    """KL(N(mu, sigma) || N(0, 1)) = (sigma^2 + mu^2 - 1)/2 - log sigma, at least 1.51 nats at the std floor."""
    sigma = math.exp(LOG_STD_MIN)
    floor = 0.5 * (sigma**2 - 1) - math.log(sigma)
    assert floor == pytest.approx(1.509, abs=1e-3)
    for latent_dim in (1, 4):
        sharp = Independent(Normal(th.zeros(latent_dim), th.full((latent_dim,), sigma)), 1)
        kl = th.distributions.kl_divergence(sharp, marginal(latent_dim)).item()
        assert kl == pytest.approx(latent_dim * floor, rel=1e-5)


class ActionLabels(nn.Module):
    """A posterior that labels each demonstration step with its sub-task, +1 for a push right and -1 otherwise."""

    def __init__(self, latent_dim: int = 1):
        super().__init__()
        self.latent_dim = latent_dim

    def forward(self, states, actions):
        mean = (actions.reshape(-1, 1) == 2).float().repeat(1, self.latent_dim) * 2 - 1
        return Independent(Normal(mean, th.ones_like(mean)), 1)


def bottleneck_run(toy_car_demos, latent_dim: int, kl_limit: float, rounds: int = 150) -> HierGAIL:
    model = quiet(tiny_model(demos=toy_car_demos, latent_dim=latent_dim, kl_limit=kl_limit, transition_lr=1e-2))
    model.posterior = ActionLabels(latent_dim)
    for _ in range(rounds):
        model._train_transition(None)
    return model


def test_kl_limit_is_per_dimension_so_four_dimensions_keep_a_sharp_transition_model(toy_car_demos):
    """
    At latent_dim=4 a sharp T costs at least 6 nats. kl_limit=2.0 per dimension (I_c = 8 in all) lets it fit the labels;
    the same 2.0 as a total (kl_limit=0.5 per dimension) makes beta grow and pushes T to the prior.
    """
    per_dimension = bottleneck_run(toy_car_demos, 4, 2.0)
    assert per_dimension.logger.name_to_value["train/I_c"] == 8.0
    as_total = bottleneck_run(toy_car_demos, 4, 0.5)
    assert as_total.logger.name_to_value["train/I_c"] == 2.0
    free, bound = per_dimension.logger.name_to_value, as_total.logger.name_to_value
    assert per_dimension.beta < 0.1 < as_total.beta
    assert bound["train/transition_kl"] < 0.8 * free["train/transition_kl"]
    assert bound["train/transition_nll"] > free["train/transition_nll"] + 1.0


# The learned reward on fixed networks, against a hand computation.


def set_linear(module: nn.Module, weight, bias) -> None:
    (linear,) = [layer for layer in module.modules() if isinstance(layer, nn.Linear)]
    with th.no_grad():
        linear.weight.copy_(th.tensor(weight, dtype=th.float32))
        linear.bias.copy_(th.tensor(bias, dtype=th.float32))


def normal_log_pdf(x, mean, log_std):
    return -0.5 * ((x - mean) / np.exp(log_std)) ** 2 - log_std - 0.5 * np.log(2 * np.pi)


def test_learned_reward_is_the_logit_of_d_plus_lambda_one_w_log_q(toy_car_demos):
    model = quiet(tiny_model(demos=toy_car_demos, mi_coef=0.5, max_importance_weight=2.0))
    discrete = model.action_space
    # No hidden layer: each network is one linear map of [s, one-hot(a)] or [c_{t-1}, s].
    model.discriminator = Discriminator(1, discrete, [])
    set_linear(model.discriminator, [[0.5, -1.0, 0.0, 2.0]], [0.1])  # logit = 0.5 s + (-1, 0, 2)[a] + 0.1
    model.posterior = Posterior(1, discrete, 1, [])
    set_linear(model.posterior, [[0.5, 0, 0, 0], [0, 0, 0, 0]], [0.1, -0.5])  # mean 0.5 s + 0.1, log-std -0.5
    model.transition = TaskTransitionModel(1, 1, [])
    set_linear(model.transition, [[0.8, 0], [0, 0]], [0.0, -1.0])  # mean 0.8 c_{t-1}, log-std -1
    s = np.array([-0.5, 0.2, -1.0, 0.4])
    a = np.array([0, 1, 2, 2])
    c = np.array([0.3, -0.8, 1.5, 0.0])
    c_previous = np.array([0.5, -1.0, -1.0, 0.2])
    rollout = {
        "states": th.tensor(s, dtype=th.float32).reshape(-1, 1),
        "actions": th.tensor(a, dtype=th.float32).reshape(-1, 1),
        "latents": th.tensor(c, dtype=th.float32).reshape(-1, 1),
        "previous_latents": th.tensor(c_previous, dtype=th.float32).reshape(-1, 1),
    }
    logit = 0.5 * s + np.array([-1.0, 0.0, 2.0])[a] + 0.1
    d = 1 / (1 + np.exp(-logit))
    reward_d = np.log(d) - np.log(1 - d)
    log_q = normal_log_pdf(c, 0.5 * s + 0.1, -0.5)
    log_w = normal_log_pdf(c, 0.0, 0.0) - normal_log_pdf(c, 0.8 * c_previous, -1.0)
    w = np.minimum(len(c) * np.exp(log_w) / np.exp(log_w).sum(), 2.0)
    assert (w == 2.0).any() and (w < 1.0).any(), "the case covers a clipped weight and a small one"
    # w_t of eq. (3) from log T as the wrapper records it when it draws c_t (T's own log-density there).
    log_t = model.transition(rollout["previous_latents"], rollout["states"]).log_prob(rollout["latents"])
    latents = rollout["latents"]
    weights = importance_weights(marginal(1).log_prob(latents), log_t.detach(), model.max_importance_weight).weights
    np.testing.assert_allclose(weights.numpy(), w, rtol=1e-5)
    rollout["weights"] = weights
    expected = reward_d + 0.5 * w * log_q
    np.testing.assert_allclose(model._learned_reward(rollout), expected, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(reward_d, logit, rtol=1e-6)
    # disc_reward="gail": -log(1 - D), eq. (4) as imitation's GAIL pays it, positive at every step.
    model.disc_reward = "gail"
    np.testing.assert_allclose(model._learned_reward(rollout), -np.log(1 - d) + 0.5 * w * log_q, rtol=1e-5, atol=1e-6)
    assert (model._learned_reward(rollout) - 0.5 * w * log_q > 0).all() and (reward_d < 0).any()
    with pytest.raises(ValueError, match="disc_reward='log'"):
        tiny_model(demos=toy_car_demos, disc_reward="log")
    # lambda_1 annealed, a schedule of progress_remaining: at each point, the reward of that lambda_1 as a constant.
    model.disc_reward = "logit"
    model.mi_coef = LinearSchedule(0.5, 0.0, 1.0)
    for progress, lambda_1 in ((1.0, 0.5), (0.5, 0.25), (0.0, 0.0)):
        model._current_progress_remaining = progress
        np.testing.assert_allclose(model._learned_reward(rollout), reward_d + lambda_1 * w * log_q, rtol=1e-5, atol=1e-6)
        assert model.logger.name_to_value["train/mi_coef"] == pytest.approx(lambda_1)


def test_the_mi_reward_can_read_the_labelling_copy_of_q(toy_car_demos):
    model = tiny_model(demos=toy_car_demos, label_tau=0.5, mi_reward_labeller=True).learn(128)
    rollout = model._rollout_data(model.rollout_buffer)
    with th.no_grad():  # Q_bar a step behind Q, as after an update
        for parameter in model.posterior_target.parameters():
            parameter.add_(0.3)
    reward_d = model.discriminator(rollout["states"], rollout["actions"]).detach().numpy()

    def mi_reward(posterior):
        log_q = posterior(rollout["states"], rollout["actions"]).log_prob(rollout["latents"])
        return (rollout["weights"] * log_q).detach().numpy()

    by_target, by_q = mi_reward(model.posterior_target), mi_reward(model.posterior)
    assert np.abs(by_target - by_q).max() > 0.1
    np.testing.assert_allclose(model._learned_reward(rollout), reward_d + 0.1 * by_target, rtol=1e-5, atol=1e-6)
    model.mi_reward_labeller = False
    np.testing.assert_allclose(model._learned_reward(rollout), reward_d + 0.1 * by_q, rtol=1e-5, atol=1e-6)


def test_the_learned_reward_normalised_by_its_running_std_keeps_its_sign_and_is_saved(toy_car_demos, tmp_path):
    model = tiny_model(demos=toy_car_demos, normalize_learned_reward=True).learn(256)
    raw = tiny_model(demos=toy_car_demos).learn(256)
    rms = model.learned_reward_rms
    assert rms is not None and raw.learned_reward_rms is None and rms.count > 256, "every learned reward counted"
    rollout = model._rollout_data(model.rollout_buffer)
    model.normalize_learned_reward = False
    unscaled = model._learned_reward(rollout)
    model.normalize_learned_reward, model.learned_reward_rms = True, copy.deepcopy(rms)
    scaled = model._learned_reward(rollout)
    # Updated with this rollout first, then divided by the std of every reward so far; the mean is not taken off.
    expected_rms = copy.deepcopy(rms)
    expected_rms.update(unscaled)
    np.testing.assert_allclose(scaled, unscaled / np.sqrt(expected_rms.var + 1e-8), rtol=1e-6)
    assert np.sqrt(expected_rms.var) != pytest.approx(1.0, abs=0.05), "the scale is not one already"
    assert (np.sign(scaled) == np.sign(unscaled)).all()
    model.save(tmp_path / "normalised.zip")
    loaded = HierGAIL.load(tmp_path / "normalised.zip")
    assert loaded.learned_reward_rms.count == model.learned_reward_rms.count
    np.testing.assert_array_equal(loaded.learned_reward_rms.var, model.learned_reward_rms.var)
    # Asked for on load, as rl-zoo's -i passes its hyperparameters, it starts scaling from then on.
    raw.save(tmp_path / "raw.zip")
    resumed = quiet(HierGAIL.load(tmp_path / "raw.zip", normalize_learned_reward=True))
    assert resumed.learned_reward_rms is None and len(resumed._learned_reward(rollout)) == len(unscaled)
    assert resumed.learned_reward_rms.count == pytest.approx(len(unscaled), abs=1e-3)


def test_an_annealed_mi_coef_falls_in_training_is_checked_by_its_values_and_is_saved(toy_car_demos, tmp_path):
    model = tiny_model(demos=toy_car_demos, mi_coef=LinearSchedule(0.2, 0.0, 1.0)).learn(256)
    progress = model._current_progress_remaining
    assert progress < 1 and model.current("mi_coef") == pytest.approx(0.2 * progress)
    model.save(tmp_path / "annealed.zip")
    loaded = HierGAIL.load(tmp_path / "annealed.zip")
    assert [loaded.mi_coef(p) for p in (1.0, 0.5, 0.0)] == pytest.approx([0.2, 0.1, 0.0])
    with pytest.raises(ValueError, match=r"mi_coef must be a finite number >= 0 at every point of training, got -0.1 at"):
        tiny_model(demos=toy_car_demos, mi_coef=lambda progress: 0.1 - 0.2 * (progress < 1))
    with pytest.raises(ValueError, match=r"mi_coef is a schedule that fails at progress_remaining=0.5"):
        tiny_model(demos=toy_car_demos, mi_coef=lambda progress: 0.1 / (progress - 0.5))
    model._current_progress_remaining = -0.01  # a run resumed past its budget
    assert model.current("mi_coef") == 0.0
    with pytest.raises(ValueError, match=r"mi_coef must be a finite number >= 0, got 'lin_0.1'"):
        tiny_model(demos=toy_car_demos, mi_coef="lin_0.1")


# The update steps of HierGAIL itself, on fixed batches.


def test_train_discriminator_separates_expert_pairs_from_the_agents(toy_car_demos):
    model = quiet(tiny_model(demos=toy_car_demos, disc_lr=1e-2))
    rng = np.random.default_rng(0)
    # The agent never pushes, where the expert always does.
    rollout = {
        "states": th.as_tensor(rng.uniform(-1.2, 0.5, (256, 1)), dtype=th.float32),
        "actions": th.ones(256, 1),
    }
    for _ in range(40):
        model._train_discriminator(rollout)
    logged = model.logger.name_to_value
    assert logged["train/disc_acc_expert"] > 0.95 and logged["train/disc_acc_gen"] > 0.95
    expert = model.discriminator(th.as_tensor(model.expert.observations), th.as_tensor(model.expert.actions))
    agent = model.discriminator(rollout["states"], rollout["actions"])
    assert (expert > 0).float().mean() > 0.95 and (agent < 0).float().mean() > 0.95


@pytest.mark.parametrize("regulariser", [{"disc_gradient_penalty": 10.0}, {"disc_input_noise": 0.5}])
def test_discriminator_regularisers_change_ds_update_and_not_the_rewards_inputs(regulariser, toy_car_demos):
    rollout = {"states": th.rand(256, 1) * 1.7 - 1.2, "actions": th.ones(256, 1)}
    trained = []
    for kwargs in ({}, regulariser):
        model = quiet(tiny_model(demos=toy_car_demos, disc_lr=1e-2, seed=0, **kwargs))
        th.manual_seed(0)
        for _ in range(20):
            model._train_discriminator(rollout)
        trained.append(model)
    plain, regularised = (m.discriminator(rollout["states"], rollout["actions"]) for m in trained)
    assert not th.allclose(plain, regularised), f"{regulariser} left D's update as it was"
    if "disc_gradient_penalty" in regulariser:
        assert "train/disc_gradient_penalty" in trained[1].logger.name_to_value
        # Smoother: D's slope between expert and agent pairs stays nearer 1 than the unregularised D's.
        inputs = trained[0].discriminator.inputs(rollout["states"], rollout["actions"])
        slopes = [
            th.autograd.functional.jacobian(lambda x, m=m: m.discriminator.logits(x).sum(), inputs).norm(dim=-1).mean()
            for m in trained
        ]
        assert abs(slopes[1] - 1) < abs(slopes[0] - 1)
    # The learned reward scores the pairs as they are, without the noise D trains on: the same under any seed.
    model = trained[1]
    model.mi_coef = 0.0
    latent_rollout = {**rollout, "latents": th.zeros(256, 1), "weights": th.ones(256)}
    rewards = []
    for seed in (1, 2):
        th.manual_seed(seed)
        rewards.append(model._learned_reward(latent_rollout))
    np.testing.assert_array_equal(rewards[0], rewards[1])
    np.testing.assert_allclose(rewards[0], regularised.detach().numpy(), rtol=1e-6)


def test_train_posterior_recovers_the_latent_that_chose_the_action(toy_car_demos):
    model = quiet(tiny_model(demos=toy_car_demos, posterior_lr=1e-2))
    latents = th.as_tensor(np.random.default_rng(0).choice([-1.0, 1.0], (256, 1)), dtype=th.float32)
    rollout = {
        "states": th.rand(256, 1) * 1.7 - 1.2,
        "actions": (latents > 0).float() * 2,  # the sub-task sets the push
        "latents": latents,
    }
    first = None
    for _ in range(40):
        model._train_posterior(rollout)
        first = model.logger.name_to_value["train/posterior_loss"] if first is None else first
    assert model.logger.name_to_value["train/posterior_loss"] < first - 1.0
    recovered = model.posterior(rollout["states"], rollout["actions"]).mean
    assert th.equal(th.sign(recovered), latents)


def test_train_transition_fits_the_labelled_demonstrations(toy_car_demos):
    model = bottleneck_run(toy_car_demos, 1, 100.0, rounds=120)
    states, labels, previous = model._transition_inputs()
    predicted = model.transition(previous, states).mean
    inside = ~th.as_tensor(model.expert.episode_starts)
    accuracy = (th.sign(predicted) == labels)[inside].float().mean()
    assert accuracy > 0.95, f"T follows the sub-task on {accuracy:.2f} of the steps"
    assert model.beta == 0.0


class StepUp(nn.Module):
    """A T whose mean is c_{t-1} + 1 with std 1, so that the mean it reads at each step says how far it has unrolled."""

    def forward(self, previous, states):
        return Independent(Normal(previous + 1, th.ones_like(previous)), 1)


@pytest.mark.parametrize("batch_size", [None, 64])
def test_transition_horizon_unrolls_t_on_its_own_mean_and_restarts_at_episode_starts(toy_car_demos, batch_size):
    """Eq. (5)'s term reads c_hat_{t-1} = 0 at every step (NLL of label 0: 1/2 plus log sqrt(2 pi)); the chain term's
    step k reads T's mean of step k-1 (here k, so (k+1)^2 / 2), except where an episode starts, where it reads the
    fresh c_{-1} as eq. (5)'s term does."""
    model = quiet(tiny_model(demos=toy_car_demos, transition_horizon=4))
    model.transition = StepUp()
    states = model._expert_tensors()[0]
    zeros = th.zeros(len(states), 1)
    r, constant = marginal(1, "cpu"), 0.5 * math.log(2 * math.pi)
    one_episode = np.zeros(len(states), dtype=bool)
    for starts, expected in ((one_episode, (4 + 9 + 16) / 6), (~one_episode, 0.5)):
        model.expert = model.expert._replace(episode_starts=starts)
        stats, chain_nll = model._transition_chain_loss(states, zeros, zeros, batch_size, r, 2.0)
        assert stats.nll.item() == pytest.approx(0.5 + constant)
        assert chain_nll.item() == pytest.approx(expected + constant)
        assert stats.loss.item() == pytest.approx(stats.nll.item() + chain_nll.item())  # beta = 0
    model.transition_chain_coef = 0.25  # the chain term's weight beside eq. (5)'s
    stats, chain_nll = model._transition_chain_loss(states, zeros, zeros, batch_size, r, 2.0)
    assert stats.loss.item() == pytest.approx(stats.nll.item() + 0.25 * chain_nll.item())
    model.transition_horizon = 1  # eq. (5) alone
    model.expert = model.expert._replace(episode_starts=one_episode)
    stats, chain_nll = model._transition_chain_loss(states, zeros, zeros, batch_size, r, 2.0)
    assert stats.nll.item() == pytest.approx(0.5 + constant) and chain_nll is None
    with pytest.raises(ValueError, match="transition_horizon"):
        tiny_model(demos=toy_car_demos, transition_horizon=0)


class Shifted(nn.Module):
    """A T with its own mean offset and log-std: mean = c_{t-1} + shift, std = exp(log_std)."""

    def __init__(self):
        super().__init__()
        self.shift, self.log_std = nn.Parameter(th.tensor(2.0)), nn.Parameter(th.tensor(0.0))

    def forward(self, previous, states):
        return Independent(Normal(previous + self.shift, self.log_std.exp().expand_as(previous)), 1)


def test_transition_horizon_fits_t_s_std_in_eq_5_s_term_only(toy_car_demos):
    """From label 0, eq. (5)'s term has error 2 at every step and the chain's steps 2 * (k + 1), k = 1..3;
    d NLL / d log_std at std 1 is 1 - error^2, so eq. (5)'s term alone gives 1 - 4, and the mean's gradient
    counts both terms."""
    model = quiet(tiny_model(demos=toy_car_demos, transition_horizon=4))
    model.transition = Shifted()
    model.expert = model.expert._replace(episode_starts=np.zeros(len(model.expert.episode_starts), dtype=bool))
    states = model._expert_tensors()[0]
    zeros = th.zeros(len(states), 1)
    model._transition_chain_loss(states, zeros, zeros, 64, marginal(1, "cpu"), 2.0)[0].loss.backward()
    assert model.transition.log_std.grad.item() == pytest.approx(1 - 4)
    # d/d shift of shift^2 / 2, plus ((k + 1) * shift)^2 / 2 averaged over k = 1..3
    assert model.transition.shift.grad.item() == pytest.approx(2.0 + 2.0 * (4 + 9 + 16) / 3)


class Recording(nn.Module):
    """A T whose mean is c_{t-1} + 1, keeping the states and c_{t-1} it is asked about, to show what each of a
    gradient step's passes reads."""

    def __init__(self):
        super().__init__()
        self.seen = []

    def forward(self, previous, states):
        self.seen.append((states[..., 0].long(), previous[..., 0]))
        return Independent(Normal(previous + 1, th.ones_like(previous)), 1)


def test_transition_horizon_windows_tile_the_full_batch_and_chain_on_t_s_means(toy_car_demos):
    """With the full batch, eq. (5)'s term covers every demonstration step, each once but for the fewer than
    ``transition_horizon`` steps where the last window wraps round, from a new offset at each gradient step; chain
    pass k reads step k of each window and T's mean of pass k - 1, or at an episode start (step 0 after the wrap
    among them) the fresh c_{-1} that eq. (5)'s term reads there."""
    model = quiet(tiny_model(demos=toy_car_demos, transition_horizon=4))
    n = len(model.expert.observations)
    starts = th.as_tensor(model.expert.episode_starts)
    assert starts[0] and starts.sum() > 1
    steps, zeros = th.arange(n, dtype=th.float32)[:, None], th.zeros(n, 1)
    previous = th.where(starts, -10.0, 100.0 + th.arange(n))[:, None]  # each step's c_hat_{t-1}, told apart
    offsets, wrapped = set(), False
    for _ in range(60):
        model.transition = Recording()
        model._transition_chain_loss(steps, zeros, previous, None, marginal(1, "cpu"), 2.0)
        (rows, read), *chain = model.transition.seen
        assert th.equal(th.unique(rows), th.arange(n)) and rows.numel() == 4 * -(-n // 4)
        assert th.equal(read, previous[rows, 0])
        mean = read[:, 0] + 1
        for k, (chain_rows, chain_read) in enumerate(chain, start=1):
            assert th.equal(chain_rows, rows[:, k])
            assert th.equal(chain_read, th.where(starts[rows[:, k]], -10.0, mean))
            mean = chain_read + 1
        wrapped |= bool((rows[:, 1:] == 0).any())  # the last window ran past the last step, on to step 0
        offsets.add(int(rows[0, 0]))  # the first window starts at the offset
    assert offsets == {0, 1, 2, 3} and wrapped, offsets


def test_transition_horizon_longer_than_the_demonstrations_is_refused(toy_car_demos):
    model = tiny_model(demos=toy_car_demos, transition_horizon=10**6)
    with pytest.raises(ValueError, match="transition_horizon=1000000 is longer than the demonstrations"):
        model.learn(64)


def test_transition_horizon_makes_t_s_own_mean_chain_follow_the_labels(toy_car_demos):
    """Fitted one step at a time, T copies each c_hat_{t-1} it is given, yet its own mean chain loses the sub-task;
    unrolled over 8 steps of that chain, it follows the labels where deterministic acting reads it."""
    accuracy = {}
    for horizon in (1, 8):
        model = quiet(tiny_model(demos=toy_car_demos, transition_lr=1e-2, transition_horizon=horizon, kl_limit=100.0))
        model.posterior = ActionLabels()
        for _ in range(100):
            model._train_transition(None)
        accuracy[horizon] = mean_chain_agreement(model)
    assert accuracy[8] > 0.8, accuracy
    assert accuracy[8] > accuracy[1] + 0.2, accuracy


def test_sampled_labels_are_fresh_draws_from_the_posterior(toy_car_demos):
    """transition_labels="sample" takes eq. (5)'s expectation under Q by drawing the labels, "mean" takes Q's mean."""
    model = quiet(tiny_model(demos=toy_car_demos, transition_labels="sample"))
    model.posterior = ActionLabels()  # mean +-1, std 1
    means = model.posterior(*model._expert_tensors()).mean
    _, first, previous = model._transition_inputs()
    _, second, _ = model._transition_inputs()
    assert not th.equal(first, second)
    assert (first - means).std().item() == pytest.approx(1.0, abs=0.05)
    inside = ~th.as_tensor(model.expert.episode_starts)
    assert th.equal(previous[inside], first.roll(1, dims=0)[inside])
    model.transition_labels = "mean"
    assert th.equal(model._transition_inputs()[1], means)
    with pytest.raises(ValueError, match="transition_labels='median'"):
        tiny_model(demos=toy_car_demos, transition_labels="median")


def test_previous_latent_noise_perturbs_only_the_c_hat_t_minus_1_that_t_learns_from(toy_car_demos):
    """T reads c_hat_{t-1} off by N(0, noise^2), as it reads its own draws in acting; its labels c_hat_t stay Q's."""
    for noise in (0.0, 0.3):
        model = quiet(tiny_model(demos=toy_car_demos, previous_latent_noise=noise))
        model.posterior = ActionLabels()
        inside = ~th.as_tensor(model.expert.episode_starts)
        means = model.posterior(*model._expert_tensors()).mean
        _, labels, previous = model._transition_inputs()
        assert th.equal(labels, means)
        offset = (previous - labels.roll(1, dims=0))[inside]
        assert offset.std().item() == pytest.approx(noise, abs=0.02)
        assert offset.mean().item() == pytest.approx(0.0, abs=0.02)
    with pytest.raises(ValueError, match="previous_latent_noise"):
        tiny_model(demos=toy_car_demos, previous_latent_noise=-0.1)


def test_beta_rises_while_kl_exceeds_i_c_and_falls_to_zero_below_it(toy_car_demos):
    model = quiet(tiny_model(demos=toy_car_demos, kl_limit=0.0, beta_lr=0.5))
    model.posterior = ActionLabels()
    betas = []
    for _ in range(3):
        before = model.beta
        model._train_transition(None)
        kl = model.logger.name_to_value["train/transition_kl"]
        assert model.beta == pytest.approx(before + 0.5 * (kl - 0.0))
        betas.append(model.beta)
    assert 0 < betas[0] < betas[1] < betas[2]
    model.kl_limit = 50.0  # far above any KL of T: the constraint is slack
    for _ in range(3):
        before = model.beta
        model._train_transition(None)
        assert model.beta == pytest.approx(max(0.0, before + 0.5 * (model.logger.name_to_value["train/transition_kl"] - 50)))
    assert model.beta == 0.0
