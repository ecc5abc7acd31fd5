"""python-control blocks: thin ``ct.nlsys`` wrappers around :mod:`tsm_analysis.core`.

Each builder returns one named block; wire them with ``ct.interconnect`` by
signal name (``notebooks/01_block_diagram`` does it by hand,
:func:`tsm_analysis.closed_loop <tsm_analysis.engines.interconnect.closed_loop>` for a whole scenario).
"""

from tsm_analysis.blocks.actuator import (
    actuator_blocks,
    delay_block,
    lag_block,
    rate_limit_block,
    saturation_block,
)
from tsm_analysis.blocks.baselines import (
    FILTER_OUTPUTS,
    cbf_filter_block,
    khatib_controller_block,
    mpc_controller_block,
    pd_controller_block,
)
from tsm_analysis.blocks.controller import CONTROLLER_OUTPUTS, controller_inputs, tsm_controller_block
from tsm_analysis.blocks.estimator import kalman_estimator
from tsm_analysis.blocks.measurement import measurement_block
from tsm_analysis.blocks.plant import point_mass
from tsm_analysis.blocks.targets import target_generator

__all__ = [
    "CONTROLLER_OUTPUTS",
    "FILTER_OUTPUTS",
    "actuator_blocks",
    "cbf_filter_block",
    "controller_inputs",
    "delay_block",
    "kalman_estimator",
    "khatib_controller_block",
    "lag_block",
    "measurement_block",
    "mpc_controller_block",
    "pd_controller_block",
    "point_mass",
    "rate_limit_block",
    "saturation_block",
    "target_generator",
    "tsm_controller_block",
]
