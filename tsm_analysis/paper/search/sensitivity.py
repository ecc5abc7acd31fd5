"""The ``paper-sensitivity`` study: how each claim's measured value moves with the unstated parameters.

Every parameter the paper leaves unstated (docs/method.md, section 7) is varied one at a time
about the assumption set of the built-in ``paper-7.x`` scenarios, for every
example and both potentials, and every claim of :mod:`tsm_analysis.paper.claims`
is measured again. ``tsm-analysis sweep paper-sensitivity`` runs it.

Parameters varied (full range; the quick size takes the two ends):

===================  =============================================  =======
name                 what                                           default
===================  =============================================  =======
``target_radius``    radius of the targets' circle                  2.0
``target_speed``     speed of the targets (units/s)                 0.4
``disc_radius``      radius of the origin obstacle                  0.5
``robot_radius``     radius of each robot                           0.25
``h``                step size                                      1e-3
``capture_radius``   range that counts as converged                 0.1
``wall_distance``    ``|s|`` (eq. 10) or ``s^2`` (eq. 11)           abs
===================  =============================================  =======

The capture radius only changes what is *measured*, not the motion, so its
variants re-measure the default run instead of simulating again.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import pandas as pd

from tsm_analysis.engines import run_scenarios
from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS, example_claims
from tsm_analysis.paper.reproduce import RunSize, example_scenario
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.edit import vary
from tsm_analysis.studies.study import Study

#: Parameter -> values tried (full size). The defaults are the scenarios' own.
RANGES: dict[str, tuple] = {
    "target_radius": (1.5, 2.0, 2.5, 3.0),
    "target_speed": (0.2, 0.4, 0.8, 1.2),
    "disc_radius": (0.25, 0.5, 1.0),
    "robot_radius": (0.0, 0.1, 0.25, 0.4),
    "h": (5e-4, 1e-3, 2e-3, 4e-3),
    "capture_radius": (1e-3, 1e-2, 0.05, 0.1, 0.2),
    "wall_distance": ("abs", "square"),
}
DEFAULTS: dict[str, Any] = {
    "target_radius": 2.0,
    "target_speed": 0.4,
    "disc_radius": 0.5,
    "robot_radius": 0.25,
    "h": 1e-3,
    "capture_radius": 0.1,
    "wall_distance": "abs",
}
#: The quick size: a coarser step, 8 s, only the paper potential.
QUICK_SIZE = RunSize("quick", 4e-3, 8.0, (), (), 0.0, ())
#: The full size: the scenarios' own step and horizon.
FULL_SIZE = RunSize("full", None, None, (), (), 0.0, ())


def vary_unstated(scenario: Scenario, parameter: str, value: Any) -> Scenario:
    """The scenario with one unstated parameter set to `value`.

    ``target_speed`` sets each target's speed on its own circle (its angular
    speed is the speed over its radius, in its own direction); every other
    parameter is :func:`tsm_analysis.scenario.edit.vary`'s.

    Parameters
    ----------
    scenario : Scenario
        A ``paper-7.x`` scene.
    parameter : str
        A key of :data:`RANGES` other than ``capture_radius`` (which
        :func:`remeasure` applies to a run, not to the scene).
    value : float or str
        The new value.

    Returns
    -------
    Scenario
        The changed scene (validated).
    """
    if parameter not in set(RANGES) - {"capture_radius"}:
        raise ValueError(f"parameter: expected one of {sorted(set(RANGES) - {'capture_radius'})}, got {parameter!r}")
    if parameter == "target_speed":
        robots = tuple(
            dataclasses.replace(
                r,
                target=dataclasses.replace(
                    r.target, omega=math.copysign(float(value) / r.target.radius, r.target.omega)
                ),
            )
            for r in scenario.robots
        )
        return scenario.replace(robots=robots)
    return vary(scenario, parameter, value)


def remeasure(result: SimulationResult, capture_radius: float) -> SimulationResult:
    """The same run measured with another capture radius.

    Parameters
    ----------
    result : SimulationResult
        The run.
    capture_radius : float
        New capture radius, > 0.

    Returns
    -------
    SimulationResult
        Same signals; metrics recomputed (the hold radius is lowered to half
        the capture radius where needed, in the label only: the motion is
        the recorded one).
    """
    sc = result.scenario
    hold = sc.controller.hold_radius
    ctrl = sc.controller
    if hold is not None and hold >= capture_radius:
        ctrl = dataclasses.replace(ctrl, hold_radius=capture_radius / 2)
    relabelled = sc.replace(
        controller=ctrl, simulation=dataclasses.replace(sc.simulation, capture_radius=float(capture_radius))
    )
    return SimulationResult(relabelled, result.time, result.outputs, result.output_labels)


def sensitivity_cases(quick: bool) -> list[tuple[str, str, str, Any]]:
    """Every case of the study.

    Parameters
    ----------
    quick : bool
        The two ends of each range, the paper potential, ``h = 4e-3``, 8 s.

    Returns
    -------
    list of tuple
        ``(example, potential, parameter, value, quick)``; ``capture_radius``
        cases ride on the default run of their example.
    """
    cases = []
    potentials = ("paper",) if quick else POTENTIAL_KINDS
    for ex in EXAMPLES:
        for pot in potentials:
            for par, values in RANGES.items():
                vals = (values[0], values[-1]) if quick else values
                for v in vals:
                    cases.append((ex, pot, par, v, quick))
    return cases


def _rows(result: SimulationResult, ex: str, pot: str, par: str, value: Any) -> list[dict]:
    rows = []
    for c in example_claims(ex, result, pot, "sweep"):
        rows.append(
            {
                "parameter": par,
                "value": value,
                "default": value == DEFAULTS[par],
                "example": ex,
                "potential": pot,
                "claim": c.claim,
                "key": c.key,
                "kind": c.kind,
                "paper": c.paper,
                "signal": c.signal,
                "measured": c.value,
                "margin": c.margin,
                "unit": c.unit,
                "holds": c.holds,
            }
        )
    return rows


def evaluate_cases(chunk: list, engine: str) -> list[dict]:
    """Simulate a chunk of cases and measure every claim in each.

    Parameters
    ----------
    chunk : list
        Cases from :func:`sensitivity_cases`.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        One row per case and sentence: parameter, value, example, potential,
        claim, key, kind, paper, signal, measured (the number at the
        limiting robot and signal), margin, unit and holds (one run, one
        step: not judged robustly).
    """
    sims, keys = [], []
    for ex, pot, par, value, quick in chunk:
        base = example_scenario(ex, pot, QUICK_SIZE if quick else FULL_SIZE)
        sims.append(base if par == "capture_radius" else vary_unstated(base, par, value))
        keys.append((ex, pot, par, value))
    results = run_scenarios(sims, engine)
    rows: list[dict] = []
    for (ex, pot, par, value), res in zip(keys, results, strict=True):
        if par == "capture_radius":
            res = remeasure(res, float(value))
        rows += _rows(res, ex, pot, par, value)
    return rows


def sensitivity_table(rows: list[dict]) -> pd.DataFrame:
    """The study's table, one row per case and claim.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate_cases`.

    Returns
    -------
    pandas.DataFrame
        Sorted by example, potential, parameter and claim.
    """
    frame = pd.DataFrame(rows)
    if frame.empty:
        return frame
    frame["value"] = frame["value"].astype(str)
    return frame.sort_values(["example", "potential", "parameter", "key"], kind="stable").reset_index(drop=True)


def claim_spread(table: pd.DataFrame) -> pd.DataFrame:
    """Per example, potential, claim and parameter: the range of the measured value and the verdicts seen.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`sensitivity_table`.

    Returns
    -------
    pandas.DataFrame
        Columns example, potential, key, parameter, min, max, verdicts.
    """
    grouped = table.groupby(["example", "potential", "key", "parameter"], sort=True)
    return grouped.agg(
        min=("measured", "min"),
        max=("measured", "max"),
        verdicts=("holds", lambda s: "/".join(sorted(set(s)))),
    ).reset_index()


FIGURE_CLAIMS = (
    ("peak", "largest peak of u_r, u_theta, |a|"),
    ("reaching", "reaching time (s)"),
    ("convergence", "convergence time (s)"),
)


def sensitivity_figure(table: pd.DataFrame):
    """One row of panels per parameter: the largest peak control, reaching and convergence time.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`sensitivity_table`.

    Returns
    -------
    matplotlib.figure.Figure
        Lines per example and potential against each parameter's values.
    """
    import matplotlib.pyplot as plt

    from tsm_analysis.plotting.style import paper_style

    params = list(dict.fromkeys(table["parameter"]))
    with paper_style():
        fig, axes = plt.subplots(len(params), len(FIGURE_CLAIMS), figsize=(11, 2.1 * len(params)), squeeze=False)
        colours = {"7.1": "black", "7.2": "tab:blue", "7.3": "tab:orange"}
        for i, par in enumerate(params):
            sub = table[table["parameter"] == par]
            order = list(dict.fromkeys(sub["value"]))
            for j, (key, label) in enumerate(FIGURE_CLAIMS):
                ax = axes[i][j]
                pick = sub[sub["key"] == key]
                for (ex, pot), g in pick.groupby(["example", "potential"]):
                    g = g.set_index("value").reindex(order)
                    y = pd.to_numeric(g["measured"], errors="coerce").to_numpy(dtype=float)
                    ax.plot(
                        range(len(order)),
                        y,
                        "o-" if pot == "paper" else "s--",
                        color=colours.get(ex, "0.5"),
                        ms=3,
                        lw=0.9,
                        label=f"{ex} {pot}",
                    )
                ax.set_xticks(range(len(order)), order, fontsize=7)
                ax.set_xlabel(par, fontsize=8)
                if i == 0:
                    ax.set_title(label)
        handles, labels = axes[0][2].get_legend_handles_labels()
        if handles:
            fig.legend(handles, labels, loc="upper center", ncols=6, fontsize=7, bbox_to_anchor=(0.5, 1.0))
        fig.tight_layout(rect=(0, 0, 1, 0.98))
    return fig


STUDY = Study(
    name="paper-sensitivity",
    description="each claim of section 7 against every unstated parameter of the paper's examples",
    cases=sensitivity_cases,
    evaluate=evaluate_cases,
    tabulate=sensitivity_table,
    figure=sensitivity_figure,
)

__all__ = [
    "DEFAULTS",
    "RANGES",
    "STUDY",
    "claim_spread",
    "evaluate_cases",
    "remeasure",
    "sensitivity_cases",
    "sensitivity_figure",
    "sensitivity_table",
    "vary_unstated",
]


def _check_ranges() -> None:
    for par, values in RANGES.items():
        if DEFAULTS[par] not in values:
            raise ValueError(f"RANGES[{par!r}]: the default {DEFAULTS[par]!r} must be one of the values")


_check_ranges()
