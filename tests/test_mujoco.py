"""The primitive MuJoCo tasks: experts trained under VecNormalize as rl-zoo trains them, recorded on raw observations."""

import json

import gymnasium as gym
import numpy as np
import pytest
from imitation.data.types import TrajectoryWithRew
from imitation.policies.base import NormalizeFeaturesExtractor
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from sb3_hgail import HierGAIL
from sb3_hgail.benchmark import evaluate, make_task
from sb3_hgail.benchmark import main as benchmark_main
from sb3_hgail.demos import bundled_demos_path, load, make_demonstrations, read_manifest, train_expert
from sb3_hgail.demos.experts import (
    NormalizedExpert,
    acting_expert,
    load_expert,
    save_expert,
    saved_statistics,
    sha256_file,
    vec_normalize_path,
)
from sb3_hgail.demos.manifest import verify_manifest
from sb3_hgail.demos.record import is_success
from sb3_hgail.plot_latent import main as plot_main
from sb3_hgail.plot_latent import plot_latent
from sb3_hgail.results_table import rows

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
    # A smaller budget that a checkpoint holds takes that checkpoint, statistics included, untrained further.
    earlier, earlier_info = train_expert(
        "Hopper-v5", "ppo", n_timesteps=128, overrides=TINY_PPO, checkpoint_dir=tmp_path / "ck", checkpoint_every=64,
        progress_bar=False,
    )  # fmt: skip
    assert earlier.num_timesteps == earlier_info.timesteps == 128
    np.testing.assert_array_equal(earlier.get_vec_normalize_env().obs_rms.mean, statistics)

    path = save_expert(resumed, info, tmp_path / "Hopper-v5-ppo.zip")
    assert vec_normalize_path(path).is_file()
    loaded, _ = load_expert(path)
    np.testing.assert_array_equal(loaded.get_vec_normalize_env().obs_rms.mean, resumed.get_vec_normalize_env().obs_rms.mean)
    expert = acting_expert(loaded, "Hopper-v5")
    assert isinstance(expert, NormalizedExpert)
    obs, _ = gym.make("Hopper-v5").reset(seed=0)
    # The reloaded expert acts as the trained one did on what it saw in training (the normalised observation) ...
    normalized = resumed.get_vec_normalize_env().normalize_obs(obs[None])
    np.testing.assert_array_equal(expert.predict(obs[None])[0], resumed.predict(normalized, deterministic=True)[0])
    # ... which is not what it would do on the raw observation.
    assert not np.allclose(expert.predict(obs[None])[0], loaded.predict(obs[None], deterministic=True)[0])


@pytest.fixture(scope="module")
def cheetah_demos(tmp_path_factory):
    """Two episodes of a barely trained HalfCheetah expert (the task never ends early, so both are kept)."""
    out = tmp_path_factory.mktemp("cheetah")
    folder = make_demonstrations(
        "HalfCheetah-v5", out, algo="ppo", n_timesteps=128, overrides=TINY_PPO, n_episodes=2, eval_episodes=1,
        progress_bar=False,
    )  # fmt: skip
    return out, folder


def test_mujoco_demonstrations_keep_raw_observations_and_episodes_that_reach_the_time_limit(cheetah_demos, tmp_path):
    out, folder = cheetah_demos
    trajectories = load(folder, "HalfCheetah-v5")
    env = gym.make("HalfCheetah-v5")
    for i, trajectory in enumerate(trajectories):  # recorded as the env gives them, not normalised
        np.testing.assert_allclose(trajectory.obs[0], env.reset(seed=i)[0], rtol=1e-6)
        assert len(trajectory.acts) == 1000
    manifest = read_manifest(folder)
    assert manifest["expert"]["hyperparameters"]["normalize"] == {"gamma": 0.98}
    assert manifest["expert"]["evaluation"]["success_rate"] is None
    statistics = vec_normalize_path(out / manifest["expert"]["zip"])
    assert manifest["expert"]["vecnormalize"] == statistics.name
    assert manifest["expert"]["vecnormalize_sha256"] == sha256_file(statistics)
    # The saved expert, statistics included, records the same demonstrations again.
    again = make_demonstrations("HalfCheetah-v5", tmp_path / "again", expert_path=out / manifest["expert"]["zip"],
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


def test_the_benchmark_applies_the_entrys_normalize_as_rl_zoo_does():
    env, hyperparameters = make_task("Hopper-v5", 0, method="hgail")
    assert isinstance(env, VecNormalize) and env.norm_obs and not env.norm_reward and env.gamma == 0.999
    assert "normalize" not in hyperparameters
    env, hyperparameters = make_task("Hopper-v5", 0, method="gail")  # imitation's way: inside the policy
    assert not isinstance(env, VecNormalize)
    assert hyperparameters["policy_kwargs"]["features_extractor_class"] is NormalizeFeaturesExtractor
    assert hyperparameters["policy_kwargs"]["net_arch"] == {"pi": [256, 256], "vf": [256, 256]}
    env, _ = make_task("MountainToyCar-v1", 0, method="hgail")  # normalize: false
    assert not isinstance(env, VecNormalize)


@pytest.mark.parametrize("method", ["hgail", "gail"])
def test_a_few_hundred_steps_on_a_mujoco_task_with_normalisation(method, cheetah_demos, tmp_path):
    _, folder = cheetah_demos
    tiny = {"demonstrations": str(folder), "n_steps": 64, "batch_size": 32, "n_epochs": 1, "pretrain_epochs": 1}
    argv = ["run", "--task", "HalfCheetah-v5", "--method", method, "--seed", "0", "--eval-episodes", "1",
            "--out", str(tmp_path), "--hyperparams", json.dumps(tiny)]  # fmt: skip
    if method == "hgail":  # checkpointed: VecNormalize's statistics are saved with the model and resumed with it
        checkpoints = tmp_path / "checkpoints" / "HalfCheetah-v5-hgail-seed0"
        benchmark_main([*argv, "--timesteps", "128", "--checkpoint-every", "128"])
        counted = statistics_count(checkpoints)
        benchmark_main([*argv, "--timesteps", "256", "--checkpoint-every", "128"])
        # 128 more steps and the resumed process's first reset, on top of the saved statistics (not from zero)
        assert statistics_count(checkpoints) == pytest.approx(counted + 129)
        model_path = tmp_path / "models" / "HalfCheetah-v5-hgail-seed0.zip"
        assert HierGAIL.load(model_path).num_timesteps == 256
        # The saved model keeps its statistics beside it, and the latent plot acts through them.
        loaded = HierGAIL.load(model_path, env=saved_statistics(model_path, "HalfCheetah-v5"))
        np.testing.assert_array_equal(loaded.get_vec_normalize_env().obs_rms.mean, load_counted(checkpoints).obs_rms.mean)
        plot_main([str(model_path), "--env", "HalfCheetah-v5", "--out", str(tmp_path / "latent.png")])
        episode = plot_latent(loaded, "HalfCheetah-v5", tmp_path / "latent.png")
        assert not episode["has_success"] and len(episode["reward"]) == 1000, "no goal: the plot gives the return"
    else:
        benchmark_main([*argv, "--timesteps", "256"])
    unit = json.loads((tmp_path / "runs" / f"HalfCheetah-v5-{method}-seed0.json").read_text())
    assert unit["timesteps"] == 256 and unit["length_mean"] == 1000


def load_counted(checkpoints) -> VecNormalize:
    return VecNormalize.load(str(checkpoints / "vecnormalize.pkl"), make_vec_env("HalfCheetah-v5"))


def statistics_count(checkpoints) -> float:
    return load_counted(checkpoints).obs_rms.count


def test_evaluation_gives_a_vecnormalize_model_the_observations_it_trained_on():
    env, _ = make_task("Hopper-v5", 0, method="ppo")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=32, n_epochs=1, seed=0).learn(128)
    statistics = model.get_vec_normalize_env()
    plain = gym.make("Hopper-v5")
    plain.reset(seed=7)  # as evaluate() seeds it; evaluate_policy resets it again, continuing that stream
    obs, _ = plain.reset()
    total, done = 0.0, False
    while not done:
        action, _ = model.predict(statistics.normalize_obs(obs), deterministic=True)
        obs, reward, terminated, truncated, _ = plain.step(action)
        total, done = total + reward, terminated or truncated
    assert evaluate(model, "Hopper-v5", 1, seed=7)["return_mean"] == pytest.approx(total, rel=1e-5)  # Monitor rounds


# The shipped primitive tasks and their experts' algorithms (docs/demos.md).
MUJOCO_TASKS = {"HalfCheetah-v5": "ppo", "Hopper-v5": "sac", "Walker2d-v5": "sac"}


@pytest.mark.parametrize("env_id, algo", MUJOCO_TASKS.items())
def test_the_shipped_mujoco_demonstrations_are_the_experts_raw_full_episodes(env_id, algo):
    trajectories = load(env_id)
    manifest = verify_manifest(bundled_demos_path(env_id), trajectories)
    assert len(trajectories) == manifest["recording"]["kept"] == 25
    assert all(len(t.acts) == 1000 for t in trajectories)  # the keep rule: each ran to the time limit
    # The env's per-step positions and reward terms are not kept: a few MB a task, not 20.
    assert all(info == {} for t in trajectories for info in t.infos)
    assert sum(f.stat().st_size for f in bundled_demos_path(env_id).iterdir()) < 4e6
    assert manifest["expert"]["algo"] == algo and manifest["expert"]["evaluation"]["n_episodes"] == 100
    assert manifest["expert"]["evaluation"]["success_rate"] is None  # no goal: the return is the outcome
    if algo == "ppo":  # rl-zoo trains its MuJoCo PPO under VecNormalize, its SAC without
        assert manifest["expert"]["vecnormalize_sha256"] == sha256_file(
            vec_normalize_path(bundled_demos_path(env_id).parent / manifest["expert"]["zip"])
        )
    for i, trajectory in zip(manifest["recording"]["kept_seeds"], trajectories, strict=True):  # raw, not normalised
        np.testing.assert_allclose(trajectory.obs[0], gym.make(env_id).reset(seed=i)[0], rtol=1e-6)


@pytest.mark.parametrize("env_id", MUJOCO_TASKS)
def test_the_shipped_mujoco_expert_acts_as_recorded_on_its_first_recorded_states(env_id):
    """The expert zip beside the demonstrations is the one that recorded them (its statistics too, where it has them)."""
    manifest = read_manifest(bundled_demos_path(env_id))
    model, _ = load_expert(bundled_demos_path(env_id).parent / manifest["expert"]["zip"], manifest["expert"]["algo"])
    expert, first = acting_expert(model, env_id), load(env_id)[0]
    # On the recorded states, not on a replay of the env, whose chaotic dynamics grow one machine's rounding
    # differences into another's over a few dozen steps.
    actions, _ = expert.predict(first.obs[:100], deterministic=True)
    np.testing.assert_allclose(actions, first.acts[:100], rtol=1e-4, atol=1e-5)


def test_a_mujoco_run_is_scored_by_its_return_against_the_experts(tmp_path):
    """HalfCheetah reports no success: the runs, the merge and the table give the return and its share of the expert's."""
    tiny = {"n_steps": 128, "batch_size": 64, "n_epochs": 1}
    common = ["--task", "HalfCheetah-v5", "--timesteps", "1024", "--eval-episodes", "1", "--out", str(tmp_path),
              "--hyperparams", json.dumps(tiny), "--seed", "0"]  # fmt: skip
    for method in ("hgail", "gail"):
        benchmark_main(["run", *common, "--method", method])
    unit = json.loads((tmp_path / "runs" / "HalfCheetah-v5-hgail-seed0.json").read_text())
    assert unit["success_rate"] is None
    assert any(r is not None for r in unit["curve"]["return_mean"]), "a training episode ended (at the time limit)"
    assert all(s is None for s in unit["curve"]["success_rate"])
    benchmark_main(["merge", "--task", "HalfCheetah-v5", "--out", str(tmp_path)])
    report = json.loads((tmp_path / "HalfCheetah-v5.json").read_text())
    expert = read_manifest(bundled_demos_path("HalfCheetah-v5"))["expert"]["evaluation"]
    assert report["expert"] == expert
    summary = report["summary"]["hgail"]
    assert summary["success_rate_mean"] is None
    assert summary["return_share_of_expert"] == pytest.approx(summary["return_mean"] / expert["mean_return"])
    report["file"] = "HalfCheetah-v5.json"
    row = next(r for r in rows([report]) if r["method"] == "HierGAIL")
    assert row["success per seed"] == "" and row["paper return"] == "5063.62 +- 76.39"
    assert row["return / expert"] == f"{summary['return_share_of_expert']:.2f}"
    assert (tmp_path / "HalfCheetah-v5-curves.png").is_file()
    # Each run keeps the expert it imitated: runs of different demonstrations are not measured against one expert.
    gail_path = tmp_path / "runs" / "HalfCheetah-v5-gail-seed0.json"
    gail = json.loads(gail_path.read_text())
    assert gail["expert"]["evaluation"] == expert
    gail["expert"]["files"] = {"data-00000-of-00001.arrow": "another set"}
    gail_path.write_text(json.dumps(gail))
    benchmark_main(["merge", "--task", "HalfCheetah-v5", "--out", str(tmp_path)])
    report = json.loads((tmp_path / "HalfCheetah-v5.json").read_text())
    assert "expert" not in report and "return_share_of_expert" not in report["summary"]["hgail"]


def test_the_cvae_baselines_refuse_an_entry_without_pre_training(tmp_path):
    argv = ["run", "--task", "Hopper-v5", "--method", "cvae_t2m", "--seed", "0", "--out", str(tmp_path)]
    with pytest.raises(ValueError, match="needs pretrain_epochs >= 1, got 0"):
        benchmark_main(argv)  # the MuJoCo entries train HierGAIL from scratch


def test_recorded_infos_keep_numbers_as_python_numbers():
    """jsonpickle stores a NumPy scalar as a pickled blob some 20 times its size; the recorder hands it numbers."""
    from sb3_hgail.demos.record import _for_task

    infos = np.array([{"x": np.float64(0.5), "ok": np.bool_(True), "n": np.int64(3), "TimeLimit.truncated": False}] * 2)
    trajectory = TrajectoryWithRew(obs=np.zeros((3, 17)), acts=np.zeros((2, 6)), infos=infos, terminal=True, rews=np.zeros(2))
    kept = _for_task(trajectory, None, (17,))
    assert kept.infos[0] == {"x": 0.5, "ok": True, "n": 3}  # the wrapper's key dropped
    assert [type(v) for v in kept.infos[0].values()] == [float, bool, int]
    assert _for_task(trajectory, None, (17,), keep_infos=False).infos[0] == {}
