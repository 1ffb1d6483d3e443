"""HierGAIL in rl-zoo3: the yaml config, the registration, the train/enjoy/optimize commands and the tensorboard logs."""

import argparse
import inspect
from pathlib import Path

import numpy as np
import optuna
import pytest
import rl_zoo3
import rl_zoo3.enjoy
import rl_zoo3.exp_manager
import rl_zoo3.hyperparams_opt
import rl_zoo3.train
import yaml
from stable_baselines3 import PPO
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator
from tensorboard.plugins.hparams import plugin_data_pb2

from sb3_hgail import HierGAIL
from sb3_hgail.callbacks import HParamCallback, LatentImageCallback
from sb3_hgail.demos import BUNDLED_ENV_IDS
from sb3_hgail.enjoy import main as enjoy
from sb3_hgail.train import main as train
from sb3_hgail.zoo import (
    DEFAULT_CONFIG,
    LatentExperimentManager,
    enjoy_argv,
    register,
    sample_hgail_params,
    train_argv,
)

TASKS = (
    "MountainToyCar-v1",
    "MountainToyCarContinuous-v1",
    "FetchPickAndPlaceFlat-v1",
    "HalfCheetah-v5",
    "Walker2d-v5",
    "Hopper-v5",
)
TOY_CARS = TASKS[:2]
# The toy-car values the benchmark measured; the config may add keys beside them, never change these.
MEASURED_TOY_CAR = {
    "n_timesteps": 1e6,
    "policy": "MlpPolicy",
    "n_envs": 8,
    "n_steps": 256,
    "batch_size": 256,
    "n_epochs": 10,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "ent_coef": 0.0,
    "latent_dim": 1,
    "mi_coef": 0.1,
    "kl_limit": 2.0,
    "transition_steps": 5,
    "pretrain_epochs": 50,
    "pretrain_kl_coef": 0.1,
    "policy_kwargs": "dict(net_arch=[64, 64])",
}
ZOO_KEYS = {"n_timesteps", "policy", "n_envs", "normalize", "env_wrapper", "callback", "policy_kwargs"}
# A run small enough for a test: 2 envs x 64 steps a rollout, two CVAE epochs.
TINY_PARAMS = ["-params", "n_steps:64", "n_envs:2", "batch_size:64", "pretrain_epochs:2", "pretrain_transition_steps:10"]
CONSTRUCTOR_ARGS = set(inspect.signature(HierGAIL.__init__).parameters) | set(inspect.signature(PPO.__init__).parameters)


def config_entries() -> dict:
    return yaml.safe_load(DEFAULT_CONFIG.read_text())


def events(folder: Path) -> EventAccumulator:
    (event_file,) = folder.rglob("events.out.tfevents.*")
    accumulator = EventAccumulator(str(event_file), size_guidance={"images": 0, "scalars": 0})
    accumulator.Reload()
    return accumulator


def logged_hparams(accumulator: EventAccumulator) -> dict:
    content = accumulator.PluginTagToContent("hparams")["_hparams_/session_start_info"]
    hparams = plugin_data_pb2.HParamsPluginData.FromString(content).session_start_info.hparams
    return {name: getattr(value, value.WhichOneof("kind")) for name, value in hparams.items()}


def experiment_manager(task: str, log_folder: Path) -> LatentExperimentManager:
    register()
    return LatentExperimentManager(
        argparse.Namespace(), "hgail", task, str(log_folder), eval_freq=-1, seed=0, verbose=0, config=str(DEFAULT_CONFIG)
    )


# The yaml config.


def test_config_has_every_task_in_rl_zoo_format():
    entries = config_entries()
    assert set(TASKS) <= set(entries)
    for task in TASKS:
        entry = entries[task]
        assert ZOO_KEYS <= set(entry), f"{task} lacks {ZOO_KEYS - set(entry)}"
        assert isinstance(entry["policy_kwargs"], str), "rl-zoo evaluates policy_kwargs from a string"
        assert set(entry) - ZOO_KEYS <= CONSTRUCTOR_ARGS, f"{task}: {set(entry) - ZOO_KEYS - CONSTRUCTOR_ARGS}"
        callbacks = [next(iter(c)) if isinstance(c, dict) else c for c in entry["callback"]]
        assert callbacks == ["sb3_hgail.callbacks.LatentImageCallback", "sb3_hgail.callbacks.HParamCallback"]
    assert entries["FetchPickAndPlaceFlat-v1"]["latent_dim"] == 4, "the paper's latent size for Fetch"


def test_toy_car_entries_keep_the_measured_values():
    # The continuous car's own measured values: its dual step, then its setting on lean T (10 seeds per
    # demonstration set at 300k, 10 on the shipped set at 1M); the discrete car's setting with the spread of
    # temperatures, on lean T too, at the 300k steps it holds at (10 seeds on each of its three demonstration sets;
    # docs/benchmarks.md, "Reliability").
    setting = {"initial_latent": "zero", "label_tau": 0.05, "transition_horizon": 8}
    lean_t = {"transition_steps": 2, "transition_batch_size": 1024, "pretrain_transition_steps": 300}
    spread = {"label_tau": 0.03, "transition_horizon": 4, "pretrain_transition_horizon": 16, "beta_lr": 0.1}
    own = {
        "MountainToyCar-v1": {**spread, "latent_temperature": [0.5, 0.1], **lean_t, "n_timesteps": 3e5},
        "MountainToyCarContinuous-v1": {"beta_lr": 0.1, **setting, **lean_t},
    }
    for task in TOY_CARS:
        entry = config_entries()[task]
        measured = {**MEASURED_TOY_CAR, **own[task]}
        assert {key: entry.get(key) for key in measured} == measured
        added = {key: value for key, value in entry.items() if key not in measured}
        assert set(added) == {"normalize", "env_wrapper", "demonstrations", "callback"}
        assert added["normalize"] is False and added["env_wrapper"] is None and added["demonstrations"] is None


def test_the_mujoco_entries_take_the_bundled_demonstrations_and_the_docs_say_which_ship():
    docs = (DEFAULT_CONFIG.parent.parent / "docs" / "zoo.md").read_text()
    for task in TASKS[3:]:
        assert config_entries()[task]["demonstrations"] is None
        shipped = task in BUNDLED_ENV_IDS
        row = next(line for line in docs.splitlines() if line.startswith(f"| `{task}` |"))
        assert ("bundled" in row) == shipped and ("none ship yet" in row) == (not shipped), row


def test_the_zoo_reads_an_annealed_mi_coef_as_its_learning_rate_schedules():
    hyperparams = LatentExperimentManager._preprocess_schedules({"mi_coef": "lin_0.1", "learning_rate": "lin_3e-4"})
    assert [hyperparams["mi_coef"](p) for p in (1.0, 0.5, 0.0)] == pytest.approx([0.1, 0.05, 0.0])
    assert hyperparams["learning_rate"](0.5) == pytest.approx(1.5e-4)
    assert LatentExperimentManager._preprocess_schedules({"mi_coef": 0.1})["mi_coef"] == 0.1


@pytest.mark.parametrize("task", TOY_CARS)
def test_rl_zoo_builds_hgail_from_the_toy_car_entries(tmp_path, task):
    model, saved = experiment_manager(task, tmp_path).setup_experiment()
    assert isinstance(model, HierGAIL) and model.n_envs == 8 and model.n_steps == 256 and model.latent_dim == 1
    assert model.policy_kwargs == {"net_arch": [64, 64]} and model.mi_coef == 0.1 and model.pretrain_epochs == 50
    assert saved["n_timesteps"] == {"MountainToyCar-v1": 3e5, "MountainToyCarContinuous-v1": 1e6}[task]
    model.env.close()


@pytest.mark.parametrize("task", TASKS[3:])
def test_rl_zoo_reads_the_mujoco_entries_and_asks_for_missing_demonstrations(tmp_path, monkeypatch, task):
    monkeypatch.chdir(tmp_path)
    manager = experiment_manager(task, tmp_path)
    if task in BUNDLED_ENV_IDS:
        model, _ = manager.setup_experiment()
        assert isinstance(model, HierGAIL) and model.get_vec_normalize_env() is not None
        assert len(model.expert.observations) == 25_000
        model.env.close()
    else:
        with pytest.raises(ValueError, match=f"python -m sb3_hgail.demos --env {task}"):
            manager.setup_experiment()
    assert [type(c) for c in manager.callbacks] == [LatentImageCallback, HParamCallback]
    assert manager.normalize


def test_rl_zoo_builds_hgail_on_fetch_from_its_bundled_demonstrations(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    model, saved = experiment_manager("FetchPickAndPlaceFlat-v1", tmp_path).setup_experiment()
    assert isinstance(model, HierGAIL) and model.latent_dim == 4 and model.information_limit == 8.0
    assert model.state_normalizer is not None and len(model.expert.observations) == 10_000
    assert saved["n_timesteps"] == 1.2e6
    model.env.close()


# Registration into rl-zoo3.


def test_registration_adds_hgail_and_keeps_the_zoo_algorithms():
    register()
    register()  # registering twice is harmless
    for module in (rl_zoo3, rl_zoo3.train, rl_zoo3.exp_manager, rl_zoo3.enjoy):
        assert module.ALGOS["hgail"] is HierGAIL
        assert {"ppo", "sac", "dqn", "ppo_lstm", "tqc", "trpo"} <= set(module.ALGOS)
    assert rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER["hgail"] is sample_hgail_params
    assert rl_zoo3.exp_manager.HYPERPARAMS_SAMPLER["hgail"] is sample_hgail_params
    assert issubclass(rl_zoo3.train.ExperimentManager, LatentExperimentManager)


def test_default_conf_file_and_log_folder_for_hgail_only():
    register()
    assert train_argv(["--algo", "hgail"]) == ["--algo", "hgail", "--conf-file", str(DEFAULT_CONFIG)]
    for given in (["-conf", "my.yml"], ["--conf-file", "my.yml"], ["--conf-file=my.yml"], ["--conf", "my.yml"]):
        assert train_argv(["--algo", "hgail", *given]) == ["--algo", "hgail", *given]
    assert train_argv(["--algo", "ppo"]) == ["--algo", "ppo"] and train_argv([]) == []
    assert enjoy_argv(["--algo=hgail"]) == ["--algo=hgail", "-f", "logs"]
    assert enjoy_argv(["--algo", "hgail", "-f", "x"]) == ["--algo", "hgail", "-f", "x"]
    assert enjoy_argv(["--algo", "sac"]) == ["--algo", "sac"]


def test_sampler_gives_hgail_arguments_in_range():
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    for _ in range(20):
        params = sample_hgail_params(study.ask(), n_actions=0, n_envs=8, additional_args={})
        assert set(params) == {"mi_coef", "kl_limit", "learning_rate", "n_steps", "pretrain_kl_coef"} <= CONSTRUCTOR_ARGS
        assert 0.01 <= params["mi_coef"] <= 1 and 0.1 <= params["kl_limit"] <= 5 and params["n_steps"] >= 64
    # A stored trial's parameters are the constructor's (rl-zoo's --trial-id converts them with this).
    converter = rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER["hgail"]
    assert converter({"mi_coef": 0.5, "n_steps": 128}) == {"mi_coef": 0.5, "n_steps": 128}


# The commands and the tensorboard logs.


def test_zoo_train_enjoy_and_tensorboard_keys(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # nothing depends on the directory the commands run from
    train(["--algo", "hgail", "--env", "MountainToyCar-v1", "-f", str(tmp_path / "logs"), "-tb", str(tmp_path / "tb"),
           "--seed", "0", "-n", "384", "--eval-freq", "256", "--eval-episodes", "1", "--save-freq", "256",
           "--num-threads", "1", "--verbose", "0", *TINY_PARAMS])  # fmt: skip
    run = tmp_path / "logs" / "hgail" / "MountainToyCar-v1_1"
    for name in ("MountainToyCar-v1.zip", "best_model.zip", "rl_model_256_steps.zip", "evaluations.npz", "0.monitor.csv"):
        assert (run / name).is_file(), name
    args = yaml.load((run / "MountainToyCar-v1" / "args.yml").read_text(), Loader=yaml.UnsafeLoader)
    assert args["conf_file"] == str(DEFAULT_CONFIG) and args["algo"] == "hgail" and args["seed"] == 0
    model = HierGAIL.load(run / "MountainToyCar-v1.zip")
    assert model.num_timesteps == 384 and model.n_steps == 64 and model.pretrain_epochs == 2

    accumulator = events(tmp_path / "tb" / "MountainToyCar-v1")
    scalars = set(accumulator.Tags()["scalars"])
    expected = {
        *("train/disc_loss", "train/transition_kl", "train/beta", "train/I_c", "train/posterior_loss"),
        *("rollout/learned_reward_mean", "rollout/mi_reward_mean", "eval/mean_reward", "eval/latent_episode_length"),
    }
    assert expected <= scalars, expected - scalars
    # Rollouts of 128 steps: images at the first rollout and at every tenth after it, i.e. only the first here.
    (image,) = accumulator.Images("eval/latent")
    assert image.step == 128 and (image.width, image.height) == (800, 700)
    hparams = logged_hparams(accumulator)
    assert hparams["algorithm"] == "HierGAIL" and hparams["env"] == "MountainToyCar-v1" and hparams["n_steps"] == 64
    assert hparams["mi_coef"] == pytest.approx(0.1) and hparams["learning_rate"] == pytest.approx(3e-4)

    # enjoy hands predict's latent back as the next step's state, and flags episode starts, as for recurrent policies.
    calls = []
    predict = HierGAIL.predict

    def recording_predict(self, observation, state=None, episode_start=None, deterministic=False):
        actions, latents = predict(self, observation, state, episode_start, deterministic)
        calls.append((state, np.array(episode_start), latents, deterministic))
        return actions, latents

    monkeypatch.setattr(HierGAIL, "predict", recording_predict)
    capsys.readouterr()
    enjoy(["--algo", "hgail", "--env", "MountainToyCar-v1", "-f", str(tmp_path / "logs"), "--no-render", "-n", "800",
           "--num-threads", "1"])  # fmt: skip
    out = capsys.readouterr().out
    lengths = [int(line.split()[-1]) for line in out.splitlines() if line.startswith("Episode Length")]
    assert "Success rate: " in out and f"{len(lengths)} Episodes" in out and lengths, out[-500:]
    assert len(calls) == 800 and calls[0][0] is None and all(deterministic for *_, deterministic in calls)
    assert all(state is previous[2] for (state, *_), previous in zip(calls[1:], calls, strict=False))
    episode_starts = [0, *np.cumsum(lengths)]
    assert [i for i, (_, start, *_) in enumerate(calls) if start.any()] == [i for i in episode_starts if i < 800]


def test_zoo_train_with_normalize_and_evaluation(tmp_path):
    """rl-zoo's EvalCallback syncs VecNormalize statistics between envs wrapped alike; HierGAIL's wraps one more layer."""
    logs = tmp_path / "logs"
    train(["--algo", "hgail", "--env", "MountainToyCarContinuous-v1", "-f", str(logs), "--seed", "0", "-n", "256",
           "--eval-freq", "128", "--eval-episodes", "1", "--num-threads", "1", "--verbose", "0", *TINY_PARAMS,
           "normalize:'dict(norm_obs=True, norm_reward=False)'"])  # fmt: skip
    run = logs / "hgail" / "MountainToyCarContinuous-v1_1"
    assert (run / "MountainToyCarContinuous-v1" / "vecnormalize.pkl").is_file()
    assert len(np.load(run / "evaluations.npz")["results"]) == 2


def test_other_algorithms_stay_available(tmp_path):
    train(["--algo", "ppo", "--env", "CartPole-v1", "-f", str(tmp_path), "-n", "64", "--eval-freq", "-1",
           "--num-threads", "1", "--verbose", "0", "-params", "n_envs:1", "n_steps:64", "batch_size:64"])  # fmt: skip
    assert (tmp_path / "ppo" / "CartPole-v1_1" / "CartPole-v1.zip").is_file()


# The callbacks from Python.


def tiny_hgail(demos, tensorboard_log=None) -> HierGAIL:
    return HierGAIL(
        "MlpPolicy", "MountainToyCar-v1", demonstrations=demos, n_steps=32, batch_size=32, n_epochs=1, seed=0,
        aux_net_arch=[8], transition_steps=1, pretrain_epochs=1, pretrain_transition_steps=1,
        policy_kwargs={"net_arch": [8]}, tensorboard_log=tensorboard_log,
    )  # fmt: skip


def test_latent_image_callback_from_python_leaves_training_unchanged(tmp_path, toy_car_demos):
    with_images = tiny_hgail(toy_car_demos, str(tmp_path)).learn(
        128, callback=[LatentImageCallback(every_n_rollouts=2, seed=3), HParamCallback(hparams=["mi_coef"])]
    )
    without = tiny_hgail(toy_car_demos, str(tmp_path / "plain")).learn(128)
    for a, b in zip(with_images.policy.parameters(), without.policy.parameters(), strict=True):
        assert np.array_equal(a.detach().numpy(), b.detach().numpy())
    accumulator = events(tmp_path / "HierGAIL_1")
    assert [image.step for image in accumulator.Images("eval/latent")] == [32, 96]
    assert [s.value for s in accumulator.Scalars("eval/latent_episode_length")] == [400.0, 400.0]
    assert logged_hparams(accumulator) == {"algorithm": "HierGAIL", "env": "MountainToyCar-v1", "n_envs": 1, "mi_coef": 0.1}


def test_latent_image_callback_needs_a_latent_model():
    with pytest.raises(ValueError, match=r"needs a model whose predict returns the sub-task latent .*got PPO"):
        PPO("MlpPolicy", "CartPole-v1", n_steps=16, batch_size=16).learn(16, callback=LatentImageCallback())
    with pytest.raises(ValueError, match="every_n_rollouts must be >= 1, got 0"):
        LatentImageCallback(every_n_rollouts=0)


# Hyperparameter search.


@pytest.mark.slow
def test_optimize_runs_a_study_on_shared_storage(tmp_path):
    """Two -optimize runs on one sqlite study, as two machines would share a database: 3 + 2 trials in one study."""
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    common = ["--algo", "hgail", "--env", "MountainToyCar-v1", "-f", str(tmp_path / "logs"), "-n", "1024", "-optimize",
              "--n-evaluations", "2", "--eval-episodes", "2", "--sampler", "tpe", "--pruner", "median",
              "--n-startup-trials", "2", "--no-optim-plots", "--storage", storage, "--study-name", "hgail-test",
              "--num-threads", "1", "--verbose", "0", "-params", "n_envs:2", "pretrain_epochs:2",
              "pretrain_transition_steps:10"]  # fmt: skip
    train([*common, "--n-trials", "3", "--seed", "0"])
    train([*common, "--n-trials", "2", "--seed", "1"])
    study = optuna.load_study(study_name="hgail-test", storage=storage)
    finished = [t for t in study.trials if t.state in (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)]
    assert len(finished) == 5
    assert set(study.best_trial.params) == {"mi_coef", "kl_limit", "learning_rate", "n_steps", "pretrain_kl_coef"}
    assert len(list((tmp_path / "logs" / "hgail").glob("report_MountainToyCar-v1_*.csv"))) == 2
    # The best trial's hyperparameters train an agent through rl-zoo's --trial-id.
    best = study.best_trial.number
    train(["--algo", "hgail", "--env", "MountainToyCar-v1", "-f", str(tmp_path / "best"), "-n", "128", "--eval-freq", "-1",
           "--storage", storage, "--study-name", "hgail-test", "--trial-id", str(best), "--num-threads", "1",
           "--verbose", "0", "-params", "n_envs:1", "pretrain_epochs:2", "pretrain_transition_steps:10"])  # fmt: skip
    model = HierGAIL.load(tmp_path / "best" / "hgail" / "MountainToyCar-v1_1" / "MountainToyCar-v1.zip")
    if best > 0:  # rl-zoo skips loading trial 0 (it tests the id for truth)
        assert model.mi_coef == pytest.approx(study.best_trial.params["mi_coef"])


def test_train_command_in_a_fresh_process_uses_the_default_config(tmp_path):
    """From another directory and a new interpreter: nothing registered beforehand, no --conf-file given."""
    import subprocess
    import sys

    command = [sys.executable, "-m", "sb3_hgail.train", "--algo", "hgail", "--env", "MountainToyCar-v1", "-f", "logs",
               "-n", "64", "--seed", "0", "--eval-freq", "-1", "--num-threads", "1",
               "-params", "n_envs:1", "n_steps:64", "batch_size:64", "pretrain_epochs:1"]  # fmt: skip
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "logs" / "hgail" / "MountainToyCar-v1_1" / "MountainToyCar-v1.zip").is_file()
