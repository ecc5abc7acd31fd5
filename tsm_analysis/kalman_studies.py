"""Studies of the Kalman-filter target estimate in the closed loop.

Three studies, each registered for ``tsm-analysis sweep NAME``:

``kf-noise``
    The paper's scene 7.1 (two robots, circular targets) with every robot on
    ``kf-cv`` or ``kf-ca`` at several measurement-noise levels, against the
    oracle: convergence time, peak control, steady tracking error and the
    estimate's RMS error against the true target. The field is the
    corrected potential, so the steady error measures the estimate and not
    the paper potential's offset minimum (SPEC 6); ``h = 0.01`` (a 100 Hz
    sensor and filter), capture radius 0.05. Two hold radii: the toolkit's
    default ``HOLD_FACTOR K h^2``, enough for true target signals, and
    :data:`ROBUST_HOLD`, a few noise levels wide (see there why it matters).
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

Every time stated is at the study's ``h`` and capture radius (SPEC 6). All
ranges called *true* are measured to the true target, while the
controller's own ``r`` is measured to the estimate.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tsm_analysis.core.targets import CircleTarget
from tsm_analysis.engines import run_scenarios
from tsm_analysis.estimation import estimate_trace
from tsm_analysis.results import SimulationResult
from tsm_analysis.scenario import (
    ControllerSpec,
    DiscSpec,
    EstimatorSpec,
    FieldSpec,
    RobotSpec,
    Scenario,
    SimulationSpec,
    load_scenario,
)
from tsm_analysis.sweeps import Study, register

#: Measurement-noise standard deviations of ``kf-noise``.
NOISE_LEVELS = (0.001, 0.003, 0.01, 0.03, 0.1)
#: Process-noise intensities, tuned on the filter alone for the lowest
#: position RMSE on the 7.1 targets at ``sigma_z = 0.01`` (cv: m^2/s^3, ca: m^2/s^5).
PROCESS_NOISE = {"kf-cv": 0.01, "kf-ca": 0.001}
#: Fraction of the horizon, at its end, over which steady errors are taken.
STEADY_FRACTION = 0.3
#: Time after which estimation errors are averaged (the filter's settling).
SETTLE_TIME = 1.0
#: A hold radius of a few noise levels: below it the Cartesian hold law
#: (``core.tsm.hold_acceleration``) replaces the polar law. A noisy estimate
#: makes ``theta' ~ noise / r`` near the target; once ``|theta'| h`` is of
#: order 1 the sampled polar law no longer cancels ``r theta'^2`` and
#: ``2 r' theta'`` and the robot spirals out. The controller now also switches
#: to the hold law wherever ``|theta'| h > core.tsm.MAX_BEARING_STEP``, which
#: removed those blow-ups at the default hold radius too; the studies keep
#: both radii so the table shows what the wider hold region still changes.
ROBUST_HOLD = 0.02
#: Hold radii the studies compare: the toolkit default (None) and ROBUST_HOLD.
HOLDS = {"default": None, "robust": ROBUST_HOLD}
#: Capture radius of the studies (the range that counts as tracking).
CAPTURE_RADIUS = 0.05


def true_range(result: SimulationResult, name: str) -> np.ndarray:
    """Range from robot `name` to its true target over the run.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    ndarray
        ``|p - t_true|``, ``(T,)``.
    """
    tr = result.robot(name)
    return np.hypot(*(tr.position - tr.target_position).T)


def tracking_summary(result: SimulationResult, name: str) -> dict:
    """Outcome of robot `name` measured against its true target.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    dict
        ``status`` (of the controller's metrics), ``convergence_time`` (first
        time the true range is at most the capture radius, None if never),
        ``peak_control`` (max ``|a|``), ``steady_error`` and
        ``steady_error_max`` (mean and max true range over the last
        :data:`STEADY_FRACTION` of the horizon) and ``tracking_holds``
        (converged and the steady maximum within the capture radius).
    """
    rng = true_range(result, name)
    cap = result.scenario.simulation.capture_radius
    hit = np.flatnonzero(rng <= cap)
    tail = result.time >= result.time[-1] * (1.0 - STEADY_FRACTION)
    m = result.metrics[name]
    steady_max = float(np.max(rng[tail]))
    return {
        "status": m["status"],
        "convergence_time": float(result.time[hit[0]]) if hit.size else None,
        "peak_control": m["peak_accel"],
        "steady_error": float(np.mean(rng[tail])),
        "steady_error_max": steady_max,
        "tracking_holds": bool(hit.size) and steady_max <= cap and m["status"] != "collision",
    }


def with_estimators(scenario: Scenario, kind: str, measurement_std: float, seed: int = 0, **settings) -> Scenario:
    """Give every robot of `scenario` the same kind of estimator.

    Parameters
    ----------
    scenario : Scenario
        The scene.
    kind : {'oracle', 'kf-cv', 'kf-ca'}
        Estimator kind.
    measurement_std : float
        Measurement noise.
    seed : int
        Robot ``i`` (0-based) gets noise seed ``seed + i``.
    **settings
        Further :class:`~tsm_analysis.scenario.EstimatorSpec` fields.

    Returns
    -------
    Scenario
        The scene with the estimators set.
    """
    if kind != "oracle":
        settings.setdefault("process_noise", PROCESS_NOISE[kind])
    robots = tuple(
        dataclasses.replace(
            r, estimator=EstimatorSpec(kind=kind, measurement_std=measurement_std, seed=seed + i, **settings)
        )
        for i, r in enumerate(scenario.robots)
    )
    return scenario.replace(robots=robots)


def _rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=-1))))


def _estimation_row(result: SimulationResult, name: str) -> dict:
    keys = ("rmse_position", "rmse_velocity", "rmse_acceleration")
    index = result.scenario.robot_names.index(name)
    if not result.scenario.robots[index].estimator.is_filter:
        return dict.fromkeys(keys, 0.0)
    est, tr = estimate_trace(result, name), result.robot(name)
    keep = result.time >= SETTLE_TIME
    pairs = [
        (est.position, tr.target_position),
        (est.velocity, tr.target_velocity),
        (est.acceleration, tr.target_acceleration),
    ]
    return {k: _rms(e[keep], t[keep]) for k, (e, t) in zip(keys, pairs, strict=True)}


# ------------------------------------------------------------- kf-noise ----


@dataclass(frozen=True)
class NoiseCase:
    """One run of ``kf-noise``.

    Parameters
    ----------
    kind : {'oracle', 'kf-cv', 'kf-ca'}
        Estimator of every robot.
    sigma : float
        Measurement noise standard deviation (0 for the oracle).
    hold : {'default', 'robust'}
        Key of :data:`HOLDS`: ``controller.hold_radius`` None (the toolkit's
        ``HOLD_FACTOR K h^2``) or :data:`ROBUST_HOLD`.
    seed : int
        Noise seed of the first robot.
    h, horizon : float
        Sample time and horizon.
    """

    kind: str
    sigma: float
    hold: str = "default"
    seed: int = 1
    h: float = 0.01
    horizon: float = 10.0


def noise_scenario(case: NoiseCase) -> Scenario:
    """Scene 7.1 on the corrected potential with the case's estimators.

    Parameters
    ----------
    case : NoiseCase
        The case.

    Returns
    -------
    Scenario
        The scene.
    """
    sc = load_scenario("paper-7.1")
    sc = sc.replace(
        name=f"kf-noise-{case.kind}-{case.sigma:g}",
        field=dataclasses.replace(sc.field, kind="corrected"),
        controller=dataclasses.replace(sc.controller, hold_radius=HOLDS[case.hold]),
        simulation=dataclasses.replace(sc.simulation, h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )
    if case.kind == "oracle":
        return sc
    return with_estimators(sc, case.kind, case.sigma, seed=case.seed)


def noise_cases(quick: bool) -> list[NoiseCase]:
    """Cases of ``kf-noise``: the oracle and each filter at every noise level.

    Both hold radii of :data:`HOLDS`.

    Parameters
    ----------
    quick : bool
        Quick size: ``kf-ca`` with :data:`ROBUST_HOLD` only.

    Returns
    -------
    list of NoiseCase
        The oracle first.
    """
    kinds = ("kf-ca",) if quick else ("kf-cv", "kf-ca")
    holds = ("robust",) if quick else tuple(HOLDS)
    cases = [NoiseCase("oracle", 0.0, hold) for hold in holds]
    return cases + [NoiseCase(k, s, hold) for hold in holds for k in kinds for s in NOISE_LEVELS]


def evaluate_noise(chunk: list[NoiseCase], engine: str) -> list[dict]:
    """Simulate the cases; one row per robot.

    Parameters
    ----------
    chunk : list of NoiseCase
        Cases.
    engine : {'batch', 'control'}
        Engine (filter scenes run on the python-control loop either way).

    Returns
    -------
    list of dict
        Case fields, robot, :func:`tracking_summary` and RMS estimation errors.
    """
    rows = []
    for case, res in zip(chunk, run_scenarios([noise_scenario(c) for c in chunk], engine), strict=True):
        for name in res.scenario.robot_names:
            rows.append(
                {
                    **dataclasses.asdict(case),
                    "hold_radius": res.scenario.hold_radius,
                    "robot": name,
                    **tracking_summary(res, name),
                    **_estimation_row(res, name),
                }
            )
    return rows


def noise_figure(table: pd.DataFrame):
    """Four panels against the noise level, one line per filter and hold radius.

    Parameters
    ----------
    table : pandas.DataFrame
        From ``kf-noise``.

    Returns
    -------
    matplotlib.figure.Figure
        Convergence time, peak control, steady tracking error, position RMSE
        (mean of the robots; the oracle as horizontal lines).
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    panels = [
        ("convergence_time", "convergence time (s)", "linear"),
        ("peak_control", "peak |a|", "log"),
        ("steady_error", "steady tracking error (mean true range)", "log"),
        ("rmse_position", "estimate RMSE, position", "log"),
    ]
    cols = [p for p, _, _ in panels]
    mean = table.assign(convergence_time=table.convergence_time.astype(float))
    mean = mean.groupby(["kind", "hold", "sigma"], as_index=False)[cols].mean()
    styles = {"default": ":", "robust": "-"}
    for ax, (col, label, scale) in zip(axes.flat, panels, strict=True):
        for (kind, hold), grp in mean.groupby(["kind", "hold"]):
            tag = f"{kind}, {hold} hold"
            if kind == "oracle":
                if col != "rmse_position":
                    ax.axhline(float(grp[col].iloc[0]), color="k", ls=styles.get(hold, ":"), lw=0.8, label=tag)
                continue
            ax.plot(grp.sigma, grp[col], marker="o", ls=styles.get(hold, ":"), label=tag)
        ax.set_xscale("log")
        ax.set_yscale(scale)
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("measurement noise sigma_z")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Target estimate on scene 7.1 (corrected potential, h = 0.01, capture 0.05): mean of both robots")
    fig.tight_layout()
    return fig


KF_NOISE = register(
    Study(
        name="kf-noise",
        description="scene 7.1 with kf-cv / kf-ca target estimates at 5 measurement-noise levels vs the oracle",
        cases=noise_cases,
        evaluate=evaluate_noise,
        tabulate=pd.DataFrame,
        figure=noise_figure,
    )
)


# ------------------------------------------------------- kf-feedforward ----

#: Target of the feed-forward study: ``|a_t| = R w^2 = 1.5`` exceeds ``K = 1``.
FF_TARGET = CircleTarget(centre=(0.0, 0.0), radius=1.5, omega=1.0, phase=0.0)
#: Feed-forward modes: where the target signals come from, and what is fed forward.
FF_MODES = ("oracle-ff", "oracle-none", "kf-ca-ff", "kf-ca-none", "kf-cv")
FF_GAINS = (0.5, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0)
#: Process noise of the filters on the fast target (tuned as PROCESS_NOISE).
FF_PROCESS_NOISE = {"kf-cv": 0.1, "kf-ca": 1.0}


@dataclass(frozen=True)
class FeedforwardCase:
    """One run of ``kf-feedforward``.

    Parameters
    ----------
    mode : str
        One of :data:`FF_MODES`: ``oracle-*`` use the true target signals,
        ``kf-ca-*`` the constant-acceleration filter's estimate, ``*-ff``
        feed the (true or estimated) acceleration forward, ``*-none`` do not;
        ``kf-cv`` estimates no acceleration, so feeds nothing forward.
    K : float
        Reaching gain.
    hold : {'default', 'robust'}
        Key of :data:`HOLDS`.
    sigma : float
        Measurement noise of the filter modes.
    h, horizon : float
        Sample time and horizon.
    """

    mode: str
    K: float
    hold: str = "robust"
    sigma: float = 0.01
    h: float = 0.01
    horizon: float = 10.0


def feedforward_scenario(case: FeedforwardCase) -> Scenario:
    """One robot chasing :data:`FF_TARGET` with no obstacles (directionless field).

    Parameters
    ----------
    case : FeedforwardCase
        The case.

    Returns
    -------
    Scenario
        The scene: robot at rest at ``(-3, 2)``, ``beta_r = 1``, capture radius 0.05.
    """
    kind = "oracle" if case.mode.startswith("oracle") else case.mode[:5]
    estimator = EstimatorSpec()
    if kind != "oracle":
        estimator = EstimatorSpec(kind=kind, measurement_std=case.sigma, process_noise=FF_PROCESS_NOISE[kind], seed=1)
    robot = RobotSpec("robot1", (-3.0, 2.0), (0.0, 0.0), FF_TARGET, estimator=estimator)
    return Scenario(
        name=f"kf-feedforward-{case.mode}-K{case.K:g}",
        robots=(robot,),
        controller=ControllerSpec(K=case.K, feedforward=case.mode.endswith("-ff"), hold_radius=HOLDS[case.hold]),
        field=FieldSpec(kind="directionless", beta_r=1.0),
        simulation=SimulationSpec(h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )


def acceleration_disturbance(result: SimulationResult, name: str) -> dict:
    """The part of the target's acceleration the ``K sgn`` terms must dominate.

    With ``a_ff`` the acceleration fed forward (true, estimated or 0), the
    residual ``delta = t'' - a_ff`` enters the relative motion as
    ``r'' = u_r - delta . e_r`` and ``theta'' = u_theta - delta . e_theta / r``
    (SPEC 1, 6), in the controller's frame (about the target it sees).

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        Robot name.

    Returns
    -------
    dict
        ``peak_d_r`` (max ``|delta . e_r|``), ``peak_d_theta`` (max
        ``|delta . e_theta| / r`` while ``r`` is at least the capture radius)
        and ``median_d_theta`` (its median there), all after
        :data:`SETTLE_TIME` (the filter's start-up, when its acceleration
        estimate is still 0, is left out).
    """
    sc = result.scenario
    index = sc.robot_names.index(name)
    tr = result.robot(name)
    est = sc.robots[index].estimator
    seen = estimate_trace(result, name).position if est.is_filter else tr.target_position
    if not sc.controller.feedforward:
        a_ff = np.zeros_like(tr.target_acceleration)
    elif est.is_filter:
        a_ff = estimate_trace(result, name).acceleration
    else:
        a_ff = tr.target_acceleration
    delta = tr.target_acceleration - a_ff
    d = tr.position - seen
    r = np.hypot(d[:, 0], d[:, 1])
    e_r = d / np.maximum(r, 1e-12)[:, None]
    e_th = np.stack([-e_r[:, 1], e_r[:, 0]], axis=-1)
    settled = result.time >= SETTLE_TIME
    far = settled & (r >= sc.simulation.capture_radius)
    d_th = np.abs(np.sum(delta * e_th, axis=-1))[far] / r[far]
    return {
        "peak_d_r": float(np.max(np.abs(np.sum(delta * e_r, axis=-1))[settled])),
        "peak_d_theta": float(np.max(d_th)) if d_th.size else 0.0,
        "median_d_theta": float(np.median(d_th)) if d_th.size else 0.0,
    }


def feedforward_cases(quick: bool) -> list[FeedforwardCase]:
    """Cases of ``kf-feedforward``: every mode at every gain, both hold radii.

    Parameters
    ----------
    quick : bool
        Quick size: three gains, the robust hold radius only.

    Returns
    -------
    list of FeedforwardCase
        The cases.
    """
    gains = (1.0, 1.5, 3.0) if quick else FF_GAINS
    holds = ("robust",) if quick else tuple(HOLDS)
    return [FeedforwardCase(m, K, hold) for hold in holds for m in FF_MODES for K in gains]


def evaluate_feedforward(chunk: list[FeedforwardCase], engine: str) -> list[dict]:
    """Simulate the cases; one row each.

    Parameters
    ----------
    chunk : list of FeedforwardCase
        Cases.
    engine : {'batch', 'control'}
        Engine.

    Returns
    -------
    list of dict
        Case fields, :func:`tracking_summary`, :func:`acceleration_disturbance`
        and the target's ``|a_t|``.
    """
    rows = []
    a_norm = FF_TARGET.radius * FF_TARGET.omega**2
    for case, res in zip(chunk, run_scenarios([feedforward_scenario(c) for c in chunk], engine), strict=True):
        rows.append(
            {
                **dataclasses.asdict(case),
                "hold_radius": res.scenario.hold_radius,
                **tracking_summary(res, "robot1"),
                **acceleration_disturbance(res, "robot1"),
                "target_accel": a_norm,
            }
        )
    return rows


def feedforward_table(rows: list[dict]) -> pd.DataFrame:
    """Rows plus ``K_threshold``: the smallest gain from which tracking holds.

    Parameters
    ----------
    rows : list of dict
        From :func:`evaluate_feedforward`.

    Returns
    -------
    pandas.DataFrame
        One row per case; ``K_threshold`` is the smallest ``K`` of the
        (mode, hold radius) group such that tracking holds at it and at every
        larger ``K`` of the grid (NaN if none).
    """
    table = pd.DataFrame(rows)
    if table.empty:
        return table

    def threshold(grp: pd.DataFrame) -> float:
        grp = grp.sort_values("K")
        holds = grp.tracking_holds.to_numpy(dtype=bool)
        ok = [k for i, k in enumerate(grp.K) if holds[i:].all()]
        return float(ok[0]) if ok else float("nan")

    keys = ["mode", "hold"]
    thresholds = {key: threshold(grp) for key, grp in table.groupby(keys)}
    table["K_threshold"] = [thresholds[(m, h)] for m, h in zip(table["mode"], table["hold"], strict=True)]
    return table


def feedforward_figure(table: pd.DataFrame):
    """Steady tracking error and the residual disturbance against ``K``, per mode.

    Parameters
    ----------
    table : pandas.DataFrame
        From ``kf-feedforward``.

    Returns
    -------
    matplotlib.figure.Figure
        Left: steady error (filled markers where tracking holds); right: the
        peak radial disturbance ``|delta . e_r|`` against the line ``K`` (the
        gain must exceed it) and the median ``|delta . e_theta| / r``.
    """
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    for (mode, hold), grp in table.groupby(["mode", "hold"]):
        grp = grp.sort_values("K")
        ls = "-" if hold == "robust" else ":"
        (line,) = ax1.plot(grp.K, grp.steady_error.clip(upper=1e3), ls=ls, label=f"{mode}, {hold} hold")
        held = grp[grp.tracking_holds]
        ax1.plot(held.K, held.steady_error, "o", color=line.get_color())
        if hold == "robust":
            ax2.plot(grp.K, grp.peak_d_r, ls="-", marker="o", color=line.get_color(), label=f"{mode}: peak |d.e_r|")
            ax2.plot(grp.K, grp.median_d_theta, ls="--", color=line.get_color())
    ks = np.sort(table.K.unique())
    ax2.plot(ks, ks, "k-", lw=2, label="K")
    ax1.axhline(CAPTURE_RADIUS, color="k", lw=0.8, ls="--")
    ax1.set_yscale("log")
    ax1.set_xlabel("K")
    ax1.set_ylabel("steady tracking error (mean true range)")
    ax1.set_title("tracking (filled: holds within the 0.05 capture radius)")
    ax1.legend(fontsize=6)
    ax2.set_yscale("log")
    ax2.set_xlabel("K")
    ax2.set_ylabel("disturbance")
    ax2.set_title("residual acceleration: radial peak (solid), angular median /r (dashed)")
    ax2.legend(fontsize=6)
    fig.suptitle(f"Feed-forward of the target acceleration, |a_t| = {FF_TARGET.radius * FF_TARGET.omega**2:g}")
    fig.tight_layout()
    return fig


KF_FEEDFORWARD = register(
    Study(
        name="kf-feedforward",
        description="true / estimated / no acceleration feed-forward against K: disturbance and tracking threshold",
        cases=feedforward_cases,
        evaluate=evaluate_feedforward,
        tabulate=feedforward_table,
        figure=feedforward_figure,
    )
)


# --------------------------------------------------------- kf-occlusion ----


@dataclass(frozen=True)
class OcclusionCase:
    """The occlusion run.

    Parameters
    ----------
    kind : {'kf-cv', 'kf-ca'}
        Filter.
    sigma : float
        Measurement noise.
    h, horizon : float
        Sample time and horizon.
    """

    kind: str = "kf-ca"
    sigma: float = 0.02
    h: float = 0.01
    horizon: float = 15.0


def occlusion_scenario(case: OcclusionCase) -> Scenario:
    """A robot closing on a target that circles behind the origin disc.

    The disc (radius 1) sits at the origin; the target circles it at radius
    1.6, clockwise at 0.4 rad/s from the bearing 2 rad; the robot starts at
    rest at ``(-4, -1.5)``, sees the target at ``t = 0`` and loses it behind
    the disc at about 1.6 s for about 1.6 s. Line of sight is on; the field
    is the corrected potential, hold radius :data:`ROBUST_HOLD`.

    Parameters
    ----------
    case : OcclusionCase
        The case.

    Returns
    -------
    Scenario
        The scene.
    """
    q = {"kf-cv": 0.05, "kf-ca": 0.01}[case.kind]
    robot = RobotSpec(
        "robot1",
        (-4.0, -1.5),
        (0.0, 0.0),
        CircleTarget((0.0, 0.0), 1.6, -0.4, 2.0),
        estimator=EstimatorSpec(
            kind=case.kind, measurement_std=case.sigma, process_noise=q, seed=1, line_of_sight=True
        ),
    )
    return Scenario(
        name=f"kf-occlusion-{case.kind}",
        robots=(robot,),
        discs=(DiscSpec((0.0, 0.0), 1.0),),
        controller=ControllerSpec(K=1.0, hold_radius=ROBUST_HOLD),
        field=FieldSpec(kind="corrected"),
        simulation=SimulationSpec(h=case.h, horizon=case.horizon, capture_radius=CAPTURE_RADIUS),
    )


def occlusion_cases(quick: bool) -> list[OcclusionCase]:
    """Cases of ``kf-occlusion``.

    Parameters
    ----------
    quick : bool
        Quick size: ``kf-ca`` over 6 s.

    Returns
    -------
    list of OcclusionCase
        One per filter.
    """
    if quick:
        return [OcclusionCase("kf-ca", horizon=6.0)]
    return [OcclusionCase("kf-cv"), OcclusionCase("kf-ca")]


def occlusion_rows(result: SimulationResult, kind: str, stride: int = 5) -> list[dict]:
    """The occlusion run as one row per `stride` samples.

    Parameters
    ----------
    result : SimulationResult
        The run.
    kind : str
        Filter name (a column).
    stride : int
        Keep every `stride`-th sample.

    Returns
    -------
    list of dict
        ``t``, ``valid``, ``std_p`` (``sqrt`` of the mean position variance),
        ``est_error`` (``|p_hat - t|``), ``true_range``, and the robot,
        target and estimate positions.
    """
    tr, est = result.robot("robot1"), estimate_trace(result, "robot1")
    std_p = np.sqrt(np.mean(est.var_position, axis=-1))
    err = np.hypot(*(est.position - tr.target_position).T)
    rng = true_range(result, "robot1")
    return [
        {
            "kind": kind,
            "t": float(t),
            "valid": bool(est.valid[k]),
            "std_p": float(std_p[k]),
            "est_error": float(err[k]),
            "true_range": float(rng[k]),
            "robot_x": float(tr.position[k, 0]),
            "robot_y": float(tr.position[k, 1]),
            "target_x": float(tr.target_position[k, 0]),
            "target_y": float(tr.target_position[k, 1]),
            "est_x": float(est.position[k, 0]),
            "est_y": float(est.position[k, 1]),
        }
        for k, t in enumerate(result.time)
        if k % stride == 0
    ]


def evaluate_occlusion(chunk: list[OcclusionCase], engine: str) -> list[dict]:
    """Simulate the occlusion runs.

    Parameters
    ----------
    chunk : list of OcclusionCase
        Cases.
    engine : {'batch', 'control'}
        Engine.

    Returns
    -------
    list of dict
        :func:`occlusion_rows` of every case.
    """
    rows = []
    for case, res in zip(chunk, run_scenarios([occlusion_scenario(c) for c in chunk], engine), strict=True):
        rows.extend(occlusion_rows(res, case.kind))
    return rows


def dropout_intervals(t: np.ndarray, valid: np.ndarray) -> list[tuple[float, float]]:
    """Maximal intervals of consecutive drop-out samples.

    Parameters
    ----------
    t : ndarray
        Sample times.
    valid : ndarray of bool
        Whether each sample was measured.

    Returns
    -------
    list of (float, float)
        ``(first, last)`` drop-out time of each interval.
    """
    drop = np.r_[False, ~np.asarray(valid, dtype=bool), False].astype(int)
    starts = np.flatnonzero(np.diff(drop) == 1)
    stops = np.flatnonzero(np.diff(drop) == -1) - 1
    return [(float(t[a]), float(t[b])) for a, b in zip(starts, stops, strict=True)]


def occlusion_figure(table: pd.DataFrame):
    """Paths, covariance and errors of the occlusion run.

    Parameters
    ----------
    table : pandas.DataFrame
        From ``kf-occlusion``.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the disc, the target's path, the robot's path and the estimate
        while coasting. Middle: the position standard deviation of the filter
        (log scale), drop-outs shaded. Right: estimation error and true range.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    ax0, ax1, ax2 = axes
    ax0.add_patch(plt.Circle((0.0, 0.0), 1.0, color="0.8"))
    for i, (kind, grp) in enumerate(table.groupby("kind", sort=False)):
        t, valid = grp.t.to_numpy(), grp.valid.to_numpy(dtype=bool)
        if i == 0:
            ax0.plot(grp.target_x, grp.target_y, "k-", lw=0.8, label="target (true)")
        (line,) = ax0.plot(grp.robot_x, grp.robot_y, label=f"robot ({kind})")
        for a, b in dropout_intervals(t, valid):
            for ax in (ax1, ax2):
                ax.axvspan(a, b, color=line.get_color(), alpha=0.12, lw=0)
        coast = ~valid
        ax0.plot(
            grp.est_x[coast], grp.est_y[coast], ".", ms=2, color=line.get_color(), label=f"estimate coasting ({kind})"
        )
        ax1.plot(t, grp.std_p, color=line.get_color(), label=kind)
        ax2.plot(t, grp.est_error, color=line.get_color(), label=f"|p_hat - t| ({kind})")
        ax2.plot(t, grp.true_range, ls="--", color=line.get_color(), label=f"true range ({kind})")
    ax0.set_aspect("equal")
    ax0.legend(fontsize=7)
    ax0.set_title("target hidden by the disc (line of sight)")
    ax1.set_yscale("log")
    ax1.set_xlabel("t (s)")
    ax1.set_ylabel("position std of the filter")
    ax1.set_title("covariance grows while coasting (shaded), shrinks after")
    ax1.legend()
    ax2.set_yscale("log")
    ax2.set_xlabel("t (s)")
    ax2.set_title("estimation error and true range")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    return fig


KF_OCCLUSION = register(
    Study(
        name="kf-occlusion",
        description="the target passes behind the origin disc: the filter coasts, its covariance grows and shrinks",
        cases=occlusion_cases,
        evaluate=evaluate_occlusion,
        tabulate=pd.DataFrame,
        figure=occlusion_figure,
    )
)
