"""The paper's section 7 examples as scenes: modes, the examples, the extra runs.

The three examples are the built-in scenarios ``paper-7.1``, ``paper-7.2``,
``paper-7.3`` (assumption set A, each unstated value commented in its TOML
file); :func:`example_scenario` sets the potential and the run size's step size
and horizon. :func:`gain_scenarios` and :func:`flaw_scenarios` are the
extra runs behind the 7.1 gain remark and the flaw figures.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from tsm_analysis.paper.claims import EXAMPLES, POTENTIAL_KINDS
from tsm_analysis.scenario import Scenario, load_scenario
from tsm_analysis.scenario.edit import scale_lengths, with_settings


@dataclass(frozen=True)
class RunSize:
    """The size of a reproduction (full or quick): its step, horizon, gains and speeds.

    Parameters
    ----------
    name : str
        ``full`` or ``quick``.
    h : float or None
        Step size (None: the scenario's own).
    horizon : float or None
        Simulated time (None: the scenario's own).
    gains : tuple of float
        Values of K for the 7.1 gain remark.
    speeds : tuple of float
        Multiples of the paper's 7.1 initial velocities tried at each K.
    gain_horizon : float
        Horizon of those runs (collisions come early).
    steps : tuple of float
        Step sizes of the sampling-flaw study.
    ideal_tolerances : tuple of float
        ``(rtol, atol)`` of the ideal engine's runs: event times to about
        1e-9 s, a third of the cost of the scenario default.
    robust : bool
        Judge the sampled runs robustly: each example run at every step of
        the plausible space (``tsm_analysis/paper/search/space.toml``), a claim
        holding only if it holds at each (:func:`~tsm_analysis.paper.claims.robust_rows`).
    """

    name: str
    h: float | None
    horizon: float | None
    gains: tuple[float, ...]
    speeds: tuple[float, ...]
    gain_horizon: float
    steps: tuple[float, ...]
    ideal_tolerances: tuple[float, float] = (1e-8, 1e-10)
    robust: bool = False

    @property
    def assumptions(self) -> str:
        """Label of the assumption set in the claims table."""
        return "A" if self.h is None else f"A, h={self.h:g}, {self.horizon:g} s"


#: The full reproduction: the scenarios' own step and horizon, three gains and four speeds for the
#: 7.1 gain remark, four steps of the sampling flaw, and the sampled runs judged robustly.
FULL = RunSize("full", None, None, (1.0, 2.0, 4.0), (1.0, 1.5, 2.0, 3.0), 4.0, (5e-4, 1e-3, 2e-3, 4e-3), robust=True)
#: The quick reproduction: ``h = 2e-3`` over 8 s, two gains and three speeds for the 7.1 gain remark,
#: three steps of the sampling flaw, and each example judged on its own run (not robustly).
QUICK = RunSize("quick", 2e-3, 8.0, (1.0, 4.0), (1.0, 2.0, 3.0), 3.0, (1e-3, 2e-3, 4e-3))


#: Assumption sets: A, the hand-picked one, and B, the joint search's best setting.
SETTINGS = ("A", "B")


def best_name(example: str, potential: str) -> str:
    """The scenario file of assumption set B for an example and potential.

    B is the joint search's output (``tsm-analysis sweep paper-search``),
    committed as ``tsm_analysis/paper/search/searched/scenarios/``; it is read from
    there, not from the built-in scenarios, so a new search replaces it.

    Parameters
    ----------
    example : str
        Paper section.
    potential : str
        ``paper`` or ``corrected``.

    Returns
    -------
    str
        The path of ``paper-7.x-best.toml``, or ``paper-7.x-best-corrected.toml``.
    """
    from importlib import resources

    name = f"paper-{example}-best" + ("" if potential == "paper" else "-corrected")
    return str(resources.files("tsm_analysis.paper.search") / "searched" / "scenarios" / f"{name}.toml")


def example_scenario(
    example: str, potential: str, size: RunSize = FULL, simulation: str = "sampled", setting: str = "A"
) -> Scenario:
    """The built-in scenario of a paper example with one potential, at a run size.

    Parameters
    ----------
    example : {'7.1', '7.2', '7.3'}
        Paper section.
    potential : {'paper', 'corrected'}
        Which potential.
    size : RunSize
        Full or quick settings.
    simulation : {'sampled', 'ideal'}
        The scenario's sampled-data loop, or the continuous-time system the
        paper reasons about (``simulation.mode = "ideal"``).
    setting : {'A', 'B'}
        Assumption set A (``paper-7.x``) or B (:func:`best_name`).

    Returns
    -------
    Scenario
        The scene.
    """
    if setting not in SETTINGS:
        raise ValueError(f"setting: expected one of {SETTINGS}, got {setting!r}")
    if example not in EXAMPLES:
        raise ValueError(f"example: expected one of {EXAMPLES}, got {example!r}")
    if potential not in POTENTIAL_KINDS:
        raise ValueError(f"potential: expected one of {POTENTIAL_KINDS}, got {potential!r}")
    sc = load_scenario(f"paper-{example}" if setting == "A" else best_name(example, potential))
    changes: dict = {"kind": potential}
    if simulation != "sampled":
        changes.update(mode=simulation, rtol=size.ideal_tolerances[0], atol=size.ideal_tolerances[1])
    if size.h is not None:
        changes["h"] = size.h
    if size.horizon is not None:
        changes["horizon"] = size.horizon
    return with_settings(sc, **changes)


#: The ideal engine's tolerances for the gain remark, which asks only whether a run collides:
#: at 1e-8 the clearances agree with 1e-10's to six digits, in a third of the time.
GAIN_RTOL, GAIN_ATOL = 1e-8, 1e-10


def gain_scenarios(size: RunSize, simulation: str = "sampled") -> list[tuple[str, float, float, Scenario]]:
    """7.1 at each K and each multiple of the paper's initial velocities.

    Parameters
    ----------
    size : RunSize
        Gains, speeds and horizon.
    simulation : {'sampled', 'ideal'}
        As for :func:`example_scenario`; the ideal runs integrate to
        :data:`GAIN_RTOL`, :data:`GAIN_ATOL`.

    Returns
    -------
    list of tuple
        ``(potential, K, speed multiple, scenario)``.
    """
    cases = []
    for pot in POTENTIAL_KINDS:
        base = example_scenario("7.1", pot, size, simulation)
        for K in size.gains:
            for v in size.speeds:
                robots = tuple(
                    dataclasses.replace(r, velocity=(v * r.velocity[0], v * r.velocity[1])) for r in base.robots
                )
                sc = with_settings(base.replace(robots=robots), K=K, horizon=size.gain_horizon)
                if simulation == "ideal":
                    sc = with_settings(sc, rtol=GAIN_RTOL, atol=GAIN_ATOL)
                cases.append((pot, K, v, sc))
    return cases


#: Target angular speed of the feed-forward flaw runs (rad/s): the targets'
#: acceleration 2.0 * 0.6^2 = 0.72 stays below K = 1, yet a_t . e_th / r exceeds
#: K once r < 0.72.
FAST_TARGET_OMEGA = 0.6
#: Hold radius of the polar-singularity flaw run: the polar law all the way down to r ~ 0.
TINY_HOLD = 1e-6


def flaw_scenarios(size: RunSize) -> dict[str, Scenario]:
    """The extra runs behind the flaw figures (the paper's unnamed flaws, docs/method.md section 6).

    Parameters
    ----------
    size : RunSize
        Full or quick settings.

    Returns
    -------
    dict
        Name -> scenario: ``hold-tiny`` (7.2 corrected, hold radius 1e-6:
        the polar law down to r ~ 0), ``feedforward-fast`` and
        ``no-feedforward-fast`` (7.1 corrected with targets at
        :data:`FAST_TARGET_OMEGA`, with and without the target's acceleration
        fed forward), ``unit-0.5``, ``unit-2``
        (7.2 paper in other length units) and ``h-<value>`` (7.1 paper at
        each step size of the run size).
    """
    fast = example_scenario("7.1", "corrected", size)
    fast = fast.replace(
        robots=tuple(
            dataclasses.replace(r, target=dataclasses.replace(r.target, omega=FAST_TARGET_OMEGA)) for r in fast.robots
        )
    )
    out = {
        "hold-tiny": with_settings(example_scenario("7.2", "corrected", size), hold_radius=TINY_HOLD),
        "feedforward-fast": fast,
        "no-feedforward-fast": with_settings(fast, feedforward=False),
    }
    for s in (0.5, 2.0):
        out[f"unit-{s:g}"] = scale_lengths(example_scenario("7.2", "paper", size), s)
    for h in size.steps:
        out[f"h-{h:g}"] = with_settings(example_scenario("7.1", "paper", size), h=h)
    return out


__all__ = [
    "FAST_TARGET_OMEGA",
    "TINY_HOLD",
    "GAIN_ATOL",
    "GAIN_RTOL",
    "FULL",
    "QUICK",
    "SETTINGS",
    "RunSize",
    "best_name",
    "example_scenario",
    "flaw_scenarios",
    "gain_scenarios",
]
