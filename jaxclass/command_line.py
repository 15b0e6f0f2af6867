"""What the `evaluate` and `render` command lines share: one usage error, the episode flags
(dynamics, drone, `--env`, observation model, team size) and the drone names.

`--drone` takes `EnvParams.drone_model`'s values ("first_order", "quadrotor"); "mpc", the
earlier name of the MPC-flown quadrotor, is kept as an alias."""

from __future__ import annotations

import argparse

from jaxclass.sim.params import DRONE_MODELS

DRONE_ALIASES = {"mpc": "quadrotor"}  # old --drone name -> EnvParams.drone_model


class UsageError(ValueError):
    """A command-line value outside its allowed range: the command exits 2 with its message."""


def drone_model(choice: str | None, default: str) -> str:
    """`EnvParams.drone_model` of a `--drone` value (`default` where none was given)."""
    return default if choice is None else DRONE_ALIASES.get(choice, choice)


def add_episode_arguments(ap: argparse.ArgumentParser, dynamics_help: str, env_help: str, drones_help: str) -> None:
    """--dynamics, --drone, --env (repeatable), --observation-model and --drones."""
    ap.add_argument("--dynamics", help=dynamics_help)
    ap.add_argument("--drone", choices=DRONE_MODELS + tuple(DRONE_ALIASES),
                    help="EnvParams.drone_model (mpc: quadrotor, the earlier name); default: the trained policy's")
    ap.add_argument("--env", action="append", default=[], metavar="FIELD=VALUE", help=env_help)
    ap.add_argument("--observation-model", choices=("synthetic", "cnn"),
                    help="cnn: the CNN reads the camera's crops (paper §VII; ten digit classes unless --env "
                         "num_classes=...; docs/perception.md); default: the trained policy's")
    ap.add_argument("--drones", type=int, help=drones_help)


def check_drones(drones: int | None) -> None:
    if drones is not None and drones < 1:
        raise UsageError(f"--drones must be >= 1, got {drones}")
