"""The command line of `python -m jaxclass.train`: flags, the run's config assembled from them
(preset < --config file < flags < --env / --net, once), checks that exit 2 with the field
and its allowed range, then processes and devices, the run and its closing table."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import jax

from jaxclass import host_heap, launch, settings
from jaxclass.policies import teacher_policy
from jaxclass.ppo import Phase, checkpoint
from jaxclass.ppo.trainer import check_shards
from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import check_observation_files
from jaxclass.train.loop import CHECKPOINT, NonFiniteLoss, run
from jaxclass.train.report import closing, closing_episodes, remember_closing, resumed_closing
from jaxclass.train_config import FLAT_NAMES, PRESETS, NetworkSettings, TrainConfig, assign_env, assign_net, merge, nest

DESCRIPTION = ("Train a viewpoint policy with PPO: `python -m jaxclass.train [--preset default|distill|ppo|paper] "
               "[flags]`.")


def _parse_phases(text: str) -> tuple:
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


def _parse_bool(text: str) -> bool:
    if text.lower() in ("1", "true", "yes", "on"):
        return True
    if text.lower() in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError(f"expected true or false, got {text!r}")


def make_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m jaxclass.train", description=DESCRIPTION,
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--preset", choices=sorted(PRESETS), default="default")
    ap.add_argument("--config", type=Path, help="JSON file of TrainConfig settings: {\"ppo\": {...}, \"env\": {...}, "
                                                "\"network\": {\"name\": ..., \"config\": {...}}, \"distill\": {...}, "
                                                "\"run\": {...}} (a config.json; the earlier flat format too)")
    ap.add_argument("--env", action="append", default=[], metavar="FIELD=VALUE",
                    help="set an EnvParams field, e.g. dynamics=social_forces, pose_library=lib.npz, social.v0=3 "
                         "(repeatable; target counts come from --phases)")
    ap.add_argument("--net", action="append", default=[], metavar="FIELD=VALUE",
                    help="set a field of the network's config, e.g. num_heads=8 (repeatable)")
    ap.add_argument("--out", type=Path, help="run folder (default runs/<preset>-<time>)")
    ap.add_argument("--resume", type=Path, help="continue the run in this folder")
    ap.add_argument("--closing-episodes", default=None, metavar="N|auto",
                    help="episodes per count of the closing table (this run against handcrafted and the shipped "
                         "attention policy at 3, 5, 10 targets, also written to summary.json; jaxclass.closing_table); "
                         "0: none; auto (the default): 16 for runs of at least 1M env steps, none for shorter ones; "
                         "--resume keeps the run's first choice unless given again")
    ap.add_argument("--stop-after", type=int, metavar="UPDATES",
                    help="stop after this many updates (checkpointed; continue with --resume), e.g. to fit a time slot")
    par = ap.add_argument_group("processes (docs/training.md, \"Several processes and hosts\")")
    par.add_argument("--local-processes", type=int, default=1,
                     help="start this many processes on this machine, each on its own share of the CPU cores")
    par.add_argument("--cpu-devices", default="auto", metavar="N|auto",
                     help="XLA CPU devices in this process, the environments split over them; auto: one per core "
                          "that divides num_envs and minibatch_size")
    par.add_argument("--cpu-cores", metavar="LIST", help="pin this process to these CPU cores, e.g. 0 or 0,2-3")
    par.add_argument("--coordinator", help=f"HOST:PORT of process 0 of a multi-process job (or ${launch.ENV_COORDINATOR})")
    par.add_argument("--num-processes", type=int, help=f"processes in the job (or ${launch.ENV_NUM_PROCESSES})")
    par.add_argument("--process-id", type=int,
                     help=f"this process's index, 0 writes the run folder (or ${launch.ENV_PROCESS_ID})")
    fields = ap.add_argument_group("settings (override preset and --config; each sets TrainConfig.BRANCH.FIELD)")
    for name, f in _flag_fields():
        flag, where = "--" + name.replace("_", "-"), "TrainConfig.{}.{}".format(*FLAT_NAMES[name])
        if name == "phases":
            fields.add_argument(flag, type=_parse_phases, help=f"STEPS:MIN:MAX[,STEPS:MIN:MAX...] ({where})")
        elif name == "teacher_setting":
            fields.add_argument(flag, action="append", metavar="FIELD=VALUE",
                                help=f"a setting of --teacher search, e.g. samples=8 (repeatable; {where})")
        elif f.type in ("bool", bool):
            fields.add_argument(flag, type=_parse_bool, metavar="true|false", help=where)
        elif f.type in ("int", int):
            fields.add_argument(flag, type=int, help=where)
        elif f.type in ("float", float):
            fields.add_argument(flag, type=float, help=where)
        else:
            fields.add_argument(flag, type=str, help=where)
    return ap


def _flag_fields():
    """(flat name, dataclass field) of every setting with a flag (all of `FLAT_NAMES` but the
    network's config, which --net sets field by field)."""
    default, out = TrainConfig(), []
    for name, (branch, field) in FLAT_NAMES.items():
        if name != "network_config":
            out.append((name, {f.name: f for f in dataclasses.fields(getattr(default, branch))}[field]))
    return out


def config_from_args(args, ap, check_teacher: bool = True) -> TrainConfig:
    """The run's TrainConfig, assembled once as one dict: preset < --config file < flags, then the
    --env / --net assignments on the environment and network config it names, then checked."""
    config = PRESETS[args.preset].to_dict()
    try:
        if args.config is not None:
            try:
                data = json.loads(args.config.read_text())
            except (OSError, json.JSONDecodeError) as err:
                ap.error(f"--config {args.config}: {err}")
            if not isinstance(data, dict):
                ap.error(f"--config {args.config}: must hold a JSON object of TrainConfig settings")
            config = merge(config, nest(data))
        flags = {name: getattr(args, name) for name, _ in _flag_fields() if getattr(args, name) is not None}
        config = merge(config, nest(flags))
        env, net = EnvParams.from_dict(config["env"]), settings.from_dict(NetworkSettings, config["network"])
        for text in args.env:
            env = assign_env(env, text)
        net_config = net.config
        for text in args.net:
            net_config = assign_net(net_config, text)
        config = TrainConfig.from_dict(dict(config, env=env.to_dict(),
                                            network={"name": net.name, "config": settings.to_dict(net_config)}))
        if config.distill.teacher and check_teacher:
            teacher_policy(config.distill.teacher, config.distill.teacher_settings)  # a clear error now, not after compiling
        return config
    except (ValueError, TypeError) as err:
        ap.error(str(err))


def _check_flags(args, ap):
    """Flags that need no config: --stop-after, --local-processes, --cpu-cores, the job's settings."""
    try:
        job = launch.settings_from(args.coordinator, args.num_processes, args.process_id)
    except ValueError as err:
        ap.error(str(err))
    if args.stop_after is not None and args.stop_after < 1:
        ap.error(f"--stop-after must be at least 1, got {args.stop_after}")
    if not 1 <= args.local_processes <= 1024:
        ap.error(f"--local-processes must be in [1, 1024], got {args.local_processes}")
    if args.local_processes > 1 and job is not None:
        ap.error("--local-processes starts its own job; do not combine it with --coordinator/--num-processes")
    if args.cpu_cores is not None:
        try:
            os.sched_setaffinity(0, launch.parse_cores(args.cpu_cores))  # before JAX starts its threads
        except ValueError as err:
            ap.error(str(err))
    return job


def saved_run_config(data) -> TrainConfig:
    """The TrainConfig of a run folder's config.json. One written before `PPOConfig.last_chunk` existed
    (2026-12-23) was trained with whole last chunks, so it continues with "whole" (docs/training.md)."""
    config = TrainConfig.from_dict(data)
    if isinstance(data, dict) and "last_chunk" not in data and "last_chunk" not in (data.get("ppo") or {}):
        config = config.replace(ppo=dataclasses.replace(config.ppo, last_chunk="whole"))
    return config


def _resumed_config(folder: Path, ap) -> TrainConfig:
    if not (folder / "config.json").exists():
        ap.error(f"--resume {folder}: no config.json there (not a run folder)")
    try:
        config = saved_run_config(json.loads((folder / "config.json").read_text()))
    except (ValueError, TypeError, json.JSONDecodeError) as err:
        ap.error(f"--resume {folder}: {err}")
    try:
        checkpoint.read_meta(folder / CHECKPOINT)
    except checkpoint.ArtifactError as err:
        ap.error(f"--resume: {err}")
    return config


def _request_devices(args, ap, config) -> None:
    if args.cpu_devices == "auto":
        launch.request_cpu_devices(launch.auto_cpu_devices(config.ppo.num_envs, config.ppo.minibatch_size))
        return
    try:
        n = int(args.cpu_devices)
        if not 1 <= n <= 1024:
            raise ValueError
    except ValueError:
        ap.error(f"--cpu-devices must be auto or an int in [1, 1024], got {args.cpu_devices!r}")
    launch.request_cpu_devices(n)


def _start_jax(args, ap, config, job, check_teacher: bool) -> None:
    """Start JAX for this process (devices, the multi-process job) and check what needs it: the
    teacher, the sharding over the devices, the observation model's files (exit 2 on bad input)."""
    _request_devices(args, ap, config)
    if job is not None:
        launch.initialize(*job)  # before any other JAX work
    try:
        if config.distill.teacher and check_teacher:
            teacher_policy(config.distill.teacher, config.distill.teacher_settings)  # the check, now that JAX may start
        check_shards(config.ppo, jax.device_count())
        check_observation_files(config.env)
    except (ValueError, TypeError) as err:  # ArtifactError included: a pose library or CNN weights file
        ap.error(str(err))


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    host_heap.keep_heap()  # before XLA allocates: freed buffers stay in the heap (jaxclass/host_heap.py)
    ap = make_parser()
    args = ap.parse_args(argv)
    job = _check_flags(args, ap)
    resume = args.resume is not None
    if resume:
        config, out = _resumed_config(args.resume, ap), args.resume
    else:
        config = config_from_args(args, ap, check_teacher=False)  # loading a teacher would start JAX
        out = args.out or Path("runs") / f"{args.preset}-{time.strftime('%Y%m%d-%H%M%S')}"
    saved = resumed_closing(out) if resume and args.closing_episodes is None else None
    try:
        episodes = saved if saved is not None else closing_episodes(args.closing_episodes or "auto", config)
    except ValueError as err:
        ap.error(str(err))
    if args.local_processes > 1:
        try:
            check_shards(config.ppo, args.local_processes)
        except ValueError as err:
            ap.error(f"{err} (--local-processes)")
        return launch.spawn_local(argv + ["--local-processes", "1"] + ([] if resume else ["--out", str(out)]),
                                  args.local_processes, folder=str(out))
    _start_jax(args, ap, config, job, check_teacher=not resume)
    if not resume and jax.process_index() == 0:
        remember_closing(out, episodes)
    try:
        result = run(config, out, resume, stop_after=args.stop_after)
    except checkpoint.ArtifactError as err:  # a checkpoint of another configuration
        print(f"error: {'--resume: ' if resume else ''}{err}", file=sys.stderr)
        return 2
    except NonFiniteLoss as err:
        print(f"error: {err}; stopped, the last good checkpoint is kept in {out / CHECKPOINT}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    if result and not result.get("stopped") and episodes:
        closing(config, out, episodes)
    return 0
