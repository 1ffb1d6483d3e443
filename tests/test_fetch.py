"""FetchPickAndPlace: the scripted controller, its phases, the shipped demonstrations, HierGAIL and the SB3 expert route."""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecEnvWrapper

from sb3_hgail import HierGAIL
from sb3_hgail.common.normalize import StateNormalizer
from sb3_hgail.demos import load, verify_manifest
from sb3_hgail.demos.experts import acting_expert, train_expert
from sb3_hgail.demos.load import bundled_demos_path
from sb3_hgail.demos.scripted import PickAndPlaceController
from sb3_hgail.envs.fetch import PHASES, goal_observation, pick_and_place_phase

FETCH = "FetchPickAndPlaceFlat-v1"


def scripted_episode(seed: int) -> tuple[list[np.ndarray], list[dict]]:
    env = gym.make(FETCH)
    controller = PickAndPlaceController(env.observation_space, env.action_space)
    obs, _ = env.reset(seed=seed)
    observations, infos, done = [obs], [], False
    while not done:
        action, _ = controller.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        observations.append(obs)
        infos.append(info)
        done = terminated or truncated
    return observations, infos


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_scripted_controller_places_the_object_within_the_standard_threshold(seed):
    _, infos = scripted_episode(seed)
    assert len(infos) == 50
    assert infos[-1]["is_success_standard"] and infos[-1]["goal_distance"] < 0.05


def test_phases_are_recorded_in_order_for_the_state_the_action_was_taken_in():
    observations, infos = scripted_episode(3)
    phases = [info["phase"] for info in infos]
    assert phases == [pick_and_place_phase(obs) for obs in observations[:-1]]
    # Reach, descend, grasp, carry, each once and in this order.
    assert [p for i, p in enumerate(phases) if i == 0 or phases[i - 1] != p] == list(range(len(PHASES)))


def test_phase_is_read_from_the_state():
    obs = np.zeros(28)
    obs[6:9] = [0.1, 0.0, 0.0]  # the object 10 cm to the side
    assert PHASES[pick_and_place_phase(obs)] == "reach"
    obs[6:9] = [0.0, 0.0, -0.05]  # right above it
    assert PHASES[pick_and_place_phase(obs)] == "descend"
    obs[6:9] = [0.0, 0.0, 0.0]
    obs[9:11] = 0.05  # at it, the fingers open
    assert PHASES[pick_and_place_phase(obs)] == "grasp"
    obs[9:11] = 0.025  # closed on the 5 cm cube
    assert PHASES[pick_and_place_phase(obs)] == "carry"
    obs[9:11] = 0.0  # closed on nothing: the grasp missed
    assert PHASES[pick_and_place_phase(obs)] == "grasp"


def test_shipped_fetch_demonstrations_load_and_are_checked():
    trajectories = load(FETCH)
    manifest = verify_manifest(bundled_demos_path(FETCH), trajectories)
    assert len(trajectories) >= 100 and manifest["expert"]["algo"] == "scripted"
    assert manifest["expert"]["evaluation"]["success_rate"] == 1.0
    assert all(t.obs.shape == (51, 28) and t.acts.shape == (50, 4) for t in trajectories)
    assert all(t.infos[-1]["is_success_standard"] for t in trajectories)
    phases = {info["phase"] for t in trajectories for info in t.infos}
    assert phases == set(range(len(PHASES)))
    with pytest.raises(ValueError, match="observation"):
        load(FETCH, "MountainToyCarContinuous-v1")


class RawObservations(VecEnvWrapper):
    """Keeps every observation the env returned, before HierGAIL's wrapper normalises it."""

    def __init__(self, venv):
        super().__init__(venv)
        self.seen = []

    def reset(self):
        obs = self.venv.reset()
        self.seen.append(obs.copy())
        return obs

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        self.seen.append(obs.copy())
        self.terminal = getattr(self, "terminal", [])
        self.terminal += [info["terminal_observation"].copy() for info in infos if "terminal_observation" in info]
        return obs, rewards, dones, infos


def test_hierGAIL_on_fetch_sees_states_normalised_by_the_demonstrations(tmp_path):
    demos = load(FETCH)[:10]
    raw = RawObservations(make_vec_env(FETCH, n_envs=2, seed=0))
    model = HierGAIL(
        "MlpPolicy",
        raw,
        demonstrations=demos,
        latent_dim=4,
        normalize_states=True,
        n_steps=64,
        batch_size=64,
        n_epochs=1,
        pretrain_epochs=1,
        pretrain_transition_steps=5,
        policy_kwargs={"net_arch": [32]},
        aux_net_arch=[16],
        seed=0,
    ).learn(256)
    normalizer = model.state_normalizer
    expert_states = np.concatenate([t.obs[:-1] for t in demos])
    np.testing.assert_allclose(normalizer.mean, expert_states.mean(axis=0), rtol=1e-4, atol=1e-6)
    # D, Q and T read the demonstrations on the same scale as the agent's states.
    np.testing.assert_allclose(model._expert_tensors()[0].numpy(), normalizer(expert_states), atol=1e-6)
    states = model.rollout_buffer.observations.reshape(-1, 32)[:, :28]
    seen = normalizer(np.concatenate(raw.seen))
    nearest = np.abs(states[:, None, :] - seen[None, :, :]).max(axis=2).min(axis=1)
    assert nearest.max() < 1e-5  # every state in the rollout is a normalised env observation
    assert np.abs(states).max() <= 10.0 and np.abs(states[:, :6].mean(axis=0)).max() < 3
    # The saved model acts on raw observations: predict normalises them itself.
    obs = raw.seen[-1]
    actions, latents = model.predict(obs, deterministic=True)
    expected, _ = model.policy.predict(np.concatenate([normalizer(obs), latents], axis=1), deterministic=True)
    np.testing.assert_allclose(actions, expected)
    model.save(tmp_path / "fetch")
    loaded = HierGAIL.load(tmp_path / "fetch")
    np.testing.assert_allclose(loaded.state_normalizer.mean, normalizer.mean)
    np.testing.assert_allclose(loaded.predict(obs, deterministic=True)[0], actions, atol=1e-6)


def test_state_normalizer_floors_the_std_and_clips():
    normalizer = StateNormalizer.from_states(np.array([[0.0, 1.0], [2.0, 1.0]]))
    np.testing.assert_allclose(normalizer(np.array([[1.0, 1.0], [3.0, 1.5]])), [[0.0, 0.0], [2.0, 10.0]])


def test_goal_observation_rebuilds_the_goal_env_observation():
    env = gym.make(FETCH)
    flat, _ = env.reset(seed=0)
    goal_env_obs = env.unwrapped.goal_env._get_obs()
    rebuilt = goal_observation(flat)
    for key in ("observation", "achieved_goal", "desired_goal"):
        np.testing.assert_allclose(rebuilt[key], goal_env_obs[key], atol=1e-12)


def test_sb3_expert_route_trains_with_her_checkpoints_resumes_and_acts_on_the_flat_task(tmp_path):
    tiny = {"batch_size": 32, "buffer_size": 2000, "learning_starts": 100, "policy_kwargs": {"net_arch": [32, 32]}}
    model, info = train_expert(
        FETCH, "tqc", n_timesteps=200, overrides=tiny, checkpoint_dir=tmp_path, checkpoint_every=100, progress_bar=False
    )
    assert info.env_id == "FetchPickAndPlace-v4" and type(model.replay_buffer).__name__ == "HerReplayBuffer"
    assert sorted(p.name for p in tmp_path.glob("*.zip")) == ["expert_100_steps.zip", "expert_200_steps.zip"]
    assert (tmp_path / "expert_replay_buffer_200_steps.pkl").is_file()
    # Run again with a larger budget: it resumes from the 200-step checkpoint and its replay buffer.
    resumed, _ = train_expert(
        FETCH, "tqc", n_timesteps=300, overrides=tiny, checkpoint_dir=tmp_path, checkpoint_every=100, progress_bar=False
    )
    assert resumed.num_timesteps == 300 and resumed.replay_buffer.size() * resumed.replay_buffer.n_envs >= 250
    expert = acting_expert(resumed, FETCH)
    flat = make_vec_env(FETCH, n_envs=1, seed=0).reset()
    action, _ = expert.predict(flat)
    expected, _ = resumed.predict(goal_observation(flat), deterministic=True)
    np.testing.assert_allclose(action, expected)


@pytest.fixture(scope="module")
def tiny_fetch_model():
    return HierGAIL(
        "MlpPolicy",
        FETCH,
        demonstrations=load(FETCH)[:5],
        latent_dim=4,
        normalize_states=True,
        pretrain_epochs=1,
        pretrain_transition_steps=5,
        policy_kwargs={"net_arch": [16]},
        aux_net_arch=[16],
        seed=0,
    ).learn(0)


def test_latent_plot_and_phase_scores_of_a_fetch_episode(tiny_fetch_model, tmp_path):
    from sb3_hgail.benchmark import subtasks
    from sb3_hgail.common.subtasks import phase_scores
    from sb3_hgail.plot_latent import latent_episode, plot_latent

    episode = plot_latent(tiny_fetch_model, FETCH, tmp_path / "latent.png")
    assert episode["latent"].shape == (50, 4) and set(np.unique(episode["phase"])) <= set(range(len(PHASES)))
    assert (tmp_path / "latent.png").stat().st_size > 10_000
    scores = subtasks(tiny_fetch_model, FETCH, 2, seed=0)["subtasks"]
    assert set(scores) == {"cluster_accuracy", "nmi", "switches_per_episode", "true_switches_per_episode"}
    episodes = [latent_episode(tiny_fetch_model, FETCH, seed) for seed in (0, 1)]  # the same deterministic episodes
    assert scores == phase_scores(episodes, len(PHASES))


def test_clip_renders_an_episode_offscreen_with_its_latent(tiny_fetch_model, tmp_path, monkeypatch):
    from PIL import Image

    from sb3_hgail.clip import write_clip

    monkeypatch.setenv("MUJOCO_GL", "egl")
    try:
        env = gym.make(FETCH, render_mode="rgb_array", width=32, height=32)
        env.reset(seed=0)
        env.render()
        env.close()
    except Exception as error:  # no EGL on this machine (Debian: libegl1 and libegl-mesa0)
        pytest.skip(f"MuJoCo cannot render offscreen here: {error!r}")

    episode = write_clip(tiny_fetch_model, FETCH, tmp_path / "clip.gif")
    with Image.open(tmp_path / "clip.gif") as gif:
        assert gif.n_frames == 50 and gif.size[0] > gif.size[1]
        frame = np.asarray(gif.convert("RGB"))
    assert frame.std() > 10, "a rendered scene, not a blank frame"
    assert len(episode["frames"]) == 51 and episode["latent"].shape == (50, 4)


def test_normalize_states_refuses_vecnormalize_and_normalises_the_terminal_observation():
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from sb3_hgail import TaskTransitionVecEnv
    from sb3_hgail.hgail.networks import TaskTransitionModel

    demos = load(FETCH)[:2]
    with pytest.raises(ValueError, match="VecNormalize"):
        HierGAIL("MlpPolicy", VecNormalize(make_vec_env(FETCH, n_envs=1)), demonstrations=demos, latent_dim=4,
                 normalize_states=True)  # fmt: skip
    # A VecNormalize that leaves the observations alone (rewards only) stacks on nothing.
    rewards_only = VecNormalize(make_vec_env(FETCH, n_envs=1), norm_obs=False)
    HierGAIL("MlpPolicy", rewards_only, demonstrations=demos, latent_dim=4, normalize_states=True, pretrain_epochs=1).learn(0)
    raw = RawObservations(DummyVecEnv([lambda: gym.wrappers.TimeLimit(gym.make(FETCH).unwrapped, 3)]))
    env = TaskTransitionVecEnv(raw, latent_dim=4)
    env.transition = TaskTransitionModel(28, 4, [8])
    env.normalizer = StateNormalizer.from_states(np.concatenate([t.obs for t in demos]))
    env.seed(0)
    env.reset()
    for _ in range(3):
        env.step_async(np.zeros((1, 4), dtype=np.float32))
        _, _, dones, infos = env.step_wait()
    assert dones[0]
    terminal = infos[0]["terminal_observation"]
    # The terminal state, as raw as the env returned it, standardised like every other state (and its latent after it).
    raw_terminal = raw.terminal[-1]
    np.testing.assert_allclose(terminal[:28], env.normalizer(raw_terminal), atol=1e-6)
    assert terminal.shape == (32,)
