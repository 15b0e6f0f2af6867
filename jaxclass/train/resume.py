"""Continuing a run folder (`python -m jaxclass.train --resume DIR`): its config as recorded (runs
written before `PPOConfig.last_chunk` continue with "whole"; shipped names retired in 0.2.0 read as their
successors) and the device and process layout its checkpoint recorded, so that a resumed run is the same
run (docs/training.md, "What a run folder guarantees")."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import jax

from jaxclass import compat
from jaxclass.ppo import checkpoint
from jaxclass.train.loop import CHECKPOINT
from jaxclass.train.config import TrainConfig


def saved_run_config(data) -> TrainConfig:
    """The TrainConfig of a run folder's config.json. One written before `PPOConfig.last_chunk` existed
    (2026-12-23) was trained with whole last chunks, so it continues with "whole" (docs/training.md)."""
    config = TrainConfig.from_dict(data)
    if compat.recorded_last_chunk(data):
        config = config.replace(ppo=dataclasses.replace(config.ppo, last_chunk=compat.recorded_last_chunk(data)))
    return _renamed_shipped(config)


def _renamed_shipped(config: TrainConfig) -> TrainConfig:
    """A recorded run that names a shipped policy retired in 0.2.0 (`jaxclass.compat.RETIRED`) as its `init_from`
    or teacher still resumes: the name is read as its successor, and one line says so (a resumed run needs
    `init_from` only for its shapes; a distillation stage still to run would learn from the successor)."""
    init_from = getattr(config.network.config, "init_from", "")
    new = compat.successor(init_from)
    if new:
        print(f"note: network_config.init_from {init_from!r} was retired in 0.2.0, read as {new!r} (the same "
              "network; a resumed run takes only its shapes)", file=sys.stderr)
        config = config.replace(network=dataclasses.replace(
            config.network, config=dataclasses.replace(config.network.config, init_from=new)))
    new = compat.successor(config.distill.teacher)
    if new:
        print(f"note: the teacher {config.distill.teacher!r} was retired in 0.2.0, read as {new!r}",
              file=sys.stderr)
        config = config.replace(distill=dataclasses.replace(config.distill, teacher=new))
    return config


def resumed_config(folder: Path, ap) -> tuple[TrainConfig, dict]:
    """The run's config and its checkpoint's metadata (exit 2 where the folder holds no run)."""
    if not (folder / "config.json").exists():
        ap.error(f"--resume {folder}: no config.json there (not a run folder)")
    try:
        config = saved_run_config(json.loads((folder / "config.json").read_text()))
    except (ValueError, TypeError, json.JSONDecodeError) as err:
        ap.error(f"--resume {folder}: {err}")
    try:
        meta = checkpoint.read_meta(folder / CHECKPOINT)
    except checkpoint.ArtifactError as err:
        ap.error(f"--resume: {err}")
    return config, meta


def _recorded_layout(meta: dict) -> tuple[int, int | None, str | None]:
    """(processes, devices in all, backend) a checkpoint was written on (None: not recorded, before 2026-12-25)."""
    return int(meta.get("processes", 1)), meta.get("devices"), meta.get("backend")


def layout_given(args, job) -> bool:
    return args.cpu_devices is not None or args.local_processes is not None or job is not None


def follow_recorded_layout(args, meta: dict) -> None:
    """A bare --resume continues on the layout the run recorded: its processes and devices per process."""
    processes, devices, _ = _recorded_layout(meta)
    if args.local_processes is None and processes > 1:
        args.local_processes = processes
    if args.cpu_devices is None and devices:
        args.cpu_devices = str(max(1, devices // processes))


def check_resumed_layout(args, ap, meta: dict, job, given: bool) -> None:
    """After JAX started: the layout now against the recorded one. A difference the user asked for is said
    in one line (the numerics will differ); one that came unasked (another backend, XLA_FLAGS) exits 2."""
    processes, devices, backend = _recorded_layout(meta)
    now = (jax.process_count(), jax.device_count(), jax.default_backend())
    then = (processes, devices or now[1], backend or now[2])
    if now == then:
        return
    what = "{} process(es), {} {} device(s)"
    if not given:
        ap.error(f"--resume {args.resume}: the run was trained on {what.format(*then)}, this machine gives "
                 f"{what.format(*now)}; pass --cpu-devices N (and --local-processes) to continue on another layout "
                 "(its numerics will differ from the uninterrupted run's)")
    if jax.process_index() == 0:
        print(f"note: the run was trained on {what.format(*then)} and continues on {what.format(*now)}: its "
              "numerics will differ from the uninterrupted run's", file=sys.stderr, flush=True)
