"""The axes of the joint search's maps: which two parameters a map about B varies."""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from tsm_analysis.paper.space import PlausibleSpace


@dataclass(frozen=True)
class MapAxis:
    """One axis of a map.

    Parameters
    ----------
    names : tuple of str
        Parameters moved together.
    shift : bool
        True: added to B's values (wrapping round the unit interval: for
        phases); False: set.
    label : str
        Axis label.
    """

    names: tuple[str, ...]
    shift: bool
    label: str


def map_axes(example: str, sobol: pd.DataFrame | None, space: PlausibleSpace) -> tuple[MapAxis, MapAxis]:
    """The two axes of an example's map.

    Parameters
    ----------
    example : str
        The example.
    sobol : pandas.DataFrame or None
        The Sobol' table (for 7.2, 7.3: the two continuous parameters with
        the largest summed total index of the paper potential).
    space : PlausibleSpace
        The space.

    Returns
    -------
    tuple of MapAxis
        x, then y.
    """
    if example == "7.1":
        return (
            MapAxis(("phase1", "phase2"), True, "shift of both targets' starting phases from B (deg)"),
            MapAxis(("target_speed",), False, "target speed (rad/s)"),
        )
    continuous = [p.name for p in space.of(example) if p.kind != "choice"]
    if sobol is None or sobol.empty:
        ranked = continuous[:2]
    else:
        part = sobol[(sobol["example"] == example) & (sobol["parameter"].isin(continuous))]
        if "paper" in set(part["potential"]):
            part = part[part["potential"] == "paper"]
        total = part.groupby("parameter")["ST"].sum().sort_values(ascending=False, kind="stable")
        ranked = [*total.index[:2], *[c for c in continuous if c not in total.index[:2]]][:2]
    return MapAxis((ranked[0],), False, ranked[0]), MapAxis((ranked[1],), False, ranked[1])


__all__ = ["MapAxis", "map_axes"]
