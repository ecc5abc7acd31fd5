"""Studies of the Kalman-filter target estimate in the closed loop.

Three studies, each registered for ``tsm-analysis sweep NAME``:

``kf-noise``
    The paper's scene 7.1 (two robots, circular targets) with every robot on
    ``kf-cv`` or ``kf-ca`` at several measurement-noise levels, against the
    oracle: convergence time, peak control, steady tracking error and the
    estimate's RMS error against the true target. The field is the
    corrected potential, so the steady error measures the estimate and not
    the paper potential's offset minimum (docs/method.md section 8, flaw 1); ``h = 0.01`` (a 100 Hz
    sensor and filter), capture radius 0.05. Two hold radii: the toolkit's
    default ``HOLD_FACTOR K h^2``, enough for true target signals, and
    :data:`~tsm_analysis.studies.kalman.common.ROBUST_HOLD`, a few noise levels wide (see there why it matters).
``kf-feedforward``
    One robot, no obstacles (directionless field, so the target's
    acceleration is the only disturbance), a target circling fast enough
    that ``|a_t| = R w^2 = 1.5`` exceeds ``K = 1``: the disturbance the
    ``K sgn`` terms must dominate, measured along each run, and the smallest
    ``K`` at which tracking holds with and without feed-forward.
``kf-occlusion``
    The target circles behind the origin obstacle as the robot closes in;
    with line of sight on, the filter coasts while the disc hides it. The
    table is the run's time series; the figure shows the position
    covariance growing during each drop-out and shrinking after.

Every time stated is at the study's ``h`` and capture radius (docs/method.md section 8, flaw 6). All
ranges called *true* are measured to the true target, while the
controller's own ``r`` is measured to the estimate.
"""

from tsm_analysis.studies.kalman.common import (
    CAPTURE_RADIUS,
    HOLDS,
    NOISE_LEVELS,
    PROCESS_NOISE,
    ROBUST_HOLD,
    SETTLE_TIME,
    STEADY_FRACTION,
    tracking_summary,
    true_range,
    with_estimators,
)
from tsm_analysis.studies.kalman.feedforward import (
    FF_GAINS,
    FF_MODES,
    FF_PROCESS_NOISE,
    FF_TARGET,
    KF_FEEDFORWARD,
    FeedforwardCase,
    acceleration_disturbance,
    evaluate_feedforward,
    feedforward_cases,
    feedforward_figure,
    feedforward_scenario,
    feedforward_table,
)
from tsm_analysis.studies.kalman.noise import (
    KF_NOISE,
    NoiseCase,
    evaluate_noise,
    noise_cases,
    noise_figure,
    noise_scenario,
)
from tsm_analysis.studies.kalman.occlusion import (
    KF_OCCLUSION,
    OcclusionCase,
    dropout_intervals,
    evaluate_occlusion,
    occlusion_cases,
    occlusion_figure,
    occlusion_rows,
    occlusion_scenario,
)

__all__ = [
    "CAPTURE_RADIUS",
    "FF_GAINS",
    "FF_MODES",
    "FF_PROCESS_NOISE",
    "FF_TARGET",
    "FeedforwardCase",
    "HOLDS",
    "KF_FEEDFORWARD",
    "KF_NOISE",
    "KF_OCCLUSION",
    "NOISE_LEVELS",
    "NoiseCase",
    "OcclusionCase",
    "PROCESS_NOISE",
    "ROBUST_HOLD",
    "SETTLE_TIME",
    "STEADY_FRACTION",
    "acceleration_disturbance",
    "dropout_intervals",
    "evaluate_feedforward",
    "evaluate_noise",
    "evaluate_occlusion",
    "feedforward_cases",
    "feedforward_figure",
    "feedforward_scenario",
    "feedforward_table",
    "noise_cases",
    "noise_figure",
    "noise_scenario",
    "occlusion_cases",
    "occlusion_figure",
    "occlusion_rows",
    "occlusion_scenario",
    "tracking_summary",
    "true_range",
    "with_estimators",
]
