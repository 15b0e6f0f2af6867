"""Viewpoint action and the first-order drone model (paper §IV-B.1, §V-B).

The action a in [-1, 1]^3 is a viewpoint displacement in the drone's body frame (x forward,
y left): (dx, dy) = a[:2] * v_max * dt metres and dyaw = a[2] * yaw_rate_max * dt radians. The
first-order drone reaches that viewpoint within the step.
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.params import EnvParams


def sanitize_action(action: jnp.ndarray) -> jnp.ndarray:
    """Clip to [-1, 1]^3; NaN or infinite components become 0 ("stay")."""
    action = jnp.asarray(action, dtype=jnp.float32)
    return jnp.where(jnp.isfinite(action), jnp.clip(action, -1.0, 1.0), 0.0)


def wrap_angle(angle: jnp.ndarray) -> jnp.ndarray:
    """Wrap to [-pi, pi) (rad)."""
    return (angle + jnp.pi) % (2.0 * jnp.pi) - jnp.pi


def rotate(vec: jnp.ndarray, angle: jnp.ndarray) -> jnp.ndarray:
    """Rotate 2-D vectors (last axis) counter-clockwise by `angle` (rad)."""
    c, s = jnp.cos(angle), jnp.sin(angle)
    x, y = vec[..., 0], vec[..., 1]
    return jnp.stack([c * x - s * y, s * x + c * y], axis=-1)


def viewpoint_displacement(action: jnp.ndarray, params: EnvParams) -> tuple[jnp.ndarray, jnp.ndarray]:
    """Body-frame displacement (dx, dy) in m and yaw change in rad of a sanitised action."""
    return action[:2] * params.max_step_m, action[2] * params.max_dyaw


def move_drone(
    pos: jnp.ndarray, yaw: jnp.ndarray, action: jnp.ndarray, params: EnvParams
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """First-order model: jump to the recommended viewpoint, kept inside the arena.

    `pos` (2,) m and `yaw` () rad in the world frame; returns new position, new yaw and the world-
    frame velocity over the step (m/s).
    """
    d_body, dyaw = viewpoint_displacement(action, params)
    new_pos = jnp.clip(pos + rotate(d_body, yaw), 0.0, params.arena_size)
    new_yaw = wrap_angle(yaw + dyaw)
    return new_pos, new_yaw, (new_pos - pos) / params.dt
