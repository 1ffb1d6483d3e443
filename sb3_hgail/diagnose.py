"""
What D, Q and T of a trained HierGAIL model do, on its demonstrations and on episodes of its own.

    python -m sb3_hgail.diagnose results/models/FetchPickAndPlaceFlat-v1-hgail-seed0.zip --env FetchPickAndPlaceFlat-v1

Prints, as JSON: D's probability of "expert" and its accuracy on the demonstrations and on the agent's steps
(deterministic episodes, latent carried), Q's log-likelihood of the agent's latents, T's NLL of Q's labels and
KL(T || r) on the demonstrations against I_c, beta, T's gain (``transition_gain``) and how well its own mean chain
follows its labels (``mean_chain_agreement``), and on the toy cars the sub-task scores of the latent and of the push
itself over those episodes (``subtasks``). Then the success rate as
training acts (latents drawn from T, actions from the policy), and with latents drawn but the policy's mode, which
tells a training success below the evaluation's apart by its cause: T's draws or the policy's.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces

from sb3_hgail.common.expert import reread_expert_data
from sb3_hgail.common.subtasks import subtask_scores
from sb3_hgail.hgail.losses import transition_loss
from sb3_hgail.hgail.networks import initial_latents, marginal

# How training acts, and half-way: latents drawn from T with the policy's mode.
SAMPLED_ACTING = {
    "as_in_training": {"deterministic": False},
    "latents_drawn": {"deterministic": True, "deterministic_latent": False},
}


def transition_gain(model: Any) -> float:
    """
    How much of c_{t-1} the mean of T(. | c_{t-1}, s_t) carries into c_t: d mean_j / d c_{t-1, j}, averaged over the
    dimensions j and the demonstration steps inside their episodes, at c_{t-1} = the mean label of the step before
    (from Q, or from its slow copy with ``label_tau`` < 1: the labels T learns from).
    At 1 T copies c_{t-1}, so that in acting the noise of its draws adds up step after step as a random walk;
    below 1 it pulls each draw back towards what s_t says. Draws no random numbers, so the rest of a diagnosis
    is as it would be without it.
    """
    states, actions = model._expert_tensors()
    with th.no_grad():
        labels = model.labeller(states, actions).mean
    inside = ~th.as_tensor(model.expert.episode_starts, device=model.device)
    previous = labels.roll(1, dims=0)[inside].clone().requires_grad_(True)
    mean = model.transition(previous, states[inside]).mean
    # Each row's mean depends on its own c_{t-1} alone, so the gradient of the sum holds each row's diagonal.
    (grad,) = th.autograd.grad(mean.sum(dim=0), previous, th.eye(model.latent_dim, device=model.device), is_grads_batched=True)
    return float(th.stack([grad[j, :, j] for j in range(model.latent_dim)]).mean())


def mean_chain_agreement(model: Any) -> float:
    """
    The share of demonstration steps (and latent dimensions) where T's own mean chain, run along the demonstration
    states from c_{-1} = the initial latent's mean as in deterministic acting, has the sign of the step's label, the
    labels T learns from (Q's means, or its slow copy's). One-step fits (T's NLL) read each c_hat_{t-1} from the
    labels; this reads T's own means. Draws no random numbers, as :func:`transition_gain`.
    """
    states, actions = model._expert_tensors()
    start = th.as_tensor(initial_latents(1, model.latent_dim, model.initial_latent, None, True), device=model.device)
    latent, agree = start, []
    with th.no_grad():
        labels = model.labeller(states, actions).mean
        for t, episode_start in enumerate(model.expert.episode_starts):
            latent = model.transition(start if episode_start else latent, states[t : t + 1]).mean
            agree.append((th.sign(latent) == th.sign(labels[t : t + 1])).float().mean().item())
    return float(np.mean(agree))


def diagnose(model: Any, env_id: str, n_episodes: int = 10, seed: int = 30_000) -> dict[str, float]:
    """D, Q and T statistics of ``model`` on its demonstrations and on ``n_episodes`` of its own episodes."""
    from sb3_hgail.plot_latent import latent_episode

    episodes = [latent_episode(model, env_id, seed + i) for i in range(n_episodes)]
    states = np.concatenate([e["observation"] for e in episodes]).astype(np.float32)
    vec_normalize = model.get_vec_normalize_env()
    states = states if vec_normalize is None else vec_normalize.normalize_obs(states)
    states = states if model.state_normalizer is None else model.state_normalizer(states)
    as_tensor = lambda x: th.as_tensor(x, device=model.device)  # noqa: E731
    agent_states = as_tensor(states).float()
    agent_actions = as_tensor(np.concatenate([e["action"] for e in episodes]))
    discrete = isinstance(model.action_space, spaces.Discrete)
    agent_actions = agent_actions.long().reshape(-1) if discrete else agent_actions.float()
    if model.expert is None:  # saved without its demonstrations: read them from where they came from
        model.expert = reread_expert_data(model.demonstrations_source, model.state_space, model.action_space)
    agent_latents = as_tensor(np.concatenate([e["latent"] for e in episodes])).float()
    expert_states, expert_actions = model._expert_tensors()
    labels_states, labels, previous = model._transition_inputs()
    with th.no_grad():
        expert_p = th.sigmoid(model.discriminator(expert_states, expert_actions))
        agent_p = th.sigmoid(model.discriminator(agent_states, agent_actions))
        stats = transition_loss(
            model.transition(previous, labels_states), labels, marginal(model.latent_dim, model.device), model.beta,
            model.information_limit,
        )  # fmt: skip
        q_log_likelihood = model.posterior(agent_states, agent_actions).log_prob(agent_latents).mean()
    return {
        "episodes": n_episodes,
        "success_rate": float(np.mean([e["success"] for e in episodes])),
        "disc_expert_probability_on_demonstrations": float(expert_p.mean()),
        "disc_expert_probability_on_agent": float(agent_p.mean()),
        "disc_accuracy_on_demonstrations": float((expert_p > 0.5).float().mean()),
        "disc_accuracy_on_agent": float((agent_p < 0.5).float().mean()),
        "posterior_log_likelihood_of_agent_latents": float(q_log_likelihood),
        "transition_nll_of_labels": float(stats.nll),
        "transition_kl": float(stats.kl),
        "information_limit": float(model.information_limit),
        "beta": float(model.beta),
        "transition_gain": transition_gain(model),
        "mean_chain_agreement": mean_chain_agreement(model),
        **({"subtasks": subtask_scores(episodes)} if not np.isnan(episodes[0]["pushing_right"]).all() else {}),
        **{
            f"success_rate_{name}": float(
                np.mean([latent_episode(model, env_id, seed + i, **acting)["success"] for i in range(n_episodes)])
            )
            for name, acting in SAMPLED_ACTING.items()
        },
    }


def main(argv: list[str] | None = None) -> None:
    from sb3_hgail import HierGAIL
    from sb3_hgail.demos.experts import saved_statistics

    parser = argparse.ArgumentParser(prog="python -m sb3_hgail.diagnose", description=__doc__.split("\n\n")[0])
    parser.add_argument("model", help="a saved HierGAIL zip")
    parser.add_argument("--env", required=True, help="env id of its episodes")
    parser.add_argument("--episodes", type=int, default=10, help="episodes of each way of acting (default: %(default)s)")
    parser.add_argument("--out", type=Path, help="also write the JSON to this file")
    args = parser.parse_args(argv)
    th.set_num_threads(1)
    model = HierGAIL.load(args.model, env=saved_statistics(args.model, args.env))
    print_json(diagnose(model, args.env, args.episodes), args.out)


def print_json(report: dict[str, Any], out: Path | None) -> None:
    """Print ``report`` as JSON, and write it to ``out`` too when given (its folder made if need be)."""
    text = json.dumps(report, indent=2)
    print(text)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text + "\n")


if __name__ == "__main__":
    main()
