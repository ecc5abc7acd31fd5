"""Simulation results: signals by name, per-robot traces and metrics.

Shaped like python-control's ``TimeResponseData``: ``.time``, ``.outputs``
(one row per signal), ``.output_labels``, ``.to_pandas()``; plus per-robot
views (:meth:`SimulationResult.robot`) and outcome metrics. The labels are
those of the signal table (:mod:`tsm_analysis.core.signals`).
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from tsm_analysis.core.potential import POTENTIALS
from tsm_analysis.core.signals import CONTROLLER, OLD_NAMES, PLANT, TARGET, Signal
from tsm_analysis.core.tsm import CAPTURED
from tsm_analysis.results.metrics import (
    FILTER_METRIC_KEYS,
    METRIC_KEYS,
    filter_metrics,
    held,
    is_trapped,
    robot_metrics,
    sliding_band,
)
from tsm_analysis.scenario import Scenario

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

#: The module whose ``time_response_plot`` draws :meth:`SimulationResult.plot`. It is resolved by
#: name when a plot is asked for, as pandas resolves its plotting backend, because the plotting
#: layer is built on the results layer and importing it here would make a cycle.
PLOTTING_BACKEND = "tsm_analysis.plotting"
#: The panels :meth:`SimulationResult.plot` draws by default, one row each.
DEFAULT_PLOT_SIGNALS = ("position", "r", "S", "controls")


@dataclass(frozen=True)
class RobotTrace:
    """One robot's signals over the run (arrays over time, vectors ``(T, 2)``).

    The fields after ``name`` and ``time`` are the ``attribute`` of each
    plant, target and controller signal of the signal table, in its order.
    """

    name: str
    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    halted: np.ndarray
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
    L: np.ndarray
    grad_L: np.ndarray
    clearance: np.ndarray
    halt_at: np.ndarray


#: The controls a claim or a plot may name, and how to read each from a trace.
CONTROL_SIGNALS = ("u_r", "u_theta", "|a|")


def control_signal(trace: RobotTrace, signal: str) -> np.ndarray:
    """One control signal of a robot over time.

    Parameters
    ----------
    trace : RobotTrace
        The robot's signals.
    signal : str
        ``'u_r'``, ``'u_theta'`` (the polar controls of eq. 4) or ``'|a|'``
        (the length of the Cartesian command).

    Returns
    -------
    ndarray
        Shape ``(T,)``.
    """
    if signal == "|a|":
        return np.hypot(trace.acceleration[:, 0], trace.acceleration[:, 1])
    if signal in ("u_r", "u_theta"):
        return getattr(trace, signal)
    raise ValueError(f"signal: expected one of {CONTROL_SIGNALS}, got {signal!r}")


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
        One label per row (see :func:`~tsm_analysis.core.signals.robot_signal_labels`).
    response : control.TimeResponseData, optional
        python-control's own response, when it produced this result
        (otherwise :attr:`response` makes one from the signals).
    events : dict, optional
        Robot name -> event-located times (``reaching_time``,
        ``convergence_time``, ``collision_time``, ``diverged_time``), from an
        engine that locates them (the ideal engine); they replace the values
        read off the samples.

    Attributes
    ----------
    metrics : dict
        Robot name -> metric dict (keys of ``results.metrics.METRIC_KEYS``).
    response : control.TimeResponseData
        The run as python-control's time response, for
        ``ct.time_response_plot(result.response)`` and the like: the one
        ``ct.input_output_response`` returned (with states), or for a result of
        another engine one made of the same outputs and the scene's
        disturbance inputs (no states). :attr:`from_python_control` says which.
    """

    def __init__(
        self,
        scenario: Scenario,
        time: np.ndarray,
        outputs: np.ndarray,
        output_labels: list[str],
        response: Any = None,
        events: dict[str, dict[str, Any]] | None = None,
    ) -> None:
        self.scenario = scenario
        self.events = dict(events or {})
        self.time = np.asarray(time, dtype=float)
        self.outputs = np.asarray(outputs, dtype=float)
        self.output_labels = list(output_labels)
        self._response = response
        self._native = response is not None
        self._index = {label: i for i, label in enumerate(self.output_labels)}
        self.metrics = {name: self._metrics(name) for name in scenario.robot_names}

    @property
    def from_python_control(self) -> bool:
        """Whether ``ct.input_output_response`` produced this result (:attr:`response` is its own)."""
        return self._native

    @property
    def response(self) -> Any:
        """The run as a ``control.TimeResponseData`` (see the class docstring)."""
        if self._response is None:
            self._response = self._make_response()
        return self._response

    def _make_response(self) -> Any:
        import control as ct

        from tsm_analysis.scenario.plan import disturbance_plan

        labels, rows = [], []
        end = float(self.time[-1]) if self.time.size else 0.0
        for rob in self.scenario.robots:
            values = disturbance_plan(rob.disturbance, self.time, horizon=end)
            rows += list(np.zeros((2, self.time.size)) if values is None else values.T)
            labels += [f"{rob.name}_d[{k}]" for k in (0, 1)]
        return ct.TimeResponseData(
            self.time,
            self.outputs,
            inputs=np.array(rows),
            output_labels=self.output_labels,
            input_labels=labels,
            sysname=f"closed_loop_{self.scenario.name}".replace("-", "_").replace(".", "_"),
            issiso=False,
        )

    def _label(self, label: str) -> str:
        if label in self._index:
            return label
        # An old spelling of a diagnostic (robot1_u_th): accepted for one release.
        for robot in self.scenario.robot_names:
            prefix = f"{robot}_"
            old = label[len(prefix) :] if label.startswith(prefix) else None
            if old in OLD_NAMES:
                new = prefix + OLD_NAMES[old]
                warnings.warn(f"signal {label!r} is now called {new!r}", DeprecationWarning, stacklevel=3)
                return new
        raise KeyError(f"label: no signal {label!r}; see .output_labels")

    def signal(self, label: str) -> np.ndarray:
        """One signal over time.

        Parameters
        ----------
        label : str
            An output label, e.g. ``'robot1_r'``, or the base name of a
            vector signal, e.g. ``'robot1_p'`` for ``robot1_p[0]``,
            ``robot1_p[1]`` (as python-control names vector signals).

        Returns
        -------
        ndarray
            Shape ``(T,)``; ``(k, T)`` for a vector signal of ``k`` components.
        """
        if label not in self._index:
            parts = [i for i, name in enumerate(self.output_labels) if name.startswith(f"{label}[")]
            if parts:
                return self.outputs[parts]
        return self.outputs[self._index[self._label(label)]]

    def series(self, robot: str, signal: Signal) -> np.ndarray:
        """One signal-table entry of a robot over time.

        Parameters
        ----------
        robot : str
            Robot name.
        signal : Signal
            An entry of :mod:`tsm_analysis.core.signals`.

        Returns
        -------
        ndarray
            ``(T,)`` for a scalar, ``(T, 2)`` for a vector.
        """
        stem = f"{robot}_{signal.name}"
        if signal.width == 1:
            return self.signal(stem)
        rows = [self._index[self._label(f"{stem}[{i}]")] for i in range(signal.width)]
        if rows == list(range(rows[0], rows[0] + signal.width)):
            # Consecutive rows (as every engine lays them out): a read-only view, not a copy.
            view = self.outputs[rows[0] : rows[0] + signal.width].T
            view.flags.writeable = False
            return view
        return np.stack([self.outputs[k] for k in rows], axis=-1)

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
        values = {s.attribute: self.series(name, s) for s in PLANT + TARGET + CONTROLLER}
        return RobotTrace(name=name, time=self.time, **values)

    def _metrics(self, name: str) -> dict[str, Any]:
        tr = self.robot(name)
        c, sim = self.scenario.controller, self.scenario.simulation
        sampled = sim.mode == "sampled"
        metrics = robot_metrics(
            tr,
            capture_radius=sim.capture_radius,
            band=sliding_band(c.K, sim.h, c.switching, c.phi),
            # Without a potential there is no critical point to be trapped at.
            trap_tolerance=-1.0 if self.scenario.field.kind not in POTENTIALS else sim.trap_tolerance,
            sampled=sampled,
            dwell=self.scenario.dwell,
        )
        located = self.events.get(name)
        if located:
            metrics.update({key: located[key] for key in METRIC_KEYS if key in located})
            stopped = bool(np.any(tr.halt_at == CAPTURED))
            entry = metrics["convergence_time"]
            if entry is not None and not stopped and not held(entry, float(tr.time[-1]), self.scenario.dwell):
                metrics["convergence_time"] = None  # the dwell, as for a sampled record
            if located.get("collision_time") is not None:
                metrics["status"] = "collision"
            elif located.get("diverged_time") is not None:
                metrics["status"] = "diverged"
            elif metrics["convergence_time"] is not None:
                metrics["status"] = "converged"
            elif located.get("trapped_time") is not None:
                # Held at the critical point it entered, even where the field has since moved on.
                metrics["status"] = "trapped"
            elif metrics["status"] == "converged":
                # Captured by the samples' account but not held the dwell by the located entry's.
                trap = -1.0 if self.scenario.field.kind not in POTENTIALS else sim.trap_tolerance
                metrics["status"] = "trapped" if is_trapped(tr.time, tr.r, tr.grad_L, trap) else "timeout"
        if c.method != "tsm":
            metrics["reaching_time"] = None  # no sliding surface to reach
        if c.filter.kind != "none":
            metrics.update(filter_metrics(self.signal(f"{name}_cbf_slack"), self.signal(f"{name}_cbf_infeasible")))
        return metrics

    def to_pandas(self, index: str = "column") -> pd.DataFrame:
        """All signals as a DataFrame, shaped like python-control's ``TimeResponseData.to_pandas()``.

        Parameters
        ----------
        index : {'column', 'time'}
            ``'column'`` (default, as python-control): a ``time`` column
            first and a range index; ``'time'``: indexed by time.

        Returns
        -------
        pandas.DataFrame
            One column per output label, with the time as a column or the index.
        """
        import pandas as pd

        if index not in ("column", "time"):
            raise ValueError(f"index: expected 'column' or 'time', got {index!r}")
        frame = pd.DataFrame(self.outputs.T, columns=self.output_labels)
        if index == "time":
            frame.index = pd.Index(self.time, name="time")
            return frame
        frame.insert(0, "time", self.time)
        return frame

    def plot(
        self, signals: Sequence[str] = DEFAULT_PLOT_SIGNALS, robots: Sequence[str] | None = None
    ) -> tuple[Figure, np.ndarray]:
        """The run against time: a row per quantity, a column per robot.

        Like python-control's ``TimeResponseData.plot()``, but with a selection
        that reads: ``ct.time_response_plot(result.response)`` (or
        ``result.response.plot()``) draws every one of the diagram's signals
        and its disturbance inputs, a row each.

        Parameters
        ----------
        signals : sequence of str
            Panels: ``position``, ``r`` (log scale), ``S`` (``S1`` and ``S2``),
            ``controls`` (``u_r`` and ``u_theta``), ``acceleration``,
            ``clearance``. Default: position, range, S and controls.
        robots : sequence of str, optional
            Robots to draw, by name (default every robot).

        Returns
        -------
        fig : matplotlib.figure.Figure
            The figure.
        axes : ndarray of matplotlib.axes.Axes
            ``(len(signals), len(robots))``.

        Raises
        ------
        ValueError
            If a panel or a robot is not one of those listed.

        See Also
        --------
        tsm_analysis.plotting.time_response_plot : The function this calls.
        """
        backend = importlib.import_module(PLOTTING_BACKEND)
        return backend.time_response_plot(self, signals=signals, robots=robots)

    def metrics_frame(self) -> pd.DataFrame:
        """Per-robot metrics as a DataFrame.

        Returns
        -------
        pandas.DataFrame
            One row per robot (index ``robot``), columns the metric keys
            (and :data:`~tsm_analysis.results.metrics.FILTER_METRIC_KEYS` with a safety filter).
        """
        import pandas as pd

        rows = [{"robot": name, **self.metrics[name]} for name in self.scenario.robot_names]
        extra = list(FILTER_METRIC_KEYS) if self.scenario.controller.filter.kind != "none" else []
        return pd.DataFrame(rows, columns=["robot", *METRIC_KEYS, *extra]).set_index("robot")

    def __repr__(self) -> str:
        status = ", ".join(f"{k}: {v['status']}" for k, v in self.metrics.items())
        return f"SimulationResult({self.scenario.name!r}, {len(self.time)} samples, {status})"


__all__ = ["CONTROL_SIGNALS", "RobotTrace", "SimulationResult", "control_signal"]
