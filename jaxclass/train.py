"""Train a viewpoint policy with PPO: `python -m jaxclass.train [--preset default|paper] [flags]`.

With no arguments it runs the embedded `default` preset (a few minutes on a 2-core CPU, 1-3
targets). Every `PPOConfig` field has a flag (`--num-envs 128`, `--phases 1000000:1:12,...`);
`--config run.json` loads a config (preset < config file < flags); `--out DIR` picks the run
folder; `--resume DIR` continues a run exactly where its last checkpoint left it.

The run folder holds config.json, metrics.jsonl (one line per update), checkpoint.npz (written
atomically after every chunk of updates and on Ctrl-C), policy.npz (final parameters; both are
data-only files, `jaxclass.files`) and learning_curve.png.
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

from jaxclass import nets
from jaxclass.policies import as_stateful, save_policy, teacher_policy
from jaxclass.ppo import PRESETS, Phase, PPOConfig, checkpoint, make_trainer
from jaxclass.ppo.distill import make_distiller
from jaxclass.ppo.sharding import data_mesh, shard_train_state
from jaxclass.sim import EnvParams, reset, step_batch

CHECKPOINT = "checkpoint.npz"
POLICY = "policy.npz"


class NonFiniteLoss(RuntimeError):
    pass


def env_params_for(config: PPOConfig, phase: Phase) -> EnvParams:
    return EnvParams(min_targets=phase.min_targets, max_targets=phase.max_targets,
                     randomize_beliefs=config.randomize_beliefs)


def updates_in(config: PPOConfig, phase: Phase) -> int:
    return max(1, math.ceil(phase.steps / config.steps_per_update))


def build(config: PPOConfig, phase: Phase):
    """Jitted, seed-vmapped init and chunk functions of one phase (cached: a resumed or repeated
    run in the same process reuses the compilations)."""
    # the PPO phases do not depend on the distillation settings: one compilation with or without them
    return _build(config.replace(teacher="", distill_steps=0), phase, step_batch)


def distill_phase(config: PPOConfig) -> Phase:
    """The distillation stage as a phase: `distill_steps` on the first phase's target counts."""
    return Phase(config.distill_steps, config.phases[0].min_targets, config.phases[0].max_targets)


def build_distill(config: PPOConfig):
    """Jitted, seed-vmapped init and chunk functions of the distillation stage (cached)."""
    return _build_distill(config, step_batch)


@functools.lru_cache(maxsize=4)
def _build_distill(config: PPOConfig, env_step_batch):
    net_init, apply = nets.make(config.network)
    env_params = env_params_for(config, distill_phase(config))
    teacher_init, teacher_act = as_stateful(teacher_policy(config.teacher))
    d = make_distiller(config, env_params, reset, env_step_batch, apply, net_init, env_params.obs_dim,
                       teacher_init, teacher_act)
    return jax.jit(jax.vmap(lambda k: d.init(k))), jax.jit(jax.vmap(d.update_chunk))


@functools.lru_cache(maxsize=16)
def _build(config: PPOConfig, phase: Phase, env_step_batch):
    # the flat mlp is tied to one observation size; the set networks are not
    net_config = nets.MLPConfig(max_targets=phase.max_targets) if config.network == "mlp" else None
    net_init, apply = nets.make(config.network, net_config)
    env_params = env_params_for(config, phase)
    tr = make_trainer(config, env_params, reset, apply, net_init, env_params.obs_dim, step_batch=env_step_batch)
    init = jax.jit(jax.vmap(tr.init, in_axes=(0, 0, 0, 0, 0, 0)))
    fresh = jax.jit(jax.vmap(lambda k, params=None: tr.init(k, params)))  # new learner, or new optimiser on params
    chunk = jax.jit(jax.vmap(tr.update_chunk))
    return fresh, init, chunk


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
    ap.add_argument("--config", type=Path, help="JSON file of PPOConfig fields")
    ap.add_argument("--out", type=Path, help="run folder (default runs/<preset>-<time>)")
    ap.add_argument("--resume", type=Path, help="continue the run in this folder")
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


def config_from_args(args, ap) -> PPOConfig:
    config = PRESETS[args.preset]
    try:
        if args.config is not None:
            try:
                data = json.loads(args.config.read_text())
            except (OSError, json.JSONDecodeError) as err:
                ap.error(f"--config {args.config}: {err}")
            config = PPOConfig.from_dict({**config.to_dict(), **data})
        overrides = {f.name: getattr(args, f.name) for f in dataclasses.fields(PPOConfig)
                     if getattr(args, f.name) is not None}
        config = config.replace(**overrides)
        if config.teacher:
            teacher_policy(config.teacher)  # a clear error now rather than after the first compile
        return config
    except (ValueError, TypeError) as err:
        ap.error(str(err))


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


def run(config: PPOConfig, out: Path, resume: bool = False, log=print, on_chunk=None) -> dict:
    """Train `config` into run folder `out` (or continue it). `on_chunk(state, phase_index,
    total_steps)` is called after every chunk (phase_index -1 during distillation)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.json").write_text(json.dumps(config.to_dict(), indent=2))
    metrics_path = out / "metrics.jsonl"
    phase_i, update_in_phase, total_updates, total_steps = (-1 if config.distill_steps else 0), 0, 0, 0
    ts = None
    if resume:
        phase_i = checkpoint.read_meta(out / CHECKPOINT)["phase"]
        _, fresh, _, _ = _stage(config, phase_i)
        ts, meta = checkpoint.load(out / CHECKPOINT, fresh(seed_keys(config, phase_i)))
        update_in_phase, total_updates, total_steps = meta["update_in_phase"], meta["total_updates"], meta["total_steps"]
        lines = metrics_path.read_text().splitlines()[:total_updates] if metrics_path.exists() else []
        metrics_path.write_text("".join(line + "\n" for line in lines))  # drop rows past the checkpoint
        log(f"resuming {out} at phase {phase_i + 1}, update {total_updates}, {total_steps:,} env steps")
    elif metrics_path.exists():
        metrics_path.unlink()

    stages = ((distill_phase(config),) if config.distill_steps else ()) + config.phases
    total_planned = sum(updates_in(config, p) * config.steps_per_update for p in stages)
    log(f"jaxclass.train: {config.network} policy, {config.num_seeds} seed(s), {total_planned:,} env steps "
        f"in {len(config.phases)} phase(s){f' after distilling {config.teacher!r}' if config.distill_steps else ''}, "
        f"{config.steps_per_update:,} steps/update; "
        f"JAX {jax.__version__} on {jax.default_backend()} ({jax.local_device_count()} device(s)); run folder {out}")

    def save(ts, phase_i, update_in_phase):
        checkpoint.save(out / CHECKPOINT, ts, {"phase": phase_i, "update_in_phase": update_in_phase,
                                               "total_updates": total_updates, "total_steps": total_steps})

    mesh = data_mesh()
    if config.num_envs % mesh.devices.size:
        raise ValueError(f"PPOConfig.num_envs ({config.num_envs}) must be a multiple of the number of devices "
                         f"({mesh.devices.size}) to shard the environments over them")
    t_start, steps_at_start = None, total_steps  # the rate is counted from the end of the first chunk
    try:
        while phase_i < len(config.phases):
            phase, fresh, init, chunk = _stage(config, phase_i)
            n_updates = updates_in(config, phase)
            if ts is None:
                ts = fresh(seed_keys(config, phase_i))
            elif update_in_phase == 0 and phase_i == 0 and config.distill_steps:  # distilled: PPO's own optimiser
                ts = fresh(seed_keys(config, phase_i), ts.params)
            elif update_in_phase == 0:  # new phase: keep the learner, start new episodes
                ts = init(seed_keys(config, phase_i), ts.params, ts.opt_state, ts.kl_coef, ts.update,
                          jnp.zeros_like(ts.env_steps))
            if mesh.devices.size > 1:
                ts = shard_train_state(ts, mesh)
            while update_in_phase < n_updates:
                t0 = time.perf_counter()
                new_ts, metrics = chunk(ts)
                rows = _host_metrics(metrics)  # blocks until the chunk is done
                dt = time.perf_counter() - t0
                if not all(r["loss"] is not None and math.isfinite(r["loss"]) for r in rows):
                    raise NonFiniteLoss(f"non-finite loss at update {total_updates + 1}-{total_updates + len(rows)}")
                take = min(len(rows), n_updates - update_in_phase)  # the last chunk may overshoot the phase
                ts = new_ts
                with open(metrics_path, "a") as f:
                    for r in rows[:take]:
                        total_updates += 1
                        total_steps += config.steps_per_update
                        r.update(update=total_updates, phase=phase_i + 1, total_env_steps=total_steps,  # 0: distillation
                                 steps_per_s=len(rows) * config.steps_per_update * config.num_seeds / dt)
                        f.write(json.dumps(r) + "\n")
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
                    f"classified {_fmt(None if last.get('classified_fraction') is None else 100 * last['classified_fraction'], '5.1f')}%  "
                    f"{loss}  ETA {time.strftime('%H:%M:%S', time.gmtime(eta))}", flush=True)
                if on_chunk is not None:
                    on_chunk(ts, phase_i, total_steps)
            phase_i += 1
            update_in_phase = 0
    except KeyboardInterrupt:
        if ts is not None:
            save(ts, phase_i, update_in_phase)
        log(f"\ninterrupted: checkpoint of update {total_updates} kept in {out / CHECKPOINT}; "
            f"continue with --resume {out}")
        raise
    save_policy(out / POLICY, config.network, EnvParams().obs_dim, ts.params)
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
            edge += updates_in(config, p) * config.steps_per_update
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
    ap = make_parser()
    args = ap.parse_args(argv)
    if args.resume is not None:
        if not (args.resume / "config.json").exists():
            ap.error(f"--resume {args.resume}: no config.json there (not a run folder)")
        try:
            config = PPOConfig.from_dict(json.loads((args.resume / "config.json").read_text()))
        except (ValueError, TypeError, json.JSONDecodeError) as err:
            ap.error(f"--resume {args.resume}: {err}")
        out, resume = args.resume, True
        try:
            checkpoint.read_meta(out / CHECKPOINT)
        except checkpoint.ArtifactError as err:
            ap.error(f"--resume: {err}")
    else:
        config = config_from_args(args, ap)
        out = args.out or Path("runs") / f"{args.preset}-{time.strftime('%Y%m%d-%H%M%S')}"
        resume = False
    devices = jax.device_count()
    if config.num_envs % devices:
        ap.error(f"PPOConfig.num_envs ({config.num_envs}) must be a multiple of the number of devices ({devices})")
    try:
        run(config, out, resume)
    except checkpoint.ArtifactError as err:  # a checkpoint of another configuration
        print(f"error: --resume: {err}", file=sys.stderr)
        return 2
    except NonFiniteLoss as err:
        print(f"error: {err}; stopped, the last good checkpoint is kept in {out / CHECKPOINT}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
