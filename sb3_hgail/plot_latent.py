"""
Plot the sub-task latent over an episode beside the state and the action, as the paper's Figures 5 and 7.

    python -m sb3_hgail.plot_latent hgail_toycar.zip --env MountainToyCar-v1 --out latent.png
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np


def latent_episode(
    model: Any,
    env_id: str,
    seed: int = 0,
    deterministic: bool = True,
    frame_size: int | None = None,
    deterministic_latent: bool | None = None,
) -> dict[str, np.ndarray]:
    """
    Run one episode with ``model.predict`` and record states, latents, actions and the env's info; with
    ``frame_size``, also the rendered frames (``rgb_array``, square, before each step and after the last).
    ``deterministic_latent`` goes to ``HierGAIL.predict`` when given.
    """
    from sb3_hgail.demos.experts import on_raw_observations

    actor = on_raw_observations(model)  # a model trained under VecNormalize sees the observations it trained on
    render = {} if frame_size is None else {"render_mode": "rgb_array", "width": frame_size, "height": frame_size}
    env = gym.make(env_id, **render)
    obs, info = env.reset(seed=seed)
    frames = [] if frame_size is None else [env.render()]
    record: dict[str, list] = {"observation": [], "latent": [], "action": [], "pushing_right": [], "phase": [], "reward": []}
    state, start, done = None, np.ones(1, dtype=bool), False
    latent = {} if deterministic_latent is None else {"deterministic_latent": deterministic_latent}
    while not done:
        action, state = actor.predict(obs, state=state, episode_start=start, deterministic=deterministic, **latent)
        start = np.zeros(1, dtype=bool)
        record["observation"].append(np.asarray(obs).ravel())
        record["latent"].append(np.asarray(state).ravel())
        record["action"].append(np.asarray(action).ravel())
        obs, reward, terminated, truncated, info = env.step(action)
        record["reward"].append(reward)
        record["pushing_right"].append(info.get("pushing_right", np.nan))
        record["phase"].append(info.get("phase", np.nan))
        if frame_size is not None:
            frames.append(env.render())
        done = terminated or truncated
    env.close()
    episode = {key: np.array(value, dtype=float) for key, value in record.items()}
    episode["success"] = np.array(bool(info.get("is_success", False)))
    episode["has_success"] = np.array("is_success" in info)  # the MuJoCo tasks have none: their return tells
    episode["success_standard"] = np.array(bool(info.get("is_success_standard", info.get("is_success", False))))
    if frame_size is not None:
        episode["frames"] = np.array(frames)
    return episode


MAX_STATE_LINES = 6


def shade_phases(ax: Any, steps: np.ndarray, phases: np.ndarray) -> None:
    """Shade each true phase (Fetch's ``info["phase"]``) in its own colour behind a plot."""
    from sb3_hgail.envs.fetch import PHASES

    for index, name in enumerate(PHASES):
        ax.fill_between(
            steps, 0, 1, where=phases == index, transform=ax.get_xaxis_transform(), alpha=0.15, color=f"C{index}",
            label=name, step="mid",
        )  # fmt: skip
    ax.legend(loc="upper right", fontsize="small", ncol=len(PHASES))


def plot_latent(model: Any, env_id: str, path: str | Path, seed: int = 0, deterministic: bool = True) -> dict[str, np.ndarray]:
    """Write a three-panel figure (state, latent, action over time) of one episode to ``path``; returns the episode."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    episode = latent_episode(model, env_id, seed, deterministic)
    steps = np.arange(len(episode["latent"]))
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    # Fetch's 28 dimensions would hide each other: its gripper and object positions say what happens.
    axes[0].plot(steps, episode["observation"][:, :MAX_STATE_LINES])
    dims = episode["observation"].shape[1]
    cut = "gripper, object xyz" if env_id.startswith("Fetch") else f"state, first {MAX_STATE_LINES} of {dims}"
    axes[0].set_ylabel("state" if dims <= MAX_STATE_LINES else cut)
    axes[1].plot(steps, episode["latent"])
    axes[1].set_ylabel("sub-task latent c_t")
    if not np.isnan(episode["phase"]).all():
        shade_phases(axes[1], steps, episode["phase"])
    if not np.isnan(episode["pushing_right"]).all():
        # Shade the steps where the hidden velocity is positive: the true "push right" sub-task.
        axes[1].fill_between(
            steps,
            0,
            1,
            where=episode["pushing_right"] > 0.5,
            transform=axes[1].get_xaxis_transform(),
            alpha=0.15,
            color="tab:green",
            label="velocity > 0 (hidden)",
        )
        axes[1].legend(loc="upper right")
    axes[2].step(steps, episode["action"], where="post")
    axes[2].set_ylabel("action")
    axes[2].set_xlabel("step")
    outcome = f"return {episode['reward'].sum():.1f}"
    if episode["has_success"]:
        outcome = "success" if episode["success"] else "no success"
    fig.suptitle(f"{env_id}: sub-task latent over one episode ({len(steps)} steps, {outcome})")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return episode


def main(argv: list[str] | None = None) -> None:
    from sb3_hgail import HierGAIL
    from sb3_hgail.demos.experts import saved_statistics

    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.plot_latent", description=__doc__.split("\n\n")[0])
    parser.add_argument("model", type=Path, help="a saved HierGAIL zip")
    parser.add_argument("--env", required=True, help="env id to run the episode in")
    parser.add_argument("--out", type=Path, default=Path("latent.png"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--stochastic", action="store_true", help="sample latents and actions instead of taking means")
    args = parser.parse_args(argv)
    # A model trained under VecNormalize acts through the statistics saved beside it.
    model = HierGAIL.load(args.model, env=saved_statistics(args.model, args.env))
    episode = plot_latent(model, args.env, args.out, args.seed, not args.stochastic)
    print(f"wrote {args.out}: {len(episode['latent'])} steps, success {bool(episode['success'])}")


if __name__ == "__main__":
    main()
