import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from imitation.algorithms import bc
from imitation.data import serialize
from imitation.data.types import Trajectory, TrajectoryWithRew
from imitation.util import logger as imit_logger

import sb3_hgail
from sb3_hgail import paths
from sb3_hgail.common.config import DEFAULT_CONFIG
from sb3_hgail.demos import (
    BUNDLED_ENV_IDS,
    bundled_demos_path,
    load,
    manifest_path,
    observation_projection,
    record_demonstrations,
    reversal_positions,
    summarize,
    train_expert,
    verify_manifest,
    zoo_hyperparams,
)
from sb3_hgail.demos.__main__ import main
from sb3_hgail.demos.experts import ZOO_ENV_IDS, sha256_file
from sb3_hgail.demos.load import DEMOS_ENV_VAR
from sb3_hgail.demos.manifest import write_manifest
from sb3_hgail.envs import FULL_STATE_TWINS, position_only

th.set_num_threads(1)


def push_with_velocity(obs, state, episode_start):
    """A hand-written full-state expert of the discrete car: push in the direction of motion."""
    return np.where(obs[:, 1] >= 0, 2, 0), state


def always_push_right(obs, state, episode_start):
    """Never builds momentum, so it never reaches the goal within the time limit."""
    return np.full(len(obs), 2), state


def trajectory(obs, acts, rews=None):
    rews = np.full(len(acts), -1.0) if rews is None else rews
    return TrajectoryWithRew(obs=np.asarray(obs), acts=np.asarray(acts), infos=None, terminal=True, rews=rews)


def discrete_trajectory(n=5, obs_dim=1):
    return trajectory(np.linspace(-0.5, -0.4, (n + 1) * obs_dim).reshape(n + 1, obs_dim).astype(np.float32), np.ones(n, int))


@pytest.fixture(scope="module")
def recording():
    return record_demonstrations(push_with_velocity, "MountainToyCar-v1", n_episodes=3, seed=5, progress_bar=False)


def test_round_trip_gives_identical_trajectories(recording, tmp_path):
    serialize.save(tmp_path / "demos", recording.trajectories)
    loaded = load(tmp_path / "demos", "MountainToyCar-v1")
    assert len(loaded) == 3
    for original, back in zip(recording.trajectories, loaded, strict=True):
        assert back == original  # imitation's equality: obs, acts, rews, terminal and infos
        for field in ("obs", "acts", "rews"):
            assert getattr(back, field).dtype == getattr(original, field).dtype
        assert back.infos[-1] == original.infos[-1]


def test_recorded_observations_are_the_position(recording):
    assert recording.kept_seeds == [5, 6, 7]
    for t in recording.trajectories:
        assert t.obs.shape == (len(t) + 1, 1)
        assert -0.6 <= t.obs[0, 0] <= -0.4
        np.testing.assert_allclose(t.obs[1:, 0], [info["position"] for info in t.infos], rtol=1e-6)
        assert t.infos[-1]["is_success"] and not any(info["is_success"] for info in t.infos[:-1])
        # Only the env's own keys: wrappers' keys would carry the full state (terminal_observation, rollout).
        assert set(t.infos[-1]) == {"is_success", "position", "velocity", "pushing_right"}


def test_projection_to_position():
    full = np.array([[-0.5, 0.01], [-0.45, -0.02], [0.1, 0.0]], dtype=np.float32)
    assert observation_projection("MountainToyCar-v1") is position_only
    assert observation_projection("MountainToyCarContinuous-v1") is position_only
    assert observation_projection("CartPole-v1") is None
    np.testing.assert_array_equal(position_only(full), full[:, :1])


def test_keep_rule_drops_failed_episodes_and_reports_them():
    with pytest.raises(RuntimeError, match="succeeded in 0 of 2 episodes of MountainToyCarFullState-v1"):
        record_demonstrations(always_push_right, "MountainToyCar-v1", n_episodes=1, seed=0, max_attempts=2, progress_bar=False)


def test_train_expert_uses_rl_zoo_hyperparameters():
    # Shorter than DQN's learning_starts, so no gradient step is taken: this checks the set-up, not learning.
    model, info = train_expert("MountainToyCar-v1", "dqn", n_timesteps=200, progress_bar=False)
    assert model.observation_space.shape == (2,)  # trained on the full-state twin
    assert model.learning_rate == pytest.approx(4e-3) and model.gamma == pytest.approx(0.98)
    assert model.policy.net_arch == [256, 256]
    assert info.env_id == "MountainToyCarFullState-v1" and info.timesteps == model.num_timesteps >= 200
    assert info.hyperparameters["zoo_entry"]["n_timesteps"] == 120_000
    sac = zoo_hyperparams("sac", "MountainCarContinuous-v0")
    assert sac.kwargs["policy_kwargs"] == {"log_std_init": -3.67, "net_arch": [64, 64], "use_expln": True}
    assert sac.n_timesteps == 50_000 and "n_timesteps" not in sac.kwargs
    ppo = zoo_hyperparams("ppo", "MountainCar-v0")
    assert ppo.n_envs == 16 and ppo.normalize == {"gamma": 0.99} and "normalize" not in ppo.kwargs
    # The -v5 MuJoCo tasks take the zoo's -v4 entries, VecNormalize with the entry's gamma as rl-zoo adds it.
    hopper = zoo_hyperparams("ppo", ZOO_ENV_IDS["Hopper-v5"])
    assert hopper.normalize == {"gamma": 0.999} and hopper.kwargs["n_steps"] == 512 and hopper.n_timesteps == 1_000_000


@pytest.mark.parametrize(
    ("trajectories", "env_id", "message"),
    [
        ([discrete_trajectory(obs_dim=2)], "MountainToyCar-v1", r"observations of shape \(2,\), env \S+ expects \(1,\)"),
        (
            [trajectory(np.zeros((4, 1)), np.zeros((3, 1))), trajectory(np.zeros((4, 1)), np.zeros((3, 2)))],
            "MountainToyCarContinuous-v1",
            "^trajectory 1 of the given list has actions",
        ),
        ([trajectory(np.zeros((4, 1)), np.zeros((3, 2)))], "MountainToyCarContinuous-v1", r"actions of shape \(2,\).* \(1,\)"),
        ([trajectory(np.zeros((4, 1)), np.array([0, 3, 1]))], "MountainToyCar-v1", r"action 3 at step 1.*\[0, 2\]"),
        ([trajectory(np.zeros((4, 1)), np.array([0.0, 1.0, 1.0]))], "MountainToyCar-v1", "dtype float64.*integers"),
        ([trajectory(np.array([[0.0], [0.1], [np.nan], [0.2]]), [1, 1, 1])], "MountainToyCar-v1", "NaN .*observations.*2"),
        ([trajectory(np.zeros((3, 1)), [1, 1], np.array([-1.0, np.inf]))], "MountainToyCar-v1", "NaN or infinite rewards"),
        ([discrete_trajectory(), {"obs": []}], "MountainToyCar-v1", "trajectory 1 of the given list is a dict"),
        ([], "MountainToyCar-v1", "no trajectories in the given list"),
    ],
)
def test_loader_rejects_bad_trajectories_in_memory(trajectories, env_id, message):
    with pytest.raises(ValueError, match=message) as error:
        load(trajectories, env_id)
    assert "the given list" in str(error.value)


def test_loader_names_the_file_with_wrong_observations(tmp_path):
    folder = tmp_path / "full_state"
    serialize.save(folder, [discrete_trajectory(obs_dim=2)])
    expected = (
        f"trajectory 0 of the demonstrations in {folder} has observations of shape (2,), env MountainToyCar-v1 expects (1,)"
    )
    with pytest.raises(ValueError, match="trajectory 0") as error:
        load(folder, "MountainToyCar-v1")
    assert str(error.value) == expected
    assert load(folder) == [discrete_trajectory(obs_dim=2)]  # no env, no space check
    with pytest.raises(ValueError, match=r"the given space expects \(3,\)"):
        load(folder, observation_space=gym.spaces.Box(-1, 1, (3,)))


def test_loader_errors_on_missing_empty_and_unreadable_sources(tmp_path):
    with pytest.raises(FileNotFoundError, match=f"no demonstrations at {tmp_path / 'nowhere'}"):
        load(tmp_path / "nowhere", "MountainToyCar-v1")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="the folder is empty"):
        load(tmp_path / "empty", "MountainToyCar-v1")
    (tmp_path / "empty.npz").touch()
    with pytest.raises(ValueError, match=f"{tmp_path / 'empty.npz'}: the file is empty"):
        load(str(tmp_path / "empty.npz"), "MountainToyCar-v1")
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "notes.txt").write_text("not a dataset")
    with pytest.raises(ValueError, match="junk cannot be read as imitation trajectories"):
        load(tmp_path / "junk", "MountainToyCar-v1")
    serialize.save(tmp_path / "none", [])
    with pytest.raises(ValueError, match="no trajectories in the demonstrations in"):
        load(tmp_path / "none", "MountainToyCar-v1")


def test_loader_errors_on_env_ids_without_bundled_demos():
    with pytest.raises(ValueError, match="no bundled demonstrations for CartPole-v1") as error:
        load("CartPole-v1")
    assert "MountainToyCar-v1" in str(error.value) and "pass a path" in str(error.value)
    with pytest.raises(ValueError, match="pass a path"):
        load()


def test_bundled_folder_can_be_moved_with_an_environment_variable(recording, tmp_path, monkeypatch):
    repo_root = Path(sb3_hgail.__file__).resolve().parent.parent
    assert bundled_demos_path("MountainToyCar-v1") == repo_root / "demos" / "MountainToyCar-v1"
    serialize.save(tmp_path / "MountainToyCar-v1", recording.trajectories)
    write_manifest(tmp_path / "MountainToyCar-v1", {"env_id": "MountainToyCar-v1"})
    monkeypatch.setenv(DEMOS_ENV_VAR, str(tmp_path))
    assert bundled_demos_path("MountainToyCar-v1") == tmp_path / "MountainToyCar-v1"
    assert load("MountainToyCar-v1") == recording.trajectories
    with pytest.raises(FileNotFoundError, match="bundled demonstrations of MountainToyCarContinuous-v1 are missing"):
        load("MountainToyCarContinuous-v1")


def test_a_checkout_reads_the_data_folders_at_the_top_level(monkeypatch):
    monkeypatch.delenv(DEMOS_ENV_VAR, raising=False)
    repo_root = Path(sb3_hgail.__file__).resolve().parent.parent
    assert bundled_demos_path("MountainToyCar-v1") == repo_root / "demos" / "MountainToyCar-v1"
    assert DEFAULT_CONFIG == repo_root / "zoo_configs" / "hgail.yml" and DEFAULT_CONFIG.is_file()
    # Only a built wheel has copies inside the package (tests/test_wheel.py); a checkout or editable install has none.
    assert not paths.INSTALLED_DATA_DIR.exists()


def test_making_demos_needs_out_when_the_bundled_folder_is_inside_an_installed_package(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv(DEMOS_ENV_VAR, raising=False)
    monkeypatch.setattr(paths, "INSTALLED_DATA_DIR", tmp_path / "_data")
    (tmp_path / "_data" / "demos").mkdir(parents=True)
    with pytest.raises(SystemExit) as exit_info:
        main(["--env", "MountainToyCar-v1", "--episodes", "1"])
    assert exit_info.value.code == 2 and "pass --out DIR" in capsys.readouterr().err
    assert not any((tmp_path / "_data" / "demos").iterdir())
    # $SB3_HGAIL_DEMOS names a folder of one's own, which is written to as before.
    monkeypatch.setenv(DEMOS_ENV_VAR, str(tmp_path / "mine"))
    assert bundled_demos_path("MountainToyCar-v1") == tmp_path / "mine" / "MountainToyCar-v1"


@pytest.mark.parametrize("env_id", list(FULL_STATE_TWINS))  # Fetch's scripted demonstrations: tests/test_fetch.py
def test_shipped_manifests_match_the_shipped_files(env_id):
    folder = bundled_demos_path(env_id)
    trajectories = load(env_id)
    manifest = verify_manifest(folder, trajectories)  # checksums, episode and step counts
    assert manifest["env_id"] == env_id and len(trajectories) >= 50
    assert manifest["recording"]["kept"] == len(trajectories) == len(manifest["recording"]["kept_seeds"])
    evaluation = manifest["expert"]["evaluation"]
    assert evaluation["success_rate"] == 1.0 and evaluation["n_episodes"] == 100
    assert all(t.infos[-1]["is_success"] for t in trajectories)
    assert all(t.obs.shape == (len(t) + 1, 1) for t in trajectories)
    expert_zip = folder.parent / manifest["expert"]["zip"]
    assert sha256_file(expert_zip) == manifest["expert"]["zip_sha256"]
    assert json.loads(expert_zip.with_suffix(".json").read_text())["algo"] == manifest["expert"]["algo"]


@pytest.mark.parametrize(
    "folder_name, env_id, timesteps, longer",
    [
        ("weak", "MountainToyCarContinuous-v1", 15_000, 1.5),
        ("weak", "MountainToyCar-v1", 45_000, 1.1),
        ("weak-ppo", "MountainToyCar-v1", 5_248, 1.2),
    ],
)
def test_the_weak_experts_set_is_longer_and_swings_more_than_the_shipped_one(folder_name, env_id, timesteps, longer):
    """The weaker sets of each car: an early checkpoint of an expert's run, slower to the goal."""
    folder = paths.data_path("demos") / folder_name / env_id
    weak = load(str(folder), env_id)
    manifest = verify_manifest(folder, weak)
    assert manifest["expert"]["timesteps"] == timesteps and "checkpoint" in manifest["expert"]["hyperparameters"]
    assert all(t.infos[-1]["is_success"] for t in weak)  # every kept episode still reaches the goal
    good = load(env_id)
    assert np.mean([len(t) for t in weak]) > longer * np.mean([len(t) for t in good])

    def reversals(trajectories):
        return np.mean([np.sum(np.diff(np.sign(np.diff(t.obs[:, 0]))) != 0) for t in trajectories])

    assert reversals(weak) > reversals(good)


def test_the_weak_ppo_set_covers_the_low_starts_that_the_dqn_weak_set_misses():
    """What sets the PPO set apart from the DQN's weaker one: episodes from the lowest starts (below -0.5625, the 8 of
    start_positions' 41 starts that the DQN fails from); and its expert, with the VecNormalize statistics it acts
    through, is the one its manifest records and the docs describe."""
    folder = paths.data_path("demos") / "weak-ppo" / "MountainToyCar-v1"
    manifest = verify_manifest(folder, load(str(folder), "MountainToyCar-v1"))
    low_starts = {
        name: sum(t.obs[0, 0] < -0.5625 for t in load(str(paths.data_path("demos") / name / "MountainToyCar-v1")))
        for name in ("weak-ppo", "weak")
    }
    assert low_starts == {"weak-ppo": 9, "weak": 0}
    experts = folder.parent / "experts"
    assert manifest["expert"]["zip_sha256"].startswith("1e63f6e18443")
    assert sha256_file(folder.parent / manifest["expert"]["zip"]) == manifest["expert"]["zip_sha256"]
    assert sha256_file(experts / manifest["expert"]["vecnormalize"]) == manifest["expert"]["vecnormalize_sha256"]
    assert manifest["expert"]["evaluation"]["success_rate"] == 1.0


def test_shipped_expert_reproduces_the_shipped_demos(tmp_path):
    manifest = json.loads(manifest_path(bundled_demos_path("MountainToyCar-v1")).read_text())
    expert_zip = bundled_demos_path("MountainToyCar-v1").parent / manifest["expert"]["zip"]
    argv = ["--env", "MountainToyCar-v1", "--expert", str(expert_zip), "--episodes", "3", "--eval-episodes", "5"]
    main([*argv, "--out", str(tmp_path), "--no-progress"])
    made = load(tmp_path / "MountainToyCar-v1", "MountainToyCar-v1")
    written = verify_manifest(tmp_path / "MountainToyCar-v1", made)
    assert written["command"].startswith("python -m sb3_hgail.demos --env MountainToyCar-v1 --expert")
    assert written["expert"]["trained_here"] is False and written["recording"]["kept"] == 3
    # Same expert, same seeds: the same episodes as the shipped ones, step for step.
    assert written["recording"]["kept_seeds"] == manifest["recording"]["kept_seeds"][:3]
    assert made == load("MountainToyCar-v1")[:3]


@pytest.mark.parametrize("env_id", BUNDLED_ENV_IDS)
def test_imitation_bc_trains_on_the_bundled_demos(env_id, tmp_path):
    env = gym.make(env_id)
    trainer = bc.BC(
        observation_space=env.observation_space,
        action_space=env.action_space,
        rng=np.random.default_rng(0),
        demonstrations=load(env_id),
        batch_size=64,
        custom_logger=imit_logger.configure(str(tmp_path), ["csv"]),
    )
    before = [p.detach().clone() for p in trainer.policy.parameters()]
    trainer.train(n_batches=5)
    assert any(not th.equal(a, b) for a, b in zip(before, trainer.policy.parameters(), strict=True))


def test_reversal_positions_and_summary():
    x = np.array([0.0, 0.1, 0.2, 0.2, 0.1, 0.0, 0.1]).reshape(-1, 1)
    t = trajectory(x, np.ones(6, int))
    assert reversal_positions(t) == pytest.approx([0.2, 0.0])
    text = summarize([t, t], name="two")
    assert text.startswith("two: 2 episodes, 12 steps") and "+0.20 +0.00" in text


def test_smoke_cli_help_and_inspect(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0 and "inspect" in capsys.readouterr().out
    main(["inspect", "MountainToyCar-v1", "--plot", str(tmp_path / "look.png"), "--episodes", "2"])
    out = capsys.readouterr().out
    assert "reversal positions" in out and (tmp_path / "look.png").stat().st_size > 0


def test_plain_trajectories_in_memory_are_returned_as_given():
    plain = [Trajectory(obs=np.zeros((3, 1), np.float32), acts=np.array([0, 2]), infos=None, terminal=True)]
    assert load(plain, "MountainToyCar-v1") == plain


def test_regenerating_without_arguments_asks_for_each_shipped_sets_episodes_and_budget(monkeypatch, tmp_path):
    """`python -m sb3_hgail.demos` alone remakes the shipped sets: Fetch's 200 episodes, HalfCheetah's 800k expert."""
    import sb3_hgail.demos.__main__ as demos_main

    asked = {}

    def record_call(env_id, out, **kwargs):
        asked[env_id] = kwargs
        raise SystemExit(0)  # stop before anything is trained

    monkeypatch.setattr(demos_main, "make_demonstrations", record_call)
    for env_id in ("FetchPickAndPlaceFlat-v1", "HalfCheetah-v5", "Hopper-v5", "MountainToyCar-v1"):
        with pytest.raises(SystemExit):
            main(["--env", env_id, "--out", str(tmp_path)])
    assert asked["FetchPickAndPlaceFlat-v1"]["n_episodes"] == 200
    assert asked["HalfCheetah-v5"]["n_episodes"] == 25 and asked["HalfCheetah-v5"]["n_timesteps"] == 800_000
    assert asked["Hopper-v5"]["n_timesteps"] == 300_000
    with pytest.raises(SystemExit):
        main(["--env", "Walker2d-v5", "--out", str(tmp_path)])
    assert asked["Walker2d-v5"]["n_timesteps"] == 300_000 and asked["Walker2d-v5"]["n_episodes"] == 25
    assert asked["MountainToyCar-v1"]["n_timesteps"] is None  # rl-zoo's own budget
    with pytest.raises(SystemExit):
        main(["--env", "HalfCheetah-v5", "--algo", "sac", "--out", str(tmp_path)])
    assert asked["HalfCheetah-v5"]["n_timesteps"] is None  # another expert: its own zoo budget
    with pytest.raises(SystemExit):
        main(["--env", "HalfCheetah-v5", "--algo", "ppo", "--out", str(tmp_path)])
    assert asked["HalfCheetah-v5"]["n_timesteps"] == 800_000  # the default expert, named
