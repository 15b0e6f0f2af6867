"""What the command lines share: the argument parser with one-line errors, one usage error, the
episode flags of `evaluate` and `render` (dynamics, drone, `--env`, observation model, team size)
and the drone names.

`--drone` takes `EnvParams.drone_model`'s values ("first_order", "quadrotor"); "mpc", the
earlier name of the MPC-flown quadrotor, is kept as an alias."""

from __future__ import annotations

import argparse
import sys

from jaxclass.files import WriteError, write_error
from jaxclass.ppo import Phase
from jaxclass.sim import observation_model
from jaxclass.sim.param_groups import DRONE_MODELS

DRONE_ALIASES = {"mpc": "quadrotor"}  # old --drone name -> EnvParams.drone_model


class UsageError(ValueError):
    """A command-line value outside its allowed range: the command exits 2 with its message."""


class ArgumentParser(argparse.ArgumentParser):
    """argparse whose errors are one line, `PROG: error: MESSAGE (see PROG --help)`, exit 2, without
    the usage block first (train's is ~30 lines that hide the one that matters)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def write_failed(prog: str, err: OSError, where) -> int:
    """Report an output that could not be written (`where`: the file or folder being written) as one
    line and return the exit status for it (`WriteError.EXIT_CODE`)."""
    print(f"{prog}: error: {write_error(where, err)}", file=sys.stderr)
    return WriteError.EXIT_CODE


def drone_model(choice: str | None, default: str) -> str:
    """`EnvParams.drone_model` of a `--drone` value (`default` where none was given)."""
    return default if choice is None else DRONE_ALIASES.get(choice, choice)


def add_episode_arguments(ap: argparse.ArgumentParser, dynamics_help: str, env_help: str, drones_help: str) -> None:
    """--dynamics, --drone, --env (repeatable), --observation-model and --drones."""
    ap.add_argument("--dynamics", help=dynamics_help)
    ap.add_argument("--drone", choices=DRONE_MODELS + tuple(DRONE_ALIASES),
                    help="EnvParams.drone_model (mpc: quadrotor, the earlier name); default: the trained policy's")
    ap.add_argument("--env", action="append", default=[], metavar="FIELD=VALUE", help=env_help)
    ap.add_argument("--observation-model", choices=observation_model.names(),
                    help="a registered observation model (jaxclass.sim.observation_model; a script that registers its "
                         "own before calling main can name it here); cnn: the CNN reads the camera's crops (paper "
                         "§VII; ten digit classes unless --env num_classes=...; docs/perception.md); default: the "
                         "trained policy's")
    ap.add_argument("--drones", type=int, help=drones_help)


def check_drones(drones: int | None) -> None:
    if drones is not None and drones < 1:
        raise UsageError(f"--drones must be >= 1, got {drones}")


def parse_phases(text: str) -> tuple:
    """`--phases STEPS:MIN:MAX,...` as PPO phases (argparse's type error naming the bad one)."""
    phases = []
    for part in text.split(","):
        bits = part.split(":")
        if len(bits) != 3:
            raise argparse.ArgumentTypeError(f"phase {part!r} must be STEPS:MIN_TARGETS:MAX_TARGETS")
        try:
            phases.append(Phase(*(int(float(b)) for b in bits)))
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err))
    return tuple(phases)


def parse_bool(text: str) -> bool:
    """true/false, yes/no, on/off, 1/0."""
    if text.lower() in ("1", "true", "yes", "on"):
        return True
    if text.lower() in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError(f"expected true or false, got {text!r}")
