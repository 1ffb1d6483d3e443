"""The benchmark's results writer, the latent plot and the config loader."""

import json

import numpy as np
import pytest

from sb3_hgail import HierGAIL
from sb3_hgail.benchmark import main as benchmark_main
from sb3_hgail.common.config import task_hyperparameters
from sb3_hgail.plot_latent import plot_latent

TINY = {
    "n_steps": 32,
    "batch_size": 32,
    "n_epochs": 1,
    "aux_net_arch": [8],
    "transition_steps": 1,
    "policy_kwargs": {"net_arch": [8]},
}


def test_config_has_every_toy_car_and_rejects_unknown_tasks():
    for task in ("MountainToyCar-v1", "MountainToyCarContinuous-v1"):
        hyperparameters = task_hyperparameters(task)
        assert hyperparameters["policy"] == "MlpPolicy" and isinstance(hyperparameters["policy_kwargs"], dict)
    with pytest.raises(ValueError, match="no hyperparameters for 'Nope-v0'"):
        task_hyperparameters("Nope-v0")


def test_benchmark_writes_results_with_provenance(tmp_path):
    overrides = {**TINY, "n_envs": 1}
    benchmark_main(
        ["--task", "MountainToyCar-v1", "--seeds", "1", "--timesteps", "64", "--ppo", "--eval-episodes", "2",
         "--workers", "1", "--out", str(tmp_path), "--hyperparams", json.dumps(overrides)]
    )  # fmt: skip
    report = json.loads((tmp_path / "MountainToyCar-v1.json").read_text())
    assert report["command"].startswith("python -m sb3_hgail.benchmark --task MountainToyCar-v1")
    assert report["timesteps"] == 64 and report["eval_episodes"] == 2
    assert {"python", "torch", "stable-baselines3", "gymnasium", "imitation", "sb3-hgail"} <= report["versions"].keys()
    assert {r["method"] for r in report["runs"]} == {"hgail", "ppo"}
    for run in report["runs"]:
        assert run["seed"] == 0 and 0.0 <= run["success_rate"] <= 1.0 and run["peak_memory_mb"] > 0
        assert run["return_mean"] == pytest.approx(-run["length_mean"]), "the env's own return, -1 a step"
    summary = report["summary"]
    assert summary["hgail_over_ppo_time_ratio"] == pytest.approx(
        summary["hgail"]["train_seconds_mean"] / summary["ppo"]["train_seconds_mean"]
    )


def test_latent_plot_records_an_episode(tmp_path, toy_car_demos):
    model = HierGAIL("MlpPolicy", "MountainToyCar-v1", demonstrations=toy_car_demos, seed=0, **TINY)
    episode = plot_latent(model, "MountainToyCar-v1", tmp_path / "latent.png")
    assert (tmp_path / "latent.png").stat().st_size > 10_000
    n = len(episode["latent"])
    assert episode["observation"].shape == (n, 1) and episode["action"].shape == (n, 1) and n == 400
    # The plotted latents are those predict() carried: replaying them gives the same actions.
    actions, _ = model.predict(np.concatenate([episode["observation"], episode["latent"]], axis=1), deterministic=True)
    np.testing.assert_array_equal(actions, episode["action"].ravel())


@pytest.mark.parametrize("method", ["bc", "gail", "cvae", "cvae_t2m", "ppo"])
def test_each_baseline_trains_and_acts(method):
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_hgail.baselines import train_method
    from sb3_hgail.benchmark import evaluate

    env = make_vec_env("MountainToyCar-v1", n_envs=1, seed=0)
    hyperparameters = {**TINY, "pretrain_epochs": 2, "bc_epochs": 1}
    if method in ("ppo", "gail", "bc"):
        hyperparameters = {"n_steps": 64, "batch_size": 32, "n_epochs": 1, "policy_kwargs": {"net_arch": [8]}, "bc_epochs": 1}
    model = train_method(method, "MountainToyCar-v1", env, seed=0, timesteps=128, hyperparameters=hyperparameters)
    result = evaluate(model, "MountainToyCar-v1", n_episodes=1, seed=0)
    assert result["episodes"] == 1 and result["return_mean"] == -result["length_mean"]


def test_cvae_acts_with_latents_drawn_afresh(toy_car_demos):
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_hgail.baselines import train_method

    env = make_vec_env("MountainToyCar-v1", n_envs=1, seed=0)
    model = train_method(
        "cvae", "MountainToyCar-v1", env, 0, 0, {**TINY, "pretrain_epochs": 1, "demonstrations": toy_car_demos}
    )
    obs = np.full((1000, 1), -0.5, dtype=np.float32)
    _, latents = model.predict(obs, state=np.full((1000, 1), 3.0, dtype=np.float32))
    assert abs(latents.mean()) < 0.15 and 0.85 < latents.std() < 1.15, "c_t ~ N(0, 1), whatever c_t-1 was"


def test_subtask_scores_on_known_latents():
    from sb3_hgail.common.subtasks import subtask_scores

    truth = np.array([0, 0, 1, 1, 1, 0], dtype=float)
    perfect = {"latent": (truth * 2 - 1).reshape(-1, 1), "pushing_right": truth}
    flipped = {"latent": (1 - 2 * truth).reshape(-1, 1), "pushing_right": truth}
    scores = subtask_scores([perfect, flipped])
    assert scores["true_switches_per_episode"] == 2.0
    assert scores["threshold_accuracy"] == 0.5 and scores["nmi"] < 1e-9, "opposite codings in two episodes separate nothing"
    scores = subtask_scores([perfect, perfect])
    assert scores["threshold_accuracy"] == 1.0 and scores["nmi"] == pytest.approx(1.0)
    assert scores["switches_per_episode"] == 2.0 and scores["latent_high_means_right"]
