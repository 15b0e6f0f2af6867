"""The optimiser of every stage, and the minibatch stage that steps it.

`clipped_adam(lr, max_grad_norm)`: global-norm clipping, then Adam (eps 1e-5), for PPO
(`make_optimizer`, with its learning-rate schedule) and for distillation (a constant
`distill_learning_rate`). One builder, so the two stages' optimiser states have one layout.
"""

from __future__ import annotations

from typing import Callable

import jax
import jax.numpy as jnp
import optax

from jaxclass.ppo.sharding import pmean_flat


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
    nb, mb = config.num_minibatches, config.minibatch_size // num_shards
    num_samples = config.steps_per_update // num_shards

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
