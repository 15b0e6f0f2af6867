"""Non-learned baseline policies (paper §VI-A), jittable and vmappable per episode.

Both read the privileged state (true target poses), as the paper's handcrafted baseline does.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.policies.sequential import Sequential
from jaxclass.sim.drone import rotate, wrap_angle
from jaxclass.sim.params import EnvParams
from jaxclass.sim.state import EnvState, Observation


def random_policy(key: jax.Array, obs: Observation, state: EnvState, params: EnvParams) -> jax.Array:
    """Uniform action in [-1, 1]^3."""
    return jax.random.uniform(key, (3,), minval=-1.0, maxval=1.0)


def fly_to_viewpoint(state: EnvState, params: EnvParams, j: jax.Array, distance: float = 2.0) -> jax.Array:
    """Action toward the viewpoint `distance` m in front of target j, camera turned to face it."""
    facing = jnp.stack([jnp.cos(state.target_heading[j]), jnp.sin(state.target_heading[j])])
    viewpoint = state.target_pos[j] + distance * facing
    d_world = viewpoint - state.drone_pos
    d_body = rotate(d_world, -state.drone_yaw)
    # look at the target from where the drone will be after this step
    step_body = jnp.clip(d_body / params.max_step_m, -1.0, 1.0)
    new_pos = state.drone_pos + rotate(step_body * params.max_step_m, state.drone_yaw)
    to_target = state.target_pos[j] - new_pos
    dyaw = wrap_angle(jnp.arctan2(to_target[1], to_target[0]) - state.drone_yaw)
    return jnp.concatenate([step_body, jnp.clip(dyaw / params.max_dyaw, -1.0, 1.0)[None]])


def make_handcrafted(distance: float = 2.0) -> Sequential:
    """The paper's handcrafted baseline: fly to the viewpoint `distance` m in front of a target,
    camera on it, one target at a time in the sequential order (`Sequential`). With no
    unclassified target left the drone stays."""
    if not (isinstance(distance, (int, float)) and 0.0 <= distance <= 50.0):
        raise ValueError(f"handcrafted distance must be in [0, 50] m, got {distance!r}")

    def act(key, obs, state, params, j):
        return fly_to_viewpoint(state, params, j, distance)

    return Sequential(act, f"handcrafted(distance={distance:g})")


handcrafted = make_handcrafted(2.0)
