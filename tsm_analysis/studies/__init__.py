"""Parameter studies: what they are, where they are registered, how they run.

* :mod:`~tsm_analysis.studies.study`, :mod:`~tsm_analysis.studies.registry`,
  :mod:`~tsm_analysis.studies.runner` (with :mod:`~tsm_analysis.studies.chunks`,
  :mod:`~tsm_analysis.studies.executors`, :mod:`~tsm_analysis.studies.outputs`);
* theory held against simulation, one study per module:
  :mod:`~tsm_analysis.studies.convergence` (convergence and reaching times, order in ``h``),
  :mod:`~tsm_analysis.studies.singularity` (``sup |u_r|`` as ``r -> 0``),
  :mod:`~tsm_analysis.studies.lyapunov` (``L`` and ``S`` along the paper's scenes),
  :mod:`~tsm_analysis.studies.chattering` (the sliding band against ``h``, ``phi``),
  :mod:`~tsm_analysis.studies.robustness` (success rates against ``K`` and ``beta`` scaling);
* the Kalman-filter studies, :mod:`~tsm_analysis.studies.kalman`;
* :mod:`~tsm_analysis.studies.stats`: fits and intervals they share.
"""

from tsm_analysis.studies.outputs import write_outputs
from tsm_analysis.studies.registry import get_study, register, studies, study_names
from tsm_analysis.studies.runner import DEFAULT_CHUNK_SIZE, RunOptions, chunked, run_study
from tsm_analysis.studies.study import Study

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "RunOptions",
    "Study",
    "chunked",
    "get_study",
    "register",
    "run_study",
    "studies",
    "study_names",
    "write_outputs",
]
