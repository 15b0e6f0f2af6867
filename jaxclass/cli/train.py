"""The command line of `python -m jaxclass.train`: flags, the run's config assembled from them
(preset < --config file < flags < --env / --net, once), checks that exit 2 with the field
and its allowed range, then the run folder claimed (`run_folder`: never trained over, one process
at a time), processes and devices (a resumed run on the layout it recorded), the run and its
closing table. Exit status: 0 done, 2 bad input, 74 an output could not be written (full or
read-only disk: the last good checkpoint is kept), 130 / 143 stopped by SIGINT / SIGTERM
(checkpointed; continue with --resume), 1 a non-finite loss."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import jax

from jaxclass import settings
from jaxclass.cli import host_heap
from jaxclass.cli.arguments import ArgumentParser, parse_bool, parse_phases
from jaxclass.files import WriteError, write_error
from jaxclass.train.teacher import teacher_policy
from jaxclass.ppo import checkpoint
from jaxclass.ppo.trainer import check_shards
from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import check_observation_files
from jaxclass.train import launch, run_folder
from jaxclass.train.resume import check_resumed_layout, follow_recorded_layout, layout_given, resumed_config
from jaxclass.train.loop import CHECKPOINT, NonFiniteLoss, run
from jaxclass.train.warm_start import check_init_from
from jaxclass.train.report import closing, closing_episodes, remember_closing, resumed_closing
from jaxclass.train.config import FLAT_NAMES, PRESETS, NetworkSettings, TrainConfig, assign_env, assign_net, merge, nest

DESCRIPTION = ("Train a viewpoint policy with PPO: `python -m jaxclass.train [--preset default|distill|ppo|paper] "
               "[flags]`.")


class _Help(argparse.HelpFormatter):
    """Help that names a flag's default only where it has one (not "(default: None)" on every setting)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default not in (None, False, [], argparse.SUPPRESS) and "%(default)" not in text:
            text += " (default: %(default)s)"
        return text


def make_parser() -> argparse.ArgumentParser:
    ap = ArgumentParser(prog="python -m jaxclass.train", description=DESCRIPTION, formatter_class=_Help)
    ap.add_argument("--preset", choices=sorted(PRESETS), default="default")
    ap.add_argument("--config", type=Path, help="JSON file of TrainConfig settings: {\"ppo\": {...}, \"env\": {...}, "
                                                "\"network\": {\"name\": ..., \"config\": {...}}, \"distill\": {...}, "
                                                "\"run\": {...}} (a config.json; the earlier flat format too)")
    ap.add_argument("--env", action="append", default=[], metavar="FIELD=VALUE",
                    help="set an EnvParams field by its name or GROUP.FIELD, e.g. dynamics=social_forces, "
                         "camera.focal_px=500, social.v0=3 (repeatable; target counts come from --phases)")
    ap.add_argument("--net", action="append", default=[], metavar="FIELD=VALUE",
                    help="set a field of the network's config, e.g. num_heads=8 (repeatable)")
    ap.add_argument("--out", type=Path, help="run folder (default runs/<preset>-<time>, a new folder); one that "
                                             "holds a run is refused (--resume or --overwrite)")
    ap.add_argument("--overwrite", action="store_true",
                    help="where --out holds a run, move it aside whole (to OUT.replaced-<time>) and start afresh")
    ap.add_argument("--resume", type=Path, help="continue the run in this folder, on the device and process "
                                                "layout it recorded (bit-identical to an uninterrupted run)")
    ap.add_argument("--closing-episodes", default=None, metavar="N|auto",
                    help="episodes per count of the closing table (this run against handcrafted and the shipped "
                         "attention policy at 3, 5, 10 targets, also written to summary.json; "
                         "jaxclass.evaluation.closing_table); "
                         "0: none; auto (the default): 16 for runs of at least 1M env steps, none for shorter ones; "
                         "--resume keeps the run's first choice unless given again")
    ap.add_argument("--stop-after", type=int, metavar="UPDATES",
                    help="stop after this many updates (checkpointed; continue with --resume), e.g. to fit a time slot")
    par = ap.add_argument_group("processes (docs/training.md, \"Several processes and hosts\")")
    par.add_argument("--local-processes", type=int,
                     help="start this many processes on this machine, each on its own share of the CPU cores "
                          "(default 1; with --resume, the run's recorded number)")
    par.add_argument("--cpu-devices", metavar="N|auto",
                     help="XLA CPU devices in this process, the environments split over them; auto (the default for "
                          "a new run): one per core that divides num_envs and minibatch_size; with --resume the "
                          "default is the run's recorded layout")
    par.add_argument("--cpu-cores", metavar="LIST", help="pin this process to these CPU cores, e.g. 0 or 0,2-3")
    par.add_argument("--coordinator", help=f"HOST:PORT of process 0 of a multi-process job (or ${launch.ENV_COORDINATOR})")
    par.add_argument("--num-processes", type=int, help=f"processes in the job (or ${launch.ENV_NUM_PROCESSES})")
    par.add_argument("--process-id", type=int,
                     help=f"this process's index, 0 writes the run folder (or ${launch.ENV_PROCESS_ID})")
    fields = ap.add_argument_group("settings (override preset and --config; each sets TrainConfig.BRANCH.FIELD)")
    for name, f in _flag_fields():
        flag, where = "--" + name.replace("_", "-"), "TrainConfig.{}.{}".format(*FLAT_NAMES[name])
        if name == "phases":
            fields.add_argument(flag, type=parse_phases, help=f"STEPS:MIN:MAX[,STEPS:MIN:MAX...] ({where})")
        elif name == "teacher_setting":
            fields.add_argument(flag, action="append", metavar="FIELD=VALUE",
                                help=f"a setting of --teacher search, e.g. samples=8 (repeatable; {where})")
        elif f.type in ("bool", bool):
            fields.add_argument(flag, type=parse_bool, metavar="true|false", help=where)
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
            owner = getattr(default, branch)
            if getattr(owner, "flat_settings", False):  # EnvParams: the field is its group's
                owner = getattr(owner, owner.FLAT_GROUP[field])
            out.append((name, {f.name: f for f in dataclasses.fields(owner)}[field]))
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
        check_init_from(config.network.config)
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
    if args.local_processes is not None and not 1 <= args.local_processes <= 1024:
        ap.error(f"--local-processes must be in [1, 1024], got {args.local_processes}")
    if (args.local_processes or 1) > 1 and job is not None:
        ap.error("--local-processes starts its own job; do not combine it with --coordinator/--num-processes")
    if args.cpu_cores is not None:
        try:
            os.sched_setaffinity(0, launch.parse_cores(args.cpu_cores))  # before JAX starts its threads
        except ValueError as err:
            ap.error(str(err))
    return job


def _request_devices(args, ap, config) -> None:
    if args.cpu_devices in (None, "auto"):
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


def _claim_folder(args, ap, resume: bool, writer: bool) -> Path:
    """The run folder, locked by the process that writes it (exit 2 where it holds another run or is in use)."""
    try:
        if resume:
            out = args.resume
        elif args.out is None:
            base = Path("runs") / f"{args.preset}-{time.strftime('%Y%m%d-%H%M%S')}"
            out = run_folder.new_folder(base) if writer else base
        else:
            out = args.out
        if writer:
            moved = None if resume else run_folder.claim(out, overwrite=args.overwrite)
            run_folder.lock(out)
            if moved is not None:
                print(f"--overwrite: the run that was in {out} is now in {moved}", file=sys.stderr, flush=True)
        return out
    except run_folder.RunFolderError as err:
        ap.error(str(err))
    except OSError as err:
        ap.error(str(write_error(out, err)))


def _spawn(args, ap, argv: list[str], config, out: Path, resume: bool) -> int:
    """--local-processes N: the job's N processes on this machine, writing `out` under this process's lock."""
    try:
        check_shards(config.ppo, args.local_processes)
    except ValueError as err:
        ap.error(f"{err} (--local-processes)")
    child = [a for a in argv if a != "--overwrite"] + ["--local-processes", "1"]
    if resume and args.cpu_devices is not None and "--cpu-devices" not in argv:
        child += ["--cpu-devices", args.cpu_devices]  # the recorded devices per process
    return launch.spawn_local(child + ([] if resume else ["--out", str(out)]), args.local_processes,
                              folder=str(out), env=run_folder.claimed_env(out))


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    host_heap.keep_heap()  # before XLA allocates: freed buffers stay in the heap (jaxclass/cli/host_heap.py)
    ap = make_parser()
    args = ap.parse_args(argv)
    job = _check_flags(args, ap)
    writer = job is None or job[2] == 0  # the process that writes the run folder
    resume = args.resume is not None
    if resume:
        (config, meta), given = resumed_config(args.resume, ap), layout_given(args, job)
        follow_recorded_layout(args, meta)
    else:
        config = config_from_args(args, ap, check_teacher=False)  # loading a teacher would start JAX
    out = _claim_folder(args, ap, resume, writer)
    saved = resumed_closing(out) if resume and args.closing_episodes is None else None
    try:
        episodes = saved if saved is not None else closing_episodes(args.closing_episodes or "auto", config)
    except ValueError as err:
        ap.error(str(err))
    if (args.local_processes or 1) > 1:
        return _spawn(args, ap, argv, config, out, resume)
    _start_jax(args, ap, config, job, check_teacher=not resume)
    if resume:
        check_resumed_layout(args, ap, meta, job, given)
    return _train_and_close(ap, config, out, resume, episodes, args.stop_after)


def _train_and_close(ap, config, out, resume: bool, episodes: int, stop_after) -> int:
    """The run, then its closing table; each way it can end as an exit status with one line."""
    try:
        if not resume and jax.process_index() == 0:
            remember_closing(out, episodes)
        result = run(config, out, resume, stop_after=stop_after)
        if result and not result.get("stopped") and episodes:
            closing(config, out, episodes)
    except checkpoint.ArtifactError as err:  # a checkpoint of another configuration
        print(f"error: {'--resume: ' if resume else ''}{err}", file=sys.stderr)
        return 2
    except NonFiniteLoss as err:
        print(f"error: {err}; stopped, the last good checkpoint is kept in {out / CHECKPOINT}", file=sys.stderr)
        return 1
    except KeyboardInterrupt as err:  # Preempted (SIGTERM, SIGINT) or a plain Ctrl-C: checkpointed by `run`
        return getattr(err, "exit_code", 130)
    except OSError as err:  # a full or read-only disk
        print(f"{ap.prog}: error: {write_error(out, err)}; the last good checkpoint is kept in {out / CHECKPOINT}: "
              f"continue with --resume {out} once the disk is writable", file=sys.stderr)
        return WriteError.EXIT_CODE
    return 0
