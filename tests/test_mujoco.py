"""The primitive MuJoCo tasks: experts trained under VecNormalize as rl-zoo trains them, recorded on raw observations."""

import gymnasium as gym
import numpy as np
import pytest
from imitation.data.types import TrajectoryWithRew

from sb3_hgail.demos import load, make_demonstrations, read_manifest, train_expert
from sb3_hgail.demos.experts import NormalizedExpert, acting_expert, load_expert, save_expert, vec_normalize_path
from sb3_hgail.demos.record import is_success

# rl-zoo's PPO entry with a tiny rollout, so that a few hundred steps take a few updates.
TINY_PPO = {"n_steps": 64, "batch_size": 32, "n_epochs": 1}


def test_a_vecnormalize_expert_checkpoints_resumes_saves_and_acts_on_raw_observations(tmp_path):
    model, info = train_expert(
        "Hopper-v5", "ppo", n_timesteps=128, overrides=TINY_PPO, checkpoint_dir=tmp_path / "ck", checkpoint_every=64,
        progress_bar=False,
    )  # fmt: skip
    assert (tmp_path / "ck" / "expert_vecnormalize_128_steps.pkl").is_file()
    assert info.hyperparameters["normalize"] == {"gamma": 0.999}
    statistics = model.get_vec_normalize_env().obs_rms.mean.copy()
    resumed, _ = train_expert(
        "Hopper-v5", "ppo", n_timesteps=192, overrides=TINY_PPO, checkpoint_dir=tmp_path / "ck", checkpoint_every=64,
        progress_bar=False,
    )  # fmt: skip
    assert resumed.num_timesteps == 192
    assert resumed.get_vec_normalize_env().obs_rms.count > 128, "the statistics went on from the checkpoint's"
    assert not np.allclose(resumed.get_vec_normalize_env().obs_rms.mean, statistics)

    path = save_expert(resumed, info, tmp_path / "Hopper-v5-ppo.zip")
    assert vec_normalize_path(path).is_file()
    loaded, _ = load_expert(path)
    np.testing.assert_array_equal(loaded.get_vec_normalize_env().obs_rms.mean, resumed.get_vec_normalize_env().obs_rms.mean)
    expert = acting_expert(loaded, "Hopper-v5")
    assert isinstance(expert, NormalizedExpert)
    obs, _ = gym.make("Hopper-v5").reset(seed=0)
    normalized = loaded.get_vec_normalize_env().normalize_obs(obs[None])
    np.testing.assert_array_equal(expert.predict(obs[None])[0], loaded.predict(normalized, deterministic=True)[0])
    assert not np.allclose(normalized, obs), "the expert does see other inputs than the env's"


def test_mujoco_demonstrations_keep_raw_observations_and_episodes_that_reach_the_time_limit(tmp_path):
    folder = make_demonstrations(
        "HalfCheetah-v5", tmp_path, algo="ppo", n_timesteps=128, overrides=TINY_PPO, n_episodes=2, eval_episodes=1,
        progress_bar=False,
    )  # fmt: skip
    trajectories = load(folder, "HalfCheetah-v5")
    env = gym.make("HalfCheetah-v5")
    for i, trajectory in enumerate(trajectories):  # recorded as the env gives them, not normalised
        np.testing.assert_allclose(trajectory.obs[0], env.reset(seed=i)[0], rtol=1e-6)
        assert len(trajectory.acts) == 1000
    manifest = read_manifest(folder)
    assert manifest["expert"]["hyperparameters"]["normalize"] == {"gamma": 0.98}
    assert manifest["expert"]["evaluation"]["success_rate"] is None
    assert vec_normalize_path(tmp_path / manifest["expert"]["zip"]).is_file()
    # The saved expert, statistics included, records the same demonstrations again.
    again = make_demonstrations("HalfCheetah-v5", tmp_path / "again", expert_path=tmp_path / manifest["expert"]["zip"],
                                n_episodes=2, eval_episodes=1, progress_bar=False)  # fmt: skip
    for a, b in zip(trajectories, load(again, "HalfCheetah-v5"), strict=True):
        np.testing.assert_array_equal(a.acts, b.acts)


@pytest.mark.parametrize(
    ("last_info", "kept"),
    [
        ({"TimeLimit.truncated": True}, True),  # ran to the time limit
        ({"TimeLimit.truncated": False}, False),  # fell: terminated
        ({"is_success": True, "TimeLimit.truncated": False}, True),  # an env with a goal: the goal decides
        ({"is_success": False, "TimeLimit.truncated": True}, False),
    ],
)
def test_keep_rule_without_a_goal_is_the_time_limit(last_info, kept):
    trajectory = TrajectoryWithRew(
        obs=np.zeros((3, 1)), acts=np.zeros((2, 1)), infos=np.array([{}, last_info]), terminal=True, rews=np.zeros(2)
    )
    assert is_success(trajectory) is kept
