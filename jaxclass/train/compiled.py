"""Each stage compiled: jitted, vmapped over the training seeds, split over every device
(`shard_map` on the data mesh when there are several, `jaxclass.ppo.sharding`), cached so that a
resumed or repeated run in the same process reuses the compilations.

A PPO phase compiles to `(fresh, init, chunk)`: `fresh(keys, params=None)` starts a learner (or a
new optimiser on `params`), `init(keys, params, opt_state, kl_coef, update, env_steps)` starts new
episodes for a kept learner, `chunk(state) -> (state, metrics)` runs `updates_per_chunk` updates.
Distillation compiles to `(fresh, chunk)`.
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import numpy as np
from jax.sharding import PartitionSpec as P

from jaxclass import nets
from jaxclass.policies import as_stateful
from jaxclass.train.teacher import teacher_policy
from jaxclass.ppo import DistillConfig, Phase, make_trainer
from jaxclass.ppo.distill import AveragedDistillState, DistillState, make_distiller
from jaxclass.ppo.sharding import DATA, data_mesh, shard_stage, state_specs
from jaxclass.ppo.trainer import TrainState
from jaxclass.sim import EnvParams, reset, step_batch
from jaxclass.sim.team import learner_reset, learner_step
from jaxclass.train.stages import Stage, distill_phase
from jaxclass.train.warm_start import warm_started
from jaxclass.train.config import TrainConfig


def env_params_for(config: TrainConfig, phase: Phase) -> EnvParams:
    """The environment that `config` trains on in `phase` (`TrainConfig.env_for`)."""
    return config.env_for(phase)


def build(config: TrainConfig, phase: Phase):
    """`(fresh, init, chunk)` of one PPO phase (see the module's docstring)."""
    # the PPO phases do not depend on the distillation settings: one compilation with or without them
    return _build(config.replace(distill=DistillConfig()), phase, step_batch, jax.device_count())


def build_distill(config: TrainConfig):
    """`(fresh, chunk)` of the distillation stage."""
    return _build_distill(config, step_batch, jax.device_count())


def build_stage(config: TrainConfig, stage: Stage):
    """`(fresh, init, chunk)` of any stage (`init` is None for distillation)."""
    if stage.is_distill:
        fresh, chunk = build_distill(config)
        return fresh, None, chunk
    return build(config, stage.phase)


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
    net = nets.make(config.network.name, config.network.config)  # the Network: the learner uses its batched form
    net_init = warm_started(net.init, config.network.config)  # expert iteration: DAgger from a shipped policy
    env_params = env_params_for(config, distill_phase(config))
    teacher = teacher_policy(config.distill.teacher, config.distill.teacher_settings)
    teacher_init, teacher_act = as_stateful(teacher)
    teacher_for = None
    if config.distill.teacher_prior == "student":  # the search around the student as it is at each update
        teacher_for = lambda student: as_stateful(dataclasses.replace(teacher, apply=net.apply, net_params=student))
    teacher_weight = None if config.distill.label_weight == "uniform" else type(teacher).gain  # "search_gain"
    d = make_distiller(config.ppo, config.distill, env_params, reset, env_step_batch, net, net_init, env_params.obs_dim,
                       teacher_init, teacher_act, axis_name=DATA if num_devices > 1 else None, num_shards=num_devices,
                       teacher_for=teacher_for, teacher_weight=teacher_weight)
    state_cls = AveragedDistillState if config.distill.weight_average > 0 else DistillState
    f = _over_devices(num_devices, state_cls, {
        "fresh": (over_seeds(lambda k: d.init(k), config.run.num_seeds), (P(),), "state")})
    return _host_args(f["fresh"]), _chunks(d.update_chunk, config, num_devices, state_cls)


@functools.lru_cache(maxsize=16)
def _build(config: TrainConfig, phase: Phase, env_step_batch, num_devices: int):
    net = nets.make(config.network.name, config.network.config)  # the Network: the learner uses its batched form
    env_params = env_params_for(config, phase)
    env_reset = reset
    if nets.takes_team(config.network.name):  # a team of drones: the joint action, the team's observation
        env_reset, env_step_batch = learner_reset, jax.vmap(learner_step, in_axes=(0, 0, 0, None))
    net_init = warm_started(net.init, config.network.config)
    tr = make_trainer(config.ppo, env_params, env_reset, net, net_init, env_params.obs_dim, step_batch=env_step_batch,
                      axis_name=DATA if num_devices > 1 else None, num_shards=num_devices)
    s = config.run.num_seeds
    f = _over_devices(num_devices, TrainState, {
        "fresh": (over_seeds(lambda k: tr.init(k), s), (P(),), "state"),  # a new learner
        "fresh_on": (over_seeds(lambda k, params: tr.init(k, params), s), (P(), P()), "state"),  # new optimiser on params
        "init": (over_seeds(tr.init, s), (P(),) * 6, "state")})  # kept learner, new episodes
    fresh, fresh_on = _host_args(f["fresh"]), _host_args(f["fresh_on"])
    return (lambda keys, params=None: fresh(keys) if params is None else fresh_on(keys, params)), \
        _host_args(f["init"]), _chunks(tr.update_chunk, config, num_devices, TrainState)


def _chunks(update_chunk, config: TrainConfig, num_devices: int, state_cls):
    """`chunk(state, updates=None)`: `updates` updates (default `updates_per_chunk`) in one compiled
    scan, each length compiled once (the stage builders are cached, so the compilations are kept)."""
    @functools.lru_cache(maxsize=None)
    def of_length(n: int):
        fn = over_seeds(functools.partial(update_chunk, length=n), config.run.num_seeds)
        return _over_devices(num_devices, state_cls, {"chunk": (fn, ("state",), ("state", P()))})["chunk"]

    def chunk(state, updates: int | None = None):
        n = config.ppo.updates_per_chunk if updates is None else updates
        if not isinstance(n, int) or n < 1:
            raise ValueError(f"chunk: updates must be an int >= 1, got {updates!r}")
        return of_length(n)(state)

    return chunk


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
