"""The PPO loss: clipped surrogate + adaptive KL penalty + clipped value loss - entropy bonus."""

from __future__ import annotations

import chex
import jax.numpy as jnp

from jaxclass.ppo import distribution as dist
from jaxclass.ppo.batch_apply import batch_apply
from jaxclass.ppo.sharding import pmean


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
    logp = dist.log_prob(batch.action, mean, log_std)
    ratio = jnp.exp(logp - batch.log_prob)
    if axis_name is None:
        adv = (batch.advantage - jnp.mean(batch.advantage)) / (jnp.std(batch.advantage) + 1e-8)
    else:  # equal shares: the global mean and variance are means of the per-device moments
        m1, m2 = pmean((jnp.mean(batch.advantage), jnp.mean(jnp.square(batch.advantage))), axis_name)
        adv = (batch.advantage - m1) / (jnp.sqrt(jnp.maximum(m2 - m1 * m1, 0.0)) + 1e-8)
    surrogate = jnp.minimum(ratio * adv, jnp.clip(ratio, 1.0 - clip_eps, 1.0 + clip_eps) * adv)
    pg_loss = -jnp.mean(surrogate)
    kl = jnp.mean(dist.kl(batch.old_mean, batch.old_log_std, mean, log_std))
    vf_loss = jnp.mean(jnp.minimum(jnp.square(value - batch.target), vf_clip))
    entropy = jnp.mean(dist.entropy(log_std))
    total = pg_loss + kl_coef * kl + vf_coef * vf_loss - ent_coef * entropy
    clip_frac = jnp.mean((jnp.abs(ratio - 1.0) > clip_eps).astype(jnp.float32))
    return total, {"loss": total, "pg_loss": pg_loss, "vf_loss": vf_loss, "kl": kl, "entropy": entropy,
                   "clip_frac": clip_frac}
