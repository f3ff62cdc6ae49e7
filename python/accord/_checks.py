"""Argument checks of the Python layer, in one place and one wording.

Each check takes the exception class to raise, so that a module's errors stay its own
(``FeatureError`` from the features, ``RegistrationError`` from the registration, ...).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["integer", "nonneg", "number", "positive"]


def number(value: object, what: str, error: type[Exception]) -> float:
    """``value`` as a float; ``error`` unless it is a real number (bools are not)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise error(f"{what} must be a number, got {type(value).__name__}")
    return float(value)


def positive(value: object, what: str, error: type[Exception]) -> float:
    """``value`` as a finite float ``> 0``, else ``error``."""
    x = number(value, what, error)
    if not (math.isfinite(x) and x > 0.0):
        raise error(f"{what} must be finite and > 0, got {value!r}")
    return x


def nonneg(value: object, what: str, error: type[Exception]) -> float:
    """``value`` as a finite float ``>= 0``, else ``error``."""
    x = number(value, what, error)
    if not (math.isfinite(x) and x >= 0.0):
        raise error(f"{what} must be finite and >= 0, got {value!r}")
    return x


def integer(
    value: object, what: str, error: type[Exception], minimum: int = 0, maximum: int = 2**64 - 1
) -> int:
    """``value`` as an int in ``minimum..maximum``, else ``error`` (bools are not integers)."""
    if (
        isinstance(value, (bool, np.bool_))
        or not isinstance(value, numbers.Integral)
        or not minimum <= int(value) <= maximum
    ):
        bounds = f">= {minimum}" if maximum == 2**64 - 1 else f"in {minimum}..{maximum}"
        raise error(f"{what} must be an integer {bounds}, got {value!r}")
    return int(value)
