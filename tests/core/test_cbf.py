"""The safety filter: its programme against Clarabel's, untouched safe commands, infeasible ones, invariance."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsm_analysis.core.baselines import PDGains, pd_controller
from tsm_analysis.core.cbf import (
    CBFGains,
    FilterSettings,
    _merge_parallel,
    barrier_constraints,
    clarabel_safe_command,
    filter_output,
    safe_command,
)
from tsm_analysis.core.obstacles import Obstacles
from tsm_analysis.core.plant import halting_step
from tsm_analysis.core.tsm import ControlInput, TSMGains

GAINS = CBFGains()
NONE = np.zeros((0, 2))


@st.composite
def programmes(draw):
    # Rows as the barrier conditions make them: unit normals (walls, discs), here scaled by up to 2.
    J = draw(st.integers(0, 6))
    rows = [(draw(st.floats(0.5, 2.0)), draw(st.floats(0.0, 2 * np.pi))) for _ in range(J)]
    A = np.array([(s * np.cos(t), s * np.sin(t)) for s, t in rows], dtype=float).reshape(J, 2)
    b = np.array([draw(st.floats(-4, 4)) for _ in range(J)])
    u0 = np.array([draw(st.floats(-6, 6)), draw(st.floats(-6, 6))])
    u_max = draw(st.one_of(st.none(), st.floats(0.3, 5.0)))
    return u0, A, b, u_max, draw(st.sampled_from(["norm", "axis"]))


# Degenerate programmes hypothesis found, with parallel rows (a condition repeated, one scaled by 2):
# Clarabel ended NumericalError on the first (infeasible by 1e-9) and was 4e-6 off on the second; on
# the third, four lines pass within 1e-9 of the optimum and the polish had looked at three.
DUPLICATED_ROWS = (
    np.zeros(2),
    np.array([[-0.41614684, 0.90929743], [-0.65364362, -0.7568025], [1.0, 0.0], [1.0, 0.0]]),
    np.array([0.0, 0.0, 0.0, 1e-9]),
    None,
    "norm",
)
SCALED_ROWS = (
    np.zeros(2),
    np.array([[1.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
    np.array([0.0, 0.0, 0.0, 1e-9]),
    None,
    "norm",
)
FOUR_LINES_NEAR_A_VERTEX = (
    np.zeros(2),
    np.array(
        [
            [1.0, 0.0],
            [0.0353686, 0.49874749],
            [0.27015115, 0.42073549],
            [1.0, 0.0],
            [-0.41614684, 0.90929743],
            [1.0, 0.0],
        ]
    ),
    np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1e-9]),
    None,
    "norm",
)


def _agree(programme):
    # Enumeration (the batch's path) and Clarabel (the python-control block's) give one answer to 1e-8.
    u0, A, b, u_max, bound = programme
    exact = safe_command(u0, A, b, GAINS, u_max, bound)
    solver = clarabel_safe_command(u0, A, b, GAINS, u_max, bound)
    assert bool(exact.infeasible) == bool(solver.infeasible)
    scale = 1.0 + np.max(np.abs(solver.command))
    np.testing.assert_allclose(exact.command, solver.command, rtol=0, atol=1e-8 * scale)


def _well_posed(programme, nudge=1e-7):
    """The exact programme's verdict and optimum barely move when ``b`` is nudged by `nudge` (relative).

    Where they jump (a feasible set empty or without interior at that scale: lines through or near one point),
    an interior-point solver at its tolerance of 1e-10 cannot be asked for the enumeration's verdict, which
    is decided at 1e-12; such a programme is no test of the solver.
    """
    u0, A, b, u_max, bound = programme
    base = safe_command(u0, A, b, GAINS, u_max, bound)
    for sign in (-1.0, 1.0):
        moved = safe_command(u0, A, b + sign * nudge * (1.0 + np.abs(b)), GAINS, u_max, bound)
        jump = np.max(np.abs(moved.command - base.command))
        if bool(moved.infeasible) != bool(base.infeasible) or jump > 1e-4 * (1.0 + np.max(np.abs(base.command))):
            return False
    return True


@settings(max_examples=400, deadline=None)
@given(programmes())
def test_the_exact_programme_equals_clarabels_answer(programme):
    """Enumeration and Clarabel agree to 1e-8 on every well-posed programme; the enumeration's answer is the optimum."""
    u0, A, b, u_max, bound = programme
    exact = safe_command(u0, A, b, GAINS, u_max, bound)
    if not exact.infeasible:
        # Feasible, and no feasible point nearer: the programme's optimum.
        assert np.all(A @ exact.command >= b - 1e-9 * (1 + np.abs(b)))
        if u_max is not None and bound == "norm":
            assert np.hypot(*exact.command) <= u_max * (1 + 1e-12)
    else:
        # Softened: the conditions need a slack, or only the bound could not be met (it is then left to
        # the actuator's saturation).
        size = np.hypot(*exact.command) if bound == "norm" else np.max(np.abs(exact.command))
        bounded = u_max is not None and size > u_max
        assert (exact.slack > 0 or bounded) and np.all(np.isfinite(exact.command))
    if _well_posed(programme):
        _agree(programme)


@pytest.mark.parametrize("programme", [DUPLICATED_ROWS, SCALED_ROWS, FOUR_LINES_NEAR_A_VERTEX])
def test_the_degenerate_programmes_hypothesis_found_agree(programme):
    """Parallel rows and lines meeting near one vertex: Clarabel after the merge and the polish, to 1e-8."""
    _agree(programme)


def test_an_ill_posed_programme_is_told_apart():
    """Lines through the origin whose feasible set is empty by 1e-9: the nudge flips the verdict."""
    A = np.array([[1.0, 0.0], [-0.95, -0.31], [-0.13, 0.99], [0.5, 0.0]])
    b = np.array([0.0, 0.0, 0.0, 1e-9])
    assert not _well_posed((np.zeros(2), A, b, None, "norm"))
    assert _well_posed((np.zeros(2), A, np.array([-1.0, -1.0, -1.0, -1.0]), None, "norm"))


def test_parallel_rows_merge_into_the_most_restrictive_one():
    """One row per direction (to 1e-12), the largest ``b / |a|`` of each; opposite and zero rows are kept."""
    A = np.array(
        [
            [1.0, 0.0],  # u_x >= 0
            [0.0, 1.0],  # u_y >= -1
            [2.0, 0.0],  # u_x >= 5e-10: the binding one of the u_x rows
            [-1.0, 0.0],  # u_x <= 3: the opposite direction, its own
            [0.0, 3.0],  # u_y >= -2: looser than u_y >= -1
            [0.0, 0.0],  # 0 >= -1: a zero row, as it is
            [1.0, 1e-13],  # u_x's direction to 1e-13: merged
            [1.0, 1e-9],  # 1e-9 off it: a direction of its own
        ]
    )
    b = np.array([0.0, -1.0, 1e-9, -3.0, -6.0, -1.0, -1.0, 0.0])
    kept_A, kept_b = _merge_parallel(A, b)
    np.testing.assert_array_equal(kept_A, A[[1, 2, 3, 5, 7]])
    np.testing.assert_array_equal(kept_b, b[[1, 2, 3, 5, 7]])
    # Equally restrictive rows: the first is kept. No two rows parallel: the arrays themselves.
    same_A, same_b = _merge_parallel(np.array([[2.0, 0.0], [1.0, 0.0]]), np.array([2.0, 1.0]))
    assert same_A.tolist() == [[2.0, 0.0]] and same_b.tolist() == [2.0]
    lone_A, lone_b = A[[0, 1, 3]], b[[0, 1, 3]]
    out_A, out_b = _merge_parallel(lone_A, lone_b)
    assert out_A is lone_A and out_b is lone_b


def test_a_safe_command_is_returned_untouched_bit_for_bit():
    A = np.array([[1.0, 0.0], [0.0, 1.0]])
    b = np.array([-1.0, -2.0])
    u0 = np.array([0.123456789012345, -1.5])
    for solve in (safe_command, clarabel_safe_command):
        out = solve(u0, A, b, GAINS, 3.0, "norm")
        assert out.command.tolist() == u0.tolist() and int(out.active) == 0 and not out.infeasible


def test_the_nearest_safe_command_on_one_condition_and_on_the_bound():
    # One condition u_x >= 1 and the nominal (0, 0): the projection (1, 0); with |u| <= 0.5 infeasible.
    A, b = np.array([[1.0, 0.0]]), np.array([1.0])
    out = safe_command(np.zeros(2), A, b, GAINS)
    np.testing.assert_allclose(out.command, [1.0, 0.0], atol=1e-15)
    assert int(out.active) == 1
    soft = safe_command(np.zeros(2), np.array([[1.0, 0.0], [-1.0, 0.0]]), np.array([1.0, 1.0]), GAINS)
    # u_x >= 1 and u_x <= -1: the softened optimum is u_x = 0 (equal slacks of 1), a recorded outcome.
    assert bool(soft.infeasible) and soft.slack == pytest.approx(1.0, rel=1e-3)
    np.testing.assert_allclose(soft.command, [0.0, 0.0], atol=1e-9)


def test_a_wall_condition_is_the_exponential_barrier_written_out():
    """Wall x = 2 (normal -x): h = 2 - x, h' = -v_x, h'' = -u_x: -u_x >= -k1 (-v_x) - k0 h."""
    ob = Obstacles(wall_points=[[2.0, 0.0]], wall_normals=[[-1.0, 0.0]], wall_power=[1.0], wall_lambda=[0.1])
    p, v = np.array([1.5, 0.3]), np.array([0.8, -0.2])
    A, b = barrier_constraints(p, v, NONE, NONE, ob, CBFGains(k0=3.0, k1=5.0))
    np.testing.assert_allclose(A, [[-1.0, 0.0]])
    np.testing.assert_allclose(b, [-5.0 * (-0.8) - 3.0 * 0.5])


def test_a_disc_condition_has_the_curvature_of_the_relative_velocity():
    """Disc at the origin, radius 1, robot at (2, 0) moving (0, 1): h'' = u_x + |w|^2 / 2 (w across e)."""
    ob = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[1.0], disc_lambda=[0.1])
    A, b = barrier_constraints(np.array([2.0, 0.0]), np.array([0.0, 1.0]), NONE, NONE, ob, CBFGains(k0=2.0, k1=1.0))
    np.testing.assert_allclose(A, [[1.0, 0.0]])
    # h = 1, h' = 0, curvature (|w|^2 - (e.w)^2) / rho = 1 / 2: u_x >= -1/2 - 0 - 2.
    np.testing.assert_allclose(b, [-0.5 - 2.0])


def _run(cbf: CBFGains, steps: int = 6000) -> np.ndarray:
    # PD towards a target behind a disc straight ahead, filtered: the clearance at every sample (a robot
    # that reaches the disc halts there, at clearance 0).
    ob = Obstacles(disc_centres=[[0.0, 0.0]], disc_radii=[0.5], disc_lambda=[0.1])
    gains = TSMGains(sample_time=1e-3)
    p, v = np.array([-3.0, 1e-3]), np.array([0.0, 0.0])
    gaps = []
    for _ in range(steps):
        out = pd_controller(
            ControlInput(p, v, [3.0, 0.0], [0.0, 0.0], [0.0, 0.0], NONE, NONE), ob, PDGains(kp=1.0, kd=1.5), gains
        )
        filt = filter_output(out, p, v, NONE, NONE, NONE, ob, FilterSettings(cbf), 1e-3)
        gaps.append(float(out.clearance))
        p, v, _ = halting_step(p, v, filt.out.acceleration, 1e-3, filt.out.halt_at)
    return np.array(gaps)


def test_the_filter_keeps_the_clearance_positive_and_a_planted_bad_gain_does_not():
    """Forward invariance: h > 0 at every sample while the programme stays feasible.

    The exponential barrier needs ``s^2 + k1 s + k0`` to have real negative roots; planted underdamped
    gains (``k0 = 100, k1 = 0.1``: complex roots) let ``h`` swing through 0, and the robot touches the disc.
    """
    assert np.min(_run(CBFGains(k0=4.0, k1=4.0))) > 0.0
    assert np.min(_run(CBFGains(k0=100.0, k1=0.1))) == 0.0


@settings(max_examples=60, deadline=None)
@given(st.lists(programmes(), min_size=1, max_size=6), st.sampled_from(["norm", "axis"]))
def test_a_stack_of_programmes_is_each_programme_alone(stack, bound):
    """One call over a stack (bounds per programme, inf for none) equals a call per programme."""
    J = max(p[1].shape[0] for p in stack)
    # Pad every programme to J rows with a condition no command can miss (0 . u >= -1).
    A = np.array([np.concatenate([p[1], np.zeros((J - p[1].shape[0], 2))]) for p in stack])
    b = np.array([np.concatenate([p[2], -np.ones(J - p[2].shape[0])]) for p in stack])
    u0 = np.array([p[0] for p in stack])
    limits = np.array([np.inf if p[3] is None else p[3] for p in stack])
    together = safe_command(u0, A, b, GAINS, limits, bound)
    for m, (u, _, _, u_max, _) in enumerate(stack):
        alone = safe_command(u, A[m], b[m], GAINS, u_max, bound)
        np.testing.assert_array_equal(together.command[m], alone.command)
        assert together.infeasible[m] == alone.infeasible and together.active[m] == alone.active
