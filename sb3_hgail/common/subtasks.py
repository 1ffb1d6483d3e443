"""How well a learned latent separates the true sub-tasks: the toy cars' push direction, Fetch's phases."""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.metrics import normalized_mutual_info_score


def subtask_scores(episodes: list[dict[str, np.ndarray]]) -> dict[str, Any]:
    """
    Scores of the first latent dimension against ``pushing_right`` (the sign of the hidden velocity) over episodes.

    - ``threshold_accuracy``: the best accuracy of ``latent > t`` (or ``<``) as a predictor of the true sub-task;
    - ``nmi``: normalised mutual information between that thresholded latent and the true sub-task;
    - ``switches_per_episode``: how often the thresholded latent changes per episode (the true sub-task's own
      number is ``true_switches_per_episode``; many more is the paper's "unstable switching");
    - ``action_threshold_accuracy`` (where the episodes hold actions): the same best accuracy for the first action
      dimension, the push itself. Q infers c_t from (s_t, a_t), so a latent that follows the push scores about
      this; the push leads the velocity at each reversal, which keeps it below 1.
    """
    latents = np.concatenate([e["latent"][:, 0] for e in episodes])
    truth = np.concatenate([e["pushing_right"] for e in episodes]).astype(bool)
    best_accuracy, best_threshold, best_sign = best_threshold_split(latents, truth)
    labels = [(e["latent"][:, 0] > best_threshold) for e in episodes]
    predicted = np.concatenate(labels)
    scores = {
        "threshold_accuracy": float(best_accuracy),
        "threshold": best_threshold,
        "latent_high_means_right": best_sign == 1,
        "nmi": float(normalized_mutual_info_score(truth, predicted)),
        "switches_per_episode": float(np.mean([np.count_nonzero(np.diff(x.astype(int))) for x in labels])),
        "true_switches_per_episode": float(np.mean([np.count_nonzero(np.diff(e["pushing_right"])) for e in episodes])),
    }
    if all("action" in e for e in episodes):
        scores["action_threshold_accuracy"] = push_threshold_accuracy(episodes)
    return scores


def push_threshold_accuracy(episodes: list[dict[str, np.ndarray]]) -> float:
    """The best accuracy of a threshold on the first action dimension, the push itself, as ``pushing_right``."""
    actions = np.concatenate([np.asarray(e["action"], dtype=float).reshape(len(e["action"]), -1)[:, 0] for e in episodes])
    truth = np.concatenate([e["pushing_right"] for e in episodes]).astype(bool)
    return best_threshold_split(actions, truth)[0]


def best_threshold_split(values: np.ndarray, truth: np.ndarray) -> tuple[float, float, int]:
    """(accuracy, threshold, sign) of the best ``values > t`` (sign 1) or ``values <= t`` (sign -1) as ``truth``,
    over the 1% to 99% quantiles of ``values`` as thresholds."""
    best_accuracy, best_threshold, best_sign = -1.0, 0.0, 1
    for threshold in np.quantile(values, np.linspace(0.01, 0.99, 99)):
        accuracy = np.mean((values > threshold) == truth)
        for sign, value in ((1, accuracy), (-1, 1 - accuracy)):
            if value > best_accuracy:
                best_accuracy, best_threshold, best_sign = value, float(threshold), sign
    return float(best_accuracy), best_threshold, best_sign


def phase_scores(episodes: list[dict[str, np.ndarray]], n_phases: int, seed: int = 0) -> dict[str, Any]:
    """
    Scores of a latent of any size against true phases (Fetch's ``info["phase"]``) over episodes.

    The latents are clustered into ``n_phases`` groups (k-means), and each group is matched to one phase (the
    best one-to-one matching):

    - ``cluster_accuracy``: the share of steps whose group is matched to their true phase;
    - ``nmi``: normalised mutual information between groups and phases (matching-free);
    - ``switches_per_episode``: how often the group changes per episode, beside ``true_switches_per_episode``.
    """
    from scipy.optimize import linear_sum_assignment
    from sklearn.cluster import KMeans

    latents = np.concatenate([e["latent"] for e in episodes])
    truth = np.concatenate([e["phase"] for e in episodes]).astype(int)
    groups = KMeans(n_phases, n_init=10, random_state=seed).fit_predict(latents)
    counts = np.zeros((n_phases, n_phases))
    np.add.at(counts, (groups, truth), 1)
    rows, cols = linear_sum_assignment(-counts)
    bounds = np.cumsum([len(e["phase"]) for e in episodes])[:-1]
    return {
        "cluster_accuracy": float(counts[rows, cols].sum() / len(truth)),
        "nmi": float(normalized_mutual_info_score(truth, groups)),
        "switches_per_episode": float(np.mean([np.count_nonzero(np.diff(g)) for g in np.split(groups, bounds)])),
        "true_switches_per_episode": float(np.mean([np.count_nonzero(np.diff(e["phase"])) for e in episodes])),
    }
