"""The sliding-surface family as one registry: each surface's law, closed forms, rules and capabilities.

:data:`SURFACE_FAMILY` holds one :class:`SlidingSurface` per surface, the
paper's ``tsm`` first, the way ``scipy.integrate`` keeps its ``METHODS``.
An entry carries everything the toolkit knows about its surface: the law
(``tsm_analysis.core.surfaces``), the closed forms that hold for it
(``tsm_analysis.theory.terminal``, ``tsm_analysis.theory.surfaces``), the
rules a scene using it must satisfy and what it supports (the ideal engine,
super-twisting, ``m, n`` with ``2m <= n``). The engines, the validation, the
compiled kernels and the studies read the entry; none of them names a
surface. Adding a surface is adding an entry here (and a branch of the
compiled step for its ``code``) with its tests.

The functions below take a surface's name and look its entry up, so that a
scene's ``controller.surface`` string reaches the right law and closed form.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tsm_analysis.core.polar import PolarState, polar_state
from tsm_analysis.core.surfaces import (
    SlidingParameters,
    SurfaceControl,
    SurfaceGains,
    cartesian_surface_law,
    fast_tsm_surface_law,
    linear_surface_law,
    ntsm_surface_law,
    signed_power,
    tsm_surface_law,
)
from tsm_analysis.theory.surfaces import (
    cartesian_convergence_time,
    fast_tsm_convergence_time,
    linear_convergence_time,
    linear_singularity_exponent,
    ntsm_singularity_exponent,
    terminal_singularity_exponent,
)
from tsm_analysis.theory.terminal import convergence_time, ideal_sliding_range, reaching_time

#: A surface's law: ``law(gains, polar, beta, *, offset, switch, twisting) -> SurfaceControl``.
SurfaceLaw = Callable[..., SurfaceControl]


@dataclass(frozen=True)
class SlidingSurface:
    """One sliding surface: its law, its closed forms, its rules and what it supports.

    Parameters
    ----------
    name : str
        The name a scene gives as ``controller.surface``.
    source : str
        Where it comes from (the paper's equation or reference).
    law : callable
        ``law(gains, polar, beta, *, offset, switch, twisting) -> SurfaceControl``
        (:mod:`tsm_analysis.core.surfaces`).
    code : int
        The compiled step's branch for this law (``tsm_analysis.kernels``).
    cartesian : bool
        Its components are per Cartesian axis (``S_x, S_y``) rather than the polar ``S1, S2``.
    terminal : bool
        Its curve is ``r' = -beta_r r^(m/n)`` (or a sum with it): exponent ``m/n``;
        otherwise the exponent is 1 (linear sliding).
    uses_alpha : bool
        It reads the linear gain ``alpha`` (a scene may set ``alpha`` only then).
    finite_time : bool
        Its sliding reaches ``r = 0`` in finite time (the capture radius may be 0).
    exact_reaching : bool
        Its law gives ``S_j' = -K sgn(S_j)``, so the reaching time is exactly
        ``max |S_j(0)| / K``; otherwise only a bound holds.
    singular_reason : str or None
        What ``2m > n`` buys (the validation's message), or None where any ``m < n`` is regular.
    law_needs_2m_gt_n : bool
        The law itself is undefined for ``2m <= n`` (the NTSM at ``r' = 0``), not
        only singular as ``r -> 0``: the pure-law study skips those exponents.
    no_super_twisting : str or None
        Why super-twisting cannot be used with it, or None where it can.
    no_ideal : str or None
        Why the ideal engine cannot run it, or None where it can.
    sliding_time : callable
        ``sliding_time(r0, bearing, beta_r, m, n, eps, alpha)``: time to slide from
        range ``r0`` at ``bearing`` to range ``eps`` with ``beta_r`` constant.
    singularity : callable
        ``singularity(m, n, on_surface)``: exponent ``e`` of ``sup |u_r| ~ r^e`` as ``r -> 0``.
    ideal_range : callable or None
        ``ideal_range(t, r0, beta_r, m, n)``: the range along its ideal sliding,
        where that has a closed form.
    """

    name: str
    source: str
    law: SurfaceLaw
    code: int
    cartesian: bool
    terminal: bool
    uses_alpha: bool
    finite_time: bool
    exact_reaching: bool
    singular_reason: str | None
    law_needs_2m_gt_n: bool
    no_super_twisting: str | None
    no_ideal: str | None
    sliding_time: Callable[..., float]
    singularity: Callable[[int, int, bool], float]
    ideal_range: Callable[..., NDArray] | None = None

    def exponent(self, m: int, n: int) -> float:
        """The exponent ``q`` of the range in the surface's curve.

        Parameters
        ----------
        m, n : int
            Terminal exponent.

        Returns
        -------
        float
            ``m / n`` for a terminal surface, 1 otherwise.
        """
        return m / n if self.terminal else 1.0

    def curve_rate(self, r: ArrayLike, beta_r: ArrayLike, m: int, n: int, alpha: ArrayLike = 1.0) -> NDArray | float:
        """The range rate ``r'_s(r)`` on the curve ``S1 = 0`` of a polar surface, constant ``beta_r``.

        Parameters
        ----------
        r : array_like
            Range.
        beta_r : array_like
            Terminal sliding parameter.
        m, n : int
            Terminal exponent.
        alpha : array_like
            Linear gain (read where :attr:`uses_alpha`).

        Returns
        -------
        ndarray or float
            ``-beta_r r^q``, minus ``alpha r`` where the surface reads ``alpha``.
        """
        # No asarray: a Python float's power can differ in the last bit from a numpy 0-d one.
        speed = beta_r * r ** self.exponent(m, n)
        if self.uses_alpha:
            speed = speed + alpha * r
        return -speed


def _polar_slide(form: Callable[..., float]) -> Callable[..., float]:
    # A polar surface's sliding time does not depend on the bearing.
    def sliding_time(r0, bearing, beta_r, m, n, eps, alpha):
        return form(r0, beta_r, m, n, eps, alpha)

    return sliding_time


def _cartesian_slide(r0, bearing, beta_r, m, n, eps, alpha):
    # The axes converge one by one from the offset r0 (cos bearing, sin bearing).
    offset = r0 * np.array([np.cos(bearing), np.sin(bearing)])
    return cartesian_convergence_time(offset, beta_r, m, n, eps)


_NON_SINGULAR_U_R = "a non-singular u_r"
# The TSM and the NTSM slide on one curve, r' = -beta_r r^(m/n) (paper eqs. 8-9).
_TERMINAL_SLIDE = _polar_slide(lambda r0, beta_r, m, n, eps, alpha: convergence_time(r0, beta_r, m, n, eps))

#: The sliding surfaces by name, the paper's first.
SURFACE_FAMILY: dict[str, SlidingSurface] = {
    s.name: s
    for s in (
        SlidingSurface(
            name="tsm",
            source="the paper's terminal sliding mode, eqs. 1 and 4",
            law=tsm_surface_law,
            code=0,
            cartesian=False,
            terminal=True,
            uses_alpha=False,
            finite_time=True,
            exact_reaching=True,
            singular_reason=_NON_SINGULAR_U_R,
            law_needs_2m_gt_n=False,
            no_super_twisting=None,
            no_ideal=None,
            sliding_time=_TERMINAL_SLIDE,
            singularity=terminal_singularity_exponent,
            ideal_range=ideal_sliding_range,
        ),
        SlidingSurface(
            name="ntsm",
            source="the non-singular TSM of Feng, Yu and Man 2002, the paper's ref. [2]",
            law=ntsm_surface_law,
            code=1,
            cartesian=False,
            terminal=True,
            uses_alpha=False,
            finite_time=True,
            exact_reaching=False,
            singular_reason="a finite law at r' = 0 (n/m < 2)",
            law_needs_2m_gt_n=True,
            no_super_twisting=(
                "super-twisting needs S' = u + ..., and the NTSM's s' is scaled by |r'|^(n/m - 1); "
                "use it with tsm, fast-tsm, linear or cartesian-tsm"
            ),
            no_ideal=None,
            sliding_time=_TERMINAL_SLIDE,
            singularity=ntsm_singularity_exponent,
            ideal_range=ideal_sliding_range,
        ),
        SlidingSurface(
            name="fast-tsm",
            source="the fast TSM of Yu and Man 2002, the paper's ref. [3]",
            law=fast_tsm_surface_law,
            code=2,
            cartesian=False,
            terminal=True,
            uses_alpha=True,
            finite_time=True,
            exact_reaching=True,
            singular_reason=_NON_SINGULAR_U_R,
            law_needs_2m_gt_n=False,
            no_super_twisting=None,
            no_ideal=None,
            sliding_time=_polar_slide(fast_tsm_convergence_time),
            singularity=terminal_singularity_exponent,
        ),
        SlidingSurface(
            name="linear",
            source="linear (asymptotic) sliding, the baseline the paper's introduction contrasts",
            law=linear_surface_law,
            code=3,
            cartesian=False,
            terminal=False,
            uses_alpha=False,
            finite_time=False,
            exact_reaching=True,
            singular_reason=None,
            law_needs_2m_gt_n=False,
            no_super_twisting=None,
            no_ideal=None,
            sliding_time=_polar_slide(lambda r0, beta_r, m, n, eps, alpha: linear_convergence_time(r0, beta_r, eps)),
            singularity=linear_singularity_exponent,
        ),
        SlidingSurface(
            name="cartesian-tsm",
            source="a reconstruction of the authors' earlier Cartesian method, the paper's ref. [5] (section 3)",
            law=cartesian_surface_law,
            code=4,
            cartesian=True,
            terminal=True,
            uses_alpha=False,
            finite_time=True,
            exact_reaching=True,
            singular_reason=_NON_SINGULAR_U_R,
            law_needs_2m_gt_n=False,
            no_super_twisting=None,
            no_ideal=(
                "the ideal engine slides on polar components; surface 'cartesian-tsm' "
                "runs in 'sampled' or 'continuous' mode"
            ),
            sliding_time=_cartesian_slide,
            singularity=terminal_singularity_exponent,
        ),
    )
}

#: Surface names, the paper's first.
SURFACES: tuple[str, ...] = tuple(SURFACE_FAMILY)
#: Surfaces whose components are the polar ``S1``, ``S2``.
POLAR_SURFACES: tuple[str, ...] = tuple(s.name for s in SURFACE_FAMILY.values() if not s.cartesian)
#: Surfaces whose law needs ``2m > n`` to stay finite.
NEEDS_2M_GT_N: tuple[str, ...] = tuple(s.name for s in SURFACE_FAMILY.values() if s.singular_reason)


def surface_entry(surface: object) -> SlidingSurface:
    """The registry's entry of a surface.

    Parameters
    ----------
    surface : object
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.

    Returns
    -------
    SlidingSurface
        Its entry.

    Raises
    ------
    ValueError
        Naming the argument and the choices.
    """
    entry = SURFACE_FAMILY.get(surface) if isinstance(surface, str) else None
    if entry is None:
        raise ValueError(f"surface: expected one of {SURFACES}, got {surface!r}")
    return entry


def check_surface(surface: object) -> str:
    """Return `surface` if it names a surface of :data:`~tsm_analysis.theory.family.SURFACES`.

    Parameters
    ----------
    surface : object
        The name to check.

    Returns
    -------
    str
        `surface`.

    Raises
    ------
    ValueError
        Naming the argument and the choices.
    """
    return surface_entry(surface).name


def surface_exponent(surface: str, m: int, n: int) -> float:
    """The exponent ``q`` of the range in a surface's curve ``r' = -beta_r r^q``.

    Parameters
    ----------
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.
    m, n : int
        Terminal exponent of the terminal surfaces.

    Returns
    -------
    float
        1 for ``linear``, ``m / n`` otherwise.
    """
    return surface_entry(surface).exponent(m, n)


def curve_rate(
    surface: str, r: ArrayLike, beta_r: ArrayLike, m: int, n: int, alpha: ArrayLike = 1.0
) -> NDArray | float:
    """The range rate ``r'_s(r)`` on a polar surface's curve (``S1 = 0``), constant ``beta_r``.

    Parameters
    ----------
    surface : str
        A name of :data:`POLAR_SURFACES`.
    r : array_like
        Range.
    beta_r : array_like
        Terminal sliding parameter.
    m, n : int
        Terminal exponent.
    alpha : array_like
        Linear gain of ``fast-tsm``.

    Returns
    -------
    ndarray or float
        ``-beta_r r^q`` (``q`` of :func:`surface_exponent`), minus ``alpha r``
        for ``fast-tsm``.
    """
    return surface_entry(surface).curve_rate(r, beta_r, m, n, alpha)


@dataclass(frozen=True)
class _UnitGains:
    # The gains surface_state evaluates a law with: its components do not depend on them.
    m: int
    n: int
    alpha: ArrayLike
    K: float = 1.0
    switching: str = "sign"
    phi: float = 0.0
    twisting_gain: float = 1.5


def surface_control(
    gains: SurfaceGains,
    surface: str,
    polar: PolarState,
    beta: SlidingParameters,
    *,
    offset: tuple[ArrayLike, ArrayLike] | None = None,
    switch: tuple[ArrayLike, ArrayLike] | None = None,
    twisting: tuple[ArrayLike, ArrayLike] | None = None,
) -> SurfaceControl:
    """Evaluate a surface's law by name.

    Parameters
    ----------
    gains : SurfaceGains
        The law's gains (``core.tsm.TSMGains``).
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.
    polar : PolarState
        The relative polar state.
    beta : SlidingParameters
        The sliding parameters and their rates (a ``Direction`` will do).
    offset : tuple of array_like, optional
        ``d = p - t`` and ``w = v - t'``, which a Cartesian surface needs.
    switch, twisting : tuple of array_like, optional
        ``sw`` values given instead of evaluated; the super-twisting integrators.

    Returns
    -------
    SurfaceControl
        The components and controls.
    """
    return surface_entry(surface).law(gains, polar, beta, offset=offset, switch=switch, twisting=twisting)


def surface_state(
    surface: str,
    position: ArrayLike,
    velocity: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
    beta_r: ArrayLike,
    beta_theta: ArrayLike = 0.0,
    m: int = 3,
    n: int = 5,
    alpha: ArrayLike = 1.0,
) -> tuple[NDArray, NDArray]:
    """A surface's two components at a robot's Cartesian state, e.g. at ``t = 0``.

    The family's form of :func:`~tsm_analysis.core.sliding.sliding_state`:
    ``S1, S2`` of a polar surface, or ``S_x, S_y`` of ``cartesian-tsm``.

    Parameters
    ----------
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.
    position, velocity, target_position, target_velocity : array_like
        Robot and target, ``(..., 2)``.
    beta_r, beta_theta : array_like
        Sliding parameters at that state (their rates do not enter the components).
    m, n : int
        Terminal exponent.
    alpha : array_like
        Linear gain of ``fast-tsm``.

    Returns
    -------
    S1, S2 : ndarray
        The components.
    """
    entry = surface_entry(surface)
    gains = _UnitGains(m, n, alpha)
    beta = SlidingParameters(beta_r, beta_theta)
    polar = polar_state(position, velocity, target_position, target_velocity)
    offset = None
    if entry.cartesian:
        d = np.asarray(position, dtype=float) - np.asarray(target_position, dtype=float)
        w = np.asarray(velocity, dtype=float) - np.asarray(target_velocity, dtype=float)
        offset = (d, w)
    out = entry.law(gains, polar, beta, offset=offset)
    return out.S1, out.S2


def surface_on_curve_velocity(
    surface: str,
    offset: ArrayLike,
    r0: float,
    e_r: ArrayLike,
    beta_r: float,
    m: int,
    n: int,
    alpha: float = 1.0,
) -> NDArray:
    """The relative velocity that puts a robot at `offset` from its target on a surface (``S = 0``).

    Parameters
    ----------
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.
    offset : array_like
        ``d = p - t``, ``(2,)``.
    r0 : float
        The range ``|d|``.
    e_r : array_like
        ``d / |d|``, ``(2,)``.
    beta_r : float
        Terminal sliding parameter (``beta_theta = 0``).
    m, n : int
        Terminal exponent.
    alpha : float
        Linear gain of ``fast-tsm``.

    Returns
    -------
    ndarray
        ``w = v - t'``, ``(2,)``: ``r'_s(r0) e_r`` on a polar surface,
        ``-beta_r sig(d_j)^(m/n)`` per axis on a Cartesian one.
    """
    entry = surface_entry(surface)
    d = np.asarray(offset, dtype=float)
    if entry.cartesian:
        return -(beta_r * signed_power(d, m / n))
    return entry.curve_rate(r0, beta_r, m, n, alpha) * np.asarray(e_r, dtype=float)


def surface_convergence_time(
    surface: str,
    r0: ArrayLike,
    beta_r: ArrayLike = 1.0,
    m: int = 3,
    n: int = 5,
    eps: ArrayLike = 0.0,
    alpha: ArrayLike = 1.0,
) -> float | np.ndarray:
    """Time to slide from range `r0` to `eps` on a polar surface's curve.

    ``tsm``, ``ntsm``: ``theory.terminal.convergence_time`` (paper eqs. 8-9);
    ``fast-tsm``: ``theory.surfaces.fast_tsm_convergence_time``; ``linear``:
    ``theory.surfaces.linear_convergence_time`` (``eps > 0``).

    Parameters
    ----------
    surface : {'tsm', 'ntsm', 'fast-tsm', 'linear'}
        The surface (``cartesian-tsm``: :func:`surface_slide_time`).
    r0 : array_like
        Range at the start of sliding, > 0.
    beta_r : array_like
        Constant terminal sliding parameter, > 0.
    m, n : int
        Terminal exponent, ``n > m >= 1`` (unused by ``linear``).
    eps : array_like
        Capture radius, ``0 <= eps < r0`` (> 0 for ``linear``).
    alpha : array_like
        Linear gain of ``fast-tsm``, > 0.

    Returns
    -------
    float or ndarray
        Time (s).

    Examples
    --------
    >>> round(surface_convergence_time("linear", 5.0, eps=0.05), 3)
    4.605
    """
    entry = surface_entry(surface)
    if entry.cartesian:
        raise ValueError("surface: the Cartesian reconstruction's time needs both offsets: cartesian_convergence_time")
    return entry.sliding_time(r0, 0.0, beta_r, m, n, eps, alpha)


def surface_slide_time(
    surface: str,
    r0: float,
    bearing: float = 0.0,
    beta_r: float = 1.0,
    m: int = 3,
    n: int = 5,
    eps: float = 0.0,
    alpha: float = 1.0,
) -> float:
    """Time to slide from range `r0` at `bearing` from the target to range `eps`, on any surface.

    The polar surfaces' time does not depend on the bearing; the Cartesian
    reconstruction's axes converge one by one from the offset
    ``r0 (cos bearing, sin bearing)`` (``theory.surfaces.cartesian_convergence_time``).

    Parameters
    ----------
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.
    r0 : float
        Initial range, > 0.
    bearing : float
        Angle of the robot seen from the target (rad).
    beta_r : float
        Terminal sliding parameter, > 0.
    m, n : int
        Terminal exponent.
    eps : float
        Capture radius (> 0 for ``linear``).
    alpha : float
        Linear gain of ``fast-tsm``.

    Returns
    -------
    float
        Time (s).
    """
    return surface_entry(surface).sliding_time(r0, bearing, beta_r, m, n, eps, alpha)


def surface_reaching_time(surface: str, s1_0: ArrayLike, s2_0: ArrayLike, K: ArrayLike) -> float | np.ndarray:
    """Exact reaching time ``max(|S1(0)|, |S2(0)|) / K`` of the surfaces whose law gives ``S_j' = -K sgn(S_j)``.

    That is every surface with :attr:`~tsm_analysis.theory.family.SlidingSurface.exact_reaching`, with
    ``beta`` constant and the target's acceleration fed forward.

    Parameters
    ----------
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES` whose reaching is exact (not ``ntsm``).
    s1_0, s2_0 : array_like
        The surface's components at ``t = 0``.
    K : array_like
        Reaching gain, > 0.

    Returns
    -------
    float or ndarray
        Reaching time (s).
    """
    if not surface_entry(surface).exact_reaching:
        raise ValueError(
            f"surface: the reaching speed of {surface!r} depends on r'; use its bound (ntsm_reaching_time_bound)"
        )
    return reaching_time(s1_0, s2_0, K)


def surface_singularity_exponent(surface: str, m: int = 3, n: int = 5, on_surface: bool = True) -> float:
    """Exponent ``e`` of ``sup |u_r| ~ r^e`` as ``r -> 0``.

    ``e < 0``: the control grows without bound; ``e = 0``: bounded;
    ``e > 0``: it vanishes (each entry's ``singularity``).

    Parameters
    ----------
    surface : str
        A name of :data:`~tsm_analysis.theory.family.SURFACES`.
    m, n : int
        Terminal exponent.
    on_surface : bool
        On the sliding surface (True) or off it with ``r' != 0``.

    Returns
    -------
    float
        The exponent.
    """
    return surface_entry(surface).singularity(m, n, on_surface)


__all__ = [
    "NEEDS_2M_GT_N",
    "POLAR_SURFACES",
    "SURFACES",
    "SURFACE_FAMILY",
    "SlidingSurface",
    "SurfaceLaw",
    "check_surface",
    "curve_rate",
    "surface_control",
    "surface_convergence_time",
    "surface_entry",
    "surface_exponent",
    "surface_on_curve_velocity",
    "surface_reaching_time",
    "surface_singularity_exponent",
    "surface_slide_time",
    "surface_state",
]
