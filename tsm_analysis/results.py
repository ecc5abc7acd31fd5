"""Simulation results: signals by name, per-robot traces and metrics.

Shaped like python-control's ``TimeResponseData``: ``.time``, ``.outputs``
(one row per signal), ``.output_labels``, ``.to_pandas()``; plus per-robot
views (:meth:`SimulationResult.robot`) and outcome metrics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from tsm_analysis.blocks.controller import DIAGNOSTICS
from tsm_analysis.metrics import METRIC_KEYS, robot_metrics, sliding_band
from tsm_analysis.scenario import Scenario


def robot_signal_labels(name: str, estimator: bool = False) -> list[str]:
    """Closed-loop output labels of robot `name`, in output order.

    Parameters
    ----------
    name : str
        Robot name.
    estimator : bool
        Whether the robot has a Kalman filter (``estimator.kind`` not oracle);
        only then are the estimator labels appended.

    Returns
    -------
    list of str
        ``{name}_p[i]``, ``{name}_v[i]``, ``{name}_target_{p,v,a}[i]`` (the
        true target), ``{name}_a[i]`` and ``{name}_{diagnostic}``; with an
        estimator also :func:`estimator_signal_labels`.
    """
    vec = [f"{name}_{s}[{i}]" for s in ("p", "v", "target_p", "target_v", "target_a", "a") for i in (0, 1)]
    return vec + [f"{name}_{d}" for d in DIAGNOSTICS] + (estimator_signal_labels(name) if estimator else [])


def estimator_signal_labels(name: str) -> list[str]:
    """Closed-loop output labels of robot `name`'s Kalman filter and sensor.

    Parameters
    ----------
    name : str
        Robot name.

    Returns
    -------
    list of str
        ``{name}_est_{p,v,a}[i]`` (estimated target motion),
        ``{name}_est_var_{p,v,a}[i]`` (covariance diagonal),
        ``{name}_meas_z[i]`` (measured position, 0 during drop-outs) and
        ``{name}_meas_valid`` (1 measured, 0 drop-out).
    """
    vec = ("est_p", "est_v", "est_a", "est_var_p", "est_var_v", "est_var_a", "meas_z")
    return [f"{name}_{s}[{i}]" for s in vec for i in (0, 1)] + [f"{name}_meas_valid"]


@dataclass(frozen=True)
class RobotTrace:
    """One robot's signals over the run (arrays over time, vectors ``(T, 2)``)."""

    name: str
    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    target_position: np.ndarray
    target_velocity: np.ndarray
    target_acceleration: np.ndarray
    acceleration: np.ndarray
    r: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    u_r: np.ndarray
    u_theta: np.ndarray
    beta_r: np.ndarray
    beta_theta: np.ndarray
    potential: np.ndarray
    grad_norm: np.ndarray
    clearance: np.ndarray


class SimulationResult:
    """Result of simulating a scenario.

    Parameters
    ----------
    scenario : Scenario
        What was simulated.
    time : ndarray
        Sample times, ``(T,)``.
    outputs : ndarray
        Signals, ``(n_signals, T)``, rows labelled by `output_labels`.
    output_labels : list of str
        One label per row (see :func:`robot_signal_labels`).
    response : control.TimeResponseData, optional
        python-control's own response, when it produced this result.

    Attributes
    ----------
    metrics : dict
        Robot name -> metric dict (keys of ``metrics.METRIC_KEYS``).
    """

    def __init__(
        self,
        scenario: Scenario,
        time: np.ndarray,
        outputs: np.ndarray,
        output_labels: list[str],
        response: Any = None,
    ) -> None:
        self.scenario = scenario
        self.time = np.asarray(time, dtype=float)
        self.outputs = np.asarray(outputs, dtype=float)
        self.output_labels = list(output_labels)
        self.response = response
        self._index = {label: i for i, label in enumerate(self.output_labels)}
        self.metrics = {name: self._metrics(name) for name in scenario.robot_names}

    def signal(self, label: str) -> np.ndarray:
        """One signal over time.

        Parameters
        ----------
        label : str
            An output label, e.g. ``'robot1_r'``.

        Returns
        -------
        ndarray
            Shape ``(T,)``.
        """
        if label not in self._index:
            raise KeyError(f"label: no signal {label!r}; see .output_labels")
        return self.outputs[self._index[label]]

    def _vec(self, label: str) -> np.ndarray:
        return np.stack([self.signal(f"{label}[0]"), self.signal(f"{label}[1]")], axis=-1)

    def robot(self, name: str) -> RobotTrace:
        """All signals of one robot.

        Parameters
        ----------
        name : str
            Robot name.

        Returns
        -------
        RobotTrace
            Its position, velocity, target, command and diagnostics.
        """
        if name not in self.scenario.robot_names:
            raise KeyError(f"name: no robot {name!r}; robots are {self.scenario.robot_names}")
        s = self.signal
        return RobotTrace(
            name=name,
            time=self.time,
            position=self._vec(f"{name}_p"),
            velocity=self._vec(f"{name}_v"),
            target_position=self._vec(f"{name}_target_p"),
            target_velocity=self._vec(f"{name}_target_v"),
            target_acceleration=self._vec(f"{name}_target_a"),
            acceleration=self._vec(f"{name}_a"),
            r=s(f"{name}_r"),
            S1=s(f"{name}_S1"),
            S2=s(f"{name}_S2"),
            u_r=s(f"{name}_u_r"),
            u_theta=s(f"{name}_u_th"),
            beta_r=s(f"{name}_b_r"),
            beta_theta=s(f"{name}_b_th"),
            potential=s(f"{name}_L"),
            grad_norm=s(f"{name}_grad_L"),
            clearance=s(f"{name}_clearance"),
        )

    def _metrics(self, name: str) -> dict[str, Any]:
        tr = self.robot(name)
        c, sim = self.scenario.controller, self.scenario.simulation
        return robot_metrics(
            tr.time,
            tr.r,
            tr.S1,
            tr.S2,
            tr.u_r,
            tr.u_theta,
            tr.acceleration,
            tr.clearance,
            tr.grad_norm,
            capture_radius=sim.capture_radius,
            band=sliding_band(c.K, sim.h, c.switching, c.phi),
            # Without a potential there is no critical point to be trapped at.
            trap_tolerance=-1.0 if self.scenario.field.kind == "directionless" else sim.trap_tolerance,
            sampled=sim.mode == "sampled",
        )

    def to_pandas(self) -> pd.DataFrame:
        """All signals as a DataFrame indexed by time.

        Returns
        -------
        pandas.DataFrame
            One column per output label, index ``time``.
        """
        frame = pd.DataFrame(self.outputs.T, columns=self.output_labels)
        frame.index = pd.Index(self.time, name="time")
        return frame

    def metrics_frame(self) -> pd.DataFrame:
        """Per-robot metrics as a DataFrame.

        Returns
        -------
        pandas.DataFrame
            One row per robot (index ``robot``), columns the metric keys.
        """
        rows = [{"robot": name, **self.metrics[name]} for name in self.scenario.robot_names]
        return pd.DataFrame(rows, columns=["robot", *METRIC_KEYS]).set_index("robot")

    def __repr__(self) -> str:
        status = ", ".join(f"{k}: {v['status']}" for k, v in self.metrics.items())
        return f"SimulationResult({self.scenario.name!r}, {len(self.time)} samples, {status})"
