"""Deprecated alias of :mod:`tsm_analysis.engines.batch` (removed in 0.3)."""

import warnings

from tsm_analysis.engines.batch import *  # noqa: F403
from tsm_analysis.engines.batch import __all__  # noqa: F401

warnings.warn(
    "tsm_analysis.batch is now tsm_analysis.engines.batch (tsm_analysis.simulate_batch at the top level)",
    DeprecationWarning,
    stacklevel=2,
)
