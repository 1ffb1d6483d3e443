"""The benchmark's results writer, the latent plot and the config loader."""

import json
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest
import torch as th
from stable_baselines3 import PPO

from sb3_hgail import HierGAIL
from sb3_hgail.benchmark import best_and_median, learning_curve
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


def test_benchmark_reads_rl_zoo_s_linear_schedules():
    from sb3_hgail.benchmark import make_task

    _, hyperparameters = make_task("MountainToyCar-v1", 0, {"learning_rate": "lin_3e-4", "clip_range": 0.2})
    schedule = hyperparameters["learning_rate"]
    assert [schedule(p) for p in (1.0, 0.5, 0.0)] == pytest.approx([3e-4, 1.5e-4, 0.0])
    assert hyperparameters["clip_range"] == 0.2
    _, hyperparameters = make_task("MountainToyCar-v1", 0, {"mi_coef": "lin_0.1"})
    assert [hyperparameters["mi_coef"](p) for p in (1.0, 0.5, 0.0)] == pytest.approx([0.1, 0.05, 0.0])
    with pytest.raises(ValueError, match="learning_rate='lin_fast' is not a linear schedule"):
        make_task("MountainToyCar-v1", 0, {"learning_rate": "lin_fast"})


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
        assert len(run["curve"]["timesteps"]) == len(run["curve"]["return_mean"]) == 25
        # the process's CPU time while it trained: on one torch thread, within the wall-clock time (and timer slack)
        assert 0 < run["train_cpu_seconds"] <= run["train_seconds"] + 0.05
    summary = report["summary"]
    assert summary["hgail_over_ppo_time_ratio"] == pytest.approx(
        summary["hgail"]["train_seconds_mean"] / summary["ppo"]["train_seconds_mean"]
    )
    assert summary["hgail_over_ppo_cpu_time_ratio"] == pytest.approx(
        summary["hgail"]["train_cpu_seconds_mean"] / summary["ppo"]["train_cpu_seconds_mean"]
    )
    hgail = next(r for r in report["runs"] if r["method"] == "hgail")
    assert HierGAIL.load(hgail["model"]).num_timesteps == 64
    for figure in ("curves", "latent-best", "latent-median"):
        assert (tmp_path / f"MountainToyCar-v1-{figure}.png").stat().st_size > 10_000


def test_learning_curve_averages_the_monitored_episodes_of_each_span(tmp_path):
    from stable_baselines3.common.monitor import ResultsWriter

    writers = [ResultsWriter(str(tmp_path / str(i)), {"t_start": 0.0}, extra_keys=("is_success",)) for i in range(2)]
    # Two envs, episodes in order of wall time: they end at total env steps 100 and 300 (span 1 of 4), 400 (span 2)
    # and 700 (span 3); none ends in span 4.
    for writer, r, t, success in [(0, -100, 1, 1), (1, -200, 2, 0), (0, -100, 3, 1), (1, -300, 4, 1)]:
        writers[writer].write_row({"r": r, "l": -r, "t": t, "is_success": success})
    curve = learning_curve(str(tmp_path), timesteps=1200, n_points=4)
    assert curve["timesteps"] == [300, 600, 900, 1200]
    assert curve["return_mean"] == [-150.0, -100.0, -300.0, None]
    assert curve["success_rate"] == [0.5, 1.0, 1.0, None]


def test_learning_curve_stitches_the_parts_of_a_resumed_run_and_drops_replayed_episodes(tmp_path):
    from stable_baselines3.common.monitor import ResultsWriter

    # The first process checkpointed at 200 steps and was killed after an episode ending at 300; the second resumed.
    first = ResultsWriter(str(tmp_path / "monitor-0" / "0"), {"t_start": 0.0}, extra_keys=("is_success",))
    for r, t, success in [(-100, 1, 0), (-100, 2, 1), (-100, 3, 1)]:
        first.write_row({"r": r, "l": -r, "t": t, "is_success": success})
    second = ResultsWriter(str(tmp_path / "monitor-1" / "0"), {"t_start": 0.0}, extra_keys=("is_success",))
    for r, t, success in [(-150, 1, 0), (-250, 2, 1)]:
        second.write_row({"r": r, "l": -r, "t": t, "is_success": success})
    parts = [
        {"monitor_dir": "monitor-0", "from_timesteps": 0, "until_timesteps": 200},
        {"monitor_dir": "monitor-1", "from_timesteps": 200, "until_timesteps": 600},
    ]
    curve = learning_curve(str(tmp_path), timesteps=600, n_points=3, parts=parts)
    # Episodes end at 100, 200 (kept), 300 (replayed after the checkpoint: dropped), then 200 + 150 and 200 + 400.
    assert curve["return_mean"] == [-100.0, -150.0, -250.0]
    assert curve["success_rate"] == [0.5, 0.0, 1.0]


def test_best_and_median_rank_by_success_then_return():
    runs = [{"method": "hgail", "seed": s, "success_rate": x, "return_mean": r} for s, x, r in
            [(0, 1.0, -110), (1, 0.5, -90), (2, 1.0, -100), (3, 0.0, -400)]]  # fmt: skip
    picked = best_and_median([*runs, {"method": "ppo", "seed": 9, "success_rate": 1.0, "return_mean": 0}])
    assert picked["best"]["seed"] == 2 and picked["median"]["seed"] == 1


def test_latent_plot_records_an_episode(tmp_path, toy_car_demos):
    model = HierGAIL("MlpPolicy", "MountainToyCar-v1", demonstrations=toy_car_demos, seed=0, **TINY)
    episode = plot_latent(model, "MountainToyCar-v1", tmp_path / "latent.png")
    assert (tmp_path / "latent.png").stat().st_size > 10_000
    n = len(episode["latent"])
    assert episode["observation"].shape == (n, 1) and episode["action"].shape == (n, 1) and n == 400
    # The plotted latents are those predict() carried: the policy, acting on (s_t, c_t), gives the same actions.
    observations = np.concatenate([episode["observation"], episode["latent"]], axis=1)
    actions, _ = model.policy.predict(observations, deterministic=True)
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
    assert "action_threshold_accuracy" not in scores, "no actions, no score of the push"
    leading = {**perfect, "action": np.array([-1, 1, 1, 1, -1, -1], dtype=float)}  # the push reverses a step early
    assert subtask_scores([leading])["action_threshold_accuracy"] == pytest.approx(4 / 6)
    assert subtask_scores([leading])["threshold_accuracy"] == 1.0


def test_push_scores_of_the_shipped_demonstrations(tmp_path):
    """The continuous car's expert pushes with the hidden velocity on most steps; a task without the toy cars'
    sub-task is refused by name."""
    from sb3_hgail.push_scores import main, push_scores

    score = push_scores("demos/MountainToyCarContinuous-v1")
    assert 0.9 < score["action_threshold_accuracy"] < 1.0 and score["steps"] == 5926
    main(["demos/MountainToyCarContinuous-v1", "--out", str(tmp_path / "scores.json")])
    assert json.loads((tmp_path / "scores.json").read_text())["demos/MountainToyCarContinuous-v1"] == score
    with pytest.raises(ValueError, match="Hopper-v5: its steps' infos have no 'pushing_right'"):
        push_scores("demos/Hopper-v5")


def test_log_means_average_each_seed_from_a_step_on(tmp_path):
    """Each key's mean over the iterations logged from --from on, per seed and over the seeds, skipping the nulls of
    a value not logged at an iteration and the seeds that never logged a key, and runs without a log; a start past
    every iteration, a seed twice, no log at all or a file without runs is refused, naming it."""
    from sb3_hgail.log_means import log_means, main

    runs = [
        {"seed": 0, "method": "hgail", "training_log": {"timesteps": [1, 2, 3], "train/beta": [9.0, 1.0, 2.0]}},
        {"seed": 1, "method": "hgail", "training_log": {"timesteps": [1, 2, 3], "train/beta": [9.0, None, 4.0]}},
        {"seed": 2, "method": "hgail", "training_log": {"timesteps": [1, 2], "train/beta": [None, None]}},
        {"seed": 3, "method": "hgail"},
    ]
    means = log_means(runs, start=2)
    assert means["per_seed"] == {0: {"train/beta": 1.5}, 1: {"train/beta": 4.0}, 2: {}}
    assert means["mean"] == {"train/beta": 2.75} and means["seeds"] == [0, 1, 2]
    assert log_means(runs)["per_seed"][0]["train/beta"] == 4.0
    with pytest.raises(ValueError, match="seed 2: no iteration logged at 3 steps or later"):
        log_means(runs, start=3)
    with pytest.raises(ValueError, match="seed 0 appears twice"):
        log_means([runs[0], runs[0]])
    with pytest.raises(ValueError, match="no run has a training_log"):
        log_means([{"seed": 0, "method": "ppo"}])
    results = tmp_path / "results.json"
    results.write_text(json.dumps({"runs": [*runs, {"seed": 0, "method": "ppo"}]}))
    main([str(results), "--from", "2", "--out", str(tmp_path / "means.json")])
    assert json.loads((tmp_path / "means.json").read_text())[str(results)]["mean"] == {"train/beta": 2.75}
    with pytest.raises(ValueError, match=r"results\.json: seed 0: no iteration logged at 9 steps"):
        main([str(results), "--from", "9"])
    (tmp_path / "single.json").write_text(json.dumps(runs[0]))
    with pytest.raises(ValueError, match=r"single\.json: no 'runs'"):
        main([str(tmp_path / "single.json")])


def test_start_positions_of_the_discrete_experts(tmp_path):
    """The weak set's DQN fails from the lowest starts, the shipped one and the weak-ppo set's PPO from none; a HierGAIL
    zip acts on the position-only task; a task other than a toy car is refused by name."""
    from sb3_hgail import HierGAIL
    from sb3_hgail.start_positions import main, start_positions

    weak = start_positions("demos/weak/experts/MountainToyCarFullState-v1-dqn.zip", "MountainToyCar-v1", points=5)
    assert weak == {"env": "MountainToyCarFullState-v1", "success_rate": 0.8, "failed_starts": [-0.6], "starts": 5}
    shipped = start_positions("demos/experts/MountainToyCarFullState-v1-dqn.zip", "MountainToyCar-v1", points=5)
    assert shipped["success_rate"] == 1.0 and shipped["failed_starts"] == []
    ppo = start_positions("demos/weak-ppo/experts/MountainToyCarFullState-v1-ppo.zip", "MountainToyCar-v1", points=41)
    assert ppo["success_rate"] == 1.0 and ppo["failed_starts"] == [], "under its VecNormalize statistics"
    HierGAIL("MlpPolicy", "MountainToyCar-v1", **TINY).save(tmp_path / "untrained.zip")
    main([str(tmp_path / "untrained.zip"), "--env", "MountainToyCar-v1", "--points", "2", "--out", str(tmp_path / "s.json")])
    untrained = json.loads((tmp_path / "s.json").read_text())[str(tmp_path / "untrained.zip")]
    assert untrained["env"] == "MountainToyCar-v1" and untrained["starts"] == 2, "a HierGAIL zip acts on the task"
    with pytest.raises(ValueError, match="--env 'Hopper-v5' is not a toy car"):
        start_positions("demos/experts/MountainToyCarFullState-v1-dqn.zip", "Hopper-v5")


def test_single_runs_write_their_own_files_and_merge_into_the_grid_results(tmp_path):
    overrides = json.dumps({**TINY, "n_envs": 1})
    common = ["--task", "MountainToyCar-v1", "--timesteps", "64", "--eval-episodes", "2", "--out", str(tmp_path)]
    for method in ("hgail", "ppo"):
        benchmark_main(["run", *common, "--method", method, "--seed", "0", "--hyperparams", overrides])
    unit = json.loads((tmp_path / "runs" / "MountainToyCar-v1-hgail-seed0.json").read_text())
    assert unit["command"].startswith("python -m sb3_hgail.benchmark run --task MountainToyCar-v1")
    assert unit["method"] == "hgail" and unit["timesteps"] == 64 and "sb3-hgail" in unit["versions"]
    # Each training iteration's D, Q, T and beta, to read beside the learning curve.
    log = unit["training_log"]
    assert log["timesteps"][-1] == 64 and np.all(np.diff(log["timesteps"]) > 0)
    assert {"train/beta", "train/disc_acc_expert", "train/transition_kl"} <= set(log)
    assert all(len(values) == len(log["timesteps"]) for values in log.values())
    benchmark_main(["merge", "--task", "MountainToyCar-v1", "--out", str(tmp_path)])
    report = json.loads((tmp_path / "MountainToyCar-v1.json").read_text())
    assert {r["method"] for r in report["runs"]} == {"hgail", "ppo"} and "hgail_over_ppo_time_ratio" in report["summary"]
    assert len(report["run_commands"]) == 2 and report["summary"]["hgail"]["seeds"] == [0]
    # A run of another budget is refused, not averaged in.
    other = {**unit, "timesteps": 128, "seed": 1}
    (tmp_path / "runs" / "MountainToyCar-v1-hgail-seed1.json").write_text(json.dumps(other))
    with pytest.raises(ValueError, match="not the task, budget or evaluation"):
        benchmark_main(["merge", "--task", "MountainToyCar-v1", "--out", str(tmp_path)])


@pytest.mark.parametrize("task", ["MountainToyCar-v1", "MountainToyCarContinuous-v1"])
def test_the_committed_grid_runs_merge_into_the_committed_table(task, tmp_path):
    """The per-run path gives back the table the grid command wrote: its runs as unit files, merged."""
    from sb3_hgail.benchmark import unit_path
    from sb3_hgail.results_table import rows

    committed = json.loads((Path(__file__).parents[1] / "results" / f"{task}.json").read_text())
    for r in committed["runs"]:
        unit = {**r, "command": committed["command"], "versions": committed["versions"]}
        unit_path(tmp_path, task, "", r["method"], r["seed"]).parent.mkdir(exist_ok=True)
        unit_path(tmp_path, task, "", r["method"], r["seed"]).write_text(json.dumps(unit))
    benchmark_main(["merge", "--task", task, "--out", str(tmp_path)])
    merged = json.loads((tmp_path / f"{task}.json").read_text())
    assert merged["summary"] == committed["summary"]
    # A grid written since the runs carried their own versions keeps them per run; older files keep one for all.
    without_versions = lambda runs: [{k: v for k, v in r.items() if k != "versions"} for r in runs]  # noqa: E731
    assert without_versions(merged["runs"]) == without_versions(committed["runs"])
    merged["file"] = committed["file"] = f"{task}.json"
    assert rows([merged]) == rows([committed])


def test_phase_scores_match_clusters_to_phases():
    from sb3_hgail.common.subtasks import phase_scores

    phases = np.array([0, 0, 1, 1, 2, 2, 3, 3, 3], dtype=float)
    codes = np.array([[0, 0], [5, 5], [-5, 5], [5, -5]], dtype=float)
    perfect = {"latent": codes[phases.astype(int)], "phase": phases}
    scores = phase_scores([perfect, perfect], 4)
    assert scores["cluster_accuracy"] == 1.0 and scores["nmi"] == pytest.approx(1.0)
    assert scores["switches_per_episode"] == scores["true_switches_per_episode"] == 3.0
    cycling = {"latent": codes[np.arange(9) % 4], "phase": phases}  # four codes, unrelated to the phases
    scores = phase_scores([cycling], 4)
    assert scores["cluster_accuracy"] == pytest.approx(4 / 9) and scores["switches_per_episode"] == 8.0


def test_a_run_resumed_from_a_checkpoint_without_cpu_time_records_none(tmp_path):
    """A progress.json written before the CPU time was kept: the run's CPU time is unknown, not its second part's."""
    from sb3_hgail.benchmark import train_with_checkpoints

    overrides = {**TINY, "n_envs": 1}
    folder = tmp_path / "checkpoints" / "MountainToyCar-v1-ppo-seed0"
    train_with_checkpoints("ppo", "MountainToyCar-v1", 0, 64, overrides, folder, every=64)
    progress = json.loads((folder / "progress.json").read_text())
    del progress["train_cpu_seconds"]
    (folder / "progress.json").write_text(json.dumps(progress))
    *_, progress = train_with_checkpoints("ppo", "MountainToyCar-v1", 0, 128, overrides, folder, every=64)
    assert progress["timesteps"] == 128 and progress["train_cpu_seconds"] is None


@pytest.mark.parametrize("method", ["hgail", "ppo", "gail"])
def test_a_checkpointed_run_resumes_where_the_last_process_stopped(method, tmp_path):
    from sb3_hgail.benchmark import train_with_checkpoints

    overrides = {**TINY, "n_envs": 1}
    folder = tmp_path / "checkpoints" / f"MountainToyCar-v1-{method}-seed0"
    # A first process that stops (or is stopped) after 64 of the 128 steps, at its checkpoint.
    *_, progress = train_with_checkpoints(method, "MountainToyCar-v1", 0, 64, overrides, folder, every=64)
    assert progress["timesteps"] == 64 and (folder / "model.zip").is_file()
    common = ["--task", "MountainToyCar-v1", "--timesteps", "128", "--eval-episodes", "2", "--out", str(tmp_path)]
    argv = ["run", *common, "--method", method, "--seed", "0", "--hyperparams", json.dumps(overrides)]
    benchmark_main([*argv, "--checkpoint-every", "64"])
    progress = json.loads((folder / "progress.json").read_text())
    assert progress["timesteps"] == 128
    assert [(p["from_timesteps"], p["until_timesteps"]) for p in progress["parts"]] == [(0, 64), (64, 128)]
    unit = json.loads((tmp_path / "runs" / f"MountainToyCar-v1-{method}-seed0.json").read_text())
    assert unit["timesteps"] == 128 and unit["train_seconds"] == pytest.approx(progress["train_seconds"])
    assert 0 < unit["train_cpu_seconds"] == pytest.approx(progress["train_cpu_seconds"])  # both processes' CPU time
    if method != "gail":  # imitation's GAIL logs to its own files
        steps = unit["training_log"]["timesteps"]
        assert steps[-1] == 128 and min(steps) <= 64 < max(steps) and np.all(np.diff(steps) > 0), "both, in order"
    assert (HierGAIL if method == "hgail" else PPO).load(folder / "model.zip").num_timesteps == 128
    if method == "hgail":  # read again from their source on resume, not copied into every checkpoint
        with zipfile.ZipFile(folder / "model.zip") as saved:
            assert "expert" not in json.loads(saved.read("data"))


def test_a_gail_run_saves_and_loads_its_learner_and_discriminator_whole(tmp_path):
    from sb3_hgail.baselines import GAILRun
    from sb3_hgail.benchmark import make_task

    def build():
        env, hyperparameters = make_task("MountainToyCar-v1", 0, {**TINY, "n_envs": 1}, None, "gail")
        return GAILRun("MountainToyCar-v1", env, 0, dict(hyperparameters))

    trained = build().learn(64)
    trained.save(tmp_path / "model.zip")
    fresh, loaded = build(), build().load(tmp_path / "model.zip")
    assert loaded.num_timesteps == 64 and fresh.num_timesteps == 0
    for name, value in trained.reward_net.state_dict().items():
        assert th.equal(loaded.reward_net.state_dict()[name], value), name
    assert any(not th.equal(fresh.reward_net.state_dict()[k], v) for k, v in trained.reward_net.state_dict().items())
    for name, value in trained.learner.policy.state_dict().items():
        assert th.equal(loaded.learner.policy.state_dict()[name], value), name
    assert loaded.trainer._disc_opt.state_dict()["state"], "D's optimiser comes back with its moments"
    loaded.learn(64)
    assert loaded.num_timesteps == 128


def test_a_checkpointed_gail_run_stops_at_its_last_whole_round(tmp_path):
    """GAIL moves in rounds of n_steps * n_envs (32 here): 80 steps in chunks of 48 are two rounds, as one call runs."""
    from sb3_hgail.benchmark import train_with_checkpoints

    folder = tmp_path / "gail"
    *_, progress = train_with_checkpoints("gail", "MountainToyCar-v1", 0, 80, {**TINY, "n_envs": 1}, folder, every=48)
    assert progress["timesteps"] == 64
    assert [(p["from_timesteps"], p["until_timesteps"]) for p in progress["parts"]] == [(0, 64)]


def test_diagnose_reports_d_q_and_t_of_a_trained_model(toy_car_demos, capsys, tmp_path):
    from test_hgail import tiny_model

    import sb3_hgail.plot_latent
    from sb3_hgail.diagnose import diagnose
    from sb3_hgail.diagnose import main as diagnose_main

    model = tiny_model(demos=toy_car_demos).learn(128)
    episode, acted = sb3_hgail.plot_latent.latent_episode, []

    def recording_episode(*args, **kwargs):
        acted.append({k: v for k, v in kwargs.items() if k.startswith("deterministic")})
        return episode(*args, **kwargs)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(sb3_hgail.plot_latent, "latent_episode", recording_episode)
        report = diagnose(model, "MountainToyCar-v1", n_episodes=1)
    # As evaluated, as in training, and with the latents drawn but the policy's mode.
    assert acted == [{}, {"deterministic": False}, {"deterministic": True, "deterministic_latent": False}]
    assert report["episodes"] == 1 and report["beta"] == model.beta
    assert report["information_limit"] == model.kl_limit * model.latent_dim
    assert np.isfinite(report["transition_gain"])
    for key in ("disc_expert_probability_on_demonstrations", "disc_expert_probability_on_agent"):
        assert 0.0 <= report[key] <= 1.0
    assert np.isfinite([report["transition_kl"], report["transition_nll_of_labels"]]).all()
    assert {report["success_rate_as_in_training"], report["success_rate_latents_drawn"]} <= {0.0, 1.0}
    model.save(tmp_path / "model.zip")
    out = tmp_path / "diagnosis" / "model.json"
    diagnose_main([str(tmp_path / "model.zip"), "--env", "MountainToyCar-v1", "--episodes", "1", "--out", str(out)])
    assert json.loads(capsys.readouterr().out)["beta"] == pytest.approx(model.beta)
    assert json.loads(out.read_text())["beta"] == pytest.approx(model.beta)


def test_transition_gain_is_how_much_of_the_previous_latent_t_carries_over(toy_car_demos):
    from test_hgail import tiny_model
    from torch import nn
    from torch.distributions import Independent, Normal

    from sb3_hgail.diagnose import transition_gain

    class LinearTransition(nn.Module):
        """mean = gains * c_{t-1} + a term in s_t and across dimensions that the gain must not count."""

        def __init__(self, gains):
            super().__init__()
            self.gains = th.tensor(gains)

        def forward(self, previous, states):
            others = previous.sum(dim=-1, keepdim=True) - previous  # each row, the other dimensions
            mean = self.gains * previous + states.sum(dim=-1, keepdim=True) + others**2
            return Independent(Normal(mean, th.ones_like(mean)), 1)

    for gains, expected in (([1.0], 1.0), ([0.5, 0.0], 0.25), ([0.2, 1.0], 0.6)):
        model = tiny_model(demos=toy_car_demos, latent_dim=len(gains))
        model.transition = LinearTransition(gains)
        assert transition_gain(model) == pytest.approx(expected, abs=1e-6)


def test_mean_chain_agreement_runs_t_on_its_own_means_from_each_episode_s_start(toy_car_demos):
    from test_contract import ActionLabels
    from test_hgail import tiny_model
    from torch import nn
    from torch.distributions import Independent, Normal

    from sb3_hgail.diagnose import mean_chain_agreement

    class Flip(nn.Module):
        """mean = 1 - c_{t-1}: from c_{-1} = 0 the chain reads 1, 0, 1, 0, ... from each episode's start."""

        def forward(self, previous, states):
            return Independent(Normal(1 - previous, th.ones_like(previous)), 1)

    model = tiny_model(demos=toy_car_demos)
    model.posterior = ActionLabels()  # +1 on a push right, -1 otherwise
    model.transition = Flip()
    starts = model.expert.episode_starts
    steps_in = np.concatenate([np.arange(n) for n in np.diff(np.append(np.flatnonzero(starts), len(starts)))])
    pushes_right = model.expert.actions == 2
    assert 0 < pushes_right.mean() < 1 and (np.diff(np.flatnonzero(starts)) % 2 == 1).any()
    assert mean_chain_agreement(model) == pytest.approx(np.mean((steps_in % 2 == 0) & pushes_right))


def test_success_stability_finds_the_first_full_window_at_0_95_and_the_lowest_after():
    from sb3_hgail.benchmark import success_stability

    steps = np.arange(1, 201) * 1_000.0  # an episode ends every 1,000 steps: 20 to a 20k window
    success = np.ones(200)
    success[:30] = 0  # learning: the first window at 0.95 ends at episode 49 (one failure, episode 30, left in it)
    success[120:126] = 0  # a dip: six failures in 20 episodes
    stability = success_stability(steps, success)
    assert stability["first_reached_at"] == 49_000
    assert stability["lowest_after"] == pytest.approx(14 / 20)
    # Shuffled episodes (several Monitor files) give the same; one that never learns has no first window.
    order = np.random.default_rng(0).permutation(200)
    assert success_stability(steps[order], success[order]) == stability
    assert success_stability(steps, np.zeros(200))["first_reached_at"] is None


def test_the_table_leaves_success_empty_where_the_task_reports_none():
    from sb3_hgail.results_table import _per_seed

    assert _per_seed([None, None, None]) == ""
    assert _per_seed([1.0, 0.5]) == "1.00 / 0.50"


def test_results_and_manifests_name_the_commit_of_the_code_that_made_them(tmp_path):
    import subprocess

    from sb3_hgail.demos.manifest import package_versions
    from sb3_hgail.paths import CHECKOUT_DIR

    head = subprocess.run(["git", "-C", str(CHECKOUT_DIR), "rev-parse", "HEAD"], capture_output=True, text=True)
    if head.returncode != 0:
        pytest.skip("not run from a git checkout")
    assert package_versions()["sb3-hgail-commit"].removesuffix("+dirty") == head.stdout.strip()


def test_the_commit_is_marked_dirty_when_the_code_or_the_zoo_config_differs_from_it(tmp_path, monkeypatch):
    import subprocess

    from sb3_hgail.demos import manifest

    for name in ("GIT_DIR", "GIT_WORK_TREE", "GIT_INDEX_FILE"):  # as under a git hook: they would point at this repo
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("GIT_CONFIG_GLOBAL", os.devnull)  # no signing or hooks from the user's config
    for folder in ("sb3_hgail", "zoo_configs", "docs"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "file.txt").write_text("as committed")
    git = ["git", "-C", str(tmp_path), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "."], check=True)
    subprocess.run([*git, "commit", "-qm", "c"], check=True)
    monkeypatch.setattr(manifest, "CHECKOUT_DIR", tmp_path)
    assert not manifest.source_commit().endswith("+dirty")
    (tmp_path / "docs" / "file.txt").write_text("edited")  # text only: what is trained stays the commit's
    assert not manifest.source_commit().endswith("+dirty")
    for folder in ("zoo_configs", "sb3_hgail"):
        (tmp_path / folder / "file.txt").write_text("edited")
        assert manifest.source_commit().endswith("+dirty"), folder
        subprocess.run([*git, "checkout", "-q", "--", folder], check=True)


@pytest.mark.parametrize("pretrain_epochs", [1, 0])
def test_cost_profile_times_each_part_of_hiergail_once_a_call(pretrain_epochs, tmp_path, capsys):
    from sb3_hgail.cost import main as cost_main

    unwrapped, threads = dict(vars(HierGAIL)), th.get_num_threads()
    overrides = {**TINY, "n_envs": 2, "n_steps": 16, "batch_size": 16, "pretrain_epochs": pretrain_epochs}
    overrides["pretrain_transition_steps"] = 3
    cost_main(
        ["--task", "MountainToyCar-v1", "--timesteps", "64", "--out", str(tmp_path), "--hyperparams", json.dumps(overrides)]
    )
    report = json.loads((tmp_path / "MountainToyCar-v1.json").read_text())
    assert (
        report["command"].startswith("python -m sb3_hgail.cost --task MountainToyCar-v1") and "sb3-hgail" in report["versions"]
    )
    hgail, ppo = report["runs"]
    parts = hgail["parts"]
    for part in ("rollouts", "rollouts/D update", "rollouts/Q update", "rollouts/learned reward", "updates", "updates/T"):
        assert parts[part]["calls"] == 64 // (2 * 16), part  # once an iteration
    if pretrain_epochs:
        assert parts["pre-training"]["calls"] == 1
        assert parts["pre-training/T"]["calls"] == 3, "pre-training's rounds of transition_steps=1, apart from training's"
    else:
        assert "pre-training" not in parts and "pre-training/T" not in parts
    steps = parts["rollouts/env steps"]
    assert steps["calls"] == parts["rollouts/env steps/bare VecEnv"]["calls"] == 64 // 2
    assert parts["rollouts/env steps/T's draws"]["calls"] >= steps["calls"] + 1, "a draw at every step and at the reset"
    for child, parent in [("rollouts/env steps/bare VecEnv", "rollouts/env steps"), ("updates/T", "updates")]:
        assert parts[child]["seconds"] < parts[parent]["seconds"], child
    assert set(ppo["parts"]) == {"rollouts", "updates"}
    assert report["hgail_over_ppo_time_ratio"] == pytest.approx(hgail["train_seconds"] / ppo["train_seconds"])
    assert dict(vars(HierGAIL)) == unwrapped, "the wrapping stays on the profiled model"
    assert th.get_num_threads() == threads
    assert "HierGAIL / PPO" in capsys.readouterr().out
