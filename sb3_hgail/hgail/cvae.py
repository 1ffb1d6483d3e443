"""
The CVAE of the paper's baselines: encoder Q(c | s, a), decoder pi(a | s, c), loss = action NLL + KL(Q || N(0, I)).

HierGAIL uses the same code to initialise its posterior and policy from the demonstrations.
"""

from __future__ import annotations

import torch as th
from stable_baselines3.common.policies import ActorCriticPolicy

from sb3_hgail.common.expert import ExpertData
from sb3_hgail.common.optim import LeanAdam
from sb3_hgail.hgail.networks import Posterior, marginal


def cvae_loss(
    policy: ActorCriticPolicy, posterior: Posterior, states: th.Tensor, actions: th.Tensor, kl_coef: float
) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
    """(loss, action NLL, KL): c ~ Q(. | s, a) by reparameterisation, then -log pi(a | s, c) + kl_coef * KL(Q || r)."""
    q = posterior(states, actions)
    latents = q.rsample()
    nll = -policy.get_distribution(th.cat([states, latents], dim=1)).log_prob(actions).mean()
    kl = th.distributions.kl_divergence(q, marginal(latents.shape[1], latents.device)).mean()
    return nll + kl_coef * kl, nll, kl


def train_cvae(
    policy: ActorCriticPolicy,
    posterior: Posterior,
    expert: ExpertData,
    epochs: int,
    batch_size: int = 256,
    learning_rate: float = 1e-3,
    kl_coef: float = 1.0,
) -> list[float]:
    """Fit the encoder and decoder to the demonstrations; returns the mean loss of each epoch."""
    device = policy.device
    states = th.as_tensor(expert.observations, dtype=th.float32, device=device)
    actions = th.as_tensor(expert.actions, device=device)
    optimizer = LeanAdam([*policy.parameters(), *posterior.parameters()], lr=learning_rate)
    history = []
    for _ in range(epochs):
        losses = []
        for batch in th.randperm(len(states), device=device).split(batch_size):
            loss, _, _ = cvae_loss(policy, posterior, states[batch], actions[batch], kl_coef)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
        history.append(sum(losses) / len(losses))
    return history
