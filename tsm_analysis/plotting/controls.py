"""Control plots: ``u_r``, ``u_theta`` and the Cartesian ``|a|`` of each robot against time.

The switch to tracking mode (the reaching time, where ``max(|S1|, |S2|)``
first enters the sliding band) is marked with a vertical line per robot, the
convergence (range at the capture radius) with a dotted one.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from tsm_analysis.plotting.style import CONTROL_SIZE, ROBOT_COLOUR, paper_style
from tsm_analysis.results import CONTROL_SIGNALS, SimulationResult, control_signal

ROBOT_SHADES = (ROBOT_COLOUR, "0.55", "tab:brown", "tab:purple")
LABELS = {"u_r": "u_r  (r'')", "u_theta": "u_theta  (theta'')", "|a|": "|a|  (Cartesian)"}


def control_figure(result: SimulationResult, title: str | None = None, clip: float | None = None) -> Figure:
    """Three stacked panels, ``u_r``, ``u_theta`` and ``|a|``, both robots in each.

    Parameters
    ----------
    result : SimulationResult
        The run.
    title : str, optional
        Figure title.
    clip : float, optional
        Symmetric y-limit; default fits every robot's data up to its collision.

    Returns
    -------
    Figure
        Three axes sharing the time axis.
    """
    names = result.scenario.robot_names
    with paper_style():
        fig, axes = plt.subplots(len(CONTROL_SIGNALS), 1, figsize=CONTROL_SIZE, sharex=True)
        for ax, sig in zip(axes, CONTROL_SIGNALS, strict=True):
            for i, name in enumerate(names):
                tr = result.robot(name)
                m = result.metrics[name]
                end = len(tr.time)
                if m["collision_time"] is not None:
                    end = int(np.searchsorted(tr.time, m["collision_time"], side="right"))
                shade = ROBOT_SHADES[i % len(ROBOT_SHADES)]
                ax.plot(tr.time[:end], control_signal(tr, sig)[:end], color=shade, lw=0.6, label=name)
                if m["reaching_time"] is not None:
                    ax.axvline(m["reaching_time"], color=shade, ls="--", lw=1.0)
                if m["convergence_time"] is not None:
                    ax.axvline(m["convergence_time"], color=shade, ls=":", lw=1.0)
            if clip is not None:
                ax.set_ylim((-clip if sig != "|a|" else 0.0), clip)
            ax.set_ylabel(LABELS[sig])
            ax.axhline(0.0, color="0.8", lw=0.5, zorder=0)
        axes[0].legend(loc="upper right", ncols=len(names))
        axes[-1].set_xlabel("t (s)")
        fig.suptitle(title or f"{result.scenario.name}: controls (dashed: tracking mode reached; dotted: converged)")
        fig.tight_layout()
    return fig
