"""What the values of a scene's fields are: the predicates the dataclasses and the rules share.

:mod:`tsm_analysis.scenario.spec` builds a wall's unit normal only from a
value these accept, and :mod:`tsm_analysis.scenario.validate` refuses every
other value, naming the field.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np


def is_number(value: Any) -> bool:
    """Whether `value` is a real number: int, float or a numpy number, not a bool.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    bool
        True for ``1``, ``1.5``, ``np.float64(1)``, a 0-d numeric array;
        False for ``True``, ``'1.5'``, None.
    """
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    # bool is an Integral, but a switch given where a gain belongs is a mistake.
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def is_pair(value: Any) -> bool:
    """Whether `value` is a planar vector: two numbers (:func:`is_number`) in a list, tuple or array.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    bool
        True for ``(1, 0.5)``, ``[1, 0]``, ``np.array([1.0, 0.0])``; False for
        ``(True, 0)``, ``('1', 0)``, three numbers, None.
    """
    if isinstance(value, np.ndarray):
        return value.shape == (2,) and value.dtype.kind in "iuf"
    return isinstance(value, (tuple, list)) and len(value) == 2 and all(is_number(v) for v in value)


__all__ = ["is_number", "is_pair"]
