"""A look at demonstrations: a printed summary and a picture of lengths, returns and position traces."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import numpy as np
from imitation.data.types import Trajectory

from sb3_hgail.demos.manifest import trajectory_stats


def reversal_positions(trajectory: Trajectory) -> list[float]:
    """
    The positions at which the car turns round (its motion changes sign), from the first observation coordinate.

    :param trajectory: a toy-car trajectory; its first observation coordinate is the position
    """
    x = np.asarray(trajectory.obs)[:, 0]
    direction = np.sign(np.diff(x))
    moving = np.flatnonzero(direction)
    turns = moving[1:][direction[moving[1:]] != direction[moving[:-1]]]
    return [float(x[i]) for i in turns]


def summarize(trajectories: Sequence[Trajectory], name: str = "demonstrations", n_episodes: int = 5) -> str:
    """
    A printable summary: counts, lengths, returns, and for a few episodes their start and reversal positions.

    :param trajectories: the demonstrations
    :param name: the heading
    :param n_episodes: how many episodes to list one by one
    """
    has_rewards = all(hasattr(t, "rews") for t in trajectories)
    lengths = np.array([len(t) for t in trajectories])
    lines = [f"{name}: {len(trajectories)} episodes, {lengths.sum()} steps"]
    lines.append(f"  length  mean {lengths.mean():.1f}  min {lengths.min()}  max {lengths.max()}")
    if has_rewards:
        stats = trajectory_stats(list(trajectories))
        returns = [float(np.sum(t.rews)) for t in trajectories]
        spread = f"{stats['mean_return']:.2f} +- {stats['std_return']:.2f}"
        lines.append(f"  return  mean {spread}  min {min(returns):.2f}  max {max(returns):.2f}")
    last = trajectories[0].infos[-1] if trajectories[0].infos is not None else {}
    for key in ("is_success", "is_success_standard"):
        if key in last:
            successes = np.mean([bool(t.infos[-1][key]) for t in trajectories])
            lines.append(f"  success rate (last step's {key})  {successes:.2f}")
    if "phase" in last:
        # Fetch: the steps spent in each true phase, instead of the toy cars' turning points.
        from sb3_hgail.envs.fetch import PHASES

        lines.append("  episode  length  return    steps per phase (" + ", ".join(PHASES) + ")")
        for index, trajectory in enumerate(trajectories[:n_episodes]):
            counts = np.bincount([info["phase"] for info in trajectory.infos], minlength=len(PHASES))
            ret = f"{float(np.sum(trajectory.rews)):8.2f}" if has_rewards else "       -"
            lines.append(f"  {index:7d}  {len(trajectory):6d}  {ret}  {' '.join(str(c) for c in counts)}")
        return "\n".join(lines)
    lines.append("  episode  length  return    start   reversal positions")
    for index, trajectory in enumerate(trajectories[:n_episodes]):
        ret = f"{float(np.sum(trajectory.rews)):8.2f}" if has_rewards else "       -"
        turns = " ".join(f"{x:+.2f}" for x in reversal_positions(trajectory))
        lines.append(f"  {index:7d}  {len(trajectory):6d}  {ret}  {float(trajectory.obs[0, 0]):+.3f}   {turns}")
    return "\n".join(lines)


def plot_demonstrations(groups: Mapping[str, Sequence[Trajectory]], path: str | os.PathLike, n_traces: int = 5) -> None:
    """
    Save a PNG with one row per group: episode lengths, episode returns, and the position trace of a few episodes.

    :param groups: demonstrations by name, e.g. by env id
    :param path: where to write the PNG
    :param n_traces: how many episodes' position traces to draw
    """
    # A bare Figure draws with the Agg canvas and leaves pyplot's global backend alone.
    from matplotlib.figure import Figure

    fig = Figure(figsize=(15, 3.5 * len(groups)))
    axes = fig.subplots(len(groups), 3, squeeze=False)
    for row, (name, trajectories) in zip(axes, groups.items(), strict=True):
        row[0].hist([len(t) for t in trajectories], bins=20)
        row[0].set(title=f"{name}: episode lengths", xlabel="steps", ylabel="episodes")
        if all(hasattr(t, "rews") for t in trajectories):
            row[1].hist([float(np.sum(t.rews)) for t in trajectories], bins=20)
        row[1].set(title="episode returns", xlabel="return", ylabel="episodes")
        for index, trajectory in enumerate(trajectories[:n_traces]):
            row[2].plot(np.asarray(trajectory.obs)[:, 0], label=f"episode {index}")
        row[2].set(title="position traces", xlabel="step", ylabel="position x")
        row[2].legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=80)
