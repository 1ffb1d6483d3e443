"""
The SB3 contract and the inputs HierGAIL refuses (predict, EvalCallback with VecNormalize, hyperparameters, load,
demonstrations outside the spaces), and the algorithm's own update steps checked against hand-worked values.
"""

import math
import re

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from test_hgail import tiny_model

TOY_CAR_STATES = spaces.Box(-1.2, 0.6, (1,), dtype=np.float32)


# Hyperparameters, checked at construction.


BAD_HYPERPARAMETERS = [
    ("latent_dim", True, "an integer >= 1"),
    ("latent_dim", 1.5, "an integer >= 1"),
    ("mi_coef", math.nan, "a finite number >= 0"),
    ("mi_coef", math.inf, "a finite number >= 0"),
    ("mi_coef", -0.1, "a finite number >= 0"),
    ("kl_limit", -1.0, "a finite number >= 0"),
    ("kl_limit", math.nan, "a finite number >= 0"),
    ("kl_limit", math.inf, "a finite number >= 0"),
    ("beta_init", -0.5, "a finite number >= 0"),
    ("beta_lr", -0.01, "a finite number >= 0"),
    ("max_importance_weight", 0.0, "a finite number > 0"),
    ("max_importance_weight", -2.0, "a finite number > 0"),
    ("disc_lr", 0.0, "a finite number > 0"),
    ("posterior_lr", -1e-3, "a finite number > 0"),
    ("transition_lr", math.nan, "a finite number > 0"),
    ("disc_epochs", 0, "an integer >= 1"),
    ("posterior_epochs", 0, "an integer >= 1"),
    ("transition_steps", 0, "an integer >= 1"),
    ("transition_steps", 2.0, "an integer >= 1"),
    ("transition_batch_size", 0, "None or an integer >= 1"),
    ("aux_batch_size", 0, "an integer >= 1"),
    ("aux_batch_size", "32", "an integer >= 1"),
    ("aux_net_arch", [0], "a list of integers >= 1"),
    ("aux_net_arch", [16, -4], "a list of integers >= 1"),
    ("aux_net_arch", 16, "a list of integers >= 1"),
    ("pretrain_epochs", -1, "an integer >= 0"),
    ("pretrain_transition_steps", -1, "an integer >= 0"),
    ("pretrain_transition_batch_size", 0, "None or an integer >= 1"),
    ("pretrain_kl_coef", -0.1, "a finite number >= 0"),
]


@pytest.mark.parametrize("name, value, accepted", BAD_HYPERPARAMETERS)
def test_bad_hyperparameters_are_refused_at_construction(toy_car_demos, name, value, accepted):
    with pytest.raises(ValueError, match=f"^{name} must be {re.escape(accepted)}, got {re.escape(repr(value))}$"):
        tiny_model(demos=toy_car_demos, **{name: value})


def test_edge_hyperparameters_are_accepted(toy_car_demos):
    model = tiny_model(demos=toy_car_demos, kl_limit=0.0, mi_coef=0.0, beta_lr=0.0, pretrain_epochs=0, aux_net_arch=[])
    assert model.kl_limit == 0.0 and model.aux_net_arch == []
    assert tiny_model(demos=toy_car_demos, latent_dim=np.int64(2), transition_steps=np.int64(3)).latent_dim == 2


@pytest.mark.parametrize("steps, expected", [(0, 0), (3, 3), (4, 4)])
def test_pretrain_takes_exactly_pretrain_transition_steps_on_t(toy_car_demos, steps, expected):
    model = tiny_model(demos=toy_car_demos, pretrain_epochs=1, pretrain_transition_steps=steps, transition_steps=2)
    before = [p.detach().clone() for p in model.transition.parameters()]
    model.learn(0)
    state = model.transition.optimizer.state_dict()["state"]
    assert (int(state[0]["step"]) if state else 0) == expected
    unchanged = all(th.equal(a, b) for a, b in zip(before, model.transition.parameters(), strict=True))
    assert unchanged == (expected == 0)
