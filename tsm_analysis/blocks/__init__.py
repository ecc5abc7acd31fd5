"""python-control blocks: thin ``ct.nlsys`` wrappers around ``tsm_analysis.core``."""

from tsm_analysis.blocks.controller import DIAGNOSTICS, controller_inputs, tsm_controller_block
from tsm_analysis.blocks.plant import point_mass, zoh_step
from tsm_analysis.blocks.targets import target_generator

__all__ = ["DIAGNOSTICS", "controller_inputs", "point_mass", "target_generator", "tsm_controller_block", "zoh_step"]
