"""LeanAdam: torch's foreach Adam to the bit, with less work a step."""

import copy

import pytest
import torch as th
from torch import nn

from sb3_hgail.common.optim import LeanAdam


def _train(make_optimizer, steps=200, seed=0):
    """A small MLP and a bias that has no gradient on every third step, as a frozen log std has none in pre-training."""
    th.manual_seed(seed)
    net = nn.Sequential(nn.Linear(3, 16), nn.Tanh(), nn.Linear(16, 2))
    extra = nn.Parameter(th.zeros(2))
    optimizer = make_optimizer([*net.parameters(), extra])
    data = th.Generator().manual_seed(1)
    for step in range(steps):
        x, y = th.randn(64, 3, generator=data), th.randn(64, 2, generator=data)
        out = net(x) + (extra if step % 3 else 0)
        optimizer.zero_grad()
        ((out - y) ** 2).mean().backward()
        optimizer.step()
    return [*net.parameters(), extra], optimizer


def test_lean_adam_gives_torch_adam_s_parameters_and_state_to_the_bit():
    torch_params, torch_optimizer = _train(lambda p: th.optim.Adam(p, lr=1e-2, foreach=True))
    lean_params, lean_optimizer = _train(lambda p: LeanAdam(p, lr=1e-2))
    for a, b in zip(torch_params, lean_params, strict=True):
        assert th.equal(a, b)
    torch_state, lean_state = torch_optimizer.state_dict()["state"], lean_optimizer.state_dict()["state"]
    assert torch_state.keys() == lean_state.keys()
    for key in torch_state:
        for name in ("step", "exp_avg", "exp_avg_sq"):
            assert th.equal(torch_state[key][name], lean_state[key][name]), (key, name)
    assert lean_state[4]["step"].item() < lean_state[0]["step"].item()  # the bias skipped its gradient-free steps


def _continue(optimizer_class, params, state, steps=30, **kwargs):
    """Copies of ``params`` trained ``steps`` more from ``state`` by a fresh ``optimizer_class``."""
    params = [nn.Parameter(p.detach().clone()) for p in params]
    optimizer = optimizer_class(params, lr=1e-2, **kwargs)
    optimizer.load_state_dict(copy.deepcopy(state))
    data = th.Generator().manual_seed(2)
    for _ in range(steps):
        optimizer.zero_grad()
        sum((p * th.randn(p.shape, generator=data)).sum() ** 2 for p in params).backward()
        optimizer.step()
    return params


@pytest.mark.parametrize("first, then", [(th.optim.Adam, LeanAdam), (LeanAdam, th.optim.Adam)])
def test_a_saved_state_carries_on_the_same_in_either_optimiser(first, then):
    """Adam's state (a zip saved before LeanAdam) goes on in LeanAdam as in Adam, and LeanAdam's in Adam."""
    foreach = lambda optimizer_class: {"foreach": True} if optimizer_class is th.optim.Adam else {}  # noqa: E731
    params, optimizer = _train(lambda p: first(p, lr=1e-2, **foreach(first)), steps=20)
    state = optimizer.state_dict()
    expected = _continue(th.optim.Adam, params, state, foreach=True)
    for a, b in zip(_continue(then, params, state, **foreach(then)), expected, strict=True):
        assert th.equal(a, b)


def test_a_copied_lean_adam_steps_as_the_original():
    params, optimizer = _train(lambda p: LeanAdam(p, lr=1e-2), steps=5)
    copied = copy.deepcopy({"params": params, "optimizer": optimizer})
    for group, each in ((params, optimizer), (copied["params"], copied["optimizer"])):
        each.zero_grad()
        (sum((p**2).sum() for p in group)).backward()
    optimizer.step()
    copied["optimizer"].step()
    for a, b in zip(params, copied["params"], strict=True):
        assert th.equal(a, b)


@pytest.mark.parametrize("options", [{"amsgrad": True}, {"weight_decay": 0.1}, {"maximize": True}])
def test_lean_adam_refuses_what_plain_adam_does_not_do(options):
    params, optimizer = _train(lambda p: LeanAdam(p, lr=1e-2), steps=1)
    optimizer.param_groups[0].update(options)
    (params[0] ** 2).sum().backward()
    with pytest.raises(ValueError, match=next(iter(options))):
        optimizer.step()


def test_lean_adam_runs_step_hooks():
    calls = []
    params, optimizer = _train(lambda p: LeanAdam(p, lr=1e-2), steps=1)
    optimizer.register_step_post_hook(lambda *_: calls.append(1))
    ((params[0] ** 2).sum()).backward()
    optimizer.step()
    assert calls == [1]
