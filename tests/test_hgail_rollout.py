"""What a rollout holds when PPO trains on it: the learned reward, c_{t-1}, log T, and what callbacks see of them."""

import copy

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import DummyVecEnv
from test_hgail import tiny_model
from torch.distributions import Independent, Normal

import sb3_hgail.hgail.hgail as hgail_module
from sb3_hgail import HierGAIL, TaskTransitionVecEnv
from sb3_hgail.hgail.losses import posterior_loss
from sb3_hgail.hgail.networks import TaskTransitionModel


class BufferAtRolloutEnd(BaseCallback):
    """Copies what the rollout buffer holds when ``on_rollout_end`` arrives."""

    def __init__(self):
        super().__init__()
        self.seen: list[dict[str, np.ndarray]] = []
        self.inits = 0

    def _init_callback(self) -> None:
        self.inits += 1

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        buffer = self.model.rollout_buffer
        self.seen.append({name: getattr(buffer, name).copy() for name in ("rewards", "advantages", "returns")})


def spy_on_train(model):
    """Copies the rollout buffer's rewards, advantages and returns at the start of each PPO update."""
    trained, train = [], model.train

    def train_and_record():
        buffer = model.rollout_buffer
        trained.append({name: getattr(buffer, name).copy() for name in ("rewards", "advantages", "returns")})
        train()

    model.train = train_and_record
    return trained


def spy_on_rollout_data(model):
    """What ``_rollout_data`` gives D, Q and the reward in training, with the buffer's episode starts beside it."""
    rollouts, rollout_data = [], model._rollout_data

    def record(buffer):
        rollouts.append({**rollout_data(buffer), "episode_starts": buffer.episode_starts.copy()})
        return rollouts[-1]

    model._rollout_data = record
    return rollouts


def test_callbacks_see_the_learned_reward_and_its_advantages(toy_car_demos):
    model = tiny_model(demos=toy_car_demos)
    trained = spy_on_train(model)
    recorder = BufferAtRolloutEnd()
    model.learn(128, callback=[recorder])
    assert recorder.n_calls == 128, "on_step reaches the user's callback"
    assert recorder.inits == 1, "initialised once, as SB3 does"
    assert len(recorder.seen) == len(trained) == 2
    for seen, used in zip(recorder.seen, trained, strict=True):
        assert np.abs(used["rewards"]).min() > 0, "PPO trains on the learned reward"
        for name in seen:
            np.testing.assert_array_equal(seen[name], used[name], err_msg=name)


def test_importance_weight_scored_with_the_transition_model_that_drew_the_latent(toy_car_demos, monkeypatch):
    """The first step of a rollout was drawn by T before its last update; its w_t must use that T."""
    env = make_vec_env("MountainToyCar-v1", n_envs=2, seed=0)
    model = tiny_model(env, toy_car_demos)
    snapshots = []  # T as it was during each rollout

    class SnapshotT(BaseCallback):
        def _on_rollout_start(self):
            snapshots.append(copy.deepcopy(self.model.transition))

        def _on_step(self):
            return True

    log_t_used, weights = [], hgail_module.importance_weights
    monkeypatch.setattr(
        hgail_module,
        "importance_weights",
        lambda log_r, log_t, clip: log_t_used.append(log_t.clone()) or weights(log_r, log_t, clip),
    )
    rollouts = spy_on_rollout_data(model)
    model.learn(256, callback=SnapshotT())
    assert len(log_t_used) == len(rollouts) == len(snapshots) == 2
    second, n_envs = rollouts[1], env.num_envs
    with th.no_grad():
        log_t_now = snapshots[1](second["previous_latents"], second["states"]).log_prob(second["latents"])
        log_t_before = snapshots[0](second["previous_latents"], second["states"]).log_prob(second["latents"])
    assert (log_t_now[:n_envs] - log_t_before[:n_envs]).abs().min() > 1e-4, "T moved between the rollouts"
    expected = th.cat([log_t_before[:n_envs], log_t_now[n_envs:]])
    th.testing.assert_close(log_t_used[1], expected, rtol=1e-5, atol=1e-5)


def test_numpy_log_probability_of_the_drawn_latents_matches_torch():
    t = TaskTransitionModel(2, 3, [8])
    rng = np.random.default_rng(0)
    previous, states = rng.standard_normal((50, 3)).astype(np.float32), rng.standard_normal((50, 2)).astype(np.float32)
    for deterministic in (True, False):
        latents, log_probs, means = t.draw_latents(previous, states, deterministic, rng)
        with th.no_grad():
            expected = t(th.as_tensor(previous), th.as_tensor(states)).log_prob(th.as_tensor(latents)).numpy()
        np.testing.assert_allclose(log_probs, expected, rtol=1e-5, atol=1e-5)
        with th.no_grad():
            np.testing.assert_allclose(means, t(th.as_tensor(previous), th.as_tensor(states)).mean.numpy(), atol=1e-5)


def test_a_latent_temperature_scales_each_draw_s_noise_and_scores_its_density():
    t = TaskTransitionModel(2, 3, [8])
    rng = np.random.default_rng(0)
    previous, states = rng.standard_normal((50, 3)).astype(np.float32), rng.standard_normal((50, 2)).astype(np.float32)
    latents, _, means = t.draw_latents(previous, states, False, np.random.default_rng(1))
    cooled, log_probs, _ = t.draw_latents(previous, states, False, np.random.default_rng(1), temperature=0.25)
    np.testing.assert_allclose(cooled - means, 0.25 * (latents - means), rtol=1e-4, atol=1e-6)
    with th.no_grad():
        dist = t(th.as_tensor(previous), th.as_tensor(states))
        expected = Independent(Normal(dist.mean, 0.25 * dist.stddev), 1).log_prob(th.as_tensor(cooled)).numpy()
    np.testing.assert_allclose(log_probs, expected, rtol=1e-5, atol=1e-4)
    assert log_probs.dtype == np.float32


def test_hgail_sets_the_wrappers_temperature_before_each_rollout(toy_car_demos):
    model = tiny_model(demos=toy_car_demos, latent_temperature=LinearSchedule(0.9, 0.6, 1.0))
    temperatures = []
    draw = model.transition.draw_latents
    model.transition.draw_latents = lambda *args: temperatures.append(args[-1]) or draw(*args)
    model.learn(192)  # three rollouts of 64 steps, at progress_remaining 1, 2/3 and 1/3
    # T itself at the reset before the first rollout, then the schedule's value in each rollout.
    assert sorted(set(temperatures), reverse=True) == pytest.approx([1.0, 0.9, 0.8, 0.7])
    assert temperatures[-1] == pytest.approx(0.7)
    with pytest.raises(ValueError, match="latent_temperature must be a finite number > 0"):
        tiny_model(demos=toy_car_demos, latent_temperature=0.0)


def test_one_temperature_per_env_scales_that_env_s_draws_and_their_density(toy_car_demos):
    """Each env's row is drawn at its own temperature, also where one env's row is drawn alone (a terminal state)."""
    model = tiny_model(make_vec_env("MountainToyCar-v1", n_envs=2, seed=0), toy_car_demos, latent_temperature=[1.0, 0.25])
    assert np.array_equal(model._rollout_temperature(), [1.0, 0.25])
    wrapper, t = model.env, model.transition
    previous, states = np.zeros((2, 1), dtype=np.float32), np.array([[-0.5], [-0.5]], dtype=np.float32)
    wrapper.temperature = model._rollout_temperature()
    wrapper.rng = np.random.default_rng(1)
    cooled, log_probs, _ = wrapper._draw(previous, states)
    latents, _, means = t.draw_latents(previous, states, False, np.random.default_rng(1))
    np.testing.assert_allclose(cooled - means, [[1.0], [0.25]] * (latents - means), rtol=1e-4, atol=1e-6)
    with th.no_grad():
        dist = t(th.as_tensor(previous), th.as_tensor(states))
        scale = th.tensor([[1.0], [0.25]])
        expected = Independent(Normal(dist.mean, scale * dist.stddev), 1).log_prob(th.as_tensor(cooled)).numpy()
    np.testing.assert_allclose(log_probs, expected, rtol=1e-5, atol=1e-4)
    wrapper.rng = np.random.default_rng(1)
    alone = wrapper._draw(previous[1:], states[1:], slice(1, 2))[0]  # env 1's row alone, with env 0's noise
    np.testing.assert_allclose(alone - means[:1], 0.25 * (latents[:1] - means[:1]), rtol=1e-4, atol=1e-6)


def test_a_list_of_temperatures_needs_positive_numbers_and_warns_with_fewer_envs(toy_car_demos):
    with pytest.raises(ValueError, match=r"latent_temperature\[1\] must be a finite number > 0, got 0"):
        tiny_model(demos=toy_car_demos, latent_temperature=[0.5, 0])
    model = tiny_model(demos=toy_car_demos, latent_temperature=[0.5, 0.1])  # one env
    with pytest.warns(UserWarning, match=r"has 2 values but there are only 1 envs: they draw at \[0.5\]"):
        model.learn(64)


@pytest.mark.parametrize("n_envs, expected", [(4, [0.5, 0.5, 0.1, 0.1]), (3, [0.5, 0.5, 0.1]), (2, [0.5, 0.1])])
def test_a_list_of_temperatures_is_spread_over_the_envs_in_blocks(toy_car_demos, n_envs, expected):
    env = make_vec_env("MountainToyCar-v1", n_envs=n_envs, seed=0)
    model = tiny_model(env, toy_car_demos, latent_temperature=[0.5, 0.1])
    assert np.array_equal(model._rollout_temperature(), np.float32(expected))
    seen = []
    draw = model.transition.draw_latents
    model.transition.draw_latents = lambda *args: seen.append(args[-1]) or draw(*args)
    model.learn(64)
    assert any(np.array_equal(t, np.float32(expected)) for t in seen if np.ndim(t))


class TemperatureSteps(TaskTransitionModel):
    """c_t = c_{t-1} + the temperature of the row's env: each latent tells which temperature drew it."""

    def draw_latents(self, previous_latents, observations, deterministic, rng, temperature=1.0):
        latents = previous_latents + np.reshape(np.asarray(temperature, dtype=np.float32), (-1, 1))
        return latents, np.zeros(len(latents), dtype=np.float32), latents


def test_each_env_s_terminal_latent_is_drawn_at_that_env_s_temperature():
    venv = DummyVecEnv([lambda: gym.make("MountainToyCar-v1", max_episode_steps=5)] * 2)
    env = TaskTransitionVecEnv(venv, latent_dim=1, initial_latent="zero")
    env.transition, env.temperature = TemperatureSteps(1, 1, [4]), np.float32([1.0, 0.25])
    env.reset()
    for _ in range(5):
        _, _, dones, infos = env.step(np.array([1, 1]))
    assert dones.all()  # the time limit, with a terminal observation and its latent: 6 steps of each temperature
    assert [info["terminal_observation"][-1] for info in infos] == pytest.approx([6.0, 1.5])


def test_a_list_of_temperatures_and_the_pretraining_chain_are_saved_and_loaded(toy_car_demos, tmp_path):
    env = make_vec_env("MountainToyCar-v1", n_envs=2, seed=0)
    model = tiny_model(env, toy_car_demos, latent_temperature=[0.5, 0.1], pretrain_transition_horizon=3)
    model.save(tmp_path / "model.zip")
    loaded = HierGAIL.load(tmp_path / "model.zip", env=make_vec_env("MountainToyCar-v1", n_envs=2, seed=0))
    assert loaded.latent_temperature == [0.5, 0.1] and loaded.pretrain_transition_horizon == 3
    assert np.array_equal(loaded._rollout_temperature(), np.float32([0.5, 0.1]))
    with pytest.raises(ValueError, match=r"latent_temperature must be a number, a schedule or a list of numbers, got \[\]"):
        tiny_model(demos=toy_car_demos, latent_temperature=[])


def counting_transition(model):
    """Make the model act with c_t = c_{t-1} + 1 and report log T = c_{t-1}, so that every row tells where it came from."""
    model.transition.draw_latents = lambda previous, observations, deterministic, rng, temperature=1.0: (
        previous + 1,
        previous[:, 0].copy(),
        previous + 1,
    )


def test_previous_latent_in_training_is_the_one_each_env_used(toy_car_demos):
    """Two envs whose episodes end at different steps; after each auto-reset the previous latent is a fresh c_-1."""
    venv = DummyVecEnv([lambda n=n: Monitor(gym.make("MountainToyCar-v1", max_episode_steps=n)) for n in (5, 7)])
    model = tiny_model(venv, toy_car_demos, n_steps=16)
    counting_transition(model)
    rollouts = spy_on_rollout_data(model)
    model.learn(32)
    steps, n_envs = 16, 2
    rollout = {k: np.asarray(v).reshape(steps, n_envs, -1)[..., 0] for k, v in rollouts[0].items() if k != "weights"}
    previous, latents, starts = rollout["previous_latents"], rollout["latents"], rollout["episode_starts"].astype(bool)
    assert not np.array_equal(starts[:, 0], starts[:, 1]), "the envs' episodes end at different steps"
    assert starts[[0, 5, 10, 15], 0].all() and starts[[0, 7, 14], 1].all() and starts.sum() == 7
    np.testing.assert_array_equal(latents, previous + 1, err_msg="each row's c_t was drawn from its own c_t-1")
    carried = ~starts[1:]
    np.testing.assert_array_equal(previous[1:][carried], latents[:-1][carried], err_msg="c_t-1 is the env's last latent")
    assert (np.abs(previous[starts]) <= 1).all(), "a fresh c_-1 from U(-1, 1) opens each episode"
    assert (latents[:-1][~carried] >= 3).all(), "and not the latent that ended the episode before"
    buffer = model.rollout_buffer  # after PPO's update, its rows are env by env
    np.testing.assert_array_equal(buffer.latent_log_probs.reshape(-1), previous.T.reshape(-1), err_msg="log T row for row")
    np.testing.assert_array_equal(buffer.previous_latents[:, 0], previous.T.reshape(-1))
    np.testing.assert_array_equal(buffer.observations[:, -1], latents.T.reshape(-1))


def test_zero_initial_latent_opens_every_episode_at_zero(toy_car_demos):
    """initial_latent="zero": each episode in training, and each demonstration episode that T learns from, starts from
    c_-1 = 0, where deterministic acting starts."""
    venv = DummyVecEnv([lambda n=n: Monitor(gym.make("MountainToyCar-v1", max_episode_steps=n)) for n in (5, 7)])
    model = tiny_model(venv, toy_car_demos, n_steps=16, initial_latent="zero")
    counting_transition(model)
    rollouts = spy_on_rollout_data(model)
    model.learn(32)
    previous = np.asarray(rollouts[0]["previous_latents"]).reshape(16, 2)
    starts = np.asarray(rollouts[0]["episode_starts"]).reshape(16, 2).astype(bool)
    assert starts.sum() == 7 and not previous[starts].any() and (previous[~starts] >= 1).all()
    labels = th.arange(1.0, len(model.expert.episode_starts) + 1).unsqueeze(1)
    demo_starts = th.as_tensor(model.expert.episode_starts)
    read = model._previous_labels(labels)
    assert not read[demo_starts].any() and th.equal(read[~demo_starts], labels.roll(1, 0)[~demo_starts])


def test_timeout_bootstrap_survives_the_learned_reward(toy_car_demos):
    """SB3 adds gamma * V(terminal observation) to the reward of a truncated step; the learned reward is added to it."""
    venv = DummyVecEnv([lambda: Monitor(gym.make("MountainToyCar-v1", max_episode_steps=5))])
    model = tiny_model(venv, toy_car_demos, n_steps=16, batch_size=16)
    learned, learned_reward = [], model._learned_reward
    model._learned_reward = lambda rollout: learned.append(learned_reward(rollout)) or learned[-1]

    class Bootstraps(BaseCallback):
        """The bootstrap SB3 adds at each step, from the infos and the policy as they are during the rollout."""

        def __init__(self):
            super().__init__()
            self.bootstraps, self.rewards = [], None

        def _on_step(self):
            info = self.locals["infos"][0]
            value = 0.0
            if self.locals["dones"][0] and info.get("TimeLimit.truncated", False):
                with th.no_grad():
                    terminal = th.as_tensor(info["terminal_observation"][None])
                    value = self.model.gamma * self.model.policy.predict_values(terminal).item()
            self.bootstraps.append(value)
            return True

        def _on_rollout_end(self):
            self.rewards = self.model.rollout_buffer.rewards[:, 0].copy()

    callback = Bootstraps()
    model.learn(16, callback=callback)
    bootstraps = np.array(callback.bootstraps, dtype=np.float32)
    assert np.count_nonzero(bootstraps) == 3, "episodes truncated at steps 5, 10 and 15"
    np.testing.assert_allclose(callback.rewards, learned[0] + bootstraps, rtol=1e-5, atol=1e-5)


def test_set_env_and_load_keep_recording_latents(tmp_path, toy_car_demos):
    model = tiny_model(demos=toy_car_demos).learn(64)
    model.save(tmp_path / "model.zip")
    loaded = HierGAIL.load(tmp_path / "model.zip")
    loaded.set_env(DummyVecEnv([lambda: Monitor(gym.make("MountainToyCar-v1", max_episode_steps=5))]))
    counting_transition(loaded)
    rollouts = spy_on_rollout_data(loaded)
    loaded.learn(128, reset_num_timesteps=False)
    rollout = rollouts[-1]
    np.testing.assert_array_equal(rollout["latents"], rollout["previous_latents"] + 1)


def test_posterior_weighted_by_importance_weights(toy_car_demos):
    """With ``posterior_weighting="importance"`` Q fits the rows of high w_t; unweighted, all rows alike."""
    n = 512
    states = th.full((n, 1), -0.5)
    actions = th.full((n,), 2.0)
    latents = th.cat([th.full((n // 2, 1), 2.0), th.full((n // 2, 1), -2.0)])
    weights = th.cat([th.full((n // 2,), 2.0), th.zeros(n // 2)])  # mean one, as the self-normalised w_t
    rollout = {"states": states, "actions": actions, "latents": latents, "weights": weights}
    means = {}
    for weighting in ("importance", "none"):
        model = tiny_model(
            demos=toy_car_demos, posterior_weighting=weighting, posterior_epochs=50, posterior_lr=1e-2, pretrain_epochs=0
        )
        model.set_logger(configure(None, []))
        model._train_posterior(rollout)
        with th.no_grad():
            means[weighting] = model.posterior(states[:1], actions[:1]).mean.item()
    assert means["importance"] > 1.5 and abs(means["none"]) < 0.5, means
    q, c = th.distributions.Normal(th.zeros(2), th.ones(2)), th.tensor([-1.0, -3.0])
    th.testing.assert_close(
        posterior_loss(q, c, th.tensor([0.5, 1.5])), (0.5 * q.log_prob(c)[0] + 1.5 * q.log_prob(c)[1]) / -2
    )
    th.testing.assert_close(posterior_loss(q, c), -q.log_prob(c).mean())
    with pytest.raises(ValueError, match="posterior_weighting='prior'"):
        tiny_model(demos=toy_car_demos, posterior_weighting="prior")
