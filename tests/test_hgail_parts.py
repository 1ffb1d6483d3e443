"""Each part of the paper learns its job on a fixed batch, and each objective matches a hand-worked value."""

import math

import numpy as np
import pytest
import torch as th
from gymnasium import spaces

from sb3_hgail.hgail.losses import (
    discriminator_loss,
    gradient_penalty,
    importance_weights,
    posterior_loss,
    transition_loss,
    update_beta,
)
from sb3_hgail.hgail.networks import Discriminator, Posterior, TaskTransitionModel, initial_latents, marginal

DISCRETE = spaces.Discrete(3)


def fit(module, loss_fn, steps=300, lr=1e-2):
    optimizer = th.optim.Adam(module.parameters(), lr=lr)
    losses = []
    for _ in range(steps):
        loss = loss_fn()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(loss.item())
    return losses


def test_discriminator_separates_expert_from_agent():
    th.manual_seed(0)
    states = th.rand(256, 1) * 1.8 - 1.2
    expert_actions = (states[:, 0] > -0.5).long() * 2  # the expert pushes right on the right side
    agent_actions = th.randint(0, 3, (256,))
    disc = Discriminator(1, DISCRETE, [32, 32])
    losses = fit(disc, lambda: discriminator_loss(disc(states, expert_actions), disc(states, agent_actions)).loss)
    stats = discriminator_loss(disc(states, expert_actions), disc(states, agent_actions))
    assert losses[-1] < 0.6 * losses[0]
    assert stats.acc_expert > 0.9 and stats.acc_gen > 0.6


def test_posterior_recovers_the_latent_that_produced_the_actions():
    th.manual_seed(0)
    latents = th.randint(0, 2, (512, 1)).float() * 2 - 1  # sub-task -1 or +1
    states = th.rand(512, 1) * 1.8 - 1.2
    actions = ((latents[:, 0] > 0).long() * 2).float().reshape(-1, 1)  # the sub-task sets the push
    q = Posterior(1, DISCRETE, 1, [32, 32])
    losses = fit(q, lambda: posterior_loss(q(states, actions), latents))
    assert losses[-1] < losses[0] - 1.0
    recovered = q(states, actions).mean
    assert (th.sign(recovered) == latents).float().mean() == 1.0
    assert (recovered - latents).abs().max() < 0.2


def test_transition_model_fits_a_labelled_latent_sequence():
    th.manual_seed(0)
    rng = np.random.default_rng(0)
    positions = th.as_tensor(rng.uniform(-1.2, 0.5, (512, 1)), dtype=th.float32)
    previous = th.as_tensor(rng.choice([-1.0, 1.0], (512, 1)), dtype=th.float32)
    # Switch from left to right below -0.7, from right to left above -0.025, as the toy car's rule.
    labels = th.where(previous < 0, th.where(positions < -0.7, 1.0, -1.0), th.where(positions > -0.025, -1.0, 1.0))
    t = TaskTransitionModel(1, 1, [64, 64])
    r = marginal(1)
    losses = fit(t, lambda: transition_loss(t(previous, positions), labels, r, beta=0.0, kl_limit=1.0).loss, steps=600)
    assert losses[-1] < losses[0] - 1.0
    predicted = t.next_latents(previous.numpy(), positions.numpy(), True, rng)
    assert (np.sign(predicted) == labels.numpy()).mean() > 0.95


def test_acting_step_follows_every_change_of_the_transition_model():
    """next_latents (numpy, for speed) draws from the same Gaussian as forward, after training and after a load."""
    th.manual_seed(0)
    rng = np.random.default_rng(0)
    previous, states = rng.uniform(-1, 1, (64, 1)).astype(np.float32), rng.uniform(-1.2, 0.5, (64, 1)).astype(np.float32)
    t = TaskTransitionModel(1, 1, [16, 16])

    def assert_matches_forward():
        dist = t(th.as_tensor(previous), th.as_tensor(states))
        mean, std = dist.mean.detach().numpy(), dist.stddev.detach().numpy()
        np.testing.assert_allclose(t.next_latents(previous, states, True, rng), mean, atol=1e-5)
        draws = np.stack([t.next_latents(previous, states, False, rng) for _ in range(400)])
        np.testing.assert_allclose(draws.mean(0), mean, atol=4 * std.max() / np.sqrt(400) + 1e-5)
        np.testing.assert_allclose(draws.std(0), std, rtol=0.2)

    assert_matches_forward()
    before = t.next_latents(previous, states, True, rng)
    fit(t, lambda: -t(th.as_tensor(previous), th.as_tensor(states)).log_prob(th.ones(64, 1)).mean(), steps=20)
    assert np.abs(t.next_latents(previous, states, True, rng) - before).max() > 1e-2, "acted with stale weights"
    assert_matches_forward()
    t.load_state_dict(TaskTransitionModel(1, 1, [16, 16]).state_dict())
    assert_matches_forward()
    t.load_state_dict(TaskTransitionModel(1, 1, [16, 16]).state_dict(), assign=True)  # new Parameters, not copies
    assert_matches_forward()
    t.net[0].weight = th.nn.Parameter(th.randn_like(t.net[0].weight))
    assert_matches_forward()


def test_beta_rises_when_kl_exceeds_limit_and_falls_to_zero_under_it():
    beta = 0.0
    for _ in range(10):
        beta = update_beta(beta, kl=2.0, kl_limit=1.0, beta_lr=0.1)
    assert beta == pytest.approx(1.0)
    for _ in range(30):
        beta = update_beta(beta, kl=0.5, kl_limit=1.0, beta_lr=0.1)
    assert beta == 0.0


def test_bottleneck_pulls_transition_model_towards_marginal():
    """With beta large, minimising the Lagrangian lowers KL(T || r) below what the NLL alone gives."""
    th.manual_seed(0)
    states, previous = th.rand(256, 1), th.zeros(256, 1)
    labels = th.where(states > 0.5, 3.0, -3.0)
    r = marginal(1)
    kls = {}
    for beta in (0.0, 5.0):
        th.manual_seed(1)
        t = TaskTransitionModel(1, 1, [32])
        fit(t, lambda t=t, beta=beta: transition_loss(t(previous, states), labels, r, beta, kl_limit=0.1).loss)
        kls[beta] = transition_loss(t(previous, states), labels, r, 0.0, 0.1).kl.item()
    assert kls[5.0] < 0.5 * kls[0.0]


def test_losses_match_hand_worked_values():
    stats = discriminator_loss(th.tensor([0.0, 2.0]), th.tensor([0.0, -2.0]))
    expected = math.log(2) / 2 + math.log(1 + math.exp(-2)) / 2
    assert stats.loss.item() == pytest.approx(2 * expected, rel=1e-6)
    assert stats.acc_expert.item() == 0.5 and stats.acc_gen.item() == 0.5
    # KL(N(1, 1) || N(0, 1)) = 0.5; NLL of label 1 under N(1, 1) = 0.5 log(2 pi).
    dist = th.distributions.Independent(th.distributions.Normal(th.ones(1, 1), th.ones(1, 1)), 1)
    out = transition_loss(dist, th.ones(1, 1), marginal(1), beta=2.0, kl_limit=0.2)
    assert out.kl.item() == pytest.approx(0.5)
    assert out.nll.item() == pytest.approx(0.5 * math.log(2 * math.pi))
    assert out.loss.item() == pytest.approx(0.5 * math.log(2 * math.pi) + 2.0 * (0.5 - 0.2))


def test_importance_weights_are_self_normalised_clipped_and_reported():
    log_r = th.zeros(4)
    log_t = th.log(th.tensor([1.0, 1.0, 1.0, 1e-3]))  # the last latent was unlikely under T: a big weight
    out = importance_weights(log_r, log_t, max_weight=2.0)
    raw = th.tensor([1.0, 1.0, 1.0, 1e3])
    raw = raw / raw.mean()
    assert out.max_raw.item() == pytest.approx(raw.max().item(), rel=1e-5)
    assert out.clipped_share.item() == 0.25
    assert out.weights.max().item() == 2.0
    np.testing.assert_allclose(out.weights[:3].numpy(), raw[:3].numpy(), rtol=1e-5)


def test_initial_latents():
    rng = np.random.default_rng(0)
    uniform = initial_latents(1000, 2, "uniform", rng)
    assert uniform.shape == (1000, 2) and uniform.min() >= -1 and uniform.max() <= 1
    assert np.abs(initial_latents(1000, 1, "normal", rng)).max() > 1.5
    assert not initial_latents(3, 1, "normal", rng, deterministic=True).any()
    assert initial_latents(3, 2, "zero", rng).shape == (3, 2) and not initial_latents(3, 2, "zero", rng).any()
    with pytest.raises(ValueError, match="initial_latent='beta'"):
        initial_latents(1, 1, "beta", rng)


def test_cvae_pretraining_encodes_the_sub_task_in_the_latent(toy_car_demos):
    """Q (encoder) and the policy (decoder) fitted to demonstrations: the loss falls and c separates the two pushes."""
    from stable_baselines3.common.policies import ActorCriticPolicy

    from sb3_hgail.common.expert import expert_data
    from sb3_hgail.hgail.cvae import train_cvae

    th.manual_seed(0)
    expert = expert_data(toy_car_demos, "MountainToyCar-v1", spaces.Box(-1.2, 0.6, (1,)), DISCRETE)
    policy = ActorCriticPolicy(spaces.Box(-np.inf, np.inf, (2,)), DISCRETE, lambda _: 3e-4, net_arch=[32, 32])
    q = Posterior(1, DISCRETE, 1, [32, 32])
    losses = train_cvae(policy, q, expert, epochs=30, kl_coef=0.1)
    assert losses[-1] < 0.5 * losses[0]
    with th.no_grad():
        codes = q(th.as_tensor(expert.observations), th.as_tensor(expert.actions)).mean[:, 0].numpy()
    left, right = codes[expert.actions == 0], codes[expert.actions == 2]
    assert left.max() < right.min() or right.max() < left.min(), "pushing left and right get disjoint codes"


def test_gradient_penalty_is_the_squared_distance_of_the_slope_from_one():
    expert, agent = th.rand(64, 3), th.rand(64, 3)
    for slope in (1.0, 3.0):  # a linear D of slope |w| has that gradient everywhere between the two
        weight = th.tensor([slope, 0.0, 0.0])
        assert gradient_penalty(lambda x, w=weight: x @ w, expert, agent).item() == pytest.approx((slope - 1) ** 2)
    # It trains D: the penalty's gradient reaches D's weights.
    disc = Discriminator(2, spaces.Box(-1, 1, (1,)), [16])
    penalty = gradient_penalty(disc.logits, expert, agent)
    penalty.backward()
    assert all(p.grad is not None and p.grad.abs().sum() > 0 for p in disc.parameters() if p.dim() == 2)
