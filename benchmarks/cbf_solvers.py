"""The safety filter's programme by three solvers: which to use, measured (docs/guide/baselines.md).

Seeded random programmes of the filter's kind (0-5 barrier rows, a norm or an axis bound or none, feasible and
infeasible), each solved by the exact enumeration (``core.cbf.safe_command``), by Clarabel
(``core.cbf.clarabel_safe_command``) and, where OSQP can state it (no norm bound: a second-order cone, which
OSQP's linear constraints cannot express; feasible), by OSQP at its default tolerances. Writes
``benchmarks/cbf-solvers.csv``: per solver the programmes it solved, the median and worst difference from the
exact optimum (relative to ``1 + |u|``) and the median solve time.

    python benchmarks/cbf_solvers.py [--programmes 3000] [--seed 2004]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd

from tsm_analysis.core.cbf import CBFGains, clarabel_safe_command, safe_command

OUT = Path(__file__).with_name("cbf-solvers.csv")


def programmes(n: int, seed: int):
    """Seeded random programmes ``(u_nom, A, b, u_max, bound)``."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        J = int(rng.integers(0, 6))
        u_max = None if rng.random() < 0.3 else float(rng.uniform(0.5, 4.0))
        yield (
            rng.normal(size=2) * 3,
            rng.normal(size=(J, 2)),
            rng.normal(size=J) * 2,
            u_max,
            str(rng.choice(["norm", "axis"])),
        )


def osqp_command(u0, A, b, u_max, bound):
    """OSQP on ``min |u - u0|^2`` over ``A u >= b`` and an axis bound; None where it cannot state the programme."""
    import osqp
    import scipy.sparse as sp

    if u_max is not None and bound == "norm":
        return None
    rows, low, high = [A], [b], [np.full(len(b), np.inf)]
    if u_max is not None:
        rows.append(np.eye(2))
        low.append(np.full(2, -u_max))
        high.append(np.full(2, u_max))
    M = np.vstack(rows) if rows else np.zeros((0, 2))
    solver = osqp.OSQP()
    solver.setup(sp.csc_matrix(2 * np.eye(2)), -2 * u0, sp.csc_matrix(M), np.concatenate(low), np.concatenate(high),
                 verbose=False)  # fmt: skip
    res = solver.solve()
    return None if res.info.status != "solved" else res.x


def main(argv: list[str] | None = None) -> pd.DataFrame:
    """Run the comparison, print and write its table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--programmes", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=2004)
    ap.add_argument("--out", default=str(OUT))
    args = ap.parse_args(argv)
    gains = CBFGains()
    errors: dict[str, list[float]] = {"exact": [], "clarabel": [], "osqp": []}
    times: dict[str, list[float]] = {"exact": [], "clarabel": [], "osqp": []}
    try:
        import osqp  # noqa: F401
    except ImportError:
        errors.pop("osqp"), times.pop("osqp")
    for u0, A, b, u_max, bound in programmes(args.programmes, args.seed):
        t = time.perf_counter()
        exact = safe_command(u0, A, b, gains, u_max, bound)
        times["exact"].append(time.perf_counter() - t)
        errors["exact"].append(0.0)
        scale = 1.0 + float(np.max(np.abs(exact.command)))
        t = time.perf_counter()
        clar = clarabel_safe_command(u0, A, b, gains, u_max, bound)
        times["clarabel"].append(time.perf_counter() - t)
        errors["clarabel"].append(float(np.max(np.abs(clar.command - exact.command))) / scale)
        if "osqp" in errors and not exact.infeasible:
            t = time.perf_counter()
            u = osqp_command(u0, A, b, u_max, bound)
            if u is not None:
                times["osqp"].append(time.perf_counter() - t)
                errors["osqp"].append(float(np.max(np.abs(u - exact.command))) / scale)
    table = pd.DataFrame(
        [
            {
                "solver": name,
                "programmes": len(err),
                "median_error": float(np.median(err)),
                "worst_error": float(np.max(err)),
                "median_us": 1e6 * float(np.median(times[name])),
            }
            for name, err in errors.items()
        ]
    )
    print(table.to_string(index=False))
    table.to_csv(args.out, index=False, float_format="%.3g")
    return table


if __name__ == "__main__":
    main()
