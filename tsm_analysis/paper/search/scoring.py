"""How well one setting reproduces an example: which sentences hold robustly, and by how much.

The joint search (:mod:`tsm_analysis.paper.search.run`) judges a setting by the
robust margins of :mod:`tsm_analysis.paper.claims` (each sentence's smallest
margin over the runs of the setting at every step of the space): a search
row holds them as ``KEY: margin`` columns, one per sentence of the example.

* A sentence **holds** at a setting if its margin exceeds its resolution
  (:func:`~tsm_analysis.paper.claims.holds_robustly`).
* A setting **is the example** if every scene of the example holds
  (:func:`scene_ok`); one that is not has a *scene violation*
  (:func:`scene_violation`): the sum over its failing scenes of how far each
  falls short of its resolution, each over its scale.
* Margins of different sentences are compared as **relative margins**
  (:func:`relative_margin`): the margin over the sentence's scale (the
  paper's value: 6 for "< 6", 2 s for "within 2 s", the 20 % tolerance for
  "about", the drop ratio of 2), floored at :data:`FLOOR` (a collision's
  ``-inf`` counts as the floor).
* **B** of an example is, among the settings that are the example, one
  holding the most claims, and among those the one whose smallest relative
  margin over the claims it holds is largest (:func:`b_key`).
* The optimisers minimise :func:`claim_objective` (one claim's relative
  margin) and :func:`b_objective` (claims held, then that smallest relative
  margin); a setting that is not the example scores :data:`PENALTY` plus its
  scene violation, so every setting that is the example beats every one that
  is not.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from tsm_analysis.paper.claims import Sentence, holds_robustly, sentences

#: What a setting that is not its example's scene scores (plus its violation).
PENALTY = 1e3
#: Relative margins are floored here (a collision's -inf; a runaway peak).
FLOOR = -100.0


def margin_column(key: str) -> str:
    """The search row's column of a sentence's robust margin.

    Parameters
    ----------
    key : str
        The sentence's key.

    Returns
    -------
    str
        ``'KEY: margin'``.
    """
    return f"{key}: margin"


def _margin(row: Mapping[str, Any], s: Sentence) -> float:
    m = row.get(margin_column(s.key))
    if m is None:
        return -math.inf
    m = float(m)
    return -math.inf if math.isnan(m) else m


def relative_margin(margin: float, scale: float) -> float:
    """A margin over its sentence's scale, floored at :data:`FLOOR`.

    Parameters
    ----------
    margin : float
        The margin (``-inf`` and NaN count as the floor).
    scale : float
        The sentence's scale, > 0.

    Returns
    -------
    float
        ``max(margin / scale, FLOOR)``.
    """
    if scale <= 0:
        raise ValueError(f"scale: expected > 0, got {scale!r}")
    if margin is None or math.isnan(margin):
        return FLOOR
    return max(float(margin) / scale, FLOOR)


def held(row: Mapping[str, Any], example: str) -> list[str]:
    """The keys of the claims (not scenes) that hold robustly at a row.

    Parameters
    ----------
    row : mapping
        A search row.
    example : str
        Its example.

    Returns
    -------
    list of str
        In the claims table's order.
    """
    return [s.key for s in sentences(example, "claim") if holds_robustly(_margin(row, s), s.resolution)]


def scene_ok(row: Mapping[str, Any], example: str) -> bool:
    """Whether every scene of the example holds robustly at a row.

    Parameters
    ----------
    row : mapping
        A search row.
    example : str
        Its example.

    Returns
    -------
    bool
        True if the setting is the example.
    """
    return all(holds_robustly(_margin(row, s), s.resolution) for s in sentences(example, "scene"))


def scene_violation(row: Mapping[str, Any], example: str) -> float:
    """How far a row is from being its example: over the failing scenes, the shortfall below the resolution.

    Parameters
    ----------
    row : mapping
        A search row.
    example : str
        Its example.

    Returns
    -------
    float
        ``sum max(0, (resolution - margin) / scale)`` (margins floored), 0
        where every scene holds.
    """
    total = 0.0
    for s in sentences(example, "scene"):
        m = _margin(row, s)
        if not holds_robustly(m, s.resolution):
            total += max(s.resolution / s.scale - relative_margin(m, s.scale), 1e-12)
    return total


def smallest_held(row: Mapping[str, Any], example: str) -> float:
    """The smallest relative margin over the claims a row holds (the largest over all claims if none holds).

    Parameters
    ----------
    row : mapping
        A search row.
    example : str
        Its example.

    Returns
    -------
    float
        A relative margin.
    """
    claims = sentences(example, "claim")
    keys = set(held(row, example))
    rel = {s.key: relative_margin(_margin(row, s), s.scale) for s in claims}
    if keys:
        return min(rel[k] for k in keys)
    return max(rel.values())


def b_key(row: Mapping[str, Any], example: str) -> tuple[bool, int, float]:
    """What B maximises: being the example, then the claims held, then the smallest held relative margin.

    Parameters
    ----------
    row : mapping
        A search row.
    example : str
        Its example.

    Returns
    -------
    tuple
        ``(scene_ok, claims held, smallest relative margin)``, compared in order.
    """
    return scene_ok(row, example), len(held(row, example)), smallest_held(row, example)


def claim_objective(row: Mapping[str, Any], example: str, key: str) -> float:
    """What a claim's optimiser minimises: minus its relative margin, in the example's scene.

    Parameters
    ----------
    row : mapping
        A search row (an infeasible setting: ``feasible`` False).
    example : str
        Its example.
    key : str
        The claim's key.

    Returns
    -------
    float
        ``-relative margin`` where the setting is the example; otherwise
        :data:`PENALTY` plus its scene violation (2 :data:`PENALTY` for a
        setting outside the space).
    """
    if not row.get("feasible", True):
        return 2 * PENALTY
    if not scene_ok(row, example):
        return PENALTY + scene_violation(row, example)
    (s,) = [s for s in sentences(example) if s.key == key]
    return -relative_margin(_margin(row, s), s.scale)


def b_objective(row: Mapping[str, Any], example: str) -> float:
    """What B's optimiser minimises: minus (claims held + a squashed smallest held relative margin).

    Parameters
    ----------
    row : mapping
        A search row.
    example : str
        Its example.

    Returns
    -------
    float
        ``-(n + 1/2 + atan(m) / pi)`` for ``n`` claims held with smallest
        relative margin ``m`` (so one more claim always wins), where the
        setting is the example; otherwise as :func:`claim_objective`.
    """
    if not row.get("feasible", True):
        return 2 * PENALTY
    if not scene_ok(row, example):
        return PENALTY + scene_violation(row, example)
    n = len(held(row, example))
    return -(n + 0.5 + math.atan(smallest_held(row, example)) / math.pi)


__all__ = [
    "FLOOR",
    "PENALTY",
    "b_key",
    "b_objective",
    "claim_objective",
    "held",
    "margin_column",
    "relative_margin",
    "scene_ok",
    "scene_violation",
    "smallest_held",
]
