"""The figures' shared style: the paper's colours, sizes and how figures are saved.

The paper draws robot paths in black and target paths in blue (section 7);
everything else here is this project's choice, kept in one place.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from pathlib import Path

import matplotlib.pyplot as plt
from matplotlib.figure import Figure

ROBOT_COLOUR = "black"
TARGET_COLOUR = "tab:blue"
OBSTACLE_COLOUR = "0.55"
WALL_COLOUR = "0.25"
COLLISION_COLOUR = "tab:red"
#: Line styles that tell robot 1 from robot 2 while both stay black.
ROBOT_LINES = ("-", "--", "-.", ":")
#: Resolution of the PNGs: small enough to commit, fine enough to read.
DPI = 120
SCENE_SIZE = (5.0, 5.0)
CONTROL_SIZE = (7.0, 6.0)

_RC = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "lines.linewidth": 1.1,
    "axes.grid": False,
    "savefig.bbox": "tight",
    "pdf.fonttype": 42,
}


@contextlib.contextmanager
def paper_style() -> Iterator[None]:
    """Apply the figures' rc settings inside a ``with`` block.

    Returns
    -------
    contextlib.AbstractContextManager
        The rc context.
    """
    with plt.rc_context(_RC):
        yield


def robot_line(index: int) -> str:
    """Line style of robot `index` (0-based).

    Parameters
    ----------
    index : int
        Robot index.

    Returns
    -------
    str
        A matplotlib line style.
    """
    return ROBOT_LINES[index % len(ROBOT_LINES)]


def save_figure(fig: Figure, stem: Path, formats: Sequence[str] = ("png", "pdf")) -> list[Path]:
    """Save `fig` as ``stem.png`` and ``stem.pdf`` and close it.

    Parameters
    ----------
    fig : Figure
        The figure.
    stem : Path
        Output path without suffix (its folder is created).
    formats : sequence of str
        File suffixes to write.

    Returns
    -------
    list of Path
        The files written.
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = stem.with_name(f"{stem.name}.{fmt}")
        fig.savefig(path, dpi=DPI)
        paths.append(path)
    plt.close(fig)
    return paths
