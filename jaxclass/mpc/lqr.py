"""LQR reference: the model linearised about hover, with the MPC's quadratic stage weights.

Used by the tests and the benchmark to judge the MPC: for small offsets no input saturates and
the MPC should fly close to this controller; `saturated` clips its input to the box.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.mpc.cost import wrap
from jaxclass.mpc.dynamics import STATE_DIM, hover_state, step
from jaxclass.mpc.params import MPCParams, QuadrotorParams


def linearise(quad: QuadrotorParams = QuadrotorParams()):
    """Discrete (A, B) of `step` about hover at the origin, yaw 0 (float64 NumPy)."""
    x0, u0 = hover_state(jnp.zeros(3), 0.0), jnp.zeros(4)
    a = jax.jacfwd(lambda x: step(x, u0, quad))(x0)
    b = jax.jacfwd(lambda u: step(x0, u, quad))(u0)
    return np.asarray(a, np.float64), np.asarray(b, np.float64)


def weights(quad: QuadrotorParams = QuadrotorParams(), mpc: MPCParams = MPCParams()):
    """Q (9, 9), R (4, 4) of the MPC's stage cost, with a tiny weight on the other states."""
    q = np.full(STATE_DIM, 1e-6)
    q[[0, 1, 2, 8]] = mpc.w_track
    r = mpc.w_u / np.square(np.asarray(quad.u_max, np.float64))
    return np.diag(q), np.diag(r)


def gain(quad: QuadrotorParams = QuadrotorParams(), mpc: MPCParams = MPCParams(), iters: int = 5000) -> np.ndarray:
    """Infinite-horizon LQR gain K (4, 9) by iterating the discrete Riccati equation."""
    a, b = linearise(quad)
    q, r = weights(quad, mpc)
    p = q.copy()
    for _ in range(iters):
        k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
        p_next = q + a.T @ p @ (a - b @ k)
        if np.max(np.abs(p_next - p)) < 1e-12 * max(1.0, np.max(np.abs(p))):
            p = p_next
            break
        p = p_next
    return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)


def lqr_input(k: jnp.ndarray, x: jnp.ndarray, goal: jnp.ndarray) -> jnp.ndarray:
    """u = -K (x - x_goal), with the yaw error wrapped."""
    dx = x - hover_state(goal[:3], goal[3])
    dx = dx.at[8].set(wrap(dx[8]))
    return -(k @ dx)


def closed_loop_lqr(x0, goal, steps: int, quad: QuadrotorParams = QuadrotorParams(), k=None, saturate: bool = False):
    k = jnp.asarray(gain(quad) if k is None else k, jnp.float32)
    u_max = jnp.asarray(quad.u_max)

    def body(x, _):
        u = lqr_input(k, x, goal)
        u = jnp.clip(u, -u_max, u_max) if saturate else u
        x = step(x, u, quad)
        return x, (x, u)

    return jax.lax.scan(body, x0, None, length=steps)[1]
