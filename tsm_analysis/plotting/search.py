"""Figures of the joint search: maps of claims over two parameters, Sobol' indices per claim.

Both take the search's tables (pandas DataFrames with the columns that
:mod:`tsm_analysis.paper.search.run` writes), so they draw a committed CSV as
well as a fresh run.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from tsm_analysis.plotting.style import paper_style

#: 7.1's time claims drawn on its map: key, the level, the band's half-width (0: a contour).
TIME_LINES_71 = (
    ("tracking mode reached [S1, S2]", 2.0, 0.0, "reaching 2 s"),
    ("convergence [r]", 5.0, 1.0, "convergence 5 s +- 20 %"),
)


def _grid(part: pd.DataFrame, column: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    xs = np.sort(part["map_x"].unique())
    ys = np.sort(part["map_y"].unique())
    z = np.full((len(ys), len(xs)), np.nan)
    for _, row in part.iterrows():
        z[np.searchsorted(ys, row["map_y"]), np.searchsorted(xs, row["map_x"])] = row[column]
    return xs, ys, z


def map_figure(
    table: pd.DataFrame,
    example: str,
    x_label: str,
    y_label: str,
    claims: int,
    b: tuple[float, float] | None = None,
    log_y: bool = False,
    together: tuple[str, ...] = (),
) -> Figure:
    """Claims held over a map's grid, with 7.1's time contours.

    Parameters
    ----------
    table : pandas.DataFrame
        Search rows; the ``map`` stage rows of `example` are drawn
        (``map_x``, ``map_y``, ``held`` and the claims' ``: x`` columns).
    example : str
        The example.
    x_label, y_label : str
        Axis labels.
    claims : int
        Claim rows of the example (the colour scale's top).
    b : tuple of float, optional
        Where assumption set B lies on the map (a star).
    log_y : bool
        Logarithmic y axis.
    together : tuple of str
        Claim keys whose joint region is hatched (where each holds,
        ``KEY: holds == 'yes'``); empty: every claim.

    Returns
    -------
    Figure
        Colour: claims held (``partly`` counts half); hatched: where the
        claims of `together` all hold; for 7.1 the reaching-time contour at
        2 s and the convergence band 4-6 s.
    """
    part = table[(table["stage"] == "map") & (table["map"] == example) & table["feasible"]]
    if part.empty:
        raise ValueError(f"table: no map rows of {example}")
    xs, ys, held = _grid(part, "held")
    with paper_style():
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        mesh = ax.pcolormesh(xs, ys, held, shading="nearest", cmap="viridis", vmin=0, vmax=claims)
        fig.colorbar(mesh, ax=ax, label=f"claims held (of {claims})")
        if together:
            part = part.assign(_joint=np.all([part[f"{k}: holds"] == "yes" for k in together], axis=0).astype(float))
            _, _, joint = _grid(part, "_joint")
        else:
            joint = (held >= claims).astype(float)
        if np.nanmax(joint) > 0:
            ax.contourf(xs, ys, joint, levels=[0.5, 1.5], colors="none", hatches=["//"])
            ax.fill([], [], color="none", hatch="//", edgecolor="white", label="the claims but the drops all hold")
        if example == "7.1":
            for (key, level, half, label), colour in zip(TIME_LINES_71, ("white", "tab:red"), strict=True):
                column = f"{key}: x"
                if column not in part:
                    continue
                _, _, z = _grid(part, column)
                levels = [level] if half == 0 else [level - half, level + half]
                if np.nanmin(z) < max(levels) and np.nanmax(z) > min(levels):
                    ax.contour(xs, ys, z, levels=levels, colors=colour, linewidths=1.0)
                ax.plot([], [], color=colour, label=label)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=7)
        if b is not None:
            ax.plot([b[0]], [b[1]], marker="*", color="white", mec="black", ms=12, ls="none")
        if log_y:
            ax.set_yscale("log")
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.set_title(f"{example}: claims held about assumption set B (star)")
    return fig


def sobol_figure(sobol: pd.DataFrame, example: str, potential: str = "paper") -> Figure:
    """Total and first-order Sobol' indices of every claim's value, bar per parameter.

    Parameters
    ----------
    sobol : pandas.DataFrame
        The search's Sobol' table.
    example : str
        The example.
    potential : str
        The potential.

    Returns
    -------
    Figure
        One panel per claim: bars of ``ST`` (light) and ``S1`` (dark) with
        their 95 % intervals.
    """
    part = sobol[(sobol["example"] == example) & (sobol["potential"] == potential)]
    if part.empty:
        raise ValueError(f"sobol: no indices of {example} ({potential})")
    claims = list(dict.fromkeys(part["claim"]))
    params = list(dict.fromkeys(part["parameter"]))
    cols = 2
    rows = (len(claims) + cols - 1) // cols
    x = np.arange(len(params))
    with paper_style():
        fig, axes = plt.subplots(rows, cols, figsize=(10, 2.2 * rows), sharex=True, squeeze=False)
        for ax, claim in zip(axes.flat, claims, strict=False):
            c = part[part["claim"] == claim].set_index("parameter").loc[params]
            for col, lo, hi, shade, off in (
                ("ST", "ST_low", "ST_high", "0.7", -0.2),
                ("S1", "S1_low", "S1_high", "0.2", 0.2),
            ):
                v = c[col].to_numpy(dtype=float)
                err = np.abs(np.vstack([v - c[lo].to_numpy(dtype=float), c[hi].to_numpy(dtype=float) - v]))
                ax.bar(
                    x + off, np.nan_to_num(v), width=0.4, color=shade, yerr=np.nan_to_num(err), capsize=1.5, label=col
                )
            ax.set_title(claim, fontsize=8)
            ax.set_ylim(-0.1, 1.1)
        for ax in axes.flat[len(claims) :]:
            ax.set_visible(False)
        for ax in axes[-1]:
            ax.set_xticks(x, params, rotation=60, ha="right", fontsize=7)
        axes.flat[0].legend(fontsize=7)
        fig.suptitle(f"{example} ({potential} potential): Sobol' indices of each claim's measured value")
        fig.tight_layout()
    return fig


__all__ = ["TIME_LINES_71", "map_figure", "sobol_figure"]
