"""The optimiser of D, Q, T and the CVAE: torch's Adam, with less work per step for small networks."""

from __future__ import annotations

import torch as th

# Options of torch's Adam that LeanAdam leaves at their defaults (False, or 0 for weight_decay).
UNSUPPORTED_OPTIONS = (
    "amsgrad", "maximize", "capturable", "differentiable", "fused", "weight_decay", "decoupled_weight_decay",
)  # fmt: skip


class LeanAdam(th.optim.Adam):
    """
    ``torch.optim.Adam(params, lr, foreach=True)``, whose step does the same foreach operations in the same order, and
    so gives the same parameters to the bit, without the work around them (regrouping the tensors by device, checks of
    options, a fresh step-count tensor) that on networks of a few thousand weights costs more than the update; D, Q
    and T take thousands of steps a run. Its state is Adam's, so optimisers saved by either load into the other.
    Plain Adam only: its step refuses the options in :data:`UNSUPPORTED_OPTIONS` and complex parameters.
    """

    def __init__(self, params, lr: float):
        super().__init__(params, lr=lr, foreach=True)
        self._one = th.tensor(1.0)

    def __setstate__(self, state: dict) -> None:
        super().__setstate__(state)  # a copy or an unpickled one: torch keeps only the defaults, state and groups
        self._one = th.tensor(1.0)

    @th.no_grad()
    def step(self, closure=None):
        loss = None
        if closure is not None:
            with th.enable_grad():
                loss = closure()
        for group in self.param_groups:
            set_options = [option for option in UNSUPPORTED_OPTIONS if group.get(option)]
            if set_options or isinstance(group["lr"], th.Tensor):
                raise ValueError(
                    f"LeanAdam is plain Adam with a float lr; this parameter group sets {set_options or ['a tensor lr']}: "
                    "use torch.optim.Adam"
                )
            params = [p for p in group["params"] if p.grad is not None]
            if params:
                self._update(group, params)
        return loss

    def _update(self, group: dict, params: list[th.Tensor]) -> None:
        # torch.optim.adam._init_group and _multi_tensor_adam for this case, line for line.
        (beta1, beta2), lr, eps = group["betas"], group["lr"], group["eps"]
        for p in params:
            if p.is_complex():
                raise ValueError("LeanAdam does not take complex parameters: use torch.optim.Adam")
            state = self.state[p]
            if not state:
                scalar = th.float64 if th.get_default_dtype() == th.float64 else th.float32
                state["step"] = th.tensor(0.0, dtype=scalar)
                state["exp_avg"] = th.zeros_like(p, memory_format=th.preserve_format)
                state["exp_avg_sq"] = th.zeros_like(p, memory_format=th.preserve_format)
        states = [self.state[p] for p in params]
        grads = [p.grad for p in params]
        exp_avgs, exp_avg_sqs = [s["exp_avg"] for s in states], [s["exp_avg_sq"] for s in states]
        steps = [s["step"] for s in states]
        th._foreach_add_(steps, self._one, alpha=1.0)
        th._foreach_lerp_(exp_avgs, grads, 1 - beta1)
        th._foreach_mul_(exp_avg_sqs, beta2)
        th._foreach_addcmul_(exp_avg_sqs, grads, grads, 1 - beta2)
        counts = [step.item() for step in steps]
        step_size = [(lr / (1 - beta1**count)) * -1 for count in counts]
        bias_correction2_sqrt = [(1 - beta2**count) ** 0.5 for count in counts]
        exp_avg_sq_sqrt = th._foreach_sqrt(exp_avg_sqs)
        th._foreach_div_(exp_avg_sq_sqrt, bias_correction2_sqrt)
        th._foreach_add_(exp_avg_sq_sqrt, eps)
        th._foreach_addcdiv_(params, exp_avgs, exp_avg_sq_sqrt, step_size)

    def zero_grad(self, set_to_none: bool = True) -> None:
        if not set_to_none:
            super().zero_grad(set_to_none)
            return
        for group in self.param_groups:
            for p in group["params"]:
                p.grad = None
