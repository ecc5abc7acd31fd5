"""Time the engines with sizes of your choice (``tsm-analysis bench`` uses fixed ones).

Examples::

    python benchmarks/engines.py                      # the full table (about 2 min on 2 cores)
    python benchmarks/engines.py --n 1000 10000 --steps 100 --discs 0 4 16 --json out/bench.json

Rows, columns and JSON are those of :mod:`tsm_analysis.bench`.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from tsm_analysis.bench import FULL, print_report, run_bench, write_json


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=list(FULL.batch_n), help="batch sizes")
    parser.add_argument("--steps", type=int, default=FULL.batch_steps, help="steps of every batch row")
    parser.add_argument("--control-steps", type=int, default=FULL.control_steps)
    parser.add_argument("--loop-n", type=int, default=FULL.loop_n, help="scenes of the numpy loop")
    parser.add_argument("--discs", type=int, nargs="+", default=list(FULL.obstacle_discs), help="disc counts")
    parser.add_argument("--obstacle-n", type=int, default=FULL.obstacle_n, help="batch size of the disc rows")
    parser.add_argument("--json", type=Path, help="write the rows as JSON")
    args = parser.parse_args()
    config = dataclasses.replace(
        FULL,
        batch_n=tuple(args.n),
        batch_steps=args.steps,
        control_steps=args.control_steps,
        loop_n=args.loop_n,
        loop_steps=args.control_steps,
        obstacle_discs=tuple(args.discs),
        obstacle_n=args.obstacle_n,
    )
    report = run_bench(config=config)
    print_report(report)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        write_json(report, args.json)
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
