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
      number is ``true_switches_per_episode``; many more is the paper's "unstable switching").
    """
    latents = np.concatenate([e["latent"][:, 0] for e in episodes])
    truth = np.concatenate([e["pushing_right"] for e in episodes]).astype(bool)
    best_accuracy, best_threshold, best_sign = -1.0, 0.0, 1
    for threshold in np.quantile(latents, np.linspace(0.01, 0.99, 99)):
        accuracy = np.mean((latents > threshold) == truth)
        for sign, value in ((1, accuracy), (-1, 1 - accuracy)):
            if value > best_accuracy:
                best_accuracy, best_threshold, best_sign = value, float(threshold), sign
    labels = [(e["latent"][:, 0] > best_threshold) for e in episodes]
    predicted = np.concatenate(labels)
    return {
        "threshold_accuracy": float(best_accuracy),
        "threshold": best_threshold,
        "latent_high_means_right": best_sign == 1,
        "nmi": float(normalized_mutual_info_score(truth, predicted)),
        "switches_per_episode": float(np.mean([np.count_nonzero(np.diff(x.astype(int))) for x in labels])),
        "true_switches_per_episode": float(np.mean([np.count_nonzero(np.diff(e["pushing_right"])) for e in episodes])),
    }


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
