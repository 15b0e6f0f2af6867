"""One PPO update as a pure function, and a chunk of updates as one `lax.scan` (PureJaxRL-style).

The trainer knows neither the environment nor the network: it takes
  - `reset(key, env_params) -> (obs, state)` per episode, and `step_batch(keys, state, action,
    env_params) -> (obs, state, reward, terminated, truncated, info)` over a batch (default:
    `jax.vmap` of a per-episode `step`), with `obs.features`, `obs.mask` and `info["final_obs"]`
    (the observation reached before an auto-reset, to bootstrap truncated episodes);
  - `apply(params, features, mask) -> (mean, log_std, value)` for one observation.
Stages, each one scan: rollout (env step, `jaxclass.ppo.collect`, shared with the distiller), GAE
(reverse scan), epochs x minibatches (`jaxclass.ppo.losses`, the optimiser below).

The optimiser of every stage: `clipped_adam(lr, max_grad_norm)`, global-norm clipping then Adam (eps
1e-5), for PPO (`make_optimizer`, with its learning-rate schedule) and for distillation (a constant
`distill_learning_rate`, `make_distill_optimizer`); one builder, so the two stages' optimiser states
have one layout. `minibatch_epochs` is the minibatch stage that steps it.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import chex
import jax
import jax.numpy as jnp
import optax

from jaxclass.ppo.collect import EPISODE_KEYS, bootstrap_gae, collect, episode_means, flatten  # noqa: F401
from jaxclass.ppo.config import PPOConfig
from jaxclass.ppo.losses import Batch, batch_apply, gaussian_log_prob, ppo_loss, sample_action, update_kl_coef
from jaxclass.ppo.sharding import local_key, pmean, pmean_flat

def clipped_adam(learning_rate, max_grad_norm: float) -> optax.GradientTransformation:
    """Global-norm clipping at `max_grad_norm`, then Adam at `learning_rate` (a float or a schedule)."""
    return optax.chain(optax.clip_by_global_norm(max_grad_norm), optax.adam(learning_rate, eps=1e-5))


def learning_rate(config):
    """The PPO learning rate: a float, or a schedule over optimiser steps (minibatches) that goes from
    `learning_rate` to `lr_end_factor * learning_rate` over all PPO phases (`PPOConfig.ppo_updates`
    updates of `num_epochs * num_minibatches` steps each) and stays there. A distillation stage
    before PPO has its own optimiser and does not count."""
    lr0, steps = config.learning_rate, config.ppo_updates * config.num_epochs * config.num_minibatches
    if config.lr_schedule == "linear":
        return optax.linear_schedule(lr0, lr0 * config.lr_end_factor, steps)
    if config.lr_schedule == "cosine":
        return optax.cosine_decay_schedule(lr0, steps, alpha=config.lr_end_factor)
    return lr0


def make_optimizer(config) -> optax.GradientTransformation:
    """PPO's optimiser (a constant learning rate keeps the state of earlier releases, so their
    checkpoints resume)."""
    return clipped_adam(learning_rate(config), config.max_grad_norm)


def make_distill_optimizer(config, distill) -> optax.GradientTransformation:
    """The distillation stage's optimiser: the same, at the constant `distill.learning_rate`."""
    return clipped_adam(distill.learning_rate, config.max_grad_norm)


def minibatch_epochs(key, params, opt_state, batch, loss_fn: Callable, optimizer, config,
                     axis_name: str | None = None, num_shards: int = 1):
    """`config.num_epochs` passes over `batch` (leading axis num_envs * rollout_steps), each in
    `num_minibatches` shuffled minibatches of `minibatch_size`: gradient of `loss_fn(params,
    minibatch) -> (loss, aux)`, optimiser step. Returns ((params, opt_state), aux stacked
    (epochs, minibatches)) with the gradient's global norm added to aux.

    Data-parallel (`axis_name`, `num_shards` devices): `batch` is this device's share, each
    minibatch takes `minibatch_size / num_shards` of it, and the gradient is averaged over the
    devices before the (identical) optimiser step."""
    nb, (_, mb, num_samples) = config.num_minibatches, config.per_device(num_shards)

    def epoch(carry, k):
        idx = jax.random.permutation(k, num_samples)[: nb * mb].reshape(nb, mb)

        def minibatch(carry, i):
            params, opt_state = carry
            b = jax.tree_util.tree_map(lambda x: x[i], batch)
            grads, aux = jax.grad(loss_fn, has_aux=True)(params, b)
            grads = pmean_flat(grads, axis_name)
            updates, opt_state = optimizer.update(grads, opt_state, params)
            aux["grad_norm"] = jnp.sqrt(sum(jnp.sum(jnp.square(g)) for g in jax.tree_util.tree_leaves(grads)))
            return (optax.apply_updates(params, updates), opt_state), aux

        return jax.lax.scan(minibatch, carry, idx)

    return jax.lax.scan(epoch, (params, opt_state), jax.random.split(key, config.num_epochs))


@chex.dataclass
class TrainState:
    params: chex.ArrayTree
    opt_state: chex.ArrayTree
    env_state: chex.ArrayTree
    obs: chex.ArrayTree
    key: chex.Array
    kl_coef: chex.Array  # ()
    update: chex.Array  # () int32, updates done (all phases)
    env_steps: chex.Array  # () int32 environment steps done in this program (the driver counts the total)


@dataclasses.dataclass(frozen=True)
class Trainer:
    """Pure functions of one phase: `init(key, params=None, opt_state=None, ...)`,
    `rollout(state) -> (state, trajectory, advantages, targets, episode sums)`, `update(state) ->
    (state, metrics)` and `update_chunk(state, length=None) -> (state, metrics)`: `length` updates
    (default `updates_per_chunk`), metrics stacked over them."""

    init: Callable
    rollout: Callable
    update: Callable
    update_chunk: Callable


def check_shards(config: PPOConfig, num_shards: int) -> None:
    for name, v in (("num_envs", config.num_envs), ("minibatch_size", config.minibatch_size)):
        if v % num_shards:
            raise ValueError(f"PPOConfig.{name} ({v}) must be a multiple of the number of devices ({num_shards}) "
                             f"to split it over them")


def make_trainer(config: PPOConfig, env_params, reset: Callable, apply: Callable, net_init: Callable,
                 obs_dim: int, step_batch: Callable | None = None, step: Callable | None = None,
                 axis_name: str | None = None, num_shards: int = 1) -> Trainer:
    """With `axis_name` (data parallel over `num_shards` devices, `jaxclass.ppo.sharding`) the
    functions are one device's share, to run under `shard_map`: `num_envs / num_shards`
    environments each, gradients and statistics averaged over the devices."""
    if step_batch is None:
        if step is None:
            raise ValueError("make_trainer needs step_batch or step")
        step_batch = jax.vmap(step, in_axes=(0, 0, 0, None))
    check_shards(config, num_shards)
    n, t_len = config.per_device(num_shards)[0], config.rollout_steps
    optimizer, lr = make_optimizer(config), learning_rate(config)
    v_apply = batch_apply(apply)

    def init(key, params=None, opt_state=None, kl_coef=None, update=0, env_steps=0) -> TrainState:
        k_net, k_env, k_run = jax.random.split(key, 3)
        if params is None:
            params = net_init(k_net, obs_dim)
        if opt_state is None:
            opt_state = optimizer.init(params)
        obs, env_state = jax.vmap(reset, in_axes=(0, None))(jax.random.split(local_key(k_env, axis_name), n),
                                                            env_params)
        return TrainState(params=params, opt_state=opt_state, env_state=env_state, obs=obs, key=k_run,
                          kl_coef=jnp.float32(config.kl_coef_init if kl_coef is None else kl_coef),
                          update=jnp.int32(update), env_steps=jnp.int32(env_steps))

    def act(k_act, obs, env_state, mean, log_std, carry):  # PPO: a sample of the policy's Gaussian
        action = sample_action(k_act[0], mean, log_std)
        return action, dict(action=action, log_prob=gaussian_log_prob(action, mean, log_std), mean=mean,
                            log_std=log_std), carry

    def rollout(ts: TrainState):
        r = collect(ts.params, ts.env_state, ts.obs, ts.key, (), v_apply=v_apply, act=act, num_act_keys=1,
                    step_batch=step_batch, env_params=env_params, n=n, t_len=t_len, config=config, axis_name=axis_name)
        return ts.replace(env_state=r.env_state, obs=r.obs, key=r.key), r.traj, r.advantages, r.targets, r.episode

    def update(ts: TrainState):
        ts, traj, adv, target, episode = rollout(ts)
        flat = lambda x: flatten(x, n, t_len)
        batch = Batch(features=flat(traj["features"]), mask=flat(traj["mask"]), action=flat(traj["action"]),
                      log_prob=flat(traj["log_prob"]), old_mean=flat(traj["mean"]), old_log_std=flat(traj["log_std"]),
                      advantage=flat(adv), target=flat(target))
        key, k_epochs = jax.random.split(ts.key)
        loss = lambda p, b: ppo_loss(p, apply, b, ts.kl_coef, config.clip_eps, config.vf_coef, config.vf_clip,
                                     config.ent_coef, axis_name)
        (params, opt_state), aux = minibatch_epochs(local_key(k_epochs, axis_name), ts.params, ts.opt_state, batch,
                                                    loss, optimizer, config, axis_name, num_shards)
        aux = pmean(aux, axis_name)
        kl_last_epoch = jnp.mean(aux["kl"][-1])  # RLlib: the KL of the last pass over the batch
        metrics = jax.tree_util.tree_map(jnp.mean, aux)
        steps_done = ts.update * config.num_epochs * config.num_minibatches  # the optimiser's step count
        metrics.update(kl_coef=ts.kl_coef, kl_last_epoch=kl_last_epoch,
                       learning_rate=jnp.float32(lr(steps_done) if callable(lr) else lr),
                       **pmean(dict(reward_mean=jnp.mean(traj["reward"]), value_mean=jnp.mean(traj["value"]),
                                    action_std=jnp.mean(jnp.exp(traj["log_std"]))), axis_name))
        metrics.update(episode_means(episode))
        new = ts.replace(params=params, opt_state=opt_state, key=key,
                         kl_coef=update_kl_coef(ts.kl_coef, kl_last_epoch, config.kl_target),
                         update=ts.update + 1, env_steps=ts.env_steps + config.steps_per_update)
        metrics["env_steps"] = new.env_steps
        return new, metrics

    def update_chunk(ts: TrainState, length: int | None = None):
        # `length` updates (default `updates_per_chunk`): a stage's last chunk runs only what the stage has left
        n = config.updates_per_chunk if length is None else length
        return jax.lax.scan(lambda s, _: update(s), ts, None, length=n)

    return Trainer(init=init, rollout=rollout, update=update, update_chunk=update_chunk)
