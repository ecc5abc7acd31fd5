"""Theory held against simulation, one study per module.

Each module defines a table function, a figure function and registers a
:class:`~tsm_analysis.sweeps.Study` (``tsm-analysis sweep NAME``):

* :mod:`.convergence`: convergence and reaching times, order in ``h``;
* :mod:`.singularity`: ``sup |u_r|`` as ``r -> 0``, on and off the surface;
* :mod:`.lyapunov`: ``L`` and ``S`` along the paper's scenes;
* :mod:`.chattering`: the sliding band and control variation against ``h``, ``phi``;
* :mod:`.robustness`: success rates against ``K`` and the ``beta`` scaling rule.
"""

from tsm_analysis.analysis import chattering, convergence, lyapunov, robustness, singularity

__all__ = ["chattering", "convergence", "lyapunov", "robustness", "singularity"]
