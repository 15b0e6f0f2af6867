"""Non-learned baseline policies (paper §VI-A), jittable and vmappable per episode.

Both read the privileged state (true target poses), as the paper's handcrafted baseline does.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.sim.drone import rotate, wrap_angle
from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState, Observation


def random_policy(key: jax.Array, obs: Observation, state: EnvState, params: EnvParams) -> jax.Array:
    """Uniform action in [-1, 1]^3."""
    return jax.random.uniform(key, (3,), minval=-1.0, maxval=1.0)


def handcrafted(
    key: jax.Array, obs: Observation, state: EnvState, params: EnvParams, distance: float = 2.0
) -> jax.Array:
    """Fly to the viewpoint `distance` m in front of the nearest unclassified target, camera on it.

    With no unclassified target left the drone stays. `key` and `obs` are unused (the signature
    is the common one of all policies).
    """
    todo = state.active & ~state.classified
    rel = state.target_pos - state.drone_pos
    dist2 = jnp.where(todo, jnp.sum(rel * rel, axis=-1), jnp.inf)
    j = jnp.argmin(dist2)
    facing = jnp.stack([jnp.cos(state.target_heading[j]), jnp.sin(state.target_heading[j])])
    viewpoint = state.target_pos[j] + distance * facing
    d_world = viewpoint - state.drone_pos
    d_body = rotate(d_world, -state.drone_yaw)
    # look at the target from where the drone will be after this step
    step_body = jnp.clip(d_body / params.max_step_m, -1.0, 1.0)
    new_pos = state.drone_pos + rotate(step_body * params.max_step_m, state.drone_yaw)
    to_target = state.target_pos[j] - new_pos
    dyaw = wrap_angle(jnp.arctan2(to_target[1], to_target[0]) - state.drone_yaw)
    action = jnp.concatenate([step_body, jnp.clip(dyaw / params.max_dyaw, -1.0, 1.0)[None]])
    return jnp.where(jnp.any(todo), action, 0.0)
