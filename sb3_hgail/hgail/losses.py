"""The objectives of the paper, eq. (1)-(7), as plain functions of network outputs."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import torch as th
from torch.distributions import Distribution, kl_divergence
from torch.nn import functional as F

from sb3_hgail.common.validation import check_choice


class DiscriminatorStats(NamedTuple):
    loss: th.Tensor
    acc_expert: th.Tensor
    acc_gen: th.Tensor


def discriminator_loss(expert_logits: th.Tensor, gen_logits: th.Tensor) -> DiscriminatorStats:
    """Binary cross-entropy of eq. (1): D says 1 for expert pairs, 0 for the agent's (logits expert-high)."""
    loss = F.binary_cross_entropy_with_logits(expert_logits, th.ones_like(expert_logits)) + F.binary_cross_entropy_with_logits(
        gen_logits, th.zeros_like(gen_logits)
    )
    return DiscriminatorStats(loss, (expert_logits > 0).float().mean(), (gen_logits < 0).float().mean())


def gradient_penalty(logits: Callable[[th.Tensor], th.Tensor], expert_inputs: th.Tensor, gen_inputs: th.Tensor) -> th.Tensor:
    """
    E[(||grad D(x)|| - 1)^2] at random points x between expert and agent inputs (Gulrajani et al., 2017), which keeps
    D smooth between the two, so that it cannot separate them with a cliff that gives the policy no slope to climb.
    """
    mix = th.rand(len(expert_inputs), 1, device=expert_inputs.device)
    points = (mix * expert_inputs + (1 - mix) * gen_inputs).requires_grad_(True)
    (grad,) = th.autograd.grad(logits(points).sum(), points, create_graph=True)
    return ((grad.norm(dim=-1) - 1) ** 2).mean()


DISC_REWARDS = ("logit", "gail")


def discriminator_reward(logits: th.Tensor, form: str = "logit") -> th.Tensor:
    """
    r_D from D's logits. ``"logit"``: log D - log(1 - D), the logit itself, negative where the agent looks unlike
    the expert, so it does not pay the agent for making an episode last (the toy cars end at the goal).
    ``"gail"``: -log(1 - D), what the policy's term of eq. (4) minimises and imitation's GAIL pays, positive at
    every step, so it pays for every step survived, which tasks that end in a fall (Hopper, Walker2d) need: under
    the logit an agent that looks unlike the expert gains by falling at once.
    """
    check_choice("disc_reward", form, DISC_REWARDS)
    return logits if form == "logit" else F.softplus(logits)


def posterior_loss(posterior: Distribution, latents: th.Tensor, weights: th.Tensor | None = None) -> th.Tensor:
    """
    Minus log Q(c_t | s_t, a_t) on the agent's own (s_t, a_t, c_t), the posterior part of eq. (4): weighted by the
    importance weights w_t of eq. (3) as in L_I when ``weights`` are given, a plain mean otherwise.
    """
    log_q = posterior.log_prob(latents)
    return -(log_q if weights is None else weights * log_q).mean()


class ImportanceWeights(NamedTuple):
    weights: th.Tensor
    max_raw: th.Tensor
    clipped_share: th.Tensor


def importance_weights(log_marginal: th.Tensor, log_transition: th.Tensor, max_weight: float) -> ImportanceWeights:
    """
    w_t = r(c_t) / T(c_t | c_{t-1}, s_t) of eq. (3), self-normalised over the batch (mean one) and clipped
    at ``max_weight``: raw density ratios of sharp Gaussians span many orders of magnitude.
    """
    log_w = log_marginal - log_transition
    weights = th.softmax(log_w, dim=0) * len(log_w)
    clipped = weights > max_weight
    return ImportanceWeights(weights.clamp(max=max_weight), weights.max(), clipped.float().mean())


class TransitionStats(NamedTuple):
    loss: th.Tensor
    nll: th.Tensor
    kl: th.Tensor


def transition_loss(transition: Distribution, labels: th.Tensor, marginal: Distribution, beta: float, kl_limit: float):
    """
    The Lagrangian of eq. (6)-(7): minus log T(c_hat_t | c_hat_{t-1}, s_t) on posterior-labelled demonstrations,
    plus beta * (E[KL(T || r)] - I_c), the information bottleneck on I(c_t; s_t | c_{t-1}).
    """
    nll = -transition.log_prob(labels).mean()
    kl = kl_divergence(transition, marginal).mean()
    return TransitionStats(nll + beta * (kl - kl_limit), nll, kl)


def update_beta(beta: float, kl: float, kl_limit: float, beta_lr: float) -> float:
    """Dual gradient step of eq. (7): beta <- max(0, beta + alpha_beta * (KL - I_c))."""
    return max(0.0, beta + beta_lr * (kl - kl_limit))
