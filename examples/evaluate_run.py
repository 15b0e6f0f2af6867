"""Your run folder against the shipped policies, on the same fixed episodes.

    python examples/evaluate_run.py RUN_FOLDER [--targets 5,10] [--episodes 16] [--out eval-run]

`jaxclass.cli.evaluate.main` is `python -m jaxclass.evaluate`: every policy named in `--policy` (a
built-in rule, a shipped network, a run folder of `python -m jaxclass.train`) flies the same
episodes of every cell; results.json, results.md and figures land in `--out`.
"""

from __future__ import annotations

import argparse
import sys

from jaxclass.cli.evaluate import main as evaluate


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--targets", default="5,10")
    ap.add_argument("--episodes", default="16")
    ap.add_argument("--out", default="eval-run")
    ap.add_argument("--against", default="attention,handcrafted", help="the policies to compare with, comma-separated")
    args = ap.parse_args(argv)
    return evaluate(["--policy", f"{args.run},{args.against}", "--targets", args.targets, "--episodes",
                     args.episodes, "--dynamics", "constant_velocity", "--out", args.out])


if __name__ == "__main__":
    sys.exit(main())
