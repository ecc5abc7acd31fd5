"""Fast per-step obstacle paths against the per-term reference (obstacle_terms + repulsion).

``nearest_clearance`` must equal ``clearance(obstacle_terms(...))`` and ``repulsion_rate``
must equal contracting :func:`repulsion`'s per-term gradients and Hessians with the
relative velocities ``v - c_i'``, for every broadcasting layout the controller and the
batch engine use, and for walls of power 1, power 2 and both mixed in one set.
"""

from typing import NamedTuple

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from tsm_analysis.core.obstacles import (
    CLEARANCE_FAR,
    V_FLOOR,
    FrontLayout,
    Obstacles,
    RepulsionRate,
    clearance,
    front_layout,
    nearest_clearance,
    obstacle_terms,
    repulsion,
    repulsion_rate,
)

POWERS = ["abs", "square", "mixed"]

# The four rates every RepulsionRate carries (it may carry more, e.g. a clearance).
RATE_FIELDS = ("value", "value_rate", "grad", "grad_rate")


class Rates(NamedTuple):
    value: np.ndarray
    value_rate: np.ndarray
    grad: np.ndarray
    grad_rate: np.ndarray


# Robot axes of p, and the leading axes the obstacle arrays carry:
# one robot; a batch whose obstacles have the same leading axes as p; obstacles shared
# by a whole batch (no leading axes); obstacles with only the trailing batch axis.
LAYOUTS = {
    "single": ((), ()),
    "batched": ((3, 2), (3, 2)),
    "shared": ((4,), ()),
    "partly-shared": ((2, 3), (3,)),
}


def wall_powers(rng: np.random.Generator, shape: tuple[int, ...], mode: str) -> np.ndarray:
    if mode == "abs":
        return np.ones(shape)
    if mode == "square":
        return np.full(shape, 2.0)
    power = rng.choice([1.0, 2.0], size=shape)
    power[..., 0], power[..., 1] = 1.0, 2.0  # both kinds present in every robot's set
    return power


def lambdas(rng: np.random.Generator, shape: tuple[int, ...], scalar: bool) -> np.ndarray:
    # scalar: one multiplier for the whole family, broadcast by both paths.
    return np.array(rng.uniform(0.05, 0.5)) if scalar else rng.uniform(0.05, 0.5, shape)


def make_obstacles(
    rng: np.random.Generator,
    lead: tuple[int, ...],
    nw: int,
    nd: int,
    nm: int,
    power: str = "mixed",
    scalar_lambda: bool = False,
) -> Obstacles:
    """Random walls around the origin, discs inside, mobile radii; arrays ``lead + (n, ...)``."""
    angle = rng.uniform(0.0, 2.0 * np.pi, lead + (nw,))
    normals = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    points = -rng.uniform(3.0, 6.0, lead + (nw,))[..., None] * normals
    return Obstacles(
        wall_points=points,
        wall_normals=normals,
        wall_power=wall_powers(rng, lead + (nw,), power) if nw else np.ones(0),
        disc_centres=rng.uniform(-3.0, 3.0, lead + (nd, 2)),
        disc_radii=rng.uniform(0.2, 0.8, lead + (nd,)),
        mobile_radii=rng.uniform(0.1, 0.5, lead + (nm,)),
        wall_lambda=lambdas(rng, lead + (nw,), scalar_lambda),
        disc_lambda=lambdas(rng, lead + (nd,), scalar_lambda),
        mobile_lambda=lambdas(rng, lead + (nm,), scalar_lambda),
    )


def sample_clear(
    rng: np.random.Generator, obs: Obstacles, p_lead: tuple[int, ...], margin: float = 0.3
) -> tuple[np.ndarray, np.ndarray]:
    """Positions and mobile centres with every wall ``|s|`` and disc gap above `margin`."""
    nw = obs.wall_points.shape[-2]
    p = rng.uniform(-4.0, 4.0, p_lead + (2,))
    c = rng.uniform(-4.0, 4.0, p_lead + (obs.n_mobile, 2))
    for _ in range(100):
        d = obstacle_terms(p, c, obs).distance
        bad = np.any(np.abs(d[..., :nw]) < margin, axis=-1) | np.any(d[..., nw:] < margin, axis=-1)
        if not bad.any():
            return p, c
        p[bad] = rng.uniform(-4.0, 4.0, (int(bad.sum()), 2))
        c[bad] = rng.uniform(-4.0, 4.0, (int(bad.sum()), obs.n_mobile, 2))
    assume(False)
    raise AssertionError("unreachable")


def reference_rate(p, v, c, cv, obs: Obstacles) -> tuple[Rates, Rates]:
    """The rates from :func:`repulsion`, and an absolute-value bound on each sum's terms.

    A mobile term depends on ``p - c_i``, so its rate is ``term_grad_i . (v - c_i')``:
    ``R' = grad R . v - sum_mobile term_grad_i . c_i'`` and
    ``(grad R)' = hess R v - sum_mobile term_hess_i c_i'``.
    """
    terms = obstacle_terms(p, c, obs)
    rep = repulsion(terms)
    nm = terms.n_mobile
    value_rate = np.einsum("...i,...i->...", rep.grad, v)
    grad_rate = np.einsum("...ik,...k->...i", rep.hess, v)
    tg, th = rep.term_grad, rep.term_hess
    if nm:
        value_rate = value_rate - np.einsum("...ji,...ji->...", tg[..., -nm:, :], cv)
        grad_rate = grad_rate - np.einsum("...jik,...jk->...i", th[..., -nm:, :, :], cv)
    # Scale for the absolute tolerance: the sums of |terms| (rounding is relative to them).
    speed = np.abs(v)[..., None, :] + np.zeros(tg.shape)
    if nm:
        speed[..., -nm:, :] += np.abs(cv)
    V = np.maximum(terms.V, V_FLOOR)
    scale = Rates(
        value=np.sum(np.abs(terms.lam / V), axis=-1),
        value_rate=np.einsum("...ji,...ji->...", np.abs(tg), speed),
        grad=np.sum(np.abs(tg), axis=-2),
        grad_rate=np.einsum("...jik,...jk->...i", np.abs(th), speed),
    )
    return Rates(rep.value, value_rate, rep.grad, grad_rate), scale


def assert_rates_match(got: RepulsionRate | Rates, want: Rates, scale: Rates) -> None:
    for name in RATE_FIELDS:
        g, w, s = getattr(got, name), getattr(want, name), getattr(scale, name)
        assert np.shape(g) == np.shape(w), name
        assert np.all(np.isfinite(g)), name
        np.testing.assert_allclose(g, w, rtol=1e-10, atol=1e-12 * (1.0 + np.max(s)), err_msg=name)


def counts(data, mixed: bool) -> tuple[int, int, int]:
    nw = data.draw(st.integers(2 if mixed else 1, 4), label="nw")
    nd = data.draw(st.integers(1, 3), label="nd")
    nm = data.draw(st.integers(1, 3), label="nm")
    return nw, nd, nm


# ------------------------------------------------------------ nearest_clearance ----


@pytest.mark.parametrize("layout", list(LAYOUTS))
@given(data=st.data())
def test_nearest_clearance_equals_clearance_of_terms(layout, data):
    p_lead, ob_lead = LAYOUTS[layout]
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1), label="seed"))
    nw, nd, nm = counts(data, mixed=False)
    obs = make_obstacles(rng, ob_lead, nw, nd, nm, data.draw(st.sampled_from(POWERS[:2])), data.draw(st.booleans()))
    # Anywhere, including outside the walls and inside discs (negative clearance).
    p = rng.uniform(-7.0, 7.0, p_lead + (2,))
    c = rng.uniform(-7.0, 7.0, p_lead + (nm, 2))
    got = nearest_clearance(p, c, obs)
    want = clearance(obstacle_terms(p, c, obs))
    assert np.shape(got) == p_lead
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


@given(data=st.data())
def test_nearest_clearance_with_mobile_centres_shared_by_the_batch(data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1), label="seed"))
    obs = make_obstacles(rng, (), 3, 2, 2)
    p = rng.uniform(-7.0, 7.0, (5, 2))
    c = rng.uniform(-7.0, 7.0, (2, 2))  # fewer leading axes than p
    got = nearest_clearance(p, c, obs)
    assert got.shape == (5,)
    np.testing.assert_allclose(got, clearance(obstacle_terms(p, c, obs)), rtol=0, atol=1e-12)


#: Each family missing in turn, and each alone.
EMPTY_FAMILIES = pytest.mark.parametrize(
    "present",
    [(0, 1, 1), (1, 0, 1), (1, 1, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)],
    ids=["no-walls", "no-discs", "no-mobile", "walls-only", "discs-only", "mobile-only"],
)


@pytest.mark.parametrize("layout", list(LAYOUTS))
@EMPTY_FAMILIES
def test_nearest_clearance_with_empty_families(layout, present):
    p_lead, ob_lead = LAYOUTS[layout]
    rng = np.random.default_rng(7)
    nw, nd, nm = (3 * k for k in present)
    obs = make_obstacles(rng, ob_lead, nw, nd, nm, "mixed" if nw else "abs")
    p = rng.uniform(-7.0, 7.0, p_lead + (2,))
    c = rng.uniform(-7.0, 7.0, p_lead + (nm, 2))
    got = nearest_clearance(p, c, obs)
    assert np.shape(got) == p_lead
    np.testing.assert_allclose(got, clearance(obstacle_terms(p, c, obs)), rtol=0, atol=1e-12)
    assert np.all(got < CLEARANCE_FAR)


@pytest.mark.parametrize("p_lead", [(), (4,), (2, 3)])
def test_no_obstacles_is_far_everywhere(p_lead):
    obs = Obstacles()
    p = np.ones(p_lead + (2,))
    c = np.zeros(p_lead + (0, 2))
    got = nearest_clearance(p, c, obs)
    assert np.shape(got) == p_lead
    np.testing.assert_array_equal(got, CLEARANCE_FAR)
    np.testing.assert_array_equal(clearance(obstacle_terms(p, c, obs)), got)
    rate = repulsion_rate(p, np.ones(p_lead + (2,)), c, c, obs)
    assert np.shape(rate.value) == np.shape(rate.value_rate) == p_lead
    assert np.shape(rate.grad) == np.shape(rate.grad_rate) == p_lead + (2,)
    for name in RATE_FIELDS:
        np.testing.assert_array_equal(getattr(rate, name), 0.0, err_msg=name)


# --------------------------------------------------------------- repulsion_rate ----


@pytest.mark.parametrize("power", POWERS)
@pytest.mark.parametrize("layout", list(LAYOUTS))
@given(data=st.data())
def test_repulsion_rate_equals_contracted_repulsion(power, layout, data):
    p_lead, ob_lead = LAYOUTS[layout]
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1), label="seed"))
    nw, nd, nm = counts(data, mixed=power == "mixed")
    obs = make_obstacles(rng, ob_lead, nw, nd, nm, power, data.draw(st.booleans(), label="scalar_lambda"))
    p, c = sample_clear(rng, obs, p_lead)
    v = rng.uniform(-2.0, 2.0, p_lead + (2,))
    cv = rng.uniform(-2.0, 2.0, p_lead + (nm, 2))
    got = repulsion_rate(p, v, c, cv, obs)
    want, scale = reference_rate(p, v, c, cv, obs)
    assert np.shape(got.value) == p_lead
    assert_rates_match(got, want, scale)


@pytest.mark.parametrize("layout", list(LAYOUTS))
@pytest.mark.parametrize("present", [(1, 1, 1), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 0)])
def test_repulsion_rate_clearance_is_nearest_clearance(layout, present):
    p_lead, ob_lead = LAYOUTS[layout]
    rng = np.random.default_rng(13)
    nw, nd, nm = (3 * k for k in present)
    obs = make_obstacles(rng, ob_lead, nw, nd, nm, "mixed" if nw else "abs")
    p = rng.uniform(-7.0, 7.0, p_lead + (2,))
    c = rng.uniform(-7.0, 7.0, p_lead + (nm, 2))
    v, cv = np.ones(p_lead + (2,)), np.ones(p_lead + (nm, 2))
    got = repulsion_rate(p, v, c, cv, obs).clearance
    assert np.shape(got) == p_lead
    np.testing.assert_allclose(got, nearest_clearance(p, c, obs), rtol=0, atol=1e-12)


@pytest.mark.parametrize("layout", list(LAYOUTS))
@EMPTY_FAMILIES
def test_repulsion_rate_with_empty_families(layout, present):
    p_lead, ob_lead = LAYOUTS[layout]
    rng = np.random.default_rng(11)
    nw, nd, nm = (3 * k for k in present)
    obs = make_obstacles(rng, ob_lead, nw, nd, nm, "mixed" if nw else "abs")
    p, c = sample_clear(rng, obs, p_lead)
    v = rng.uniform(-2.0, 2.0, p_lead + (2,))
    cv = rng.uniform(-2.0, 2.0, p_lead + (nm, 2))
    want, scale = reference_rate(p, v, c, cv, obs)
    assert_rates_match(repulsion_rate(p, v, c, cv, obs), want, scale)


@pytest.mark.parametrize("power", POWERS)
def test_mobile_disc_moving_with_the_robot_has_no_rate(power):
    # R depends on p - c for a mobile disc: if it moves with the robot (c' = v), its
    # terms are frozen and only the stationary obstacles contribute to the rates.
    rng = np.random.default_rng(3)
    moving = make_obstacles(rng, (), 3, 2, 2, power)
    fixed = Obstacles(
        wall_points=moving.wall_points,
        wall_normals=moving.wall_normals,
        wall_power=moving.wall_power,
        disc_centres=moving.disc_centres,
        disc_radii=moving.disc_radii,
        wall_lambda=moving.wall_lambda,
        disc_lambda=moving.disc_lambda,
    )
    p, c = sample_clear(rng, moving, (6,))
    v = rng.uniform(-2.0, 2.0, (6, 2))
    cv = np.broadcast_to(v[:, None, :], (6, 2, 2))
    got = repulsion_rate(p, v, c, cv, moving)
    ref = repulsion_rate(p, v, np.zeros((6, 0, 2)), np.zeros((6, 0, 2)), fixed)
    np.testing.assert_allclose(got.value_rate, ref.value_rate, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(got.grad_rate, ref.grad_rate, rtol=1e-10, atol=1e-12)
    assert np.all(got.value > ref.value)  # the mobile discs still repel


@given(data=st.data())
def test_repulsion_rate_matches_finite_differences_along_the_motion(data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1), label="seed"))
    obs = make_obstacles(rng, (), 3, 2, 2, "mixed")
    p, c = sample_clear(rng, obs, (), margin=0.5)
    v = rng.uniform(-2.0, 2.0, 2)
    cv = rng.uniform(-2.0, 2.0, (2, 2))

    def at(s: float) -> RepulsionRate:
        return repulsion_rate(p + s * v, v, c + s * cv, cv, obs)

    now, h = at(0.0), 1e-6
    value_fd = (at(h).value - at(-h).value) / (2 * h)
    grad_fd = (at(h).grad - at(-h).grad) / (2 * h)
    assert now.value_rate == pytest.approx(value_fd, rel=1e-5, abs=1e-6 * (1 + abs(now.value_rate)))
    np.testing.assert_allclose(now.grad_rate, grad_fd, rtol=1e-5, atol=1e-6 * (1 + np.abs(now.grad_rate).max()))


# ----------------------------------------------------------------- front layout ----


@pytest.mark.parametrize("ob_lead", [(), (3,), (2, 3)])
def test_front_is_cached_term_first_and_contiguous(ob_lead):
    rng = np.random.default_rng(5)
    obs = make_obstacles(rng, ob_lead, 3, 2, 4, "mixed", scalar_lambda=True)
    front = obs.front
    assert isinstance(front, FrontLayout)
    assert obs.front is front
    for family, n in ((front.walls, 3), (front.discs, 2), (front.mobile, 4)):
        for name, arr in family._asdict().items():
            if arr is None or isinstance(arr, bool):
                continue
            assert arr.shape == (n,) + ob_lead, name
            assert arr.flags.c_contiguous, name
    assert front.mobile.cx is None and front.mobile.cy is None
    # The values: the family arrays with their last axis moved first.
    n, q = obs.wall_normals, obs.wall_points
    np.testing.assert_array_equal(front.walls.nx, np.moveaxis(n[..., 0], -1, 0))
    np.testing.assert_array_equal(front.walls.ny, np.moveaxis(n[..., 1], -1, 0))
    np.testing.assert_allclose(front.walls.offset, np.moveaxis(np.sum(q * n, axis=-1), -1, 0), atol=1e-15)
    np.testing.assert_array_equal(front.walls.lam, np.broadcast_to(obs.wall_lambda, (3,) + ob_lead))
    np.testing.assert_array_equal(front.discs.cx, np.moveaxis(obs.disc_centres[..., 0], -1, 0))
    np.testing.assert_array_equal(front.discs.radius, np.moveaxis(obs.disc_radii, -1, 0))
    np.testing.assert_array_equal(front.mobile.radius, np.moveaxis(obs.mobile_radii, -1, 0))
    # front_layout builds the same thing afresh.
    again = front_layout(obs)
    assert again is not front
    np.testing.assert_array_equal(again.walls.offset, front.walls.offset)


@pytest.mark.parametrize("ob_lead", [(), (2, 3)])
def test_front_square_flag(ob_lead):
    rng = np.random.default_rng(9)
    assert make_obstacles(rng, ob_lead, 3, 1, 1, "square").front.walls.square is True
    assert make_obstacles(rng, ob_lead, 3, 1, 1, "abs").front.walls.square is False
    mixed = make_obstacles(rng, ob_lead, 4, 1, 1, "mixed")
    square = mixed.front.walls.square
    assert isinstance(square, np.ndarray) and square.dtype == bool
    assert square.shape == (4,) + ob_lead and square.flags.c_contiguous
    np.testing.assert_array_equal(square, np.moveaxis(mixed.wall_power == 2.0, -1, 0))
    # A scalar power broadcast to every wall is uniform.
    scalar = Obstacles(wall_points=mixed.wall_points, wall_normals=mixed.wall_normals, wall_power=2.0, wall_lambda=0.1)
    assert scalar.front.walls.square is True


def test_front_empty_families_are_none():
    rng = np.random.default_rng(1)
    assert Obstacles().front == FrontLayout(None, None, None)
    only_discs = make_obstacles(rng, (), 0, 2, 0)
    assert only_discs.front.walls is None and only_discs.front.mobile is None
    assert only_discs.front.discs is not None
    only_mobile = make_obstacles(rng, (), 0, 0, 2)
    assert only_mobile.front.walls is None and only_mobile.front.discs is None
    assert only_mobile.front.mobile is not None


# ------------------------------------------------------------- contact, singular ----


def contact_scene(power: str) -> Obstacles:
    # A tilted wall, a disc, two mobile discs.
    normals = np.array([[0.6, 0.8], [-1.0, 0.0]])
    return Obstacles(
        wall_points=np.array([[-1.0, -2.0], [3.0, 0.5]]),
        wall_normals=normals,
        wall_power={"abs": np.ones(2), "square": np.full(2, 2.0), "mixed": np.array([1.0, 2.0])}[power],
        disc_centres=np.array([[0.5, 1.5]]),
        disc_radii=np.array([0.4]),
        mobile_radii=np.array([0.3, 0.2]),
        wall_lambda=np.array([0.1, 0.2]),
        disc_lambda=np.array([0.1]),
        mobile_lambda=np.array([0.1, 0.3]),
    )


@pytest.mark.parametrize("power", POWERS)
def test_contact_and_singular_points_give_finite_rates(power):
    obs = contact_scene(power)
    c = np.array([[-2.0, 2.5], [0.0, -0.5]])
    # Rows: on wall 0 (s = 0), on wall 1, at the disc centre (rho = 0), at a mobile
    # centre (rho = 0), and a free point that must not be spoiled by the others.
    p = np.array([[-1.0, -2.0], [3.0, 0.5], [0.5, 1.5], [0.0, -0.5], [1.0, 0.0]])
    centres = np.broadcast_to(c, (5, 2, 2))
    v = np.array([[0.3, -0.7]] * 5)
    cv = np.broadcast_to(np.array([[0.2, 0.1], [-0.4, 0.5]]), (5, 2, 2))
    gap = nearest_clearance(p, centres, obs)
    np.testing.assert_array_equal(gap, clearance(obstacle_terms(p, centres, obs)))
    assert np.all(gap[:4] <= 0.0) and gap[4] > 0.3
    np.testing.assert_array_equal(gap[2:4], [-0.4, -0.2])
    rate = repulsion_rate(p, v, centres, cv, obs)
    for name in RATE_FIELDS:
        assert np.all(np.isfinite(getattr(rate, name))), name
    # V is floored at V_FLOOR, so each contact row carries at least lambda / V_FLOOR.
    lam_at_contact = np.array([0.1, 0.2, 0.1, 0.3])
    assert np.all(rate.value[:4] >= 0.99 * lam_at_contact / V_FLOOR)
    want, scale = reference_rate(p[4], v[4], c, cv[4], obs)
    assert_rates_match(Rates(*(getattr(rate, name)[4] for name in RATE_FIELDS)), want, scale)


@pytest.mark.parametrize("power", POWERS)
def test_single_robot_exactly_on_contact_is_finite(power):
    obs = contact_scene(power)
    c = np.array([[-2.0, 2.5], [0.0, -0.5]])
    cv = np.array([[0.2, 0.1], [-0.4, 0.5]])
    for p in ([-1.0, -2.0], [0.5, 1.5], [0.0, -0.5]):
        p = np.array(p)
        assert nearest_clearance(p, c, obs) <= 0.0
        rate = repulsion_rate(p, np.array([0.3, -0.7]), c, cv, obs)
        assert all(np.all(np.isfinite(getattr(rate, name))) for name in RATE_FIELDS)
        # Both paths floor V and |p - c| the same way, so they still agree there.
        want, scale = reference_rate(p, np.array([0.3, -0.7]), c, cv, obs)
        assert_rates_match(rate, want, scale)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"wall_points": np.zeros((4, 2)), "wall_normals": np.ones((4, 2)), "wall_lambda": 0.1}, "wall_power"),
        ({"wall_points": np.zeros((4, 2)), "wall_normals": np.ones((4, 2)), "wall_power": 1.0}, "wall_lambda"),
        ({"wall_points": np.zeros((4, 2)), "wall_normals": np.ones((3, 2))}, "wall_normals"),
        ({"disc_centres": np.zeros((2, 2)), "disc_radii": [1.0, 2.0, 3.0], "disc_lambda": 0.1}, "disc_radii"),
        ({"mobile_radii": [0.3, 0.3], "mobile_lambda": [0.1, 0.1, 0.1]}, "mobile_lambda"),
    ],
)
def test_family_arrays_that_do_not_broadcast_are_named(kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}: (shape|expected one value per term)"):
        Obstacles(**kwargs)


def test_one_value_for_all_terms_broadcasts():
    obs = Obstacles(disc_centres=np.zeros((2, 2)), disc_radii=[1.0, 2.0], disc_lambda=0.1)
    np.testing.assert_array_equal(obs.front.discs.lam, [0.1, 0.1])
