"""The compiled closed-loop step: the law, contact, plant and actuator stages as numba kernels.

:mod:`tsm_analysis.core` is the readable reference, vectorised numpy;
:mod:`~tsm_analysis.kernels.compiled` is the same arithmetic per robot,
compiled, which every engine runs: the batch engine's steps, the ideal
engine's right-hand side and the python-control controller block's output.
:mod:`~tsm_analysis.kernels.law` packs a law's field, obstacles and gains for
it; a field the kernels do not know (one of your own) runs on the reference.
"""

from tsm_analysis.kernels.law import LawArrays, compiled_controller, output_of, pack_law

__all__ = ["LawArrays", "compiled_controller", "output_of", "pack_law"]
