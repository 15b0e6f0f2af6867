"""Training on your own environment settings: a smaller arena with social-force walkers.

    python examples/custom_env_training.py [--steps 200000] [--out runs/custom]

`jaxclass.train.run(config, out)` is the program behind `python -m jaxclass.train`: the same run
folder (config.json, metrics.jsonl, checkpoints, policy.npz, learning curve), resumable with
`python -m jaxclass.train --resume OUT`. The settings are frozen dataclasses: `EnvParams` for the
simulator, `PPOConfig` for the learner, `TrainConfig` for both; the command line's
`--env arena_size=30 --env dynamics=social_forces` sets the same fields.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from jaxclass import train
from jaxclass.ppo import DistillConfig, Phase
from jaxclass.sim import EnvParams
from jaxclass.train.config import PRESETS, TrainConfig


def config_for(steps: int) -> TrainConfig:
    """The default preset's learner on 1-3 targets, no distillation, in a smaller arena with social
    forces (the settings tree: replace a branch, or a field of one)."""
    env = EnvParams(arena_size=30.0, dynamics="social_forces", target_speed_mean=0.8, randomize_beliefs=True)
    default = PRESETS["default"]
    return default.replace(ppo=default.ppo.replace(phases=(Phase(steps, 1, 3),)), distill=DistillConfig(), env=env)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000)
    ap.add_argument("--out", type=Path, default=Path("runs/custom"))
    args = ap.parse_args(argv)
    summary = train.run(config_for(args.steps), args.out)
    print(f"run folder {args.out}; classified share {summary['first']['classified_fraction']} -> "
          f"{summary['last']['classified_fraction']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
