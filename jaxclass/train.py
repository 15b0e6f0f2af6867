"""Train a viewpoint policy with PPO: `python -m jaxclass.train [--preset default|distill|ppo|paper] [flags]`.

With no arguments it runs the embedded `default` preset: 1M steps of distillation from the
shipped single-target network, then 0.5M of PPO, on 1-10 targets (about 3 minutes on a 2-core
CPU), and closes with a table of this run against the handcrafted rule and the shipped attention
policy (`jaxclass.closing_table`). Every `PPOConfig` field has a flag (`--num-envs 128`, `--phases 1000000:1:12,...`),
every `EnvParams` field is set with `--env FIELD=VALUE` (`--env dynamics=social_forces`,
`--env pose_library=lib.npz`, nested `--env social.v0=3`) and every network-config field with
`--net FIELD=VALUE` (`--net num_heads=8`); `--config run.json` loads a config (preset < config
file < flags); `--out DIR` picks the run folder; `--resume DIR` continues a run exactly where
its last checkpoint left it. The whole config (`jaxclass.train_config.TrainConfig`) is saved.

The run folder holds config.json, metrics.jsonl (one line per update), checkpoint.npz (written
atomically after every chunk of updates and on Ctrl-C), policy.npz (final parameters; both are
data-only files, `jaxclass.files`), learning_curve.png and, for runs of 1M steps or more,
summary.json (the closing table).
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import math
import os
import sys
import time
import warnings
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass import closing_table, files, launch, nets, settings
from jaxclass.policies import as_stateful, load_policy, save_policy, teacher_policy
from jax.sharding import PartitionSpec as P

from jaxclass.ppo import PRESETS, Phase, PPOConfig, checkpoint, make_trainer
from jaxclass.sim.state import ADDED_FIELDS
from jaxclass.ppo.distill import DistillState, make_distiller
from jaxclass.ppo.sharding import DATA, data_mesh, place, shard_stage, state_specs, to_host
from jaxclass.ppo.trainer import TrainState, check_shards
from jaxclass.sim import EnvParams, reset, step_batch
from jaxclass.sim.team import learner_reset, learner_step
from jaxclass.sim.classifier import check_observation_files
from jaxclass.train_config import TrainConfig, as_train_config, assign_env, assign_net

CHECKPOINT = "checkpoint.npz"
POLICY = files.POLICY_FILE  # the final policy in the run folder


class NonFiniteLoss(RuntimeError):
    pass


def env_params_for(config: PPOConfig, phase: Phase) -> EnvParams:
    """The environment that `config` trains on in `phase` (`TrainConfig.env_for`)."""
    return as_train_config(config).env_for(phase)


def build(config: PPOConfig, phase: Phase):
    """Jitted, seed-vmapped `(fresh, init, chunk)` of one PPO phase over all devices (cached: a
    resumed or repeated run in the same process reuses the compilations). `fresh(keys, params=None)`
    starts a learner (or a new optimiser on `params`), `init(keys, params, opt_state, kl_coef,
    update, env_steps)` starts new episodes for a kept learner, `chunk(state) -> (state, metrics)`."""
    # the PPO phases do not depend on the distillation settings: one compilation with or without them
    return _build(as_train_config(config).replace(teacher="", distill_steps=0), phase, step_batch, jax.device_count())


def distill_phase(config: PPOConfig) -> Phase:
    """The distillation stage as a phase: `distill_steps` on the first phase's target counts."""
    return Phase(config.distill_steps, config.phases[0].min_targets, config.phases[0].max_targets)


def build_distill(config: PPOConfig):
    """Jitted, seed-vmapped `(fresh, chunk)` of the distillation stage over all devices (cached)."""
    return _build_distill(as_train_config(config), step_batch, jax.device_count())


def _over_devices(num_devices: int, state_cls, fns: dict) -> dict:
    """Each `(fn, in_specs, out_specs)` jitted: as it is on one device, under `shard_map` over the
    data mesh on several (specs name "state" for the state's own layout)."""
    if num_devices == 1:
        return {name: jax.jit(fn) for name, (fn, _, _) in fns.items()}
    mesh = data_mesh()
    st = state_specs(state_cls)
    sub = lambda spec: st if spec == "state" else (tuple(sub(x) for x in spec) if isinstance(spec, tuple)
                                                   and not isinstance(spec, P) else spec)
    return {name: jax.jit(shard_stage(fn, mesh, sub(i), sub(o))) for name, (fn, i, o) in fns.items()}


@functools.lru_cache(maxsize=4)
def _build_distill(config: TrainConfig, env_step_batch, num_devices: int):
    net_init, apply = nets.make(config.network, config.network_config)
    net_init = warm_started(net_init, config.network_config)  # expert iteration: DAgger from a shipped policy
    env_params = env_params_for(config, distill_phase(config))
    teacher_init, teacher_act = as_stateful(teacher_policy(config.teacher))
    d = make_distiller(config, env_params, reset, env_step_batch, apply, net_init, env_params.obs_dim,
                       teacher_init, teacher_act, axis_name=DATA if num_devices > 1 else None, num_shards=num_devices)
    f = _over_devices(num_devices, DistillState, {
        "fresh": (over_seeds(lambda k: d.init(k), config.num_seeds), (P(),), "state"),
        "chunk": (over_seeds(d.update_chunk, config.num_seeds), ("state",), ("state", P()))})
    return _host_args(f["fresh"]), f["chunk"]


def warm_started(net_init, network_config):
    """`net_init` with the target encoder, pooling and heads of the shipped policy
    `network_config.init_from` (its seed `init_seed`) copied in: the attention network then starts
    as that policy (fine-tuning), the team network as independent copies of it
    (`jaxclass.nets.attention_team_policy`)."""
    name = getattr(network_config, "init_from", "")
    if not name:
        return net_init
    from jaxclass.policies.networks import load_shipped

    if Path(name).is_dir():  # a run folder of python -m jaxclass.train: its final policy
        trained, what = load_policy(Path(name) / POLICY), f"run folder {name}"
    else:
        trained, what = load_shipped(name), repr(name)
    if trained.network != "attention":
        raise ValueError(f"network_config.init_from must name an attention policy (shipped or a run folder), {what} "
                         f"is {trained.network!r}")
    seeds = jax.tree_util.tree_leaves(trained.params)[0].shape[0]
    if network_config.init_seed >= seeds:
        raise ValueError(f"network_config.init_seed must be in [0, {seeds - 1}] for {what}, got {network_config.init_seed}")
    base = jax.tree_util.tree_map(lambda x: jnp.asarray(x[network_config.init_seed]), trained.params)

    def init(key, obs_dim):
        return dict(net_init(key, obs_dim), sab=base["sab"], pma=base["pma"], heads=base["heads"])

    return init


@functools.lru_cache(maxsize=16)
def _build(config: TrainConfig, phase: Phase, env_step_batch, num_devices: int):
    net_init, apply = nets.make(config.network, config.network_config)
    env_params = env_params_for(config, phase)
    env_reset = reset
    if config.network == "attention_team":  # a team of drones: the joint action, the team's observation
        env_reset, env_step_batch = learner_reset, jax.vmap(learner_step, in_axes=(0, 0, 0, None))
    net_init = warm_started(net_init, config.network_config)
    tr = make_trainer(config, env_params, env_reset, apply, net_init, env_params.obs_dim, step_batch=env_step_batch,
                      axis_name=DATA if num_devices > 1 else None, num_shards=num_devices)
    s = config.num_seeds
    f = _over_devices(num_devices, TrainState, {
        "fresh": (over_seeds(lambda k: tr.init(k), s), (P(),), "state"),  # a new learner
        "fresh_on": (over_seeds(lambda k, params: tr.init(k, params), s), (P(), P()), "state"),  # new optimiser on params
        "init": (over_seeds(tr.init, s), (P(),) * 6, "state"),  # kept learner, new episodes
        "chunk": (over_seeds(tr.update_chunk, s), ("state",), ("state", P()))})
    fresh, fresh_on = _host_args(f["fresh"]), _host_args(f["fresh_on"])
    return (lambda keys, params=None: fresh(keys) if params is None else fresh_on(keys, params)), \
        _host_args(f["init"]), f["chunk"]


def over_seeds(fn, num_seeds: int):
    """`fn` mapped over a leading seeds axis of every argument and output. One seed: the axis is
    squeezed and restored around the plain function rather than vmapped (a size-1 vmap measured 20%
    slower: XLA:CPU keeps the unit batch dimension in every matmul)."""
    if num_seeds > 1:
        return jax.vmap(fn)
    one = lambda tree: jax.tree_util.tree_map(lambda x: x[0], tree)
    return lambda *args: jax.tree_util.tree_map(lambda x: x[None], fn(*(one(a) for a in args)))


def _host_args(fn):
    """Keys and counters passed as host values (replicated on every process)."""
    def host(a):
        if jax.process_count() > 1 and isinstance(a, jax.Array) and not isinstance(a, jax.core.Tracer) \
                and len(a.devices()) == 1:
            return np.asarray(a)
        return a

    return lambda *args: fn(*map(host, args))


def seed_keys(config: PPOConfig, phase_index: int):
    base = jax.random.fold_in(jax.random.PRNGKey(config.seed), phase_index + 1000 if phase_index < 0 else phase_index)
    return jax.random.split(base, config.num_seeds)


# --- command line -----------------------------------------------------------------------------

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
    ap = argparse.ArgumentParser(prog="python -m jaxclass.train", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--preset", choices=sorted(PRESETS), default="default")
    ap.add_argument("--config", type=Path, help="JSON file of TrainConfig fields (PPOConfig fields, \"env\": {EnvParams "
                                                "fields}, \"network_config\": {network fields}); a config.json")
    ap.add_argument("--env", action="append", default=[], metavar="FIELD=VALUE",
                    help="set an EnvParams field, e.g. dynamics=social_forces, pose_library=lib.npz, social.v0=3 "
                         "(repeatable; target counts come from --phases)")
    ap.add_argument("--net", action="append", default=[], metavar="FIELD=VALUE",
                    help="set a field of the network's config, e.g. num_heads=8 (repeatable)")
    ap.add_argument("--out", type=Path, help="run folder (default runs/<preset>-<time>)")
    ap.add_argument("--resume", type=Path, help="continue the run in this folder")
    ap.add_argument("--closing-episodes", default="auto", metavar="N|auto",
                    help="episodes per count of the closing table (this run against handcrafted and the shipped "
                         "attention policy at 3, 5, 10 targets, also written to summary.json; jaxclass.closing_table); "
                         "0: none; auto: 16 for runs of at least 1M env steps, none for shorter ones")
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
    fields = ap.add_argument_group("PPOConfig fields (override preset and --config)")
    for f in dataclasses.fields(PPOConfig):
        flag = "--" + f.name.replace("_", "-")
        if f.name == "phases":
            fields.add_argument(flag, type=_parse_phases, help="STEPS:MIN:MAX[,STEPS:MIN:MAX...]")
        elif f.type in ("bool", bool):
            fields.add_argument(flag, type=_parse_bool, metavar="true|false")
        elif f.type in ("int", int):
            fields.add_argument(flag, type=int)
        elif f.type in ("float", float):
            fields.add_argument(flag, type=float)
        else:
            fields.add_argument(flag, type=str)
    return ap


def config_from_args(args, ap, check_teacher: bool = True) -> TrainConfig:
    """preset < --config file < PPOConfig flags < --env / --net assignments."""
    config = PRESETS[args.preset].to_dict()
    try:
        if args.config is not None:
            try:
                data = json.loads(args.config.read_text())
            except (OSError, json.JSONDecodeError) as err:
                ap.error(f"--config {args.config}: {err}")
            if not isinstance(data, dict):
                ap.error(f"--config {args.config}: must hold a JSON object of TrainConfig fields")
            config = _with_network_change(config, data)
        overrides = {f.name: getattr(args, f.name) for f in dataclasses.fields(PPOConfig)
                     if getattr(args, f.name) is not None}
        config = _with_network_change(config, overrides)
        network = config.get("network", PPOConfig.network)
        nets.check_network(network)
        env, net = EnvParams.from_dict(config.get("env", {})), nets.config_from_dict(network, config.get("network_config"))
        for text in args.env:
            env = assign_env(env, text)
        for text in args.net:
            net = assign_net(net, text)
        config = TrainConfig.from_dict(dict(config, env=env.to_dict(), network_config=settings.to_dict(net)))
        if config.teacher and check_teacher:
            teacher_policy(config.teacher)  # a clear error now rather than after the first compile
        return config
    except (ValueError, TypeError) as err:
        ap.error(str(err))


def _with_network_change(base: dict, changes: dict) -> dict:
    """`base` updated by `changes`; a change of network drops the old network's config (unless
    `changes` gives one) and `env` changes merge field by field."""
    out = {**base, **changes}
    if "network" in changes and changes["network"] != base.get("network") and "network_config" not in changes:
        out.pop("network_config", None)
    if isinstance(base.get("env"), dict) and isinstance(changes.get("env"), dict):
        out["env"] = {**base["env"], **changes["env"]}
    return out


# --- the run ----------------------------------------------------------------------------------

def _host_metrics(metrics: dict) -> list[dict]:
    """Per-update rows from chunk metrics shaped (seeds, updates): seed means and per-seed lists."""
    m = {k: np.asarray(v, np.float64) for k, v in metrics.items()}
    rows = []
    for u in range(next(iter(m.values())).shape[1]):
        row = {}
        for k, v in m.items():
            col = v[:, u]
            row[k] = None if np.all(np.isnan(col)) else float(np.nanmean(col))
            if col.shape[0] > 1:
                row[k + "_per_seed"] = [None if np.isnan(x) else float(x) for x in col]
        rows.append(row)
    return rows


def _fmt(x, spec):
    return "   n/a" if x is None else format(x, spec)


def _stage(config: PPOConfig, phase_i: int):
    """(phase, fresh, init, chunk) of stage `phase_i`: -1 is distillation, 0.. the PPO phases."""
    if phase_i < 0:
        fresh, chunk = build_distill(config)
        return distill_phase(config), fresh, None, chunk
    phase = config.phases[phase_i]
    return (phase,) + build(config, phase)


def run(config: PPOConfig, out: Path, resume: bool = False, log=print, on_chunk=None,
        stop_after: int | None = None) -> dict:
    """Train `config` into run folder `out` (or continue it). `on_chunk(state, phase_index,
    total_steps)` is called after every chunk (phase_index -1 during distillation). With
    `stop_after`, stop (checkpointed, resumable) once this call has done that many updates.

    Uses every device `jax.devices()` lists (all processes' after `jax.distributed.initialize`):
    the environments are split over them (`jaxclass.ppo.sharding`). With several processes every
    process calls `run` with the same arguments; only process 0 logs and writes the run folder."""
    config = as_train_config(config)
    main_process = jax.process_index() == 0
    if not main_process:
        log = lambda *a, **k: None
    num_devices = jax.device_count()
    mesh = data_mesh() if num_devices > 1 else None
    if main_process:
        out.mkdir(parents=True, exist_ok=True)
        files.write_text(out / "config.json", json.dumps(config.to_dict(), indent=2))
    metrics_path = out / "metrics.jsonl"
    phase_i, update_in_phase, total_updates, total_steps = (-1 if config.distill_steps else 0), 0, 0, 0
    ts = None
    if resume:
        phase_i = checkpoint.read_meta(out / CHECKPOINT)["phase"]
        _, fresh, _, _ = _stage(config, phase_i)
        template = jax.eval_shape(fresh, seed_keys(config, phase_i))
        ts, meta = checkpoint.load(out / CHECKPOINT, template, added=ADDED_FIELDS)
        if mesh is not None:
            ts = place(ts, mesh, state_specs(type(template)))
        update_in_phase, total_updates, total_steps = meta["update_in_phase"], meta["total_updates"], meta["total_steps"]
        if main_process:
            lines = metrics_path.read_text().splitlines()[:total_updates] if metrics_path.exists() else []
            metrics_path.write_text("".join(line + "\n" for line in lines))  # drop rows past the checkpoint
        log(f"resuming {out} at phase {phase_i + 1}, update {total_updates}, {total_steps:,} env steps")
    elif metrics_path.exists() and main_process:
        metrics_path.unlink()

    stages = ((distill_phase(config),) if config.distill_steps else ()) + config.phases
    total_planned = sum(config.updates_in(p) * config.steps_per_update for p in stages)
    procs = f", {jax.process_count()} processes" if jax.process_count() > 1 else ""
    log(f"jaxclass.train: {config.network} policy, {config.num_seeds} seed(s), {total_planned:,} env steps "
        f"in {len(config.phases)} phase(s){f' after distilling {config.teacher!r}' if config.distill_steps else ''}, "
        f"{config.steps_per_update:,} steps/update; "
        f"JAX {jax.__version__} on {jax.default_backend()} ({num_devices} device(s){procs}); run folder {out}")
    changed = {k: v for k, v in config.env.changed_fields().items() if k not in ("min_targets", "max_targets",
                                                                               "randomize_beliefs")}
    if changed:
        log("environment: " + ", ".join(f"{k}={v!r}" for k, v in changed.items()))

    def save(ts, phase_i, update_in_phase):
        host = to_host(ts) if num_devices > 1 else ts  # collective with several processes: all call it
        if main_process:
            checkpoint.save(out / CHECKPOINT, host, {"phase": phase_i, "update_in_phase": update_in_phase,
                                                     "total_updates": total_updates, "total_steps": total_steps,
                                                     "devices": num_devices})

    t_start, steps_at_start = None, total_steps  # the rate is counted from the end of the first chunk
    updates_at_start = total_updates
    try:
        while phase_i < len(config.phases):
            phase, fresh, init, chunk = _stage(config, phase_i)
            n_updates = config.updates_in(phase)
            if ts is None:
                ts = fresh(seed_keys(config, phase_i))
            elif update_in_phase == 0 and phase_i == 0 and config.distill_steps:  # distilled: PPO's own optimiser
                ts = fresh(seed_keys(config, phase_i), ts.params)
            elif update_in_phase == 0:  # new phase: keep the learner, start new episodes
                ts = init(seed_keys(config, phase_i), ts.params, ts.opt_state, ts.kl_coef, ts.update,
                          jnp.zeros_like(ts.env_steps))
            while update_in_phase < n_updates:
                t0 = time.perf_counter()
                new_ts, metrics = chunk(ts)
                rows = _host_metrics(to_host(metrics))  # blocks until the chunk is done
                dt = time.perf_counter() - t0
                if not all(r["loss"] is not None and math.isfinite(r["loss"]) for r in rows):
                    raise NonFiniteLoss(f"non-finite loss at update {total_updates + 1}-{total_updates + len(rows)}")
                take = min(len(rows), n_updates - update_in_phase)  # the last chunk may overshoot the phase
                ts = new_ts
                for r in rows[:take]:
                    total_updates += 1
                    total_steps += config.steps_per_update
                    r.update(update=total_updates, phase=phase_i + 1, total_env_steps=total_steps,  # 0: distillation
                             steps_per_s=len(rows) * config.steps_per_update * config.num_seeds / dt)
                if main_process:
                    with open(metrics_path, "a") as f:
                        f.write("".join(json.dumps(r) + "\n" for r in rows[:take]))
                update_in_phase += take
                save(ts, phase_i, update_in_phase)
                last = rows[take - 1]
                if t_start is None:  # first chunk: includes compilation
                    t_start, steps_at_start = time.perf_counter(), total_steps
                    rate = take * config.steps_per_update * config.num_seeds / dt
                else:
                    rate = (total_steps - steps_at_start) * config.num_seeds / (time.perf_counter() - t_start)
                eta = (total_planned - total_steps) * config.num_seeds / max(rate, 1e-9)
                stage = "distill" if phase_i < 0 else f"phase {phase_i + 1}/{len(config.phases)}"
                loss = f"bc {last['bc_loss']:.4f}" if phase_i < 0 else f"kl {last['kl']:.4f}"
                log(f"[{stage} {phase.min_targets}-{phase.max_targets} targets] "
                    f"update {total_updates:>5}  steps {total_steps:>12,}  {rate:>8,.0f} steps/s  "
                    f"return {_fmt(last.get('episode_return'), '8.1f')}  "
                    f"classified {_fmt(None if last.get('classified_fraction') is None else 100 * last['classified_fraction'], '5.1f')}%  "  # noqa: E501
                    f"{loss}  ETA {time.strftime('%H:%M:%S', time.gmtime(eta))}", flush=True)
                if on_chunk is not None and main_process:
                    on_chunk(ts, phase_i, total_steps)
                if stop_after is not None and total_updates - updates_at_start >= stop_after:
                    log(f"stopped after {total_updates - updates_at_start} updates (--stop-after); checkpoint in "
                        f"{out / CHECKPOINT}; continue with --resume {out}")
                    return {"stopped": True, "total_updates": total_updates}
            phase_i += 1
            update_in_phase = 0
    except KeyboardInterrupt:
        if ts is not None and jax.process_count() == 1:  # several processes: the last chunk's checkpoint stands
            save(ts, phase_i, update_in_phase)
        log(f"\ninterrupted: checkpoint of update {total_updates} kept in {out / CHECKPOINT}; "
            f"continue with --resume {out}")
        raise
    params = to_host(ts.params)
    if not main_process:
        return {}
    save_policy(out / POLICY, config.network, config.env.obs_dim, params, config.network_config,
                config.env.replace(randomize_beliefs=False))
    rows = [json.loads(line) for line in metrics_path.read_text().splitlines()]
    plot_learning_curve(rows, out / "learning_curve.png", config)
    summary = summarise(rows)
    log(summary["text"])
    return summary


def summarise(rows: list[dict]) -> dict:
    k = max(1, len(rows) // 10)

    def mean(key, part):
        vals = [r[key] for r in part if r.get(key) is not None]
        return float(np.mean(vals)) if vals else None

    first, last = rows[:k], rows[-k:]
    s = {key: (mean(key, first), mean(key, last)) for key in ("episode_return", "classified_fraction", "episode_length")}
    lines = [f"summary over {len(rows)} updates (first vs last {k} updates):"]
    for key, (a, b) in s.items():
        lines.append(f"  {key:<20} {_fmt(a, '10.3f')} -> {_fmt(b, '10.3f')}")
    return {"first": {key: v[0] for key, v in s.items()}, "last": {key: v[1] for key, v in s.items()},
            "text": "\n".join(lines)}


def plot_learning_curve(rows: list[dict], path: Path, config: PPOConfig) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = np.array([r["total_env_steps"] for r in rows], float)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for ax, key, label in ((axes[0], "episode_return", "mean episode return"),
                           (axes[1], "classified_fraction", "fraction of targets classified")):
        y = np.array([np.nan if r.get(key) is None else r[key] for r in rows], float)
        per = [r.get(key + "_per_seed") for r in rows]
        if per and all(p is not None for p in per):
            arr = np.array([[np.nan if v is None else v for v in p] for p in per], float)
            with warnings.catch_warnings():  # updates in which no episode ended are all-NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                ax.fill_between(x, np.nanmin(arr, 1), np.nanmax(arr, 1), alpha=0.25, label="seed range")
        ax.plot(x, y, alpha=0.3, lw=0.8, label="per update (mean over seeds)")
        w = max(1, len(y) // 30)
        valid = np.isfinite(y)
        if valid.sum() >= w:
            ys, xs = y[valid], x[valid]
            smooth = np.convolve(ys, np.ones(w) / w, mode="valid")
            ax.plot(xs[w - 1:], smooth, lw=2, label=f"running mean of {w} updates")
        edge = 0
        for p in ((distill_phase(config),) if config.distill_steps else ()) + config.phases[:-1]:
            edge += config.updates_in(p) * config.steps_per_update
            ax.axvline(edge, color="grey", ls="--", lw=0.8)
        ax.set_xlabel("environment steps")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right")
    fig.suptitle(f"PPO, {config.network} policy, {config.num_seeds} seed(s)")
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    ap = make_parser()
    args = ap.parse_args(argv)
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
    if args.resume is not None:
        if not (args.resume / "config.json").exists():
            ap.error(f"--resume {args.resume}: no config.json there (not a run folder)")
        try:
            config = TrainConfig.from_dict(json.loads((args.resume / "config.json").read_text()))
        except (ValueError, TypeError, json.JSONDecodeError) as err:
            ap.error(f"--resume {args.resume}: {err}")
        out, resume = args.resume, True
        try:
            checkpoint.read_meta(out / CHECKPOINT)
        except checkpoint.ArtifactError as err:
            ap.error(f"--resume: {err}")
    else:
        config = config_from_args(args, ap, check_teacher=False)  # loading a teacher would start JAX
        out = args.out or Path("runs") / f"{args.preset}-{time.strftime('%Y%m%d-%H%M%S')}"
        resume = False
    try:
        episodes = closing_episodes(args.closing_episodes, config)
    except ValueError as err:
        ap.error(str(err))
    if args.local_processes > 1:
        try:
            check_shards(config, args.local_processes)
        except ValueError as err:
            ap.error(f"{err} (--local-processes)")
        return launch.spawn_local(argv + ["--local-processes", "1"] + ([] if resume else ["--out", str(out)]),
                                  args.local_processes)
    if args.cpu_devices == "auto":
        launch.request_cpu_devices(launch.auto_cpu_devices(config.num_envs, config.minibatch_size))
    else:
        try:
            n = int(args.cpu_devices)
            if not 1 <= n <= 1024:
                raise ValueError
        except ValueError:
            ap.error(f"--cpu-devices must be auto or an int in [1, 1024], got {args.cpu_devices!r}")
        launch.request_cpu_devices(n)
    if job is not None:
        launch.initialize(*job)  # before any other JAX work
    if config.teacher and not resume:
        config_from_args(args, ap)  # the teacher's check, now that JAX may start
    devices = jax.device_count()
    try:
        check_shards(config, devices)
    except ValueError as err:
        ap.error(str(err))
    try:
        check_observation_files(config.env)
    except ValueError as err:  # ArtifactError included: a pose library or CNN weights file
        ap.error(str(err))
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


def closing_episodes(text: str, config: TrainConfig) -> int:
    """Episodes per count of the closing table from `--closing-episodes` (see its help)."""
    if text == "auto":
        planned = sum(config.updates_in(p) * config.steps_per_update for p in config.phases)
        return closing_table.EPISODES if planned + config.distill_steps >= 1_000_000 else 0
    try:
        n = int(text)
        if not 0 <= n <= 10_000:
            raise ValueError
    except ValueError:
        raise ValueError(f"--closing-episodes must be auto or an int in [0, 10000], got {text!r}") from None
    return n


def closing(config: TrainConfig, out: Path, episodes: int, log=print) -> dict | None:
    """Print the closing table of the finished run in `out` and write its summary.json (one-drone
    networks; a team's run has its own evaluation, `evaluate --drones`)."""
    if config.network == "attention_team":
        return None
    log(f"closing table: {episodes} episodes per count at {', '.join(map(str, closing_table.COUNTS))} targets ...",
        flush=True)
    table = closing_table.closing_table(load_policy(out / POLICY), config.env, episodes)
    log(closing_table.format_table(table, config.env, episodes))
    closing_table.write_summary(table, out)
    log(f"run folder {out}: policy {POLICY}, learning curve learning_curve.png, metrics metrics.jsonl, "
        f"this table {closing_table.SUMMARY_FILE}")
    return table


if __name__ == "__main__":
    sys.exit(main())
