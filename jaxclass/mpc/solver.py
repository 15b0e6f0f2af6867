"""Fixed-budget gradient MPC: Adam on unconstrained z with u = u_max tanh(z), warm-started.

`mpc_step(solver_state, drone_state, goal) -> (u, solver_state)`: solve the horizon from the
shifted previous solution with `MPCParams.iterations` Adam steps, apply the first input. The
tanh reparameterisation keeps every input strictly inside its box, with no projection step.
"""

from __future__ import annotations

import chex
import jax
import jax.numpy as jnp
import optax

from jaxclass.mpc.cost import pose_error, sequence_cost
from jaxclass.mpc.dynamics import INPUT_DIM, step
from jaxclass.mpc.params import MPCParams, QuadrotorParams

Z_MAX = 2.5


@chex.dataclass
class SolverState:
    z: chex.Array  # (N, 4) unconstrained inputs of the last solution


def init_solver(mpc: MPCParams = MPCParams()) -> SolverState:
    return SolverState(z=jnp.zeros((mpc.horizon, INPUT_DIM), jnp.float32))


def inputs(z: jnp.ndarray, quad: QuadrotorParams) -> jnp.ndarray:
    return jnp.asarray(quad.u_max) * jnp.tanh(z)


def solve(z0, x0, goal, quad: QuadrotorParams, mpc: MPCParams, iterations: int | None = None):
    """Adam from z0 for a fixed number of iterations; returns (z, cost after each iteration)."""
    opt = optax.adam(mpc.learning_rate, eps_root=1e-12)  # eps_root: differentiable at zero gradients
    f = lambda z: sequence_cost(inputs(z, quad), x0, goal, quad, mpc)
    grad = jax.value_and_grad(f)

    def body(carry, _):
        z, s = carry
        c, g = grad(z)
        g = jnp.where(jnp.isfinite(g), g, 0.0)
        upd, s = opt.update(g, s, z)
        # |z| <= Z_MAX (tanh = 0.987): no deep saturation, where the gradient vanishes and a
        # warm start could not leave the bound within the iteration budget
        return (jnp.clip(optax.apply_updates(z, upd), -Z_MAX, Z_MAX), s), c

    n = mpc.iterations if iterations is None else iterations
    (z, _), costs = jax.lax.scan(body, (z0, opt.init(z0)), None, length=n)
    return z, jnp.concatenate([costs[1:], f(z)[None]])


def shift(z: jnp.ndarray) -> jnp.ndarray:
    """Warm start: drop the applied input, repeat the last one."""
    return jnp.concatenate([z[1:], z[-1:]], axis=0)


def mpc_step(solver_state: SolverState, drone_state: jnp.ndarray, goal: jnp.ndarray,
             quad: QuadrotorParams = QuadrotorParams(), mpc: MPCParams = MPCParams()):
    """First input of the solved horizon (4,), inside its box, and the warm start for next time.

    `drone_state` (9,) as in `jaxclass.mpc.dynamics`; `goal` (4,) = (x, y, z, yaw) in m, rad.
    Non-finite states or goals give the hover input (zeros) and keep the solver state.
    """
    ok = jnp.all(jnp.isfinite(drone_state)) & jnp.all(jnp.isfinite(goal))
    x0 = jnp.where(ok, drone_state, 0.0)
    g = jnp.where(ok, goal, 0.0)
    z, _ = solve(solver_state.z, x0, g, quad, mpc)
    u = jnp.where(ok, inputs(z[0], quad), 0.0)
    return u, SolverState(z=jnp.where(ok, shift(z), solver_state.z))


def closed_loop(x0, goal, steps: int, quad: QuadrotorParams = QuadrotorParams(), mpc: MPCParams = MPCParams(),
                solver_state: SolverState | None = None):
    """Fly `steps` control periods toward `goal`: returns states (steps, 9), inputs (steps, 4)
    and the final solver state."""
    s0 = init_solver(mpc) if solver_state is None else solver_state

    def body(carry, _):
        x, s = carry
        u, s = mpc_step(s, x, goal, quad, mpc)
        x = step(x, u, quad)
        return (x, s), (x, u)

    (_, s), (xs, us) = jax.lax.scan(body, (x0, s0), None, length=steps)
    return xs, us, s


def closed_loop_cost(xs, us, goal, quad: QuadrotorParams = QuadrotorParams(), mpc: MPCParams = MPCParams()):
    """Realised stage cost of a closed-loop run (the MPC's own stage terms), for comparisons."""
    e = jax.vmap(pose_error, in_axes=(0, None))(xs, goal)
    return mpc.w_u * jnp.sum(jnp.square(us / jnp.asarray(quad.u_max))) + mpc.w_track * jnp.sum(jnp.square(e))
