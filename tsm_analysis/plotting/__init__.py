"""Figures in the paper's style: scenes to scale, control plots, the 7.3 animation, the flaws.

* :mod:`.style`: the shared look (colours, sizes, saving PNG and PDF);
* :mod:`.scene`: walls, discs, paths, cross-hairs and robot discs to scale;
* :mod:`.controls`: ``u_r``, ``u_th`` and ``|a|`` against time, switch marked;
* :mod:`.animation`: the 7.3 animation (matplotlib.animation);
* :mod:`.flaws`: one figure per unnamed flaw of the paper (docs/method.md section 8).
"""

from tsm_analysis.plotting.controls import control_figure
from tsm_analysis.plotting.response import time_response_plot
from tsm_analysis.plotting.scene import scene_figure, snapshot_times
from tsm_analysis.plotting.style import paper_style, save_figure

__all__ = ["control_figure", "paper_style", "save_figure", "scene_figure", "snapshot_times", "time_response_plot"]
