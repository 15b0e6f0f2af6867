"""Viewpoint action and the first-order drone model (paper §IV-B.1, §V-B).

The action a in [-1, 1]^3 is a viewpoint displacement in the drone's body frame (x forward,
y left): (dx, dy) = a[:2] * v_max * dt metres and dyaw = a[2] * yaw_rate_max * dt radians. The
first-order drone reaches that viewpoint within the step.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.mpc.dynamics import step as quad_step
from jaxclass.mpc.solver import SolverState, mpc_step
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
    pos: jnp.ndarray, yaw: jnp.ndarray, d_body: jnp.ndarray, dyaw: jnp.ndarray, params: EnvParams
) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """First-order model: jump to the recommended viewpoint, kept inside the arena.

    `pos` (2,) m and `yaw` () rad in the world frame, the viewpoint displacement `d_body` (2,) m
    in the body frame and `dyaw` rad (`viewpoint_displacement`); returns new position, new yaw
    and the world-frame velocity over the step (m/s).
    """
    new_pos = jnp.clip(pos + rotate(d_body, yaw), 0.0, params.arena_size)
    new_yaw = wrap_angle(yaw + dyaw)
    return new_pos, new_yaw, (new_pos - pos) / params.dt


def fly_quadrotor(quad_state: jnp.ndarray, mpc_z: jnp.ndarray, pos: jnp.ndarray, yaw: jnp.ndarray,
                  d_body: jnp.ndarray, dyaw: jnp.ndarray, params: EnvParams):
    """The MPC flies the quadrotor for dt toward the recommended viewpoint (paper §IV-C), given as
    its body-frame displacement `d_body` (2,) m and `dyaw` rad (`viewpoint_displacement`).

    The MPC's goal is where the recommended motion leads over its horizon: the displacement of
    this step extrapolated to the horizon's length (N tau_l / dt times, 4 by default), inside the
    arena, at `drone_altitude`, and yaw + dyaw. Aiming only at this step's viewpoint (0.5 m away
    at most) makes the MPC brake for it every step, and the drone would cruise at a third of
    v_max (docs/mpc.md). `dt / tau_l` MPC steps. Returns new (quad_state, mpc_z, planar
    position, yaw, planar velocity); the planar position is kept inside the arena.
    """
    lookahead = params.mpc.horizon * params.quad.tau_l / params.dt
    target = jnp.clip(pos + lookahead * rotate(d_body, yaw), 0.0, params.arena_size)
    goal = jnp.concatenate([target, jnp.array([params.drone_altitude]), (yaw + dyaw)[None]])
    # unwrap the goal yaw next to the drone's so that the MPC turns the short way
    goal = goal.at[3].set(quad_state[8] + wrap_angle(goal[3] - quad_state[8]))

    def body(carry, _):
        x, z = carry
        u, s = mpc_step(SolverState(z=z), x, goal, params.quad, params.mpc)
        return (quad_step(x, u, params.quad), s.z), None

    (x, z), _ = jax.lax.scan(body, (quad_state, mpc_z), None, length=params.control_steps)
    new_pos = jnp.clip(x[:2], 0.0, params.arena_size)
    x = x.at[:2].set(new_pos).at[8].set(wrap_angle(x[8]))
    return x, z, new_pos, x[8], x[3:5]
