"""Demonstrations inside HierGAIL: device tensors made again only when the statistics change, kept in the zip or not."""

import shutil

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from imitation.data import serialize
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.vec_env import VecNormalize
from test_hgail import tiny_model

from sb3_hgail import HierGAIL


def test_demonstration_tensors_are_kept_until_the_statistics_change(toy_car_demos):
    env = VecNormalize(make_vec_env("MountainToyCar-v1", n_envs=1, seed=0))
    model = tiny_model(env, toy_car_demos, pretrain_epochs=0)
    states, actions = model._expert_tensors()
    again, actions_again = model._expert_tensors()
    assert again is states and actions_again is actions, "made once, not on every call"
    np.testing.assert_allclose(states.numpy(), env.normalize_obs(model.expert.observations), rtol=1e-6)
    env.obs_rms.update(np.array([[0.3], [0.5]]))
    changed, _ = model._expert_tensors()
    assert changed is not states, "new VecNormalize statistics, new states"
    np.testing.assert_allclose(changed.numpy(), env.normalize_obs(model.expert.observations), rtol=1e-6)
    assert not np.allclose(changed.numpy(), states.numpy())
    model.learn(64)  # the statistics move with every step
    np.testing.assert_allclose(model._expert_tensors()[0].numpy(), env.normalize_obs(model.expert.observations), rtol=1e-6)


@pytest.fixture
def demos_folder(tmp_path, toy_car_demos):
    folder = tmp_path / "demos"
    serialize.save(folder, toy_car_demos)
    return folder


def test_demonstrations_saved_in_the_zip(tmp_path, demos_folder):
    model = tiny_model(demos=str(demos_folder)).learn(64)
    model.save(tmp_path / "model.zip")
    shutil.rmtree(demos_folder)
    assert "expert" in load_from_zip_file(tmp_path / "model.zip")[0]
    loaded = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1"))
    np.testing.assert_array_equal(loaded.expert.observations, model.expert.observations)
    loaded.learn(64, reset_num_timesteps=False)


def test_demonstrations_read_again_from_their_source(tmp_path, demos_folder, toy_car_demos, monkeypatch):
    model = tiny_model(demos=str(demos_folder), save_demonstrations=False).learn(64)
    model.save(tmp_path / "model.zip")
    kept = tiny_model(demos=str(demos_folder)).learn(64)
    kept.save(tmp_path / "kept.zip")
    data = load_from_zip_file(tmp_path / "model.zip")[0]
    assert "expert" not in data and data["demonstrations_source"] == str(demos_folder.resolve())
    assert (tmp_path / "model.zip").stat().st_size < (tmp_path / "kept.zip").stat().st_size
    monkeypatch.chdir(tmp_path)  # the source is an absolute path
    loaded = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1"))
    loaded.learn(64, reset_num_timesteps=False)
    for name in ("observations", "actions", "episode_starts"):
        np.testing.assert_array_equal(getattr(loaded.expert, name), getattr(model.expert, name), err_msg=name)
    th.testing.assert_close(loaded._expert_tensors()[0], model._expert_tensors()[0])
    shutil.rmtree(demos_folder)
    gone = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1"))
    assert gone.predict(np.array([-0.5], dtype=np.float32), deterministic=True)[0].shape == ()  # acting needs none
    with pytest.raises(FileNotFoundError, match=r"saved without its demonstrations \(save_demonstrations=False\)"):
        gone.learn(64, reset_num_timesteps=False)
    with pytest.raises(ValueError, match=r"save_demonstrations=False .* not as trajectories in memory"):
        tiny_model(demos=toy_car_demos, save_demonstrations=False)


def test_bundled_demonstrations_read_again_by_env_id(tmp_path):
    model = tiny_model(save_demonstrations=False, pretrain_epochs=0)
    model.save(tmp_path / "model.zip")
    assert load_from_zip_file(tmp_path / "model.zip")[0]["demonstrations_source"] == "MountainToyCar-v1"
    loaded = HierGAIL.load(tmp_path / "model.zip", env=gym.make("MountainToyCar-v1")).learn(64)
    np.testing.assert_array_equal(loaded.expert.observations, model.expert.observations)
