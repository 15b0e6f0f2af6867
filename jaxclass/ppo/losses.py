"""What the learner differentiates, in one place: the network over a batch (`batch_apply`), the
diagonal Gaussian over the action (log-probability, entropy, KL), generalised advantage estimation
(Schulman et al. 2016, one reverse `lax.scan`), the PPO loss (clipped surrogate + adaptive KL penalty +
clipped value loss - entropy bonus) and RLlib's adaptive KL coefficient.

A network's `apply` takes one observation. A `jaxclass.nets.Network` may also carry
`apply_batched(params, features (B, M, d), mask (B, M))` computing the same thing for a batch in one
function (the attention policy does, with a hand-written backward pass: `jaxclass/nets/attention_batched.py`);
the learner uses that where it exists and `jax.vmap` of `apply` otherwise (any plain function included).
"""

from __future__ import annotations

import math
from typing import Callable

import chex
import jax
import jax.numpy as jnp

from jaxclass.nets.network import Network
from jaxclass.ppo.sharding import pmean

_LOG_2PI = math.log(2.0 * math.pi)


def batch_apply(apply: Callable) -> Callable:
    """(params, features (B, M, d), mask (B, M)) -> (mean (B, 3), log_std (B, 3), value (B,))."""
    if isinstance(apply, Network) and apply.apply_batched is not None:
        return apply.apply_batched
    return jax.vmap(apply, in_axes=(None, 0, 0))


# --- the diagonal Gaussian policy distribution --------------------------------------------------

def sample_action(key: jax.Array, mean: jnp.ndarray, log_std: jnp.ndarray) -> jnp.ndarray:
    return mean + jnp.exp(log_std) * jax.random.normal(key, mean.shape)


def gaussian_log_prob(x: jnp.ndarray, mean: jnp.ndarray, log_std: jnp.ndarray) -> jnp.ndarray:
    """Sum over the last axis of log N(x; mean, exp(log_std)^2)."""
    z = (x - mean) * jnp.exp(-log_std)
    return jnp.sum(-0.5 * z * z - log_std - 0.5 * _LOG_2PI, axis=-1)


def gaussian_entropy(log_std: jnp.ndarray) -> jnp.ndarray:
    return jnp.sum(log_std + 0.5 * (1.0 + _LOG_2PI), axis=-1)


def gaussian_kl(mean_p, log_std_p, mean_q, log_std_q) -> jnp.ndarray:
    """KL(p || q) of two diagonal Gaussians, summed over the last axis."""
    var_p, var_q = jnp.exp(2 * log_std_p), jnp.exp(2 * log_std_q)
    return jnp.sum(log_std_q - log_std_p + (var_p + (mean_p - mean_q) ** 2) / (2 * var_q) - 0.5, axis=-1)


# --- advantages ----------------------------------------------------------------------------------

def gae(rewards, values, next_values, terminated, truncated, gamma: float, lam: float):
    """Advantages and value targets, each shaped like `rewards` (T, ...), time first.

    `next_values[t]` is V of the state reached at step t, *before* any auto-reset (for a truncated
    step: V of its final observation). Termination cuts the bootstrap (no value after the end);
    truncation (time limit) bootstraps from next_values; both stop the advantage recursion.
        delta_t = r_t + gamma (1 - term_t) V'_t - V_t
        A_t     = delta_t + gamma lam (1 - done_t) A_{t+1}
    """
    not_term = 1.0 - terminated.astype(rewards.dtype)
    not_done = 1.0 - (terminated | truncated).astype(rewards.dtype)
    deltas = rewards + gamma * not_term * next_values - values

    def body(next_adv, inp):
        delta, nd = inp
        adv = delta + gamma * lam * nd * next_adv
        return adv, adv

    _, adv = jax.lax.scan(body, jnp.zeros_like(rewards[0]), (deltas, not_done), reverse=True)
    return adv, adv + values


# --- the loss and its KL coefficient ---------------------------------------------------------------

@chex.dataclass
class Batch:
    """One minibatch of transitions (leading axis B)."""

    features: chex.Array  # (B, M, d)
    mask: chex.Array  # (B, M)
    action: chex.Array  # (B, 3) the Gaussian sample, before clipping to the action box
    log_prob: chex.Array  # (B,) its log-probability under the behaviour policy
    old_mean: chex.Array  # (B, 3)
    old_log_std: chex.Array  # (B, 3)
    advantage: chex.Array  # (B,)
    target: chex.Array  # (B,) value target (advantage + old value)


def ppo_loss(params, apply, batch: Batch, kl_coef, clip_eps: float, vf_coef: float, vf_clip: float,
             ent_coef: float, axis_name: str | None = None):
    """Total loss and its terms. `apply(params, features, mask) -> (mean, log_std, value)`.

    Advantages are standardised over the minibatch (over all devices' shares of it when data
    parallel along `axis_name`). The value loss is RLlib's: the squared error
    clamped at `vf_clip` (a bound on each sample's loss, not on the value change).
    """
    mean, log_std, value = batch_apply(apply)(params, batch.features, batch.mask)
    logp = gaussian_log_prob(batch.action, mean, log_std)
    ratio = jnp.exp(logp - batch.log_prob)
    if axis_name is None:
        adv = (batch.advantage - jnp.mean(batch.advantage)) / (jnp.std(batch.advantage) + 1e-8)
    else:  # equal shares: the global mean and variance are means of the per-device moments
        m1, m2 = pmean((jnp.mean(batch.advantage), jnp.mean(jnp.square(batch.advantage))), axis_name)
        adv = (batch.advantage - m1) / (jnp.sqrt(jnp.maximum(m2 - m1 * m1, 0.0)) + 1e-8)
    surrogate = jnp.minimum(ratio * adv, jnp.clip(ratio, 1.0 - clip_eps, 1.0 + clip_eps) * adv)
    pg_loss = -jnp.mean(surrogate)
    kl = jnp.mean(gaussian_kl(batch.old_mean, batch.old_log_std, mean, log_std))
    vf_loss = jnp.mean(jnp.minimum(jnp.square(value - batch.target), vf_clip))
    entropy = jnp.mean(gaussian_entropy(log_std))
    total = pg_loss + kl_coef * kl + vf_coef * vf_loss - ent_coef * entropy
    clip_frac = jnp.mean((jnp.abs(ratio - 1.0) > clip_eps).astype(jnp.float32))
    return total, {"loss": total, "pg_loss": pg_loss, "vf_loss": vf_loss, "kl": kl, "entropy": entropy,
                   "clip_frac": clip_frac}


def update_kl_coef(coef, kl, target: float):
    """x1.5 when kl > 2 target, x0.5 when kl < target / 2, unchanged otherwise."""
    return jnp.where(kl > 2.0 * target, coef * 1.5, jnp.where(kl < 0.5 * target, coef * 0.5, coef))
