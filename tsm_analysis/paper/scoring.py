"""How well one run reproduces an example: claim verdicts as numbers, margins, a score.

The joint search (:mod:`tsm_analysis.paper.search`) compares settings by the
claims of section 7 they make hold. For one run of one example:

* every claim row of :func:`~tsm_analysis.paper.claims.example_claims` (one
  per claim and control signal, as in the claims table) counts ``1`` if it
  holds, ``0.5`` if it partly holds, ``0`` if not: :func:`claims_held`;
* each row also gets a *margin* (:func:`claim_margin`), a signed,
  unit-free distance of the measured value from the claim's bound, positive
  inside it: ``(bound - x) / bound`` for "< bound" and "within T",
  ``(tolerance - error) / tolerance`` for "about v" (tolerance the 20 % of
  a ``yes``), ``(ratio - DROP_RATIO) / DROP_RATIO`` for the sharp drop, and
  +-0.5 by the verdict for the diversion; -1 where the value is missing or
  the run collided (a collision fails every claim);
* the score is ``claims held + 0.1 mean(tanh(margins))``: the count decides,
  the margins (each inside (-0.1, 0.1) on average) only break ties and give
  an optimiser a slope.

The measured value of a claim that never happened (no convergence, no
switch to tracking mode) is recorded as missing; :func:`sensitivity_value`
gives the number the sensitivity analysis uses for it (the horizon for a
time, 0 for a drop ratio), stated so a reader can judge it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from tsm_analysis.paper.claims import ABOUT_TOLERANCE, DROP_RATIO, ClaimRow

#: Weight of the mean tanh margin in the score (below one claim's half).
MARGIN_WEIGHT = 0.1
#: Points per verdict.
VERDICT_POINTS = {"yes": 1.0, "partly": 0.5, "no": 0.0}


def claim_key(row: ClaimRow) -> str:
    """A short column name for a claim row: ``claim [signal]``.

    Parameters
    ----------
    row : ClaimRow
        The row.

    Returns
    -------
    str
        Unique within an example.
    """
    return f"{row.claim} [{row.signal}]"


def claim_name(key: str) -> str:
    """The claim of a :func:`claim_key`, without its signal.

    Parameters
    ----------
    key : str
        ``claim [signal]``.

    Returns
    -------
    str
        ``claim``.
    """
    return key.rsplit(" [", 1)[0]


def _number(text: str) -> float:
    return float("".join(ch for ch in text if ch.isdigit() or ch == "."))


def claim_margin(row: ClaimRow, collided: bool = False) -> float:
    """Signed distance of a claim's measured value inside its bound (see the module notes).

    Parameters
    ----------
    row : ClaimRow
        The measured claim.
    collided : bool
        Whether a robot of the run collided.

    Returns
    -------
    float
        Positive inside the bound, negative outside; -1 when missing or collided.
    """
    if collided:
        return -1.0
    paper = row.paper
    if paper == "both":
        return {"yes": 0.5, "partly": 0.0}.get(row.holds, -0.5)
    if row.value is None or not math.isfinite(row.value):
        return -1.0
    x = float(row.value)
    if paper == "sharp drop":
        return (x - DROP_RATIO) / DROP_RATIO
    if paper.startswith(("<", "within", "under")):
        bound = _number(paper)
        return (bound - x) / bound
    if paper.startswith("about"):
        target = _number(paper)
        return (ABOUT_TOLERANCE[0] - abs(x - target) / target) / ABOUT_TOLERANCE[0]
    raise ValueError(f"row.paper: no margin rule for {paper!r}")


def claims_held(rows: Sequence[ClaimRow]) -> float:
    """Claims held: 1 per ``yes``, 0.5 per ``partly``.

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows of one run.

    Returns
    -------
    float
        The count.
    """
    return float(sum(VERDICT_POINTS[r.holds] for r in rows))


def score(rows: Sequence[ClaimRow], margins: Sequence[float]) -> float:
    """``claims_held + MARGIN_WEIGHT * mean(tanh(margins))``.

    Parameters
    ----------
    rows : sequence of ClaimRow
        The rows of one run.
    margins : sequence of float
        Their margins, in the same order.

    Returns
    -------
    float
        The score; higher is better.
    """
    if len(rows) != len(margins) or not rows:
        raise ValueError("margins: expected one margin per row, and at least one row")
    mean = sum(math.tanh(m) for m in margins) / len(margins)
    return claims_held(rows) + MARGIN_WEIGHT * mean


def sensitivity_value(row: ClaimRow, horizon: float) -> float:
    """The number the sensitivity analysis takes for a claim's measured value.

    Parameters
    ----------
    row : ClaimRow
        The measured claim.
    horizon : float
        The run's horizon, s.

    Returns
    -------
    float
        The value; a missing time is the horizon (censored), a missing drop
        ratio 0 (no drop seen).
    """
    if row.value is not None and math.isfinite(row.value):
        return float(row.value)
    return float(horizon) if row.signal in ("S1, S2", "r") else 0.0


__all__ = [
    "MARGIN_WEIGHT",
    "VERDICT_POINTS",
    "claim_key",
    "claim_name",
    "claim_margin",
    "claims_held",
    "score",
    "sensitivity_value",
]
