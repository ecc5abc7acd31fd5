"""Scenes to scale: walls, discs, robot and target paths, cross-hairs, robot discs.

Lengths are drawn in the scenario's own units with an equal aspect ratio, so
obstacles, walls and the robots' discs appear at their true size.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from tsm_analysis.plotting.style import (
    COLLISION_COLOUR,
    OBSTACLE_COLOUR,
    ROBOT_COLOUR,
    SCENE_SIZE,
    TARGET_COLOUR,
    WALL_COLOUR,
    paper_style,
    robot_line,
)
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario

MARGIN = 0.4


def scene_limits(scenario: Scenario) -> tuple[float, float, float, float]:
    """Axis limits that frame the walls (or the robots and discs without walls).

    Parameters
    ----------
    scenario : Scenario
        The scene.

    Returns
    -------
    tuple of float
        ``(xmin, xmax, ymin, ymax)``.
    """
    pts = [np.asarray(w.point) for w in scenario.walls]
    pts += [np.asarray(r.position) for r in scenario.robots]
    pts += [np.asarray(d.centre) + s * d.radius for d in scenario.discs for s in (-1.0, 1.0)]
    arr = np.array(pts)
    lo, hi = arr.min(axis=0) - MARGIN, arr.max(axis=0) + MARGIN
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


def draw_obstacles(ax: Axes, scenario: Scenario) -> None:
    """Draw the walls (as lines across the view) and the stationary discs, to scale.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    scenario : Scenario
        The scene.

    Returns
    -------
    None
        Draws on `ax` and sets its limits.
    """
    xmin, xmax, ymin, ymax = scene_limits(scenario)
    span = max(xmax - xmin, ymax - ymin)
    for w in scenario.walls:
        p, n = np.asarray(w.point), np.asarray(w.normal)
        tangent = np.array([-n[1], n[0]])
        ends = np.array([p - 2 * span * tangent, p + 2 * span * tangent])
        ax.plot(ends[:, 0], ends[:, 1], color=WALL_COLOUR, lw=2.5, solid_capstyle="butt", zorder=1)
        outside = ends - 0.5 * span * n
        ax.fill([*ends[:, 0], *outside[::-1, 0]], [*ends[:, 1], *outside[::-1, 1]], color="0.9", zorder=0)
    for d in scenario.discs:
        ax.add_patch(Circle(d.centre, d.radius, fc=OBSTACLE_COLOUR, ec="black", lw=0.8, zorder=2))
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def _end_index(result: SimulationResult, name: str, t: float | None) -> int:
    time = result.time
    end = len(time) if t is None else int(np.searchsorted(time, t, side="right"))
    hit = result.metrics[name]["collision_time"]
    if hit is not None:
        end = min(end, int(np.searchsorted(time, hit, side="right")))
    return max(end, 1)


def draw_paths(ax: Axes, result: SimulationResult, t: float | None = None) -> None:
    """Robot paths in black and target paths in blue, up to time `t`.

    A robot's path stops at its collision (marked with a red cross).

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : SimulationResult
        The run.
    t : float, optional
        Last time drawn (default: the whole run).

    Returns
    -------
    None
        Draws on `ax`.
    """
    for i, name in enumerate(result.scenario.robot_names):
        tr = result.robot(name)
        end = _end_index(result, name, t)
        tend = len(tr.time) if t is None else int(np.searchsorted(tr.time, t, side="right"))
        ls = robot_line(i)
        ax.plot(*tr.target_position[: max(tend, 1)].T, color=TARGET_COLOUR, ls=ls, lw=1.0, zorder=3)
        ax.plot(*tr.position[:end].T, color=ROBOT_COLOUR, ls=ls, zorder=4, label=f"{name} path")
        ax.plot(*tr.position[0], "o", color=ROBOT_COLOUR, ms=3, zorder=5)
        hit = result.metrics[name]["collision_time"]
        if hit is not None and (t is None or hit <= t):
            ax.plot(*tr.position[end - 1], "x", color=COLLISION_COLOUR, ms=9, mew=2, zorder=7)


def draw_state(ax: Axes, result: SimulationResult, t: float) -> None:
    """Targets as cross-hairs and robots as discs of their true radius at time `t`.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    result : SimulationResult
        The run.
    t : float
        Time of the snapshot.

    Returns
    -------
    None
        Draws on `ax`.
    """
    for i, spec in enumerate(result.scenario.robots):
        tr = result.robot(spec.name)
        k = min(_end_index(result, spec.name, t), len(tr.time)) - 1
        kt = min(int(np.searchsorted(tr.time, t, side="right")), len(tr.time)) - 1
        tx, ty = tr.target_position[kt]
        ax.plot(tx, ty, "+", color=TARGET_COLOUR, ms=12, mew=1.4, zorder=6)
        ax.add_patch(Circle((tx, ty), 0.15, fc="none", ec=TARGET_COLOUR, lw=1.0, zorder=6))
        x, y = tr.position[k]
        if spec.radius > 0:
            ax.add_patch(Circle((x, y), spec.radius, fc="white", ec=ROBOT_COLOUR, lw=1.2, zorder=6))
        else:
            ax.plot(x, y, "o", color=ROBOT_COLOUR, ms=4, zorder=6)
        ax.annotate(f"R{i + 1}", (x, y), xytext=(6, 6), textcoords="offset points", fontsize=8, zorder=8)


def scene_figure(result: SimulationResult, t: float | None = None, title: str | None = None) -> Figure:
    """The scene of a run: obstacles, paths up to `t`, and the state at `t`.

    Parameters
    ----------
    result : SimulationResult
        The run.
    t : float, optional
        Snapshot time (default: the end of the run).
    title : str, optional
        Axes title.

    Returns
    -------
    Figure
        One axes, equal aspect.
    """
    t_snap = float(result.time[-1]) if t is None else float(t)
    with paper_style():
        fig, ax = plt.subplots(figsize=SCENE_SIZE)
        draw_obstacles(ax, result.scenario)
        draw_paths(ax, result, t_snap)
        draw_state(ax, result, t_snap)
        ax.set_title(title or f"{result.scenario.name}, t = {t_snap:.2f} s")
    return fig


def snapshot_times(result: SimulationResult, mover: int = 1) -> dict[str, float]:
    """The three 7.3 snapshot times (paper Figures 4-6), from events of the run.

    Parameters
    ----------
    result : SimulationResult
        The 7.3 run.
    mover : int
        Index of the robot that goes round the others (robot 2).

    Returns
    -------
    dict
        ``'mobile'``: when `mover` passes closest to another robot (Figure 4,
        "accelerating around the mobile obstacle"); ``'stationary'``: when it
        is closest to the origin disc (Figure 5, "confronted by the stationary
        obstacle"); ``'final'``: its convergence, or the end (Figure 6).
    """
    sc = result.scenario
    names = sc.robot_names
    tr = result.robot(names[mover])
    end = _end_index(result, names[mover], None)
    gaps = [
        np.hypot(*(tr.position[:end] - result.robot(n).position[:end]).T) for j, n in enumerate(names) if j != mover
    ]
    k_mobile = int(np.argmin(np.min(gaps, axis=0)))
    centre = np.asarray(sc.discs[0].centre) if sc.discs else np.zeros(2)
    k_disc = int(np.argmin(np.hypot(*(tr.position[:end] - centre).T)))
    conv = result.metrics[names[mover]]["convergence_time"]
    final = float(result.time[end - 1]) if conv is None else float(conv)
    return {"mobile": float(result.time[k_mobile]), "stationary": float(result.time[k_disc]), "final": final}
