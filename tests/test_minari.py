"""Minari datasets in and out: written by DataCollector and trained on; bundled demonstrations round-tripped."""

import dataclasses

import gymnasium as gym
import gymnasium_robotics
import minari
import numpy as np
import pytest
from conftest import two_phase_push
from test_hgail import tiny_model

from sb3_hgail.demos import load
from sb3_hgail.demos.__main__ import main as demos_main
from sb3_hgail.demos.minari_io import default_dataset_id, to_minari


@pytest.fixture(autouse=True)
def minari_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    return tmp_path / "minari"


def collect(env_id: str, n_episodes: int, dataset_id: str) -> minari.MinariDataset:
    """Episodes of the two-phase rule recorded by Minari's own DataCollector, infos included."""
    env = minari.DataCollector(gym.make(env_id), record_infos=True)
    continuous = env.unwrapped.continuous
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=episode)
        phase, done = -1.0, False
        while not done:
            phase = two_phase_push(float(obs[0]), phase)
            obs, _, terminated, truncated, _ = env.step(np.array([phase], np.float32) if continuous else int(phase + 1))
            done = terminated or truncated
    return env.create_dataset(dataset_id=dataset_id, algorithm_name="two-phase rule")


def test_hgail_trains_from_a_data_collector_dataset(minari_folder):
    dataset = collect("MountainToyCarContinuous-v1", 3, "test/car-v0")
    steps = [len(episode.rewards) for episode in dataset.iterate_episodes()]
    for demonstrations in (dataset, "test/car-v0"):  # in memory, or by its local id
        model = tiny_model("MountainToyCarContinuous-v1", demonstrations).learn(256)
        assert model.num_timesteps == 256
        assert len(model.expert.observations) == dataset.total_steps == sum(steps)
        np.testing.assert_array_equal(model.expert.episode_starts.nonzero()[0], np.cumsum([0, *steps[:-1]]))
        first = dataset[0]
        np.testing.assert_array_equal(model.expert.observations[: steps[0]], first.observations[:-1])
        np.testing.assert_array_equal(model.expert.actions[: steps[0]], first.actions)
    trajectories = load("test/car-v0", "MountainToyCarContinuous-v1")
    # The reset's info is dropped: each trajectory keeps one info per step, the step's own.
    assert [np.float32(t.infos[-1]["position"]) for t in trajectories] == [t.obs[-1][0] for t in trajectories]
    assert all(len(t.infos) == len(t.acts) for t in trajectories)


@pytest.mark.parametrize("env_id", ["MountainToyCar-v1", "MountainToyCarContinuous-v1", "FetchPickAndPlaceFlat-v1"])
def test_bundled_demonstrations_round_trip_through_minari(env_id, capsys):
    demos_main(["export-minari", env_id])
    assert default_dataset_id(env_id) in capsys.readouterr().out
    bundled = load(env_id)
    back = load(default_dataset_id(env_id), env_id)
    assert len(back) == len(bundled)
    for original, copy in zip(bundled, back, strict=True):
        for field in ("obs", "acts", "rews"):
            a, b = getattr(original, field), getattr(copy, field)
            assert a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b), field
        assert copy.terminal == original.terminal
        assert list(copy.infos) == list(original.infos)
    # The hidden sub-task is a step info of the Minari dataset itself, for any Minari user.
    episode = minari.load_dataset(default_dataset_id(env_id))[0]
    hidden = "phase" if env_id.startswith("Fetch") else "pushing_right"
    assert episode.infos[hidden][1:].tolist() == [info[hidden] for info in bundled[0].infos]


def test_export_refuses_to_overwrite_a_dataset():
    demos_main(["export-minari", "MountainToyCar-v1"])
    with pytest.raises(SystemExit, match=r"exists already.*minari delete"):
        demos_main(["export-minari", "MountainToyCar-v1"])
    assert len(load(default_dataset_id("MountainToyCar-v1"))) == len(load("MountainToyCar-v1")), "still readable"


def test_minari_datasets_get_the_same_checks(toy_car_demos):
    collect("MountainToyCar-v1", 1, "test/discrete-v0")
    with pytest.raises(ValueError, match=r"trajectory 0 of Minari dataset test/discrete-v0 has actions of shape"):
        load("test/discrete-v0", "MountainToyCarContinuous-v1")
    # Without an env, the spaces the dataset records are checked.
    acts = toy_car_demos[0].acts.copy()
    acts[2] = 5
    to_minari([dataclasses.replace(toy_car_demos[0], acts=acts)], "test/outside-v0", "MountainToyCar-v1")
    with pytest.raises(ValueError, match=r"Minari dataset test/outside-v0 has action 5 at step 2, the given space expects"):
        load("test/outside-v0")
    obs = toy_car_demos[0].obs.copy()
    obs[3] = np.nan
    nan = dataclasses.replace(toy_car_demos[0], obs=obs)
    to_minari([toy_car_demos[1], nan], "test/nan-v0", "MountainToyCar-v1")
    with pytest.raises(ValueError, match=r"trajectory 1 of Minari dataset test/nan-v0 has NaN .* \(first at step 3"):
        load("test/nan-v0", "MountainToyCar-v1")
    to_minari([], "test/empty-v0", "MountainToyCar-v1")
    with pytest.raises(ValueError, match="no trajectories in Minari dataset test/empty-v0"):
        load("test/empty-v0", "MountainToyCar-v1")
    with pytest.raises(FileNotFoundError, match="nor a local Minari dataset id"):
        load("test/missing-v0", "MountainToyCar-v1")


def test_dict_observations_are_refused_with_the_way_to_flatten_them():
    gym.register_envs(gymnasium_robotics)
    env = minari.DataCollector(gym.make("FetchPickAndPlace-v4"))
    env.reset(seed=0)
    for _ in range(50):  # one whole episode
        env.step(env.action_space.sample())
    dataset = env.create_dataset(dataset_id="test/goal-v0")
    with pytest.raises(ValueError, match=r"episode 0 of Minari dataset test/goal-v0 has observations of type dict .*Flatten"):
        load(dataset, "FetchPickAndPlaceFlat-v1")
