"""The networks of the paper: the task transition model T, the posterior Q, the discriminator D and the marginal r."""

from __future__ import annotations

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.preprocessing import get_action_dim
from torch import nn
from torch.distributions import Independent, Normal

# A floor on the std keeps the NLL of a label on the wrong side of a sub-task switch bounded; without it the
# fit of T to labels that flip spikes by orders of magnitude.
LOG_STD_MIN, LOG_STD_MAX = -2.0, 2.0
LOG_2PI = np.log(2 * np.pi)  # a NumPy float64, as np.log gives it: the log-densities keep their dtype and value
INITIAL_LATENTS = ("uniform", "normal", "zero")


def mlp(input_dim: int, output_dim: int, net_arch: list[int], activation_fn: type[nn.Module] = nn.Tanh) -> nn.Sequential:
    layers: list[nn.Module] = []
    for size in net_arch:
        layers += [nn.Linear(input_dim, size), activation_fn()]
        input_dim = size
    layers.append(nn.Linear(input_dim, output_dim))
    return nn.Sequential(*layers)


def encode_actions(actions: th.Tensor, action_space: spaces.Space) -> th.Tensor:
    """Actions as network input: one-hot for ``Discrete``, flat floats for ``Box``."""
    if isinstance(action_space, spaces.Discrete):
        return nn.functional.one_hot(actions.long().reshape(-1), int(action_space.n)).float()
    return actions.float().reshape(len(actions), -1)


def action_input_dim(action_space: spaces.Space) -> int:
    return int(action_space.n) if isinstance(action_space, spaces.Discrete) else get_action_dim(action_space)


class GaussianHead(nn.Module):
    """An MLP that outputs a diagonal Gaussian; its mean and log-std are both trained by the owner's optimiser."""

    def __init__(self, input_dim: int, latent_dim: int, net_arch: list[int], log_std_min: float = LOG_STD_MIN):
        super().__init__()
        self.latent_dim = latent_dim
        self.log_std_min = float(log_std_min)  # a NumPy float64 would turn np.clip's float32 latents into float64
        self.net = mlp(input_dim, 2 * latent_dim, net_arch)

    def mean_and_std(self, inputs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        mean, log_std = self.net(inputs).chunk(2, dim=-1)
        return mean, log_std.clamp(self.log_std_min, LOG_STD_MAX).exp()

    def distribution(self, inputs: th.Tensor) -> Independent:
        return diagonal_gaussian(*self.mean_and_std(inputs))


def diagonal_gaussian(mean: th.Tensor, std: th.Tensor) -> Independent:
    """The diagonal Gaussian of T and Q; argument validation costs more than the networks themselves at these sizes."""
    return Independent(Normal(mean, std, validate_args=False), 1, validate_args=False)


class TaskTransitionModel(GaussianHead):
    """
    T(c_t | c_{t-1}, s_t): the task transition model, a diagonal Gaussian over the next sub-task latent.

    :param observation_dim: size of the flat state s_t
    :param latent_dim: size of the sub-task latent c_t
    :param net_arch: hidden layer sizes
    :param log_std_min: the floor of its log-std, which bounds how sharply it can draw each c_t
    """

    def __init__(self, observation_dim: int, latent_dim: int, net_arch: list[int], log_std_min: float = LOG_STD_MIN):
        super().__init__(observation_dim + latent_dim, latent_dim, net_arch, log_std_min)

    def forward(self, previous_latents: th.Tensor, observations: th.Tensor) -> Independent:
        return self.distribution(th.cat([previous_latents, observations.float()], dim=-1))

    def next_latents(
        self, previous_latents: np.ndarray, observations: np.ndarray, deterministic: bool, rng: np.random.Generator
    ) -> np.ndarray:
        """Draw c_t ~ T(. | c_{t-1}, s_t) for a batch (its mean when ``deterministic``); numpy in and out."""
        return self.draw_latents(previous_latents, observations, deterministic, rng)[0]

    def draw_latents(
        self,
        previous_latents: np.ndarray,
        observations: np.ndarray,
        deterministic: bool,
        rng: np.random.Generator,
        temperature: float | np.ndarray = 1.0,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        As :meth:`next_latents`, with log T(c_t | c_{t-1}, s_t) of the latents drawn, as T is now, and T's means.
        A ``temperature`` other than 1 draws from T's Gaussian with its std scaled by it, and scores that density;
        an array holds one temperature per row.
        """
        # Called once per env step on a handful of rows, where torch's per-call overhead is most of the cost:
        # the same layers in numpy, on a copy of the weights taken whenever they have changed.
        x = np.concatenate([previous_latents, observations], axis=-1, dtype=np.float32)
        for weight, bias, tanh in self._numpy_layers():
            x = np.dot(x, weight)  # the same product as x @ weight, with less overhead a call
            x += bias
            if tanh:
                np.tanh(x, out=x)
        d = self.latent_dim
        # np.minimum(np.maximum()) is np.clip without its per-call overhead, the same values.
        mean, log_std = x[:, :d], np.minimum(np.maximum(x[:, d:], self.log_std_min), LOG_STD_MAX)
        noise = np.zeros_like(mean) if deterministic else rng.standard_normal(mean.shape).astype(np.float32)
        # The Gaussian's log-density at mean + std * noise.
        log_probs = (-0.5 * noise**2 - log_std).sum(axis=1) - 0.5 * d * LOG_2PI
        if np.ndim(temperature) > 0:  # one per row; the scalar branch keeps its float64 log, as runs at one t had it
            scale = np.asarray(temperature, dtype=np.float32)
            noise, log_probs = scale[:, None] * noise, log_probs - d * np.log(scale)
        elif temperature != 1.0:
            noise, log_probs = temperature * noise, log_probs - d * np.log(temperature)
        return mean + np.exp(log_std) * noise, log_probs.astype(np.float32), mean

    def _numpy_layers(self) -> list:
        # The linear layers' parameter dicts are looked up once, as walking the modules costs more than the check.
        cache = getattr(self, "_numpy_cache", None)
        if cache is None or _weights_key(cache[0]) != cache[1]:
            parameters = [layer._parameters for layer in self.net if isinstance(layer, nn.Linear)]
            self._numpy_cache = (parameters, _weights_key(parameters), _numpy_weights(self.net))
        return self._numpy_cache[2]


def _weights_key(parameters: list[dict[str, nn.Parameter]]) -> list[tuple[int, int, int]]:
    """Which tensors the weights are (a Parameter replaced), where they live (.to(device)) and how often they were
    written in place (an optimiser step, load_state_dict): what changes whenever the weights do."""
    return [(id(t), t.data_ptr(), t._version) for p in parameters for t in (p["weight"], p["bias"])]


def _numpy_weights(net: nn.Sequential) -> list[tuple[np.ndarray, np.ndarray, bool]]:
    """Each linear layer's weight (transposed) and bias in numpy, and whether a tanh follows it."""
    layers = []
    for layer in net:
        if isinstance(layer, nn.Linear):
            layers.append((layer.weight.detach().cpu().numpy().T.copy(), layer.bias.detach().cpu().numpy().copy(), False))
        elif isinstance(layer, nn.Tanh) and layers and not layers[-1][2]:
            layers[-1] = (*layers[-1][:2], True)
        else:
            raise TypeError(f"no numpy version of {type(layer).__name__} at this place in T's network")
    return layers


class Posterior(GaussianHead):
    """
    Q(c_t | s_t, a_t): the posterior over the sub-task latent given a state and an action.

    :param observation_dim: size of the flat state s_t
    :param action_space: the env's action space (discrete actions are one-hot encoded)
    :param latent_dim: size of the sub-task latent c_t
    :param net_arch: hidden layer sizes
    """

    def __init__(self, observation_dim: int, action_space: spaces.Space, latent_dim: int, net_arch: list[int]):
        super().__init__(observation_dim + action_input_dim(action_space), latent_dim, net_arch)
        self.action_space = action_space

    def forward(self, observations: th.Tensor, actions: th.Tensor) -> Independent:
        return self.distribution(th.cat([observations.float(), encode_actions(actions, self.action_space)], dim=-1))


class Discriminator(nn.Module):
    """
    D(s_t, a_t): the GAIL discriminator. ``forward`` returns logits, high for expert pairs.

    :param observation_dim: size of the flat state s_t
    :param action_space: the env's action space (discrete actions are one-hot encoded)
    :param net_arch: hidden layer sizes
    """

    def __init__(self, observation_dim: int, action_space: spaces.Space, net_arch: list[int]):
        super().__init__()
        self.action_space = action_space
        self.net = mlp(observation_dim + action_input_dim(action_space), 1, net_arch)

    def inputs(self, observations: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """The network's input: the state and the encoded action, side by side (what a gradient penalty acts on)."""
        return th.cat([observations.float(), encode_actions(actions, self.action_space)], dim=-1)

    def logits(self, inputs: th.Tensor) -> th.Tensor:
        return self.net(inputs).squeeze(-1)

    def forward(self, observations: th.Tensor, actions: th.Tensor) -> th.Tensor:
        return self.logits(self.inputs(observations, actions))


def marginal(latent_dim: int, device: th.device | str = "cpu") -> Independent:
    """r(c_t): the marginal over sub-task latents, a standard normal as in the paper."""
    zeros = th.zeros(latent_dim, device=device)
    return Independent(Normal(zeros, th.ones_like(zeros)), 1)


def initial_latents(
    n: int, latent_dim: int, distribution: str, rng: np.random.Generator, deterministic: bool = False
) -> np.ndarray:
    """
    c_{-1}, the latent before the first step of an episode: uniform on [-1, 1]^d (the paper), N(0, I), or zero.
    All have mean zero, which is what deterministic acting starts from.
    """
    if deterministic or distribution == "zero":
        return np.zeros((n, latent_dim), dtype=np.float32)
    if distribution == "uniform":
        return rng.uniform(-1.0, 1.0, size=(n, latent_dim)).astype(np.float32)
    if distribution == "normal":
        return rng.standard_normal((n, latent_dim)).astype(np.float32)
    raise ValueError(f"initial_latent={distribution!r} is not supported; expected one of {INITIAL_LATENTS}")
