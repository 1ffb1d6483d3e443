import gymnasium as gym
import numpy as np
import pytest
import torch as th
from conftest import two_phase_push
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

from sb3_hgail import HierGAIL, TaskTransitionVecEnv
from sb3_hgail.hgail.networks import TaskTransitionModel

TINY = {
    "n_steps": 64,
    "batch_size": 32,
    "n_epochs": 2,
    "aux_net_arch": [16],
    "aux_batch_size": 32,
    "transition_steps": 2,
    "policy_kwargs": {"net_arch": [16]},
    "seed": 0,
}


def tiny_model(env="MountainToyCar-v1", demos=None, **kwargs):
    return HierGAIL("MlpPolicy", env, demonstrations=demos, **{**TINY, **kwargs})


def test_smoke_learn_discrete_toy_car(toy_car_demos):
    model = tiny_model(demos=toy_car_demos).learn(256)
    assert model.num_timesteps == 256
    assert model.observation_space.shape == (2,)


def test_smoke_learn_continuous_toy_car_with_two_envs_and_vecnormalize(toy_car_continuous_demos):
    env = VecNormalize(make_vec_env("MountainToyCarContinuous-v1", n_envs=2, seed=0))
    model = tiny_model(env, toy_car_continuous_demos, latent_dim=2).learn(256)
    assert model.get_vec_normalize_env() is env
    assert model.observation_space.shape == (3,)


def test_smoke_learn_subproc_vec_env(toy_car_demos):
    # The "module:" prefix makes each worker import sb3_hgail, which registers the env there too.
    env = make_vec_env("sb3_hgail:MountainToyCar-v1", n_envs=2, seed=0, vec_env_cls=SubprocVecEnv)
    tiny_model(env, toy_car_demos).learn(256)


@pytest.mark.parametrize("env_id", ["Pendulum-v1", "CartPole-v1"])
def test_smoke_learn_other_tasks(env_id):
    """A Box-action and a Discrete-action task that are not toy cars, with demonstrations given in memory."""
    from imitation.data.types import Trajectory

    env = gym.make(env_id)
    rng = np.random.default_rng(0)
    obs_dim = env.observation_space.shape[0]

    def actions(n):
        if isinstance(env.action_space, gym.spaces.Discrete):
            return rng.integers(0, env.action_space.n, n)
        return rng.uniform(-2, 2, (n, 1)).astype(np.float32)

    demos = [
        Trajectory(obs=rng.uniform(-1, 1, (21, obs_dim)).astype(np.float32), acts=actions(20), infos=None, terminal=True)
        for _ in range(3)
    ]
    model = tiny_model(env, demos).learn(128)
    assert model.num_timesteps == 128 and model.observation_space.shape == (obs_dim + 1,)


def test_reward_replaces_env_reward(toy_car_demos):
    model = tiny_model(demos=toy_car_demos)
    learned, learned_reward = [], model._learned_reward
    model._learned_reward = lambda rollout: learned.append(learned_reward(rollout)) or learned[-1]
    values, predict_values = [], model.policy.predict_values  # SB3 calls it on the state after the rollout's last
    model.policy.predict_values = lambda obs: values.append(predict_values(obs)) or values[-1]
    model.learn(64)  # one rollout, no episode ends: no timeout bootstrap in the buffer
    buffer = model.rollout_buffer
    assert not np.allclose(buffer.rewards, -1.0), "the env reward (-1 a step) must not reach PPO"
    np.testing.assert_array_equal(buffer.rewards, learned[0].reshape(buffer.rewards.shape))
    # The advantages are GAE of the learned reward: A_t = r_t + gamma V_t+1 - V_t + gamma lambda A_t+1.
    r, v, a = buffer.rewards[:, 0], buffer.values[:, 0], buffer.advantages[:, 0]
    expected = r[:-1] + model.gamma * v[1:] - v[:-1] + model.gamma * model.gae_lambda * a[1:]
    np.testing.assert_allclose(a[:-1], expected, rtol=1e-4, atol=1e-5)
    last = r[-1] + model.gamma * values[-1][0].item() - v[-1]  # bootstrapped from the value after the rollout
    assert a[-1] == pytest.approx(last, rel=1e-4, abs=1e-5)


LOGGED_KEYS = [
    "train/disc_loss",
    "train/disc_acc_expert",
    "train/disc_acc_gen",
    "train/posterior_loss",
    "train/posterior_log_likelihood",
    "train/transition_nll",
    "train/transition_kl",
    "train/beta",
    "train/I_c",
    "train/importance_weight_mean",
    "train/importance_weight_max",
    "train/importance_weight_clipped_share",
    "train/policy_gradient_loss",
    "rollout/learned_reward_mean",
    "rollout/mi_reward_mean",
    "rollout/disc_reward_mean",
    "rollout/ep_rew_mean",
]


def test_logged_keys_and_true_episode_return(tmp_path, toy_car_demos):
    import pandas as pd
    from stable_baselines3.common.logger import configure

    model = tiny_model(demos=toy_car_demos)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(512)
    log = pd.read_csv(tmp_path / "progress.csv")
    missing = [key for key in LOGGED_KEYS if key not in log.columns]
    assert not missing, f"keys missing from the log: {missing}"
    last = log.dropna(subset=["rollout/ep_rew_mean"]).iloc[-1]
    # MountainToyCar pays -1 a step: the logged return is the env's own, not the learned reward.
    assert last["rollout/ep_rew_mean"] == -last["rollout/ep_len_mean"]


def test_latent_resets_at_episode_boundaries():
    class Counter(TaskTransitionModel):
        """c_t = c_{t-1} + 1: the latent counts the steps since the episode began."""

        def draw_latents(self, previous_latents, observations, deterministic, rng, temperature=1.0):
            return previous_latents + 1, np.zeros(len(previous_latents), dtype=np.float32), previous_latents + 1

    venv = DummyVecEnv([lambda: gym.make("MountainToyCar-v1", max_episode_steps=5)] * 2)
    env = TaskTransitionVecEnv(venv, latent_dim=1, deterministic=True)
    env.transition = Counter(1, 1, [4])
    obs = env.reset()
    np.testing.assert_array_equal(obs[:, -1], [1, 1])
    for t in range(2, 12):
        obs, rewards, dones, infos = env.step(np.array([1, 1]))
        expected = (t - 1) % 5 + 1
        np.testing.assert_array_equal(obs[:, -1], [expected, expected])
        np.testing.assert_array_equal(rewards, [0.0, 0.0])
        assert infos[0]["env_reward"] == -1.0
        if dones[0]:
            assert infos[0]["terminal_observation"].shape == (2,)
            assert infos[0]["terminal_observation"][-1] == 6, "the terminal latent continues the old episode"


class OffsetDraws(TaskTransitionModel):
    """T's mean is c_{t-1} + 1 and every draw lands 10 above it, so each latent tells what T read before it."""

    def draw_latents(self, previous_latents, observations, deterministic, rng, temperature=1.0):
        means = previous_latents + 1
        return means + 10, np.zeros(len(previous_latents), dtype=np.float32), means

    def next_latents(self, previous_latents, observations, deterministic, rng):
        return self.draw_latents(previous_latents, observations, deterministic, rng)[2 if deterministic else 0]


@pytest.mark.parametrize("carry_mean, expected", [(False, [11, 22, 33, 44]), (True, [11, 12, 13, 14])])
def test_the_previous_latent_that_t_reads_is_the_draw_or_t_s_mean(carry_mean, expected):
    """Carried draws add their noise up step after step; carried means keep each draw's noise to its own step."""
    venv = DummyVecEnv([lambda: gym.make("MountainToyCar-v1")])
    env = TaskTransitionVecEnv(venv, latent_dim=1, deterministic=True, carry_mean=carry_mean)
    env.transition = OffsetDraws(1, 1, [4])
    latents = [env.reset()[0, -1]]
    for _ in range(3):
        obs, _, _, infos = env.step(np.array([1]))
        latents.append(obs[0, -1])
        # The step was taken with the latent before it, drawn 11 above what T read then.
        assert infos[0]["previous_latent"][0] == latents[-2] - 11
        # step_latents, which the rollout buffer reads, says the same as the infos.
        previous, log_probs = env.step_latents
        assert previous[0, 0] == infos[0]["previous_latent"][0] and log_probs[0] == infos[0]["latent_log_prob"]
    np.testing.assert_array_equal(latents, expected)


def test_predict_returns_the_latent_that_t_reads_next(toy_car_demos):
    """With previous_latent="mean", predict acts on the draw and returns T's mean as the state to carry."""
    obs = np.array([[-0.5]], dtype=np.float32)
    for previous_latent, carried in (("draw", 11.0), ("mean", 1.0)):
        model = tiny_model(demos=toy_car_demos, previous_latent=previous_latent)
        model.transition = OffsetDraws(1, 1, [4])
        model.policy.predict = lambda x, deterministic=False, **_: (x[:, -1].copy(), None)  # "acts" with its latent
        acted_on, state = model.predict(obs, state=np.zeros((1, 1), np.float32), deterministic=False)
        np.testing.assert_array_equal(acted_on, [11.0])
        np.testing.assert_array_equal(state, [[carried]])
    with pytest.raises(ValueError, match="previous_latent='last'"):
        tiny_model(demos=toy_car_demos, previous_latent="last")


def test_the_training_env_carries_t_s_mean_after_a_save_and_load(toy_car_demos, tmp_path):
    model = tiny_model(demos=toy_car_demos, previous_latent="mean").learn(128)
    assert model.get_env().carry_mean and not tiny_model(demos=toy_car_demos).get_env().carry_mean
    model.save(tmp_path / "model.zip")
    loaded = HierGAIL.load(tmp_path / "model.zip", env=make_vec_env("MountainToyCar-v1", n_envs=2))
    assert loaded.previous_latent == "mean" and loaded.get_env().carry_mean


def test_hand_written_transition_and_policy_solve_toy_car(toy_car_demos):
    """The two-phase rule as T and the latent's sign as the push: the plumbing alone solves the task."""

    class RuleTransition(TaskTransitionModel):
        def next_latents(self, previous_latents, observations, deterministic, rng):
            return np.array(
                [
                    [two_phase_push(float(x), float(c))]
                    for x, c in zip(observations[:, 0], previous_latents[:, 0], strict=False)
                ]
            )

    model = tiny_model(demos=toy_car_demos)
    model.transition = RuleTransition(1, 1, [4])
    model.policy.predict = lambda obs, deterministic=False, **_: ((obs[:, -1] > 0).astype(int) * 2, None)
    env = gym.make("MountainToyCar-v1")
    _rewards, lengths = evaluate_policy(model, env, n_eval_episodes=21, deterministic=True, return_episode_rewards=True)
    assert max(lengths) < 400, f"every episode must reach the goal, got lengths {lengths}"


def test_predict_carries_latent_and_resets_it(toy_car_demos):
    model = tiny_model(demos=toy_car_demos)
    obs = np.array([[-0.5], [-0.45]], dtype=np.float32)
    actions, latents = model.predict(obs, deterministic=True)
    assert actions.shape == (2,) and latents.shape == (2, 1)
    _, again = model.predict(obs, state=latents, episode_start=np.array([True, True]), deterministic=True)
    np.testing.assert_allclose(again, latents, err_msg="a fresh episode starts from the same c_-1")
    _, carried = model.predict(obs, state=latents + 5, episode_start=np.array([False, True]), deterministic=True)
    assert not np.allclose(carried[0], latents[0]) and np.allclose(carried[1], latents[1])
    action, latent = model.predict(obs[0], deterministic=True)
    assert np.ndim(action) == 0 and latent.shape == (1,)
    with pytest.raises(ValueError, match=r"observation of shape \(2, 3\)"):
        model.predict(np.zeros((2, 3)))


def all_parameters(model):
    return {
        f"{module}.{name}": p.detach().clone()
        for module in ("policy", "transition", "posterior", "discriminator")
        for name, p in getattr(model, module).state_dict().items()
    }


def test_save_load_round_trip(tmp_path, toy_car_demos):
    model = tiny_model(demos=toy_car_demos).learn(128)
    model.beta = 0.37
    model.save(tmp_path / "model.zip")
    loaded = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1"))
    before, after = all_parameters(model), all_parameters(loaded)
    assert before.keys() == after.keys()
    for name in before:
        th.testing.assert_close(before[name], after[name], msg=name)
    assert loaded.beta == 0.37 and loaded.latent_dim == 1 and loaded.initial_latent == "uniform"
    np.testing.assert_array_equal(loaded.expert.observations, model.expert.observations)
    assert loaded.posterior.optimizer.state_dict()["state"], "optimiser state travels"
    obs = np.linspace(-1.1, 0.4, 20, dtype=np.float32).reshape(-1, 1)
    state_a = state_b = None
    for _ in range(3):
        a, state_a = model.predict(obs, state_a, deterministic=True)
        b, state_b = loaded.predict(obs, state_b, deterministic=True)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(state_a, state_b)
    loaded.learn(64, reset_num_timesteps=False)
    assert loaded.num_timesteps == 192
    assert HierGAIL.load(tmp_path / "model.zip").predict(obs, deterministic=True)[0].shape == (20,)


def test_critic_warmup_trains_the_value_function_alone(toy_car_continuous_demos):
    model = tiny_model("MountainToyCarContinuous-v1", toy_car_continuous_demos, pretrain_epochs=0, critic_warmup_steps=128)
    actor = lambda: {n: p.detach().clone() for n, p in model.policy.named_parameters() if "value" not in n}  # noqa: E731
    critic = lambda: {n: p.detach().clone() for n, p in model.policy.named_parameters() if "value" in n}  # noqa: E731
    actor_before, critic_before = actor(), critic()
    assert "log_std" in actor_before and critic_before
    model.learn(128)
    for name, value in actor().items():
        th.testing.assert_close(value, actor_before[name], msg=name)
    assert all(not th.equal(value, critic_before[name]) for name, value in critic().items())
    model.learn(64, reset_num_timesteps=False)  # past the warm-up, PPO trains the policy too
    assert any(not th.equal(value, actor_before[name]) for name, value in actor().items())


def test_label_tau_makes_t_learn_from_a_slow_copy_of_q(tmp_path, toy_car_demos):
    model = tiny_model(demos=toy_car_demos, pretrain_epochs=0, label_tau=0.25)
    start = {n: p.detach().clone() for n, p in model.posterior.state_dict().items()}
    model.learn(64)  # one rollout: one Polyak step of Q_bar towards the trained Q
    for name, target in model.posterior_target.state_dict().items():
        th.testing.assert_close(target, 0.75 * start[name] + 0.25 * model.posterior.state_dict()[name], msg=name)
    states, actions = model._expert_tensors()
    th.testing.assert_close(model._transition_labels(), model.posterior_target(states, actions).mean)
    assert not th.allclose(model._transition_labels(), model.posterior(states, actions).mean)
    model.save(tmp_path / "model.zip")
    loaded = HierGAIL.load(tmp_path / "model.zip")
    for name, target in model.posterior_target.state_dict().items():
        th.testing.assert_close(loaded.posterior_target.state_dict()[name], target, msg=name)
    assert tiny_model(demos=toy_car_demos).posterior_target is None  # label_tau=1: Q labels the demonstrations
    pretrained = tiny_model(demos=toy_car_demos, pretrain_epochs=1, pretrain_transition_steps=2, label_tau=0.25).learn(0)
    for name, value in pretrained.posterior.state_dict().items():  # Q_bar starts as the CVAE's Q
        th.testing.assert_close(pretrained.posterior_target.state_dict()[name], value, msg=name)
    tiny_model(demos=toy_car_demos, pretrain_epochs=0).learn(64).save(tmp_path / "paper.zip")
    slow = HierGAIL.load(tmp_path / "paper.zip", label_tau=0.5)  # a zip saved without Q_bar gets one, as Q
    for name, value in slow.posterior.state_dict().items():
        th.testing.assert_close(slow.posterior_target.state_dict()[name], value, msg=name)
    assert HierGAIL.load(tmp_path / "model.zip", label_tau=1.0).posterior_target is None
    with pytest.raises(ValueError, match=r"label_tau must be a finite number > 0 and <= 1, got 1.5"):
        tiny_model(demos=toy_car_demos, label_tau=1.5)


def test_same_seed_same_result(toy_car_demos):
    a = all_parameters(tiny_model(demos=toy_car_demos, seed=3).learn(128))
    b = all_parameters(tiny_model(demos=toy_car_demos, seed=3).learn(128))
    c = all_parameters(tiny_model(demos=toy_car_demos, seed=4).learn(128))
    for name in a:
        th.testing.assert_close(a[name], b[name], msg=name)
    assert any(not th.equal(a[name], c[name]) for name in a)


def test_bad_constructor_input(toy_car_demos, toy_car_continuous_demos):
    with pytest.raises(ValueError, match="latent_dim must be an integer >= 1, got 0"):
        tiny_model(demos=toy_car_demos, latent_dim=0)
    with pytest.raises(ValueError, match="initial_latent='cauchy'"):
        tiny_model(demos=toy_car_demos, initial_latent="cauchy")
    with pytest.raises(ValueError, match="action"):
        tiny_model("MountainToyCar-v1", toy_car_continuous_demos)
    with pytest.raises(ValueError, match="CartPole-v1"):
        tiny_model("CartPole-v1")
