"""A run's signals against time: a panel per quantity, a column per robot.

Named after python-control's ``time_response_plot``, for a toolkit result.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from tsm_analysis.plotting.style import paper_style
from tsm_analysis.results import SimulationResult
from tsm_analysis.results.result import DEFAULT_PLOT_SIGNALS

#: Panel -> (label, the robot-trace arrays drawn in it, log scale).
PANELS: dict[str, tuple[str, tuple[str, ...], bool]] = {
    "position": ("position", ("position",), False),
    "r": ("range r", ("r",), True),
    "S": ("S1, S2", ("S1", "S2"), False),
    "controls": ("u_r, u_theta", ("u_r", "u_theta"), False),
    "acceleration": ("a (command)", ("acceleration",), False),
    "clearance": ("clearance", ("clearance",), False),
}
DEFAULT_PANELS = DEFAULT_PLOT_SIGNALS


def time_response_plot(
    result: SimulationResult,
    signals: Sequence[str] = DEFAULT_PANELS,
    robots: Sequence[str] | None = None,
) -> tuple[Figure, np.ndarray]:
    """A run's signals against time: a row per quantity, a column per robot.

    Parameters
    ----------
    result : SimulationResult
        The run.
    signals : sequence of str
        Panels, from :data:`~tsm_analysis.plotting.response.PANELS`: ``position``, ``r`` (log scale), ``S``
        (``S1`` and ``S2``), ``controls`` (``u_r``, ``u_theta``),
        ``acceleration``, ``clearance``. Default: position, range, S, controls.
    robots : sequence of str, optional
        Robots to draw (default every robot).

    Returns
    -------
    fig : Figure
        The figure.
    axes : ndarray of Axes
        ``(len(signals), len(robots))``, as python-control's plot functions
        return their axes array.
    """
    unknown = [s for s in signals if s not in PANELS]
    if unknown or not signals:
        raise ValueError(f"signals: expected some of {tuple(PANELS)}, got {list(signals)!r}")
    names = list(result.scenario.robot_names if robots is None else robots)
    missing = [n for n in names if n not in result.scenario.robot_names]
    if missing or not names:
        raise ValueError(f"robots: expected some of {result.scenario.robot_names}, got {list(names)!r}")
    with paper_style():
        fig, axes = plt.subplots(
            len(signals), len(names), figsize=(4.5 * len(names), 2.0 * len(signals)), sharex=True, squeeze=False
        )
        for j, name in enumerate(names):
            tr = result.robot(name)
            for i, panel in enumerate(signals):
                label, fields, log = PANELS[panel]
                ax: Axes = axes[i, j]
                for field in fields:
                    values = getattr(tr, field)
                    if values.ndim == 2:
                        for k, axis in enumerate("xy"):
                            ax.plot(tr.time, values[:, k], lw=0.8, label=f"{field} {axis}")
                    else:
                        ax.plot(tr.time, np.maximum(values, 1e-12) if log else values, lw=0.8, label=field)
                if log:
                    ax.set_yscale("log")
                if len(fields) > 1 or values.ndim == 2:
                    ax.legend(fontsize=7, loc="upper right")
                ax.set_ylabel(label)
                if i == 0:
                    ax.set_title(name)
            axes[-1, j].set_xlabel("time (s)")
        fig.tight_layout()
    return fig, axes


__all__ = ["DEFAULT_PANELS", "PANELS", "time_response_plot"]
