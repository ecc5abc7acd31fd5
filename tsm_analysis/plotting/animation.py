"""The 7.3 animation: the scene redrawn frame by frame with matplotlib.animation."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from tsm_analysis.plotting.scene import draw_obstacles, draw_paths, draw_state
from tsm_analysis.plotting.style import SCENE_SIZE, paper_style
from tsm_analysis.results import SimulationResult


def frame_times(result: SimulationResult, frame_step: float) -> np.ndarray:
    """Snapshot times from 0 to the end of the run, `frame_step` apart.

    Parameters
    ----------
    result : SimulationResult
        The run.
    frame_step : float
        Simulated seconds between frames, > 0.

    Returns
    -------
    ndarray
        Frame times, the last one the end of the run.
    """
    if frame_step <= 0:
        raise ValueError(f"frame_step: expected a positive time step, got {frame_step!r}")
    end = float(result.time[-1])
    times = np.arange(0.0, end, frame_step)
    return np.append(times, end)


def animate(result: SimulationResult, path: Path, frame_step: float = 0.1, fps: int = 10, dpi: int = 80) -> Path:
    """Write the run as an animated GIF (paths growing, robots and cross-hairs moving).

    Parameters
    ----------
    result : SimulationResult
        The run.
    path : Path
        Output ``.gif`` file (its folder is created).
    frame_step : float
        Simulated seconds per frame.
    fps : int
        Frames per second of the GIF.
    dpi : int
        Resolution of each frame.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    times = frame_times(result, frame_step)
    with paper_style():
        fig, ax = plt.subplots(figsize=SCENE_SIZE)

        def draw(k: int) -> list:
            ax.clear()
            draw_obstacles(ax, result.scenario)
            draw_paths(ax, result, times[k])
            draw_state(ax, result, times[k])
            ax.set_title(f"{result.scenario.name}, t = {times[k]:.1f} s")
            return []

        anim = FuncAnimation(fig, draw, frames=len(times), blit=False)
        anim.save(path, writer=PillowWriter(fps=fps), dpi=dpi)
        plt.close(fig)
    return path
