"""What a simulation gives back: the result object, its metrics, the filter's estimate."""

from tsm_analysis.core.signals import robot_signal_labels
from tsm_analysis.results.estimation import EstimateTrace, estimate_trace, estimation_errors
from tsm_analysis.results.metrics import (
    FILTER_METRIC_KEYS,
    METRIC_KEYS,
    STATUSES,
    MetricSignals,
    filter_metrics,
    robot_metrics,
    sliding_band,
)
from tsm_analysis.results.result import CONTROL_SIGNALS, RobotTrace, SimulationResult, control_signal

__all__ = [
    "CONTROL_SIGNALS",
    "FILTER_METRIC_KEYS",
    "METRIC_KEYS",
    "STATUSES",
    "EstimateTrace",
    "MetricSignals",
    "RobotTrace",
    "SimulationResult",
    "control_signal",
    "estimate_trace",
    "estimation_errors",
    "filter_metrics",
    "robot_metrics",
    "robot_signal_labels",
    "sliding_band",
]
