"""Closed-form results, with argument validation: the paper's TSM and the surface family.

* :mod:`~tsm_analysis.theory.terminal`: the paper's terminal sliding mode
  (convergence and reaching times, the ``2m > n`` condition, the disturbance
  bound).
* :mod:`~tsm_analysis.theory.surfaces`: the same results for the surfaces of
  ``core.surfaces`` (NTSM, fast TSM, linear sliding, the Cartesian
  reconstruction).
* :mod:`~tsm_analysis.theory.family`: the registry of the surfaces, each
  entry its law, closed forms, rules and capabilities, and the closed forms
  looked up by a surface's name.
"""

from tsm_analysis.theory.family import (
    surface_convergence_time,
    surface_reaching_time,
    surface_singularity_exponent,
    surface_slide_time,
)
from tsm_analysis.theory.surfaces import (
    cartesian_convergence_time,
    levant_gain_floor,
    ntsm_reaching_time_bound,
    super_twisting_gains_suffice,
)
from tsm_analysis.theory.terminal import (
    angular_sliding_range,
    convergence_time,
    disturbed_reaching_time_bound,
    ideal_sliding_range,
    is_nonsingular,
    reaching_time,
    reaching_time_bound,
    rejects_disturbance,
    singularity_exponent,
)

__all__ = [
    "angular_sliding_range",
    "cartesian_convergence_time",
    "convergence_time",
    "disturbed_reaching_time_bound",
    "ideal_sliding_range",
    "is_nonsingular",
    "levant_gain_floor",
    "ntsm_reaching_time_bound",
    "reaching_time",
    "reaching_time_bound",
    "rejects_disturbance",
    "singularity_exponent",
    "surface_convergence_time",
    "surface_reaching_time",
    "super_twisting_gains_suffice",
    "surface_singularity_exponent",
    "surface_slide_time",
]
