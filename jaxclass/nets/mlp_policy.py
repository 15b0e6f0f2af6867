"""Flat MLP over the whole observation (features flattened, then the mask), like the default
policy of Gymnasium-based learners (SB3's MlpPolicy: 64-64 tanh). Not permutation invariant and
tied to one `max_targets`; it exists for like-for-like speed comparisons (benchmarks/vs_sb3.py).
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.nets.config_checks import check_dims, check_hidden
from jaxclass.nets.heads import apply_heads, init_heads
from jaxclass.nets.linear import init_linear, linear
from jaxclass.nets.network import Network


@dataclasses.dataclass(frozen=True)
class MLPConfig:
    max_targets: int = 12
    hidden: tuple[int, ...] = (64, 64)
    log_std_init: float = -0.5
    log_std_min: float = -5.0
    log_std_max: float = 1.0

    def __post_init__(self):
        check_dims(self, "max_targets", hi=1000)
        check_hidden(self)


def make_mlp(config: MLPConfig):
    def init(key: jax.Array, obs_dim: int) -> dict:
        keys = jax.random.split(key, len(config.hidden) + 1)
        dims = (config.max_targets * (obs_dim + 1),) + tuple(config.hidden)
        return {"mlp": [init_linear(k, a, b, "orthogonal", scale=2 ** 0.5) for k, a, b in zip(keys, dims[:-1], dims[1:])],
                "heads": init_heads(keys[-1], dims[-1], config.log_std_init)}

    def apply(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        if features.shape[0] != config.max_targets:
            raise ValueError(f"mlp network built for max_targets={config.max_targets}, got {features.shape[0]} targets")
        x = jnp.concatenate([features.reshape(-1), mask.astype(features.dtype)])
        for layer in params["mlp"]:
            x = jnp.tanh(linear(layer, x))
        return apply_heads(params["heads"], x, config.log_std_min, config.log_std_max)

    return Network(init, apply)
