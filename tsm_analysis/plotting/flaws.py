"""One figure per flaw the paper does not name, from the reproduction's runs.

* ``offset-minimum``: the paper potential's minimum is not the target;
* ``polar-singularity``: the polar law's ``1/r`` terms near ``r = 0`` in a sampled loop;
* ``no-feedforward``: the target's acceleration as an undominated disturbance;
* ``length-unit``: the same scene in another unit moves differently;
* ``hessian-spikes``: ``beta'`` grows as an obstacle gets near;
* ``sampling``: the sliding band and the residual range depend on ``h``.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from tsm_analysis.plotting.scene import draw_obstacles
from tsm_analysis.plotting.style import ROBOT_COLOUR, TARGET_COLOUR, paper_style
from tsm_analysis.results import SimulationResult
from tsm_analysis.results.replay import direction_along, other_robots, range_term
from tsm_analysis.scenario.plan import robot_field

SHADES = ("black", "tab:blue", "tab:orange", "tab:green", "tab:red")


def offset_minimum_figure(paper: SimulationResult, corrected: SimulationResult, index: int = 0) -> Figure:
    """Range against time for both potentials, and the paper potential near the target.

    Parameters
    ----------
    paper, corrected : SimulationResult
        The same example with each potential.
    index : int
        Robot shown.

    Returns
    -------
    Figure
        Left: ``r(t)`` (log) with the capture radius; right: contours of the
        paper's ``L`` round the target at the end, its minimum and the robot.
    """
    name = paper.scenario.robot_names[index]
    with paper_style():
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
        for res, label, colour in ((paper, "paper L", "black"), (corrected, "corrected L", "tab:blue")):
            tr = res.robot(name)
            ax1.semilogy(tr.time, np.maximum(tr.r, 1e-8), color=colour, lw=0.8, label=label)
        ax1.axhline(paper.scenario.simulation.capture_radius, color="0.5", ls="--", lw=0.8, label="capture radius")
        ax1.set_xlabel("t (s)")
        ax1.set_ylabel(f"range r of {name}")
        ax1.legend()
        ax1.set_title("the paper's L stops short of the target")
        tr = paper.robot(name)
        k = len(tr.time) - 1
        tgt = tr.target_position[k]
        half = max(3.0 * float(tr.r[k]), 0.15)
        xs = np.linspace(tgt[0] - half, tgt[0] + half, 161)
        ys = np.linspace(tgt[1] - half, tgt[1] + half, 161)
        grid = np.stack(np.meshgrid(xs, ys), axis=-1)
        centres, _ = other_robots(paper, index)
        pot = robot_field(paper.scenario, index).potential
        ev = pot.evaluate(grid, tgt, centres[k])
        cs = ax2.contour(xs, ys, ev.value, levels=20, cmap="Greys", linewidths=0.6)
        ax2.clabel(cs, fontsize=6, fmt="%.3g")
        j = np.unravel_index(np.argmin(ev.value), ev.value.shape)
        ax2.plot(*tgt, "+", color=TARGET_COLOUR, ms=14, mew=1.5, label="target")
        ax2.plot(xs[j[1]], ys[j[0]], "s", mfc="none", color="tab:red", label="minimum of L")
        ax2.plot(*tr.position[k], "o", color=ROBOT_COLOUR, ms=5, label=f"{name} at t = {tr.time[k]:.1f} s")
        ax2.set_aspect("equal")
        ax2.legend(loc="upper right", fontsize=7)
        ax2.set_title(f"paper L near the target: minimum {np.hypot(xs[j[1]] - tgt[0], ys[j[0]] - tgt[1]):.3f} off")
        fig.suptitle(f"{paper.scenario.name}: grad L(target) = grad(sum lambda/V) != 0")
        fig.tight_layout()
    return fig


def polar_singularity_figure(tiny: SimulationResult, default: SimulationResult) -> Figure:
    """The polar law run down to ``r ~ 0``: the range and the range term of ``u_r``.

    Parameters
    ----------
    tiny : SimulationResult
        The run with a hold radius of 1e-6 (polar law almost to the target).
    default : SimulationResult
        The same scene with the scenario's hold radius.

    Returns
    -------
    Figure
        Left: ``r`` against time for both runs; right: the range term of
        ``u_r`` against ``r`` in the first run, with its on-surface size
        ``(m/n) b_r^2 r^((2m-n)/n)`` and the off-surface growth
        ``(m/n) K h r^((m-n)/n)`` of a sampled law whose ``|S1|`` is ``O(K h)``.
    """
    sc = tiny.scenario
    m, n, K, h = sc.controller.m, sc.controller.n, sc.controller.K, sc.simulation.h
    with paper_style():
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
        for res, label, colour in (
            (tiny, f"hold radius {tiny.scenario.hold_radius:g}", "tab:red"),
            (default, f"hold radius {default.scenario.hold_radius:g}", "black"),
        ):
            for i, name in enumerate(res.scenario.robot_names):
                tr = res.robot(name)
                ls = "-" if i == 0 else "--"
                ax1.semilogy(tr.time, np.maximum(tr.r, 1e-8), color=colour, ls=ls, lw=0.8, label=f"{name}, {label}")
        ax1.set_xlabel("t (s)")
        ax1.set_ylabel("range r")
        ax1.legend(fontsize=7)
        ax1.set_title("range")
        for i, name in enumerate(sc.robot_names):
            r, term, _ = range_term(tiny, i)
            ax2.loglog(r, term + 1e-12, ".", ms=1.2, color=SHADES[i + 1], label=f"{name}: |b_r (m/n) r^(-2/5) r'|")
        rr = np.geomspace(1e-6, 3.0, 50)
        ax2.loglog(rr, (m / n) * rr ** ((2 * m - n) / n), "k--", lw=0.8, label="on the surface: (m/n) r^(1/5)")
        ax2.loglog(
            rr,
            (m / n) * K * h * rr ** ((m - n) / n),
            ":",
            color="tab:red",
            lw=1.0,
            label="|S1| = K h off it: (m/n) K h r^(-2/5)",
        )
        ax2.set_xlabel("range r")
        ax2.set_ylabel("range term of u_r")
        ax2.set_ylim(1e-4, 1e2)
        ax2.legend(fontsize=7, markerscale=6)
        ax2.set_title(f"polar law to r = {tiny.scenario.hold_radius:g}")
        fig.suptitle(f"{sc.name}: 2m > n bounds u_r on the sliding surface only")
        fig.tight_layout()
    return fig


def feedforward_figure(with_ff: SimulationResult, without: SimulationResult) -> Figure:
    """Tracking with and without the target's acceleration fed forward.

    Parameters
    ----------
    with_ff, without : SimulationResult
        The same scene with and without feed-forward.

    Returns
    -------
    Figure
        ``r`` and ``u_theta`` against time.
    """
    with paper_style():
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
        for res, label, colour in ((with_ff, "fed forward", "black"), (without, "not fed forward", "tab:red")):
            for i, name in enumerate(res.scenario.robot_names):
                tr = res.robot(name)
                ls = "-" if i == 0 else "--"
                ax1.semilogy(tr.time, np.maximum(tr.r, 1e-8), color=colour, ls=ls, lw=0.8, label=f"{name}, {label}")
                ax2.plot(tr.time, tr.u_theta, color=colour, ls=ls, lw=0.5)
        ax1.axhline(with_ff.scenario.simulation.capture_radius, color="0.5", ls=":", lw=0.8)
        ax1.set_ylabel("range r")
        ax1.legend(fontsize=7)
        ax2.set_ylabel("u_theta")
        ax2.set_xlabel("t (s)")
        omega = with_ff.scenario.robots[0].target.omega
        fig.suptitle(f"{with_ff.scenario.name}, targets at {omega:g} rad/s: a_t . e_th / r enters theta''")
        fig.tight_layout()
    return fig


def length_unit_figure(runs: Mapping[float, SimulationResult]) -> Figure:
    """Paths of one scene simulated in several length units, drawn back in the first.

    Parameters
    ----------
    runs : mapping
        Length scale -> result (1.0 for the original).

    Returns
    -------
    Figure
        The scene with each run's paths divided by its scale.
    """
    base = runs[1.0]
    with paper_style():
        fig, ax = plt.subplots(figsize=(5.5, 5.5))
        draw_obstacles(ax, base.scenario)
        for (scale, res), colour in zip(sorted(runs.items()), SHADES, strict=False):
            for i, name in enumerate(res.scenario.robot_names):
                tr = res.robot(name)
                conv = res.metrics[name]["convergence_time"]
                label = f"unit x{1 / scale:g}: {name} " + ("not converged" if conv is None else f"{conv:.2f} s")
                ax.plot(*(tr.position / scale).T, color=colour, ls="-" if i == 0 else "--", lw=0.9, label=label)
        ax.legend(fontsize=6, loc="lower left")
        ax.set_title(f"{base.scenario.name} in three length units (lambda scaled so L is the same field)")
    return fig


def hessian_figure(result: SimulationResult) -> Figure:
    """``|beta_r'|`` and ``|beta_theta'|`` against clearance along a run.

    Parameters
    ----------
    result : SimulationResult
        A run that passes near walls (7.1).

    Returns
    -------
    Figure
        Log-log scatter of the rates against the clearance, both robots.
    """
    with paper_style():
        fig, ax = plt.subplots(figsize=(6, 4.5))
        for i, name in enumerate(result.scenario.robot_names):
            tr = result.robot(name)
            d = direction_along(result, i)
            conv = result.metrics[name]["convergence_time"]
            upto = tr.time <= (conv if conv is not None else tr.time[-1])
            gap = np.maximum(tr.clearance[upto], 1e-6)
            ax.loglog(
                gap, np.abs(d.beta_r_dot[upto]) + 1e-9, ".", ms=1.5, color=SHADES[2 * i], label=f"{name} |beta_r'|"
            )
            ax.loglog(
                gap,
                np.abs(d.beta_theta_dot[upto]) + 1e-9,
                ".",
                ms=1.5,
                color=SHADES[2 * i + 1],
                label=f"{name} |beta_theta'|",
            )
        g = np.geomspace(0.3, 3.0, 20)
        ax.loglog(g, 0.5 * g**-3.0, color="0.5", lw=0.8, ls="--", label="slope -3 (lambda/V^3)")
        ax.set_xlabel("clearance to the nearest obstacle")
        ax.set_ylabel("rate of the sliding parameters (1/s)")
        ax.legend(fontsize=7, markerscale=6)
        ax.set_title(f"{result.scenario.name}: beta' from the Hessian of L, until convergence")
    return fig


def sampling_figure(runs: Mapping[float, SimulationResult]) -> Figure:
    """The sliding band and the residual range against the step size.

    Parameters
    ----------
    runs : mapping
        Step size -> result of the same scene.

    Returns
    -------
    Figure
        Log-log: ``max |S1|`` in tracking mode (after the reaching time) and
        the final range of each robot against ``h``, with the ``2 K h`` band.
    """
    hs = np.array(sorted(runs))
    with paper_style():
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
        names = runs[hs[0]].scenario.robot_names
        for i, name in enumerate(names):
            band, final, conv = [], [], []
            for h in hs:
                res = runs[h]
                tr = res.robot(name)
                t_reach = res.metrics[name]["reaching_time"]
                after = tr.time > (t_reach if t_reach is not None else tr.time[-1])
                band.append(float(np.max(np.abs(tr.S1[after]))) if after.any() else np.nan)
                final.append(res.metrics[name]["final_range"])
                conv.append(res.metrics[name]["convergence_time"])
            ax1.loglog(hs, band, "o-", color=SHADES[i], label=f"{name} max |S1| in tracking mode")
            ax2.semilogx(
                hs, [np.nan if c is None else c for c in conv], "o-", color=SHADES[i], label=f"{name} convergence time"
            )
        K = runs[hs[0]].scenario.controller.K
        ax1.loglog(hs, 2 * K * hs, "--", color="0.5", label="2 K h")
        ax1.set_xlabel("step size h")
        ax1.legend(fontsize=7)
        ax1.set_title("a sampled sgn law holds S only to O(K h)")
        ax2.set_xlabel("step size h")
        ax2.set_ylabel("convergence time (s)")
        ax2.legend(fontsize=7)
        ax2.set_title("reported times depend on h")
        fig.suptitle(f"{runs[hs[0]].scenario.name}: sampling")
        fig.tight_layout()
    return fig
