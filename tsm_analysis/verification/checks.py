"""One theory check: a closed-form value, a measurement, and the rule that compares them."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Check:
    """One theory check.

    Parameters
    ----------
    case : str
        What is checked.
    theory : float
        The closed-form value.
    measure : callable
        Runs the simulation and returns the measured value.
    tolerance : float
        Largest relative error that passes.
    bound : bool
        If True the check passes when measured <= theory (an upper bound).
    absolute : bool
        If True `tolerance` bounds the absolute error ``|measured - theory|``
        (for a theory value of 0, e.g. an exponent or a count).
    """

    case: str
    theory: float
    measure: Callable[[], float]
    tolerance: float
    bound: bool = False
    absolute: bool = False


#: Relative tolerance of the theory checks in each mode: a sampled sgn law is
#: accurate to O(h); the ideal engine to its integrator's tolerance.
TOLERANCES = {"sampled": 1e-2, "ideal": 1e-6}

__all__ = ["TOLERANCES", "Check"]
