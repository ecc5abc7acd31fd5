"""Pure, vectorised numpy math of the method: no python-control in here."""

from tsm_analysis.core.direction import Direction, DirectionField, Directionless, SteepestDescent
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.polar import PolarState, cartesian_acceleration, polar_state
from tsm_analysis.core.potential import CorrectedPotential, PaperPotential, Potential, make_potential
from tsm_analysis.core.sliding import sliding_lyapunov, sliding_surface, switching_function, tsm_control
from tsm_analysis.core.tsm import ControlOutput, TSMGains, tsm_controller

__all__ = [
    "ControlOutput",
    "CorrectedPotential",
    "Direction",
    "DirectionField",
    "Directionless",
    "Obstacles",
    "PaperPotential",
    "PolarState",
    "Potential",
    "SteepestDescent",
    "TSMGains",
    "cartesian_acceleration",
    "make_potential",
    "polar_state",
    "sliding_lyapunov",
    "sliding_surface",
    "switching_function",
    "tsm_control",
    "tsm_controller",
]
