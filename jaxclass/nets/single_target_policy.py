"""Single-target ablation (paper §VI-A): an MLP on the features of one target.

`apply` picks the target the sequential extension works on, the nearest unclassified real one,
and reads only its features; `apply_one` takes one target's features directly.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.nets.config_checks import check_hidden
from jaxclass.nets.heads import apply_heads, init_heads
from jaxclass.nets.linear import init_linear, linear
from jaxclass.features import CLASSIFIED, REL_POS
from jaxclass.nets.network import Network


@dataclasses.dataclass(frozen=True)
class SingleTargetConfig:
    hidden: tuple[int, ...] = (64, 64)
    log_std_init: float = -0.5
    log_std_min: float = -5.0
    log_std_max: float = 1.0

    def __post_init__(self):
        check_hidden(self)


def nearest_unclassified(features: jnp.ndarray, mask: jnp.ndarray) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Index of the nearest unclassified real target and whether there is one."""
    valid = mask & (features[:, CLASSIFIED] < 0.5)
    dist2 = jnp.where(valid, jnp.sum(features[:, REL_POS] ** 2, axis=-1), jnp.inf)
    return jnp.argmin(dist2), jnp.any(valid)


def make_single_target(config: SingleTargetConfig):
    def init(key: jax.Array, obs_dim: int) -> dict:
        keys = jax.random.split(key, len(config.hidden) + 1)
        dims = (obs_dim,) + tuple(config.hidden)
        return {"mlp": [init_linear(k, a, b, "he_normal") for k, a, b in zip(keys, dims[:-1], dims[1:])],
                "heads": init_heads(keys[-1], dims[-1], config.log_std_init)}

    def apply_one(params: dict, target_features: jnp.ndarray):
        x = target_features
        for layer in params["mlp"]:
            x = jax.nn.relu(linear(layer, x))
        return apply_heads(params["heads"], x, config.log_std_min, config.log_std_max)

    def apply(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        j, any_left = nearest_unclassified(features, mask)
        return apply_one(params, jnp.where(any_left, features[j], 0.0))

    return Network(init, apply, apply_one=apply_one)
