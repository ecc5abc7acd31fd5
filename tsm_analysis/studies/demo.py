"""A small study for exercising the sweep runner (not a built-in study).

``runner-demo``: directionless tracking from a ring of start points, each
case one short simulation. Importing this module registers it, so
``python -c "import tsm_analysis.studies.demo; ..."`` or a test can run it
through :mod:`tsm_analysis.studies.runner` and the ``sweep`` command without
depending on the analysis studies.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.scenario import FieldSpec, RobotSpec, Scenario, SimulationSpec
from tsm_analysis.studies.registry import register
from tsm_analysis.studies.study import Study

NAME = "runner-demo"


def cases(quick: bool) -> list[tuple[int, float, float]]:
    """Start points on a ring: ``(index, x0, y0)``.

    Parameters
    ----------
    quick : bool
        24 cases if True, 200 otherwise.

    Returns
    -------
    list of tuple
        One case per start point.
    """
    n = 24 if quick else 200
    ang = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    radius = 1.0 + 0.5 * np.cos(3.0 * ang)
    return [(i, float(radius[i] * np.cos(a)), float(radius[i] * np.sin(a))) for i, a in enumerate(ang)]


def scenario_of(case: tuple[int, float, float]) -> Scenario:
    """The scene of one case: one robot at rest, a target on a small circle.

    Parameters
    ----------
    case : tuple
        ``(index, x0, y0)`` from :func:`cases`.

    Returns
    -------
    Scenario
        Directionless tracking over 0.4 s at ``h = 1e-3``.
    """
    i, x0, y0 = case
    robot = RobotSpec("robot1", (x0, y0), (0.0, 0.0), CircleTarget((0.0, 0.0), 0.2, 0.5))
    return Scenario(
        f"demo{i}",
        (robot,),
        field=FieldSpec(kind="directionless", beta_r=1.0 + 0.01 * i),
        simulation=SimulationSpec(h=1e-3, horizon=0.4, capture_radius=0.05),
    )


def evaluate(chunk: list, engine: str) -> list[dict]:
    """Simulate a chunk of cases and report each one's outcome.

    Parameters
    ----------
    chunk : list of tuple
        Cases.
    engine : {'batch', 'control'}
        Simulation engine.

    Returns
    -------
    list of dict
        ``case, x0, y0, status, final_range, peak_accel`` per case, in order.
    """
    results = run_scenarios([scenario_of(c) for c in chunk], engine)
    rows = []
    for (i, x0, y0), res in zip(chunk, results, strict=True):
        m = res.metrics["robot1"]
        rows.append(
            {
                "case": i,
                "x0": x0,
                "y0": y0,
                "status": m["status"],
                "final_range": m["final_range"],
                "peak_accel": m["peak_accel"],
            }
        )
    return rows


def tabulate(rows: list[dict]) -> pd.DataFrame:
    """Rows as a table.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate`.

    Returns
    -------
    pandas.DataFrame
        One row per case.
    """
    return pd.DataFrame(rows)


STUDY = register(Study(NAME, "runner demo: directionless tracking from a ring", cases, evaluate, tabulate))
