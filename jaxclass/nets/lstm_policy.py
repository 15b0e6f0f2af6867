"""LSTM encoder baseline (paper §VI-A, after the crowd-navigation LSTMs it cites).

A linear layer (+ ReLU) encodes each target; the LSTM reads the unclassified real targets ordered
by distance to the drone, farthest first, so the closest is read last and weighs most in the
final hidden state; that state feeds the heads. Classified and padded targets are skipped (the
carry passes through them unchanged), so the order is the only thing a permutation can change.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.features import CLASSIFIED, REL_POS  # columns written by jaxclass.sim.observation
from jaxclass.nets.config_checks import check_dims
from jaxclass.nets.heads import apply_heads, init_heads
from jaxclass.nets.linear import init_linear, linear
from jaxclass.nets.lstm_cell import init_lstm_cell, lstm_cell
from jaxclass.nets.network import Network


@dataclasses.dataclass(frozen=True)
class LSTMConfig:
    enc_dim: int = 64
    hidden_dim: int = 64
    log_std_init: float = -0.5
    log_std_min: float = -5.0
    log_std_max: float = 1.0

    def __post_init__(self):
        check_dims(self, "enc_dim", "hidden_dim")


def reading_order(features: jnp.ndarray, mask: jnp.ndarray) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Indices of the targets in reading order and whether each is read (unclassified, real)."""
    valid = mask & (features[:, CLASSIFIED] < 0.5)
    dist2 = jnp.sum(features[:, REL_POS] ** 2, axis=-1)
    order = jnp.argsort(jnp.where(valid, -dist2, jnp.inf))  # farthest first; skipped ones last
    return order, valid[order]


def read_sequence(params: dict, config: LSTMConfig, x: jnp.ndarray, read: jnp.ndarray) -> jnp.ndarray:
    """Final hidden state (hidden_dim,) after reading the encoded rows x (M, enc_dim) in order,
    skipping rows where `read` is False."""

    def body(carry, inp):
        x_j, read_j = inp
        new = lstm_cell(params["lstm"], carry, x_j)
        return jax.tree_util.tree_map(lambda n, o: jnp.where(read_j, n, o), new, carry), None

    zeros = jnp.zeros((config.hidden_dim,), jnp.float32)
    (h, _), _ = jax.lax.scan(body, (zeros, zeros), (x, read))
    return h


def make_lstm(config: LSTMConfig):
    def init(key: jax.Array, obs_dim: int) -> dict:
        k1, k2, k3 = jax.random.split(key, 3)
        return {"enc": init_linear(k1, obs_dim, config.enc_dim, "he_normal"),
                "lstm": init_lstm_cell(k2, config.enc_dim, config.hidden_dim),
                "heads": init_heads(k3, config.hidden_dim, config.log_std_init)}

    def apply(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        order, read = reading_order(features, mask)
        x = jax.nn.relu(linear(params["enc"], features[order]))
        h = read_sequence(params, config, x, read)
        return apply_heads(params["heads"], h, config.log_std_min, config.log_std_max)

    return Network(init, apply)
