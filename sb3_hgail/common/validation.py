"""Checks of numeric hyperparameters at construction, so that a bad value fails there with its name and range."""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np


class Range(NamedTuple):
    """
    What a hyperparameter accepts.

    :param low: the smallest accepted value
    :param open_low: whether ``low`` itself is refused (a strict ``> low``)
    :param integer: whether it must be an integer (``bool`` is not one here)
    :param optional: whether ``None`` is accepted too
    :param high: the largest accepted value
    """

    low: float
    open_low: bool = False
    integer: bool = False
    optional: bool = False
    high: float = math.inf

    def describe(self) -> str:
        kind = "an integer" if self.integer else "a finite number"
        bound = f"{'>' if self.open_low else '>='} {self.low:g}" + (f" and <= {self.high:g}" if self.high < math.inf else "")
        return f"{'None or ' if self.optional else ''}{kind} {bound}"

    def accepts(self, value: Any) -> bool:
        if value is None:
            return self.optional
        # bool is an int to Python, but latent_dim=True is a mistake, not a size of one.
        if isinstance(value, bool | np.bool_):
            return False
        if self.integer and not isinstance(value, int | np.integer):
            return False
        if not isinstance(value, int | float | np.integer | np.floating) or not math.isfinite(value):
            return False
        return (value > self.low if self.open_low else value >= self.low) and value <= self.high


def check_range(name: str, value: Any, accepted: Range) -> None:
    """Raise a ValueError naming ``name`` and what it accepts unless ``value`` lies in ``accepted``."""
    if not accepted.accepts(value):
        raise ValueError(f"{name} must be {accepted.describe()}, got {value!r}")


def check_choice(name: str, value: Any, choices: tuple[str, ...]) -> None:
    """Raise a ValueError naming ``name`` and its choices unless ``value`` is one of them."""
    if value not in choices:
        raise ValueError(f"{name}={value!r} is not supported; expected one of {choices}")


def check_hyperparameters(values: dict[str, Any], ranges: dict[str, Range]) -> None:
    """Check each of ``values`` named in ``ranges``; the first one out of its range raises a ValueError."""
    for name, accepted in ranges.items():
        check_range(name, values[name], accepted)


def check_schedule(name: str, schedule: Any, accepted: Range, points: tuple[float, ...] = (1.0, 0.5, 0.0)) -> None:
    """
    A schedule of SB3's ``progress_remaining`` (1 at the start of training, 0 at the end): its values at ``points``
    must lie in ``accepted``, else a ValueError names ``name``, the point and what it accepts.
    """
    for progress in points:
        try:
            value = schedule(progress)
        except Exception as error:
            raise ValueError(f"{name} is a schedule that fails at progress_remaining={progress:g}: {error!r}") from error
        if not accepted.accepts(value):
            raise ValueError(
                f"{name} must be {accepted.describe()} at every point of training, "
                f"got {value!r} at progress_remaining={progress:g}"
            )


def check_layer_sizes(name: str, sizes: Any) -> None:
    """Hidden layer sizes: a list (or tuple) of integers >= 1, possibly empty (a linear map)."""
    layer = Range(1, integer=True)
    if not isinstance(sizes, list | tuple) or not all(layer.accepts(size) for size in sizes):
        raise ValueError(f"{name} must be a list of integers >= 1, got {sizes!r}")
