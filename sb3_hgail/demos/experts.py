"""Stock SB3 experts for the demonstrations: trained with rl-zoo's tuned hyperparameters, or loaded from a zip."""

from __future__ import annotations

import copy
import hashlib
import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from sb3_contrib import QRDQN, TQC
from stable_baselines3 import A2C, DQN, PPO, SAC, TD3
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecNormalize

import sb3_hgail  # noqa: F401  (registers the toy cars with gymnasium)
from sb3_hgail.demos.scripted import GAIN, HOVER, PickAndPlaceController
from sb3_hgail.envs import FULL_STATE_TWINS
from sb3_hgail.envs.fetch import PHASES, goal_observation

ALGOS: dict[str, type[BaseAlgorithm]] = {
    "a2c": A2C,
    "dqn": DQN,
    "ppo": PPO,
    "qrdqn": QRDQN,
    "sac": SAC,
    "td3": TD3,
    "tqc": TQC,
}

# The rl-zoo entry whose tuned hyperparameters fit each expert env: the twins have gymnasium's dynamics, and the zoo
# keys its TQC+HER Fetch entry by the old env version.
ZOO_ENV_IDS = {
    "MountainToyCarFullState-v1": "MountainCar-v0",
    "MountainToyCarContinuousFullState-v1": "MountainCarContinuous-v0",
    "FetchPickAndPlace-v4": "FetchPickAndPlace-v1",
    # The zoo keys its MuJoCo entries -v4; the -v5 tasks have the same dynamics, observations and rewards.
    "HalfCheetah-v5": "HalfCheetah-v4",
    "Walker2d-v5": "Walker2d-v4",
    "Hopper-v5": "Hopper-v4",
}
# Where an SB3 expert trains when that is not where it acts: rl-zoo trains Fetch with HER on the goal env (sparse
# reward, Dict observations); the expert then acts on the flat task through ``FlatGoalExpert``.
TRAINING_ENV_IDS = {"FetchPickAndPlaceFlat-v1": "FetchPickAndPlace-v4"}

# The expert trained for each task by default: the zoo algorithm whose tuned budget solves its twin.
DEFAULT_EXPERT_ALGOS = {
    "MountainToyCar-v1": "dqn",
    "MountainToyCarContinuous-v1": "sac",
    # An SB3 expert for Fetch takes 10 to 35 hours on a 2-core CPU (docs/demos.md); the scripted controller none.
    "FetchPickAndPlaceFlat-v1": "scripted",
    # The primitive tasks (the paper's Table 2): the zoo's tuned PPO, which runs at CPU speed, where it learns the
    # task; on Hopper it learned to stand still and on Walker2d it fell, and SAC, slower a step on this CPU, hops
    # and walks (docs/demos.md).
    "HalfCheetah-v5": "ppo",
    "Walker2d-v5": "sac",
    "Hopper-v5": "sac",
}
SCRIPTED = "scripted"

# Zoo keys that configure the experiment rather than the algorithm; each is handled or refused below.
_ZOO_ONLY_KEYS = ("n_timesteps", "policy", "n_envs", "normalize")
_UNSUPPORTED_ZOO_KEYS = ("frame_stack", "env_wrapper", "callback", "vec_env_wrapper", "normalize_kwargs")


def expert_env_id(env_id: str) -> str:
    """The env on which the expert of ``env_id`` acts: its full-state twin if it has one, else ``env_id`` itself."""
    return FULL_STATE_TWINS.get(env_id, env_id)


@dataclass
class ZooHyperparams:
    """
    rl-zoo's tuned hyperparameters for one algorithm and env, split as rl-zoo's experiment manager splits them.

    :param algo: the zoo's algorithm name (``dqn``, ``sac``, ...)
    :param zoo_env_id: the key in the zoo's yaml file
    :param source: the yaml file they were read from
    :param raw: the entry as written in the yaml file
    :param policy: the policy name given to the algorithm
    :param n_timesteps: the zoo's training budget
    :param n_envs: the number of parallel envs the zoo trains with
    :param kwargs: the algorithm's constructor arguments (``policy_kwargs`` evaluated, schedules built)
    :param normalize: ``VecNormalize``'s arguments where the entry trains under it (rl-zoo's ``normalize``, with the
        entry's ``gamma`` as rl-zoo adds it), else ``None``
    """

    algo: str
    zoo_env_id: str
    source: str
    raw: dict[str, Any]
    policy: str
    n_timesteps: int
    n_envs: int
    kwargs: dict[str, Any]
    normalize: dict[str, Any] | None = None


def zoo_hyperparams(algo: str, zoo_env_id: str) -> ZooHyperparams:
    """
    Read rl-zoo's tuned hyperparameters from the yaml files of the installed ``rl_zoo3`` package.

    :param algo: the zoo's algorithm name, e.g. ``"dqn"``
    :param zoo_env_id: the env key in the zoo's file, e.g. ``"MountainCar-v0"``
    :return: the hyperparameters, ready for the algorithm's constructor
    """
    try:
        import rl_zoo3
        import yaml
        from rl_zoo3.utils import linear_schedule
    except ImportError as error:
        raise ImportError("training an expert reads rl-zoo's hyperparameters: pip install 'sb3-hgail[zoo]'") from error
    source = Path(rl_zoo3.__file__).parent / "hyperparams" / f"{algo}.yml"
    if not source.is_file():
        raise ValueError(f"rl-zoo has no hyperparameter file for algorithm {algo!r} (looked for {source})")
    with open(source) as f:
        entries = yaml.safe_load(f)
    if zoo_env_id not in entries:
        raise ValueError(f"rl-zoo's {source.name} has no entry for {zoo_env_id!r}")
    raw = entries[zoo_env_id]
    kwargs = {key: value for key, value in raw.items() if key not in _ZOO_ONLY_KEYS}
    for key in _UNSUPPORTED_ZOO_KEYS:
        if key in kwargs:
            raise ValueError(f"rl-zoo's {algo} entry for {zoo_env_id} uses {key!r}, which expert training does not support")
    for key in ("policy_kwargs", "replay_buffer_kwargs"):
        if isinstance(kwargs.get(key), str):
            # rl-zoo writes these as Python source and evaluates them the same way.
            kwargs[key] = eval(kwargs[key], {"dict": dict, "nn": torch.nn, "th": torch})
    if isinstance(kwargs.get("replay_buffer_class"), str):
        from stable_baselines3 import HerReplayBuffer

        if kwargs["replay_buffer_class"] != "HerReplayBuffer":
            raise ValueError(f"rl-zoo's {algo} entry for {zoo_env_id} uses {kwargs['replay_buffer_class']}, not supported")
        kwargs["replay_buffer_class"] = HerReplayBuffer
    for key in ("learning_rate", "clip_range", "clip_range_vf"):
        if isinstance(kwargs.get(key), str) and kwargs[key].startswith("lin_"):
            kwargs[key] = linear_schedule(float(kwargs[key][len("lin_") :]))
    return ZooHyperparams(
        algo=algo,
        zoo_env_id=zoo_env_id,
        source=f"rl_zoo3/hyperparams/{algo}.yml (rl_zoo3 {_version('rl_zoo3')})",
        raw=dict(raw),
        policy=raw.get("policy", "MlpPolicy"),
        n_timesteps=int(raw["n_timesteps"]),
        n_envs=int(raw.get("n_envs", 1)),
        kwargs=kwargs,
        normalize=vec_normalize_kwargs(raw),
    )


def vec_normalize_kwargs(entry: dict[str, Any]) -> dict[str, Any] | None:
    """``VecNormalize``'s arguments for a zoo entry, as rl-zoo's experiment manager reads its ``normalize`` key."""
    normalize = entry.get("normalize", False)
    if isinstance(normalize, str):
        normalize = eval(normalize, {"dict": dict})
    if normalize is False:
        return None
    kwargs = dict(normalize) if isinstance(normalize, dict) else {}
    if "gamma" in entry:
        kwargs["gamma"] = entry["gamma"]
    return kwargs


@dataclass
class ExpertEvaluation:
    """
    Deterministic evaluation of an expert over ``n_episodes`` episodes with SB3's ``evaluate_policy``.

    :param env_id: the env it was evaluated on
    :param n_episodes: the number of episodes
    :param seed: the seed of the evaluation env
    :param mean_return: mean episode return
    :param std_return: standard deviation of the episode return
    :param mean_length: mean episode length
    :param success_rate: share of episodes whose last step has ``info["is_success"]``; ``None`` where the env
        reports no success (the MuJoCo tasks)
    :param success_rate_standard: the same for ``info["is_success_standard"]`` (Fetch's 0.05), where the env has it
    """

    env_id: str
    n_episodes: int
    seed: int
    mean_return: float
    std_return: float
    mean_length: float
    success_rate: float | None
    success_rate_standard: float | None = None


def training_env_id(env_id: str) -> str:
    """The env on which an SB3 expert of ``env_id`` trains (``TRAINING_ENV_IDS``, else where it acts)."""
    return TRAINING_ENV_IDS.get(env_id, expert_env_id(env_id))


def _register(env_id: str) -> None:
    if env_id not in gym.registry:
        import gymnasium_robotics

        gym.register_envs(gymnasium_robotics)


class FlatGoalExpert:
    """
    An SB3 expert trained on the goal env, acting on the flat task: each flat observation is turned back into the
    ``Dict`` one (:func:`sb3_hgail.envs.fetch.goal_observation`). Deterministic; usable by ``evaluate_policy``
    (``predict``) and by imitation's rollout (called as ``(obs, state, episode_start) -> (actions, state)``).

    :param model: an SB3 model with a ``Dict`` observation space (``observation``, ``achieved_goal``, ``desired_goal``)
    """

    def __init__(self, model: BaseAlgorithm):
        self.model = model

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        return self.model.predict(goal_observation(observation), state, episode_start, deterministic=True)

    def __call__(self, observation, state, episode_start):
        return self.predict(observation, state, episode_start)


class NormalizedExpert:
    """
    An SB3 model trained under ``VecNormalize``, acting on the plain env: each observation is normalised with the
    model's statistics, which it does not update, so that what it is given (and what is recorded) is the env's raw
    observation. Usable by ``evaluate_policy`` (``predict``, the recurrent state passed through) and by imitation's
    rollout (called as ``(obs, state, episode_start) -> (actions, state)``, deterministically), as ``FlatGoalExpert``.

    :param model: an SB3 model whose env is a ``VecNormalize`` (``model.get_vec_normalize_env()``)
    """

    def __init__(self, model: BaseAlgorithm):
        self.model = model
        self.vec_normalize = model.get_vec_normalize_env()
        if self.vec_normalize is None:
            raise ValueError("NormalizedExpert needs a model trained (or loaded) with its VecNormalize statistics")

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True, **kwargs):
        return self.model.predict(self.vec_normalize.normalize_obs(observation), state, episode_start, deterministic, **kwargs)

    def __call__(self, observation, state, episode_start):
        return self.predict(observation, state, episode_start)


def on_raw_observations(model: Any) -> Any:
    """``model`` wrapped in ``NormalizedExpert`` if it was trained under ``VecNormalize``, else ``model`` itself."""
    if isinstance(model, BaseAlgorithm) and model.get_vec_normalize_env() is not None:
        return NormalizedExpert(model)
    return model


def acting_expert(model: Any, env_id: str) -> Any:
    """
    ``model`` as it acts on ``env_id``: wrapped in ``FlatGoalExpert`` when it was trained on the goal env, in
    ``NormalizedExpert`` when it was trained under ``VecNormalize``.
    """
    if isinstance(getattr(model, "observation_space", None), gym.spaces.Dict) and env_id in TRAINING_ENV_IDS:
        return FlatGoalExpert(model)
    return on_raw_observations(model)


def evaluate_expert(expert: Any, env_id: str, n_episodes: int = 100, seed: int = 0) -> ExpertEvaluation:
    """
    Evaluate ``expert`` deterministically on ``env_id`` (use the expert env, e.g. the full-state twin), on the
    env's raw observations (a ``VecNormalize`` expert through ``NormalizedExpert``).

    :param expert: an SB3 model, or anything with SB3's ``predict``
    :param env_id: the env it acts in
    :param n_episodes: the number of evaluation episodes
    :param seed: the seed of the evaluation env (episodes continue its random stream)
    """
    _register(env_id)
    env = make_vec_env(env_id, n_envs=1, seed=seed)
    successes: list[bool] = []
    standard: list[bool] = []

    def note_success(locals_: dict[str, Any], _globals: dict[str, Any]) -> None:
        if locals_["done"] and "is_success" in locals_["info"]:
            successes.append(bool(locals_["info"]["is_success"]))
            if "is_success_standard" in locals_["info"]:
                standard.append(bool(locals_["info"]["is_success_standard"]))

    returns, lengths = evaluate_policy(
        on_raw_observations(expert),
        env,
        n_eval_episodes=n_episodes,
        deterministic=True,
        return_episode_rewards=True,
        callback=note_success,
    )
    env.close()
    return ExpertEvaluation(
        env_id=env_id,
        n_episodes=n_episodes,
        seed=seed,
        mean_return=float(np.mean(returns)),
        std_return=float(np.std(returns)),
        mean_length=float(np.mean(lengths)),
        success_rate=float(np.mean(successes)) if successes else None,
        success_rate_standard=float(np.mean(standard)) if standard else None,
    )


@dataclass
class ExpertInfo:
    """
    Where an expert comes from; saved beside its zip as ``<name>.json`` and copied into the demo manifests.

    :param algo: the algorithm name, a key of ``ALGOS``
    :param env_id: the env it was trained on
    :param seed: the training seed
    :param timesteps: environment steps of training
    :param hyperparameters: the zoo entry used, its source and what was changed
    :param evaluation: its deterministic evaluation, once made
    """

    algo: str
    env_id: str
    seed: int | None
    timesteps: int
    hyperparameters: dict[str, Any]
    evaluation: ExpertEvaluation | None = None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def train_expert(
    env_id: str,
    algo: str | None = None,
    *,
    n_timesteps: int | None = None,
    seed: int = 0,
    overrides: dict[str, Any] | None = None,
    checkpoint_dir: str | os.PathLike | None = None,
    checkpoint_every: int = 50_000,
    progress_bar: bool = True,
    verbose: int = 0,
) -> tuple[BaseAlgorithm, ExpertInfo]:
    """
    Train a stock SB3 / sb3-contrib expert with rl-zoo's tuned hyperparameters for ``env_id``.

    With ``checkpoint_dir``, the model and its replay buffer are saved there every ``checkpoint_every`` steps
    (SB3's ``CheckpointCallback``), and a later call with the same folder resumes from the newest checkpoint within
    its budget (SB3's ``load`` and ``load_replay_buffer``, ``reset_num_timesteps=False``). A budget at which a
    checkpoint was saved takes that checkpoint as it is: the expert as it was at that step of the longer run.

    :param env_id: a compound task (its expert is trained on its full-state twin) or any env id
    :param algo: the algorithm, a key of ``ALGOS`` with an rl-zoo entry for the env; ``None`` takes
        ``DEFAULT_EXPERT_ALGOS[env_id]``
    :param n_timesteps: the training budget; ``None`` takes the zoo's
    :param seed: seeds the algorithm and the training envs
    :param overrides: constructor arguments that replace the zoo's (say ``{"batch_size": 256}``), noted in the provenance
    :param checkpoint_dir: a folder to checkpoint to and resume from; ``None`` trains in one go
    :param checkpoint_every: env steps between checkpoints
    :param progress_bar: show SB3's progress bar while training
    :param verbose: SB3's verbosity
    :return: the trained model and its provenance (not yet evaluated)
    """
    algo = algo or default_expert_algo(env_id)
    if algo not in ALGOS:
        raise ValueError(f"unknown expert algorithm {algo!r}; expected one of {sorted(ALGOS)}")
    if algo == SCRIPTED:
        raise ValueError(
            "the scripted controller is not trained; use scripted_expert() or make_demonstrations(algo='scripted')"
        )
    train_env_id = training_env_id(env_id)
    _register(train_env_id)
    zoo = zoo_hyperparams(algo, ZOO_ENV_IDS.get(train_env_id, train_env_id))
    budget = zoo.n_timesteps if n_timesteps is None else int(n_timesteps)
    venv = make_vec_env(train_env_id, n_envs=zoo.n_envs, seed=seed)
    kwargs = {**copy.deepcopy(zoo.kwargs), **(overrides or {})}
    model = _resume(ALGOS[algo], checkpoint_dir, venv, budget) if checkpoint_dir else None
    resumed_at = None if model is None else int(model.num_timesteps)
    if model is None:
        venv = venv if zoo.normalize is None else VecNormalize(venv, **zoo.normalize)
        model = ALGOS[algo](zoo.policy, venv, seed=seed, verbose=verbose, **kwargs)
    callback = None
    if checkpoint_dir:
        from stable_baselines3.common.callbacks import CheckpointCallback

        every = max(1, checkpoint_every // zoo.n_envs)
        callback = CheckpointCallback(
            every, str(checkpoint_dir), CHECKPOINT_PREFIX, save_replay_buffer=True, save_vecnormalize=True
        )
    remaining = budget - model.num_timesteps
    if remaining > 0:
        model.learn(remaining, callback=callback, reset_num_timesteps=model.num_timesteps == 0, progress_bar=progress_bar)
    hyperparameters = {
        "source": zoo.source,
        "zoo_env_id": zoo.zoo_env_id,
        "zoo_entry": zoo.raw,
        "zoo_n_timesteps": zoo.n_timesteps,
        "n_timesteps": budget,
        "normalize": zoo.normalize,
        "policy": zoo.policy,
        "n_envs": zoo.n_envs,
        "overrides": {key: _json_safe(value) for key, value in (overrides or {}).items()},
        "algorithm_kwargs": {key: _json_safe(value) for key, value in kwargs.items()},
    }
    if resumed_at is not None:  # a checkpoint of a run whose own budget (and schedules) may have been longer
        hyperparameters["resumed_from_checkpoint"] = {"folder": str(checkpoint_dir), "timesteps": resumed_at}
    return model, ExpertInfo(algo, train_env_id, seed, int(model.num_timesteps), hyperparameters)


CHECKPOINT_PREFIX = "expert"


def _resume(
    algo_class: type[BaseAlgorithm], checkpoint_dir: str | os.PathLike, venv: Any, budget: int
) -> BaseAlgorithm | None:
    """
    The newest checkpoint in ``checkpoint_dir`` at no more than ``budget`` steps, with its replay buffer and
    VecNormalize, or None if there is none.
    """
    folder = Path(checkpoint_dir)
    saved = (int(p.stem.split("_")[-2]) for p in folder.glob(f"{CHECKPOINT_PREFIX}_*_steps.zip"))
    steps = sorted(n for n in saved if n <= budget)
    if not steps:
        return None
    statistics = folder / f"{CHECKPOINT_PREFIX}_vecnormalize_{steps[-1]}_steps.pkl"
    if statistics.is_file():
        venv = VecNormalize.load(str(statistics), venv)
    model = algo_class.load(folder / f"{CHECKPOINT_PREFIX}_{steps[-1]}_steps.zip", env=venv, device="cpu")
    buffer = folder / f"{CHECKPOINT_PREFIX}_replay_buffer_{steps[-1]}_steps.pkl"
    if buffer.is_file():
        model.load_replay_buffer(buffer)
    return model


def scripted_expert(env_id: str) -> tuple[PickAndPlaceController, ExpertInfo]:
    """The scripted pick-and-place controller and its provenance (not yet evaluated)."""
    if env_id != "FetchPickAndPlaceFlat-v1":
        raise ValueError(f"the scripted controller acts on FetchPickAndPlaceFlat-v1 only, not {env_id}")
    env = gym.make(env_id)
    controller = PickAndPlaceController(env.observation_space, env.action_space)
    env.close()
    provenance = {
        "source": "sb3_hgail.demos.scripted.PickAndPlaceController (no parameters, nothing trained)",
        "phases": list(PHASES),
        "gain": GAIN,
        "hover": HOVER,
    }
    return controller, ExpertInfo(SCRIPTED, env_id, None, 0, provenance)


def default_expert_algo(env_id: str) -> str:
    """The algorithm of the default expert of ``env_id`` (a task or its twin)."""
    for task, algo in DEFAULT_EXPERT_ALGOS.items():
        if env_id in (task, expert_env_id(task)):
            return algo
    raise ValueError(f"no default expert algorithm for {env_id}; pass one of {sorted(ALGOS)} or {SCRIPTED!r}")


def continue_training(model: BaseAlgorithm, info: ExpertInfo, n_timesteps: int, progress_bar: bool = True) -> None:
    """Train ``model`` for ``n_timesteps`` more steps, keeping its schedules' place, and note it in ``info``."""
    model.learn(n_timesteps, reset_num_timesteps=False, progress_bar=progress_bar)
    info.timesteps = int(model.num_timesteps)
    info.hyperparameters["n_timesteps"] += n_timesteps


def expert_file_name(env_id: str, algo: str) -> str:
    """``<expert env id>-<algo>.zip``, the name an expert of ``env_id`` is saved under."""
    return f"{expert_env_id(env_id)}-{algo}.zip"


def save_expert(model: BaseAlgorithm, info: ExpertInfo, path: str | os.PathLike) -> Path:
    """
    Save ``model`` as an SB3 zip and its provenance beside it as ``<path without .zip>.json``; an expert trained
    under ``VecNormalize`` also gets its statistics, ``<path without .zip>-vecnormalize.pkl`` (SB3's
    ``VecNormalize.save``), which it needs to act.

    :return: the path of the zip
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    model.save(path)
    save_statistics(model, path)
    with open(path.with_suffix(".json"), "w") as f:
        json.dump(info.to_dict(), f, indent=2)
        f.write("\n")
    return path


def load_expert(path: str | os.PathLike, algo: str | None = None) -> tuple[BaseAlgorithm, ExpertInfo]:
    """
    Load an SB3 zip saved by ``save_expert`` (provenance from the ``.json`` beside it) or by any SB3 user.

    :param path: the zip
    :param algo: its algorithm; ``None`` reads it from the provenance file or a name ending in ``-<algo>.zip``
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no expert zip at {path}")
    sidecar = path.with_suffix(".json")
    saved = json.loads(sidecar.read_text()) if sidecar.is_file() else None
    if algo is None:
        algo = saved["algo"] if saved else path.stem.rsplit("-", 1)[-1].lower()
    if algo not in ALGOS:
        raise ValueError(f"cannot tell the algorithm of expert {path}: pass algo= or --algo (one of {sorted(ALGOS)})")
    env = None
    if vec_normalize_path(path).is_file():
        env = saved_statistics(path, _statistics_env(path, saved["env_id"] if saved else None))
    model = ALGOS[algo].load(path, env=env, device="cpu")
    if saved:
        saved.pop("evaluation", None)
        info = ExpertInfo(**saved)
    else:
        provenance = {"source": f"loaded from {path}, no provenance file"}
        info = ExpertInfo(algo, "unknown", None, int(model.num_timesteps), provenance)
    return model, info


def vec_normalize_path(zip_path: str | os.PathLike) -> Path:
    """Where the ``VecNormalize`` statistics of the model saved at ``zip_path`` go."""
    zip_path = Path(zip_path)
    return zip_path.with_name(f"{zip_path.stem}-vecnormalize.pkl")


def save_statistics(model: BaseAlgorithm, zip_path: str | os.PathLike) -> None:
    """Save the ``VecNormalize`` statistics of ``model``, if it has any, beside its zip (``vec_normalize_path``)."""
    if model.get_vec_normalize_env() is not None:
        model.get_vec_normalize_env().save(str(vec_normalize_path(zip_path)))


def saved_statistics(zip_path: str | os.PathLike, env_id: str) -> VecNormalize | None:
    """
    The ``VecNormalize`` statistics saved beside ``zip_path``, frozen, on one ``env_id`` env, to load the model
    with (``ALGO.load(zip_path, env=...)``) so that it acts as it trained; ``None`` if it was saved without any.
    """
    path = vec_normalize_path(zip_path)
    if not path.is_file():
        return None
    # The statistics hold no env; any env of the right spaces carries them.
    env = VecNormalize.load(str(path), make_vec_env(env_id, n_envs=1))
    env.training, env.norm_reward = False, False
    return env


def _statistics_env(path: Path, env_id: str | None) -> str:
    if env_id is None or env_id == "unknown":
        raise ValueError(f"expert {path} has VecNormalize statistics but no provenance file naming its env")
    _register(env_id)
    return env_id


def sha256_file(path: str | os.PathLike) -> str:
    """The sha256 of a file's bytes, as hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def check_env_matches(model: BaseAlgorithm, env_id: str) -> None:
    """Raise a ValueError if ``model`` cannot act in ``env_id`` (different observation or action space)."""
    env = gym.make(env_id)
    if model.observation_space.shape != env.observation_space.shape or model.action_space != env.action_space:
        raise ValueError(
            f"the expert acts on observations {model.observation_space} with actions {model.action_space}, "
            f"but {env_id} has {env.observation_space} and {env.action_space}"
        )
    env.close()


def _json_safe(value: Any) -> Any:
    """``value`` if JSON can hold it, else its repr (schedules, classes)."""
    try:
        json.dumps(value)
    except TypeError:
        return repr(value)
    return value


def _version(package: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(package)
    except PackageNotFoundError:
        return "not installed"
