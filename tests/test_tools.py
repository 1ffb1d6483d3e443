"""The benchmark's results writer, the latent plot and the config loader."""

import json

import numpy as np
import pytest

from sb3_hgail import HierGAIL
from sb3_hgail.benchmark import main as benchmark_main
from sb3_hgail.benchmark import task_hyperparameters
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
    assert {"torch", "stable_baselines3", "gymnasium", "imitation", "sb3_hgail"} <= report["versions"].keys()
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
