"""The surface laws called with plain numbers, the way a hand derivation writes them.

The package's laws take the gains, the polar state and the sliding parameters
as objects; these wrappers build them from scalars so that a test reads like
its formula.
"""

from __future__ import annotations

import numpy as np

from tsm_analysis.core.polar import PolarState
from tsm_analysis.core.surfaces import SlidingParameters, cartesian_surface_control
from tsm_analysis.core.tsm import TSMGains
from tsm_analysis.theory.family import surface_control


def polar_law(
    surface,
    r,
    r_dot,
    theta_dot,
    beta_r,
    beta_theta=0.0,
    beta_r_dot=0.0,
    beta_theta_dot=0.0,
    K=1.0,
    m=3,
    n=5,
    law="sign",
    phi=0.0,
    alpha=1.0,
    *,
    switch=None,
    twisting=None,
    twisting_gain=1.5,
):
    """``S1, S2, u_r, u_theta`` of a polar surface's law (the polar laws read ``r, r', theta'`` only)."""
    r = np.asarray(r, dtype=float)
    polar = PolarState(
        r, np.zeros_like(r), np.asarray(r_dot, dtype=float), np.asarray(theta_dot, dtype=float), None, None
    )
    gains = TSMGains(K=K, m=m, n=n, switching=law, phi=phi, surface=surface, alpha=alpha, twisting_gain=twisting_gain)
    beta = SlidingParameters(beta_r, beta_theta, beta_r_dot, beta_theta_dot)
    if surface == "cartesian-tsm":
        raise ValueError("surface: expected one of the polar surfaces, got 'cartesian-tsm'")
    out = surface_control(gains, surface, polar, beta, switch=switch, twisting=twisting)
    return out.S1, out.S2, out.u_r, out.u_theta


def cartesian_law(
    d,
    w,
    beta_r,
    beta_theta=0.0,
    beta_r_dot=0.0,
    beta_theta_dot=0.0,
    K=1.0,
    m=3,
    n=5,
    law="sign",
    phi=0.0,
    *,
    switch=None,
    twisting=None,
    twisting_gain=1.5,
):
    """``S_x, S_y, d''`` of the Cartesian reconstruction's law."""
    gains = TSMGains(K=K, m=m, n=n, switching=law, phi=phi, surface="cartesian-tsm", twisting_gain=twisting_gain)
    beta = SlidingParameters(beta_r, beta_theta, beta_r_dot, beta_theta_dot)
    return cartesian_surface_control(gains, d, w, beta, switch=switch, twisting=twisting)
