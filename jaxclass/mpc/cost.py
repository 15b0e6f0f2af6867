"""Cost of one input sequence (paper eq. 6 plus the documented tracking terms).

    J = sum_k [ w_u ||u_k / u_max||^2 + w_track ||e_k||^2 ] + w_g ||e_N|| / max(||e_0||, floor) + w_vel ||v_N||^2
with e = (p - p_goal, wrap(yaw - yaw_goal)) in m and rad, floor = `MPCParams.terminal_floor`.
Norms are smoothed (sqrt(.. + 1e-6)) so the gradient exists at the goal.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.mpc.dynamics import INTEGRATORS, step
from jaxclass.mpc.params import MPCParams, QuadrotorParams


def wrap(a):
    return (a + jnp.pi) % (2 * jnp.pi) - jnp.pi


def pose_error(x: jnp.ndarray, goal: jnp.ndarray) -> jnp.ndarray:
    """(4,) error of position (m) and wrapped yaw (rad) against goal (x, y, z, yaw)."""
    return jnp.concatenate([x[:3] - goal[:3], wrap(x[8] - goal[3])[None]])


def rollout(x0: jnp.ndarray, us: jnp.ndarray, quad: QuadrotorParams, integrator=step) -> jnp.ndarray:
    """States after each input of `us` (N, 4): (N, 9), integrated with `integrator` (RK4 `step`
    unless given)."""
    def body(x, u):
        x = integrator(x, u, quad)
        return x, x

    return jax.lax.scan(body, x0, us)[1]


def sequence_cost(us: jnp.ndarray, x0: jnp.ndarray, goal: jnp.ndarray, quad: QuadrotorParams, mpc: MPCParams):
    xs = rollout(x0, us, quad, INTEGRATORS[mpc.integrator])  # the prediction model
    u_max = jnp.asarray(quad.u_max)
    e = jax.vmap(pose_error, in_axes=(0, None))(xs, goal)
    e0 = pose_error(x0, goal)
    smooth_norm = lambda v: jnp.sqrt(jnp.sum(v * v) + 1e-6)
    stage = mpc.w_u * jnp.sum(jnp.square(us / u_max)) + mpc.w_track * jnp.sum(jnp.square(e))
    terminal = mpc.w_g * smooth_norm(e[-1]) / jnp.maximum(smooth_norm(e0), mpc.terminal_floor)
    return stage + terminal + mpc.w_vel * jnp.sum(jnp.square(xs[-1, 3:6]))
