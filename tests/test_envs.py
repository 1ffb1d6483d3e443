import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import sb3_hgail  # noqa: F401  (registers the environments)
from sb3_hgail.envs import FULL_STATE_TWINS, position_only

TOY_CARS = [
    "MountainToyCar-v1",
    "MountainToyCarContinuous-v1",
    "MountainToyCarFullState-v1",
    "MountainToyCarContinuousFullState-v1",
]
GYM_REFERENCE = {False: "MountainCar-v0", True: "MountainCarContinuous-v0"}


@pytest.mark.parametrize("env_id", TOY_CARS)
def test_env_checkers(env_id):
    gym_check_env(gym.make(env_id).unwrapped, skip_render_check=True)
    sb3_check_env(gym.make(env_id), warn=True)


@pytest.mark.parametrize("env_id", TOY_CARS)
def test_dynamics_match_gymnasium_mountain_car(env_id):
    """Same start state, same actions: the same trajectory as gymnasium's own MountainCar."""
    env = gym.make(env_id)
    continuous = env.unwrapped.continuous
    reference = gym.make(GYM_REFERENCE[continuous])
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=3)
    reference.reset(seed=3)
    reference.unwrapped.state = env.unwrapped.state.copy()
    observed_dim = env.observation_space.shape[0]
    for t in range(400):
        # A swinging policy with noise, so the car visits the walls, both slopes and the goal.
        push = 1.0 if env.unwrapped.state[1] >= 0 else -1.0
        push = float(np.clip(push + rng.normal(0, 0.5), -1, 1))
        action = np.array([push], dtype=np.float32) if continuous else int(np.round(push)) + 1
        obs, reward, terminated, _truncated, info = env.step(action)
        ref_obs, ref_reward, ref_terminated, _ref_truncated, _ = reference.step(action)
        np.testing.assert_allclose(obs, ref_obs[:observed_dim], rtol=0, atol=1e-5, err_msg=f"step {t}")
        assert obs.shape == (observed_dim,)
        assert reward == pytest.approx(ref_reward, abs=1e-6)
        assert terminated == ref_terminated
        assert info["is_success"] == terminated
        assert info["pushing_right"] == (ref_obs[1] >= 0)
        if terminated:
            break
    assert terminated, "the noisy swinging policy should reach the goal within 400 steps"


@pytest.mark.parametrize("env_id", ["MountainToyCar-v1", "MountainToyCarContinuous-v1"])
def test_position_only_observation_and_limits(env_id):
    env = gym.make(env_id)
    assert env.observation_space.shape == (1,)
    assert env.spec.max_episode_steps == 400
    starts = []
    for seed in range(50):
        obs, info = env.reset(seed=seed)
        starts.append(obs[0])
        assert info["velocity"] == 0.0 and info["is_success"] is False
    assert -0.6 <= min(starts) and max(starts) <= -0.4
    idle = np.zeros(1, dtype=np.float32) if env.unwrapped.continuous else 1
    for _ in range(400):
        _, _, terminated, truncated, _ = env.step(idle)
        assert not terminated
    assert truncated


@pytest.mark.parametrize("env_id", ["MountainToyCar-v1", "MountainToyCarContinuous-v1"])
def test_reset_bounds_as_gymnasium_mountain_car(env_id):
    """reset's options low/high narrow the start range as in gymnasium's MountainCar; without them, the same draws."""
    env = gym.make(env_id)
    reference = gym.make(GYM_REFERENCE[env.unwrapped.continuous])
    for seed, options in [(4, None), (5, {"low": -0.58, "high": -0.57}), (6, {"low": -0.5, "high": -0.5})]:
        obs, _ = env.reset(seed=seed, options=options)
        ref_obs, _ = reference.reset(seed=seed, options=options)
        assert obs[0] == pytest.approx(ref_obs[0], abs=1e-7)
        if options is not None:
            assert options["low"] - 1e-7 <= obs[0] <= options["high"] + 1e-7
    with pytest.raises(ValueError, match="Lower bound"):
        env.reset(options={"low": -0.4, "high": -0.6})


@pytest.mark.parametrize("env_id", TOY_CARS)
def test_seeding_is_reproducible(env_id):
    def trajectory(seed):
        env = gym.make(env_id)
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for _ in range(50):
            out.append(env.step(env.action_space.sample())[0])
        return np.array(out)

    np.testing.assert_array_equal(trajectory(1), trajectory(1))
    assert not np.array_equal(trajectory(1), trajectory(2))


def test_full_state_twin_projects_to_compound_task():
    for env_id, twin_id in FULL_STATE_TWINS.items():
        env, twin = gym.make(env_id), gym.make(twin_id)
        obs, _ = env.reset(seed=5)
        twin_obs, _ = twin.reset(seed=5)
        np.testing.assert_array_equal(position_only(twin_obs), obs)
        action = env.action_space.sample()
        np.testing.assert_array_equal(position_only(twin.step(action)[0]), env.step(action)[0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 2\)"):
        position_only(np.zeros((4, 1)))


def test_bad_arguments_give_clear_errors():
    with pytest.raises(ValueError, match="observe='velocity' is not a MountainToyCar variant"):
        gym.make("MountainToyCar-v1", observe="velocity")
    with pytest.raises(ValueError, match="render_mode='ansi'"):
        gym.make("MountainToyCar-v1", render_mode="ansi")
    env = gym.make("MountainToyCar-v1").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action 3 is outside the action space Discrete"):
        env.step(3)
    env = gym.make("MountainToyCarContinuous-v1").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="outside the action space Box"):
        env.step(np.array([2.0], dtype=np.float32))
    with pytest.raises(ValueError, match="outside the action space Box"):
        env.step(np.array([np.nan], dtype=np.float32))


def test_render_rgb_array():
    env = gym.make("MountainToyCar-v1", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (400, 600, 3) and frame.dtype == np.uint8
    env.unwrapped.state[0] = 0.3
    assert not np.array_equal(env.render(), frame), "the car must move in the picture"


def test_fetch_pick_and_place_flat():
    env = gym.make("FetchPickAndPlaceFlat-v1")
    obs, info = env.reset(seed=0)
    assert obs.shape == (28,) and env.observation_space.shape == (28,)
    goal_obs = env.unwrapped.goal_env._get_obs()
    np.testing.assert_allclose(obs[25:], goal_obs["desired_goal"] - goal_obs["achieved_goal"])
    assert env.spec.max_episode_steps == 50
    obs, reward, _terminated, _truncated, info = env.step(env.action_space.sample())
    assert reward == pytest.approx(-info["goal_distance"], abs=1e-6), "dense reward is minus the distance"
    assert info["is_success"] == (info["goal_distance"] < 0.1)
    assert info["is_success_standard"] == (info["goal_distance"] < 0.05)
    sb3_check_env(env, warn=True)
    gym_check_env(env.unwrapped, skip_render_check=True)
