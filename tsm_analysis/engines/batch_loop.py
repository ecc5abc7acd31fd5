"""The batch engine's stacked loop: what :func:`~tsm_analysis.engines.batch.prepare` builds and the steppers take.

Apart from :mod:`tsm_analysis.engines.batch`, so the compiled stepper there and
its numpy reference (:mod:`tsm_analysis.engines.reference`) both take it
without importing each other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tsm_analysis.core.direction import DirectionField
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.signals import FILTER, RECORDED, width
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.engines.batch_filters import ESTIMATOR_SIGNALS, FilterBank
from tsm_analysis.kernels import LawArrays
from tsm_analysis.scenario import Scenario
from tsm_analysis.scenario.plan import MethodPlan

#: Columns :func:`~tsm_analysis.engines.batch.advance` records per robot: the signal table's plant and
#: controller groups (the target's motion, known before stepping, is joined
#: in by :func:`~tsm_analysis.engines.batch.results_from_record`).
RECORDED_PER_ROBOT = width(RECORDED)

#: Columns recorded per robot of a scene with a safety filter: the signal table's filter group.
FILTER_SIGNALS = width(FILTER)


def record_width(filtered: bool, safe: bool = False) -> int:
    """Columns the batch engine records per robot.

    Parameters
    ----------
    filtered : bool
        Whether the batch has Kalman filters (then every robot has their columns).
    safe : bool
        Whether the scenes have a safety filter.

    Returns
    -------
    int
        :data:`RECORDED_PER_ROBOT`, plus ``ESTIMATOR_SIGNALS`` and :data:`FILTER_SIGNALS` as they apply.
    """
    return RECORDED_PER_ROBOT + (ESTIMATOR_SIGNALS if filtered else 0) + (FILTER_SIGNALS if safe else 0)


@dataclass(frozen=True)
class ActuatorBank:
    """One robot's actuator stages across the batch (``core.actuator``).

    Attributes
    ----------
    robot : int
        The robot's index.
    stages : tuple of str
        Its stages, in the order applied.
    delay : int
        Delay-line length in samples.
    saturation : str
        Saturation shape.
    lag_factor, rate_step, u_max : ndarray
        ``(N,)``: ``exp(-h / tau)``, ``rate_max h`` and the bound of each scene
        (unused entries where a stage is absent).
    """

    robot: int
    stages: tuple[str, ...]
    delay: int
    saturation: str
    lag_factor: np.ndarray
    rate_step: np.ndarray
    u_max: np.ndarray


@dataclass(frozen=True)
class BatchLoop:
    """``N`` closed loops of one shape, stacked and ready to step.

    Attributes
    ----------
    scenarios : tuple of Scenario
        The scenes, in batch order.
    time : ndarray
        The common time grid, ``(T,)``.
    h : float
        Sample time.
    position, velocity : ndarray
        Initial robot states, ``(N, R, 2)``.
    target_position, target_velocity, target_acceleration : ndarray
        Every target's motion on the grid, ``(T, N, R, 2)``.
    others : ndarray
        ``others[i]`` lists the robots that are robot ``i``'s mobile obstacles,
        ``(R, R - 1)`` integer indices.
    obstacles : Obstacles
        Stacked obstacles, every array with leading axes ``(N, R)``.
    field : DirectionField
        The direction field on the stacked obstacles.
    gains : TSMGains
        Gains; ``K``, ``phi`` and ``hold_radius`` are ``(N, R)`` arrays (each
        scene's value repeated for its robots).
    filters : tuple of FilterBank
        The Kalman filters, one bank per model (empty: oracle targets).
    actuators : tuple of ActuatorBank
        One per robot with an actuator stage (empty: the ideal actuator).
    disturbance : ndarray or None
        Every robot's disturbance on the grid, ``(T, N, R, 2)`` (None: none).
    law : LawArrays or None
        The law as the compiled kernel takes it (:func:`~tsm_analysis.kernels.pack_law`
        of `field`, `obstacles` and `gains`); :func:`~tsm_analysis.engines.batch.prepare` packs it.
    method : MethodPlan
        The control method and the safety filter; a scene of another method
        than ``tsm``, or with a filter, is stepped by the numpy reference
        (:func:`~tsm_analysis.engines.reference.reference_advance`).
    filter_bound : ndarray or None
        The bound the safety filter respects, ``(N, R)`` (``inf``: none; None
        without a filter).
    filter_shapes : tuple of str
        The bound's shape per robot (``norm`` or ``axis``).
    """

    scenarios: tuple[Scenario, ...]
    time: np.ndarray
    h: float
    position: np.ndarray
    velocity: np.ndarray
    target_position: np.ndarray
    target_velocity: np.ndarray
    target_acceleration: np.ndarray
    others: np.ndarray
    obstacles: Obstacles
    field: DirectionField
    gains: TSMGains
    filters: tuple[FilterBank, ...] = ()
    actuators: tuple[ActuatorBank, ...] = ()
    disturbance: np.ndarray | None = None
    law: LawArrays | None = None
    method: MethodPlan = MethodPlan()
    filter_bound: np.ndarray | None = None
    filter_shapes: tuple[str, ...] = ()

    @property
    def stepped_in_numpy(self) -> bool:
        """Whether :func:`~tsm_analysis.engines.batch.advance` steps this batch with the numpy reference.

        It does for another method than ``tsm``, or with a safety filter.
        """
        return self.method.name != "tsm" or self.method.cbf is not None

    @property
    def n_scenarios(self) -> int:
        """Batch size ``N``."""
        return int(self.position.shape[0])

    @property
    def n_robots(self) -> int:
        """Robots per scenario ``R``."""
        return int(self.position.shape[1])


__all__ = ["FILTER_SIGNALS", "RECORDED_PER_ROBOT", "ActuatorBank", "BatchLoop", "record_width"]
