"""The training loop: every stage of the run in order, a chunk of updates at a time, each chunk's
metrics appended to metrics.jsonl and its state checkpointed atomically (and on SIGTERM or Ctrl-C,
at the update boundary the run has reached), so that `--resume` continues exactly where the last
checkpoint left off. A folder that holds a run is never trained over (`jaxclass.train.run_folder`)."""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import time
from pathlib import Path

import jax
import jax.numpy as jnp

from jaxclass import files
from jaxclass.compat import ADDED_FIELDS
from jaxclass.policies import save_policy
from jaxclass.ppo import checkpoint
from jaxclass.ppo.distill import AveragedDistillState, distilled_params
from jaxclass.ppo.sharding import data_mesh, place, state_specs, to_host
from jaxclass.train import compiled, report
from jaxclass.train.run_folder import RunFolderError, holds_run
from jaxclass.train.stop_signals import StopSignals
from jaxclass.train.stages import stage_at, stage_keys, stages_of
from jaxclass.train.config import PHASE_FIELDS, TrainConfig, as_train_config

CHECKPOINT = "checkpoint.npz"
POLICY = files.POLICY_FILE  # the final policy in the run folder
METRICS = "metrics.jsonl"  # one row per update
LIVE_STUDENT = "live_student"  # folder of the student's own weights after a weight-averaged distillation


class NonFiniteLoss(RuntimeError):
    """A chunk produced a non-finite loss: the run stops, the last good checkpoint is kept."""


@dataclasses.dataclass
class Progress:
    """Where the run stands: the latest learner state (what Ctrl-C checkpoints) and the host-side
    counters saved in every checkpoint's metadata: the stage's position in `stages_of(config)`,
    updates done in it, updates and env steps done in all."""
    state: object = None
    state_pos: int = -1  # the stage `state` belongs to (behind `pos` while the next stage compiles)
    pos: int = 0
    update_in_stage: int = 0
    total_updates: int = 0
    total_steps: int = 0
    episodes: dict = dataclasses.field(default_factory=dict)  # the latest finished episodes' figures (progress line)


class _Rate:
    """Env steps/s, counted from the end of this call's first chunk (which includes compiling), and
    the time left to the run's planned steps (`planned_steps`, counted once)."""

    def __init__(self, num_seeds: int, planned: int):
        self.num_seeds, self.planned, self.t_start, self.steps_at_start = num_seeds, planned, None, 0

    def eta(self, total_steps: int, steps_per_s: float) -> float:
        """Seconds left at `steps_per_s` (all seeds together)."""
        return (self.planned - total_steps) * self.num_seeds / max(steps_per_s, 1e-9)

    def after_chunk(self, steps_in_chunk: int, chunk_s: float, total_steps: int) -> float:
        if self.t_start is None:
            self.t_start, self.steps_at_start = time.perf_counter(), total_steps
            return steps_in_chunk * self.num_seeds / chunk_s
        return (total_steps - self.steps_at_start) * self.num_seeds / (time.perf_counter() - self.t_start)


def run(config: TrainConfig, out: Path, resume: bool = False, log=print, on_chunk=None,
        stop_after: int | None = None) -> dict:
    """Train `config` into run folder `out` (or continue it). `on_chunk(state, phase_index,
    total_steps)` is called after every chunk (phase_index -1 during distillation). With
    `stop_after`, stop (checkpointed, resumable) once this call has done that many updates.

    Uses every device `jax.devices()` lists (all processes' after `jax.distributed.initialize`):
    the environments are split over them (`jaxclass.ppo.sharding`). With several processes every
    process calls `run` with the same arguments; only process 0 logs and writes the run folder.

    SIGTERM and SIGINT (in the main thread) stop it at an update boundary: the state is checkpointed
    and `jaxclass.train.stop_signals.Preempted` (a KeyboardInterrupt) raised. A new run refuses a
    folder that holds one (RunFolderError)."""
    config = as_train_config(config)
    main_process = jax.process_index() == 0
    if not main_process:
        log = lambda *a, **k: None
    if main_process and not resume and holds_run(out):
        raise RunFolderError(f"{out} holds a run already: continue it with resume=True or choose another folder")
    with StopSignals() as signals:
        return _run(config, out, resume, log, on_chunk, stop_after, main_process, signals)


def _run(config, out: Path, resume: bool, log, on_chunk, stop_after, main_process: bool, signals) -> dict:
    plan = stages_of(config)
    if resume:  # the checkpoint read (and checked) before anything in the folder is written
        prog = _resumed(config, out, plan, main_process, log)
    else:
        prog = Progress()
        if main_process:
            out.mkdir(parents=True, exist_ok=True)
            (out / METRICS).unlink(missing_ok=True)
    if main_process:
        files.write_text(out / "config.json", json.dumps(config.to_dict(), indent=2))
    rate = _Rate(config.run.num_seeds, planned_steps(config, plan))
    _log_start(config, out, plan, rate.planned, log)
    save = functools.partial(_save, out, main_process)
    critical = signals.critical
    stop_at = None if stop_after is None else prog.total_updates + stop_after
    try:
        while prog.pos < len(plan):
            prog.state, prog.state_pos = _enter_stage(config, plan, prog), prog.pos
            stopped = _train_stage(config, plan[prog.pos], prog, out, main_process, log, save, rate, on_chunk, stop_at,
                                   critical)
            if stopped:
                log(f"stopped after {prog.total_updates - stop_at + stop_after} updates (--stop-after); "
                    f"checkpoint in {out / CHECKPOINT}; continue with --resume {out}")
                return {"stopped": True, "total_updates": prog.total_updates}
            if isinstance(prog.state, AveragedDistillState):
                _save_live_student(config, out, prog.state, main_process, log)
            prog.pos, prog.update_in_stage = prog.pos + 1, 0
    except KeyboardInterrupt:
        # the state of the stage under way; between stages (or with several processes) the last
        # chunk's checkpoint stands
        if prog.state is not None and prog.state_pos == prog.pos and jax.process_count() == 1:
            with critical():
                save(prog.state, plan[prog.pos], prog)
        log(f"\ninterrupted: checkpoint of update {prog.total_updates} kept in {out / CHECKPOINT}; "
            f"continue with --resume {out}")
        raise
    return _finish(config, out, prog.state, main_process, log)


def _resumed(config, out: Path, plan, main_process: bool, log):
    """The progress (and state) checkpointed in `out`; metrics.jsonl cut back to it."""
    pos = plan.index(stage_at(config, checkpoint.read_meta(out / CHECKPOINT)["phase"]))
    prog = Progress(pos=pos, state_pos=pos)
    fresh, _, _ = compiled.build_stage(config, plan[prog.pos])
    template = jax.eval_shape(fresh, stage_keys(config, plan[prog.pos]))
    prog.state, meta = checkpoint.load(out / CHECKPOINT, template, added=ADDED_FIELDS)
    if jax.device_count() > 1:
        prog.state = place(prog.state, data_mesh(), state_specs(type(template)))
    prog.update_in_stage, prog.total_updates, prog.total_steps = \
        meta["update_in_phase"], meta["total_updates"], meta["total_steps"]
    if main_process:
        path = out / METRICS
        lines = path.read_text().splitlines()[:prog.total_updates] if path.exists() else []
        files.write_text(path, "".join(line + "\n" for line in lines))  # drop rows past the checkpoint
    log(f"resuming {out} at {plan[prog.pos].label(len(config.ppo.phases))}, update {prog.total_updates}, "
        f"{prog.total_steps:,} env steps")
    return prog


def planned_steps(config, plan) -> int:
    """Env steps per seed that the stages in `plan` run (each stage rounds up to whole updates)."""
    return sum(config.ppo.updates_in(s.phase) * config.ppo.steps_per_update for s in plan)


def _log_start(config, out: Path, plan, total: int, log) -> None:
    procs = f", {jax.process_count()} processes" if jax.process_count() > 1 else ""
    log(f"jaxclass.train: {config.network.name} policy, {config.run.num_seeds} seed(s), {total:,} env steps "
        f"in {len(config.ppo.phases)} phase(s)"
        f"{f' after distilling {config.distill.teacher!r}' if config.distill.steps else ''}, "
        f"{config.ppo.steps_per_update:,} steps/update; "
        f"JAX {jax.__version__} on {jax.default_backend()} ({jax.device_count()} device(s){procs}); run folder {out}")
    changed = {k: v for k, v in config.env.changed_fields().items() if k not in PHASE_FIELDS + ("randomize_beliefs",)}
    if changed:
        log("environment: " + ", ".join(f"{k}={v!r}" for k, v in changed.items()))


def _save(out: Path, main_process: bool, ts, stage, prog: Progress) -> None:
    """Checkpoint `ts` atomically with the run's progress (a collective with several processes:
    every process calls it, process 0 writes)."""
    host = to_host(ts) if jax.device_count() > 1 else ts
    if main_process:
        checkpoint.save(out / CHECKPOINT, host, {"phase": stage.checkpoint_index, "update_in_phase": prog.update_in_stage,
                                                 "total_updates": prog.total_updates, "total_steps": prog.total_steps,
                                                 "devices": jax.device_count(), "processes": jax.process_count(),
                                                 "backend": jax.default_backend()})


def _enter_stage(config, plan, prog: Progress):
    """The state the current stage starts from: a fresh learner (first stage), PPO's own optimiser on
    the distilled parameters (first phase after distillation), the kept learner with new episodes
    (any later phase), or the state itself (a stage already under way)."""
    stage, ts = plan[prog.pos], prog.state
    fresh, init, _ = compiled.build_stage(config, stage)
    keys = stage_keys(config, stage)
    if ts is None:
        return fresh(keys)
    if prog.update_in_stage:
        return ts
    if prog.pos > 0 and plan[prog.pos - 1].is_distill:
        return fresh(keys, distilled_params(ts))  # the Polyak average, where the distillation kept one
    return init(keys, ts.params, ts.opt_state, ts.kl_coef, ts.update, jnp.zeros_like(ts.env_steps))


def _train_stage(config, stage, prog: Progress, out: Path, main_process: bool, log, save, rate: _Rate,
                 on_chunk, stop_at, critical):
    """Chunks of updates until `stage` is done (or `stop_at` total updates): metrics appended,
    checkpoint saved and progress logged after each, in one `critical()` section (a stop signal waits
    for its end); `prog.state` is the latest state throughout. Returns whether `stop_at` stopped it."""
    _, _, chunk = compiled.build_stage(config, stage)
    n_updates = config.ppo.updates_in(stage.phase)
    while prog.update_in_stage < n_updates:
        t0 = time.perf_counter()
        new_ts, metrics = chunk(prog.state, _chunk_length(config, n_updates - prog.update_in_stage,
                                                          None if stop_at is None else stop_at - prog.total_updates))
        rows = report.host_metrics(to_host(metrics))  # blocks until the chunk is done
        dt = time.perf_counter() - t0
        if not all(r["loss"] is not None and math.isfinite(r["loss"]) for r in rows):
            raise NonFiniteLoss(f"non-finite loss at update {prog.total_updates + 1}-{prog.total_updates + len(rows)}")
        take = min(len(rows), n_updates - prog.update_in_stage)  # last_chunk "whole": rows past the stage dropped
        with critical():  # the state, counters, metrics rows and checkpoint move together
            prog.state = new_ts
            for r in rows[:take]:
                prog.total_updates += 1
                prog.total_steps += config.ppo.steps_per_update
                r.update(update=prog.total_updates, phase=stage.checkpoint_index + 1,  # 0: distillation
                         total_env_steps=prog.total_steps,
                         steps_per_s=len(rows) * config.ppo.steps_per_update * config.run.num_seeds / dt)
            if main_process:
                files.append_text(out / METRICS, "".join(json.dumps(r) + "\n" for r in rows[:take]))
            prog.update_in_stage += take
            save(prog.state, stage, prog)
        steps_per_s = rate.after_chunk(take * config.ppo.steps_per_update, dt, prog.total_steps)
        eta = rate.eta(prog.total_steps, steps_per_s)
        prog.episodes = report.latest_episodes(rows[:take], prog.episodes)
        log(report.progress_line(stage, len(config.ppo.phases), {**rows[take - 1], **prog.episodes}, prog.total_updates,
                                 prog.total_steps, steps_per_s, eta), flush=True)
        if on_chunk is not None and main_process:
            on_chunk(prog.state, stage.checkpoint_index, prog.total_steps)
        if stop_at is not None and prog.total_updates >= stop_at:
            return True
    return False


def _chunk_length(config, left_in_stage: int, left_to_stop: int | None) -> int:
    """Updates in the next chunk: `updates_per_chunk`, or fewer where the stage (or `--stop-after`) ends
    sooner (`last_chunk` "exact"); always `updates_per_chunk` with "whole", as runs before 2026-12-23 did."""
    n = config.ppo.updates_per_chunk
    if config.ppo.last_chunk == "whole":
        return n
    return max(1, min(n, left_in_stage, n if left_to_stop is None else left_to_stop))


def _save_live_student(config, out: Path, ds, main_process: bool, log) -> None:
    """The student's own (not averaged) weights at the end of a weight-averaged distillation, as a policy
    folder (`evaluate --policy OUT/live_student`): the run's twin without the average, for comparison."""
    params = to_host(ds.params)  # every process (a collective with several)
    if not main_process:
        return
    path = out / LIVE_STUDENT / POLICY
    path.parent.mkdir(exist_ok=True)
    save_policy(path, config.network.name, config.env.obs_dim, params, config.network.config,
                config.env.replace(randomize_beliefs=False))
    log(f"distillation done: the PPO phases start from the weights' Polyak average; the live student's own "
        f"weights are in {path.parent}")


def _finish(config, out: Path, ts, main_process: bool, log) -> dict:
    """The final policy, learning curve and summary of a finished run."""
    params = to_host(ts.params)
    if not main_process:
        return {}
    save_policy(out / POLICY, config.network.name, config.env.obs_dim, params, config.network.config,
                config.env.replace(randomize_beliefs=False))
    rows = [json.loads(line) for line in (out / METRICS).read_text().splitlines()]
    report.plot_learning_curve(rows, out / "learning_curve.png", config)
    summary = report.summarise(rows)
    log(summary["text"])
    return summary
