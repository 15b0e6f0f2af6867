"""Per-target features in the drone's body frame (paper §IV-B.1: o^j = (y^j, H[b^j], H[p^j], l^j)).

Feature order (EnvParams.obs_dim = 9), body frame x forward, y left:
  0-1  relative position (target - drone) / obs_pos_scale            (m / m)
  2-3  relative velocity (target - drone) / obs_vel_scale            (m/s / m/s)
  4-5  facing direction (cos, sin) of target heading - drone yaw     (unit vector)
  6    normalised entropy of the belief                              ([0, 1])
  7    normalised entropy of the current measurement                 ([0, 1], 1 if unseen)
  8    classified flag                                               (0 or 1)
With EnvParams.features = "arena" (obs_dim 15; jaxclass.features), world frame, arena centre 0,
walls at -1 and 1:
  9-10  target position / (arena_size / 2) - 1
  11-12 drone position / (arena_size / 2) - 1 (the same on every row)
  13-14 (cos, sin) of the drone's yaw
Padded slots are all zeros and have mask False.
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.conflation import normalized_entropy
from jaxclass.sim.drone import rotate
from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState, Observation


def observe(state: EnvState, params: EnvParams) -> Observation:
    """Features (M, obs_dim) and mask (M,) of a state."""
    yaw = state.drone_yaw
    rel_pos = rotate(state.target_pos - state.drone_pos, -yaw) / params.obs_pos_scale
    rel_vel = rotate(state.target_vel - state.drone_vel, -yaw) / params.obs_vel_scale
    rel_heading = state.target_heading - yaw
    columns = [
        rel_pos,
        rel_vel,
        jnp.stack([jnp.cos(rel_heading), jnp.sin(rel_heading)], -1),
        normalized_entropy(state.belief)[:, None],
        normalized_entropy(state.measurement)[:, None],
        state.classified.astype(jnp.float32)[:, None],
    ]
    if params.features == "arena":
        half = 0.5 * params.arena_size
        m = state.target_pos.shape[0]
        columns += [
            state.target_pos / half - 1.0,
            jnp.broadcast_to(state.drone_pos / half - 1.0, (m, 2)),
            jnp.broadcast_to(jnp.stack([jnp.cos(yaw), jnp.sin(yaw)]), (m, 2)),
        ]
    feats = jnp.concatenate(columns, axis=-1)
    feats = jnp.where(state.active[:, None], feats, 0.0).astype(jnp.float32)
    return Observation(features=feats, mask=state.active)
