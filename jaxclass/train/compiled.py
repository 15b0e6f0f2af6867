"""Each stage compiled: jitted, vmapped over the training seeds, split over every device
(`shard_map` on the data mesh when there are several: `jaxclass.ppo.sharding.compile_stage`),
cached so that a resumed or repeated run in the same process reuses the compilations.

A PPO phase compiles to `(fresh, init, chunk)`: `fresh(keys, params=None)` starts a learner (or a
new optimiser on `params`), `init(keys, params, opt_state, kl_coef, update, env_steps)` starts new
episodes for a kept learner, `chunk(state) -> (state, metrics)` runs `updates_per_chunk` updates.
Distillation compiles to `(fresh, chunk)` (`build_stage`: `(fresh, None, chunk)`). The warm start and
the teacher are read once per run (`jaxclass.train.warm_start`, `jaxclass.train.teacher`, both cached).
"""

from __future__ import annotations

import dataclasses
import functools

import jax
from jax.sharding import PartitionSpec as P

from jaxclass import nets
from jaxclass.policies import as_stateful
from jaxclass.train.teacher import teacher_policy
from jaxclass.ppo import DistillConfig, Phase, make_trainer
from jaxclass.ppo.distill import AveragedDistillState, DistillState, make_distiller
from jaxclass.ppo.sharding import DATA, chunked, compile_stage
from jaxclass.ppo.trainer import TrainState
from jaxclass.sim import reset, step_batch
from jaxclass.sim.team import learner_reset, learner_step
from jaxclass.train.stages import Stage, distill_phase
from jaxclass.train.warm_start import warm_started
from jaxclass.train.config import TrainConfig


def build(config: TrainConfig, phase: Phase):
    """`(fresh, init, chunk)` of one PPO phase (see the module's docstring)."""
    # the PPO phases do not depend on the distillation settings: one compilation with or without them
    return _build(config.replace(distill=DistillConfig()), phase, step_batch, jax.device_count())


def build_distill(config: TrainConfig):
    """`(fresh, chunk)` of the distillation stage."""
    fresh, _, chunk = _build_distill(config, step_batch, jax.device_count())
    return fresh, chunk


def build_stage(config: TrainConfig, stage: Stage):
    """`(fresh, init, chunk)` of any stage (`init` is None for distillation)."""
    if stage.is_distill:
        return _build_distill(config, step_batch, jax.device_count())
    return build(config, stage.phase)


@functools.lru_cache(maxsize=4)
def _build_distill(config: TrainConfig, env_step_batch, num_devices: int):
    net = nets.make(config.network.name, config.network.config)  # the Network: the learner uses its batched form
    env_params = config.env_for(distill_phase(config))
    teacher = teacher_policy(config.distill.teacher, config.distill.teacher_settings)
    teacher_init, teacher_act = as_stateful(teacher)
    teacher_for = None
    if config.distill.teacher_prior == "student":  # the search around the student as it is at each update
        teacher_for = lambda student: as_stateful(dataclasses.replace(teacher, apply=net.apply, net_params=student))
    teacher_weight = None if config.distill.label_weight == "uniform" else type(teacher).gain  # "search_gain"
    net_init = warm_started(net.init, config.network.config)  # expert iteration: DAgger from a shipped policy
    d = make_distiller(config.ppo, config.distill, env_params, reset, env_step_batch, net, net_init, env_params.obs_dim,
                       teacher_init, teacher_act, axis_name=DATA if num_devices > 1 else None, num_shards=num_devices,
                       teacher_for=teacher_for, teacher_weight=teacher_weight)
    state_cls = AveragedDistillState if config.distill.weight_average > 0 else DistillState
    s = config.run.num_seeds
    f = compile_stage({"fresh": (lambda k: d.init(k), (P(),), "state")}, s, num_devices, state_cls)
    return f["fresh"], None, chunked(d.update_chunk, config.ppo.updates_per_chunk, s, num_devices, state_cls)


@functools.lru_cache(maxsize=16)
def _build(config: TrainConfig, phase: Phase, env_step_batch, num_devices: int):
    net = nets.make(config.network.name, config.network.config)  # the Network: the learner uses its batched form
    env_params = config.env_for(phase)
    env_reset = reset
    if nets.takes_team(config.network.name):  # a team of drones: the joint action, the team's observation
        env_reset, env_step_batch = learner_reset, jax.vmap(learner_step, in_axes=(0, 0, 0, None))
    net_init = warm_started(net.init, config.network.config)
    tr = make_trainer(config.ppo, env_params, env_reset, net, net_init, env_params.obs_dim, step_batch=env_step_batch,
                      axis_name=DATA if num_devices > 1 else None, num_shards=num_devices)
    s = config.run.num_seeds
    f = compile_stage({"fresh": (lambda k: tr.init(k), (P(),), "state"),  # a new learner
                       "fresh_on": (lambda k, params: tr.init(k, params), (P(), P()), "state"),  # new optimiser on params
                       "init": (tr.init, (P(),) * 6, "state")}, s, num_devices, TrainState)  # kept learner, new episodes
    fresh, fresh_on = f["fresh"], f["fresh_on"]
    return (lambda keys, params=None: fresh(keys) if params is None else fresh_on(keys, params)), \
        f["init"], chunked(tr.update_chunk, config.ppo.updates_per_chunk, s, num_devices, TrainState)
