"""Quadrotor model and MPC: box, reaching goals, warm starts, vmap, optimality, LQR, gradients."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.mpc import (MPCParams, QuadrotorParams, closed_loop, closed_loop_cost, continuous, hover_state,
                          init_solver, mpc_step, solve, step, step_midpoint)
from jaxclass.mpc.dynamics import INTEGRATORS
from jaxclass.mpc.lqr import closed_loop_lqr
from jaxclass.mpc.params import INTEGRATOR_NAMES
from conftest import OPTIMISED

Q, M = QuadrotorParams(), MPCParams()  # the default prediction model: midpoint
RK4, MIDPOINT = M.replace(integrator="rk4"), M.replace(integrator="midpoint")  # the closed-loop bars hold for both
# the closed-loop checks: the default prediction model (midpoint) in the default run, RK4 in the slow run (CI runs both;
# RK4's programs take 7-17 s each to compile on a slow CPU)
RK4_SLOW_MIDPOINT = [pytest.param(RK4, marks=pytest.mark.slow), MIDPOINT]
U_MAX = np.asarray(Q.u_max, np.float32)
fly = jax.jit(closed_loop, static_argnums=(2, 3, 4))
fly_many = jax.jit(jax.vmap(closed_loop, in_axes=(0, 0, None, None, None)), static_argnums=(2, 3, 4))
fly_many_optimised = jax.jit(jax.vmap(closed_loop, in_axes=(0, 0, None, None, None)), static_argnums=(2, 3, 4),
                             compiler_options=OPTIMISED)  # runtime-bound: 48 drones x 200 steps


def _starts(n, seed, radius=3.0):
    rng = np.random.default_rng(seed)
    pos = np.c_[rng.uniform(-radius, radius, (n, 2)), 4.0 + rng.uniform(-0.5, 0.5, n)]
    return jnp.asarray(np.stack([np.asarray(hover_state(p, y)) for p, y in zip(pos, rng.uniform(-3, 3, n))]),
                       jnp.float32)


def test_hover_is_an_equilibrium_and_signs():
    x = hover_state(jnp.array([1.0, 2.0, 4.0]), 0.3)
    np.testing.assert_allclose(step(x, jnp.zeros(4), Q), x, atol=1e-7)
    d = continuous(hover_state(jnp.zeros(3), 0.0).at[7].set(0.1), jnp.zeros(4), Q)  # pitched
    assert float(d[3]) > 0 and abs(float(d[4])) < 1e-7  # nose-down pitch: forward
    d = continuous(hover_state(jnp.zeros(3), 0.0).at[6].set(0.1), jnp.zeros(4), Q)  # rolled
    assert float(d[4]) < 0  # roll right: to -y
    np.testing.assert_allclose(float(d[4]), -Q.g * np.tan(0.1), rtol=1e-6)


def test_rk4_matches_fine_euler():
    x = hover_state(jnp.array([0.0, 0.0, 4.0]), 0.5).at[3:8].set(jnp.array([0.5, -0.3, 0.2, 0.1, -0.15]))
    u = jnp.array([0.1, -0.2, 0.5, 1.0])
    fine = x
    for _ in range(1000):
        fine = fine + (Q.tau_l / 1000) * continuous(fine, u, Q)
    np.testing.assert_allclose(step(x, u, Q), fine, atol=2e-5)


def _continuous_numpy(x, u, q: QuadrotorParams):
    """The model's equations (docs/mpc.md) in float64 NumPy: an independent reference."""
    roll, pitch, yaw = x[6], x[7], x[8]
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([x[3], x[4], x[5],
                     q.g * (c * np.tan(pitch) + s * np.tan(roll)) - q.drag_x * x[3],
                     q.g * (s * np.tan(pitch) - c * np.tan(roll)) - q.drag_y * x[4],
                     (q.vz_gain * u[2] - x[5]) / q.vz_tau,
                     (q.roll_gain * u[0] - roll) / q.roll_tau,
                     (q.pitch_gain * u[1] - pitch) / q.pitch_tau,
                     u[3]])


def test_midpoint_and_rk4_have_their_orders():
    """Halving tau_l divides the one-step error (against a float64 NumPy integration of the same
    equations, 2000 RK4 substeps) by about 2^3 for the midpoint rule and 2^5 for RK4 (local
    errors O(h^3), O(h^5)); an Euler step would give 2^2."""
    x = hover_state(jnp.array([0.0, 0.0, 4.0]), 0.5).at[3:8].set(jnp.array([0.5, -0.3, 0.2, 0.1, -0.15]))
    u = jnp.array([0.1, -0.2, 0.5, 1.0])
    x64, u64 = np.asarray(x, np.float64), np.asarray(u, np.float64)

    def reference(h, n=2000):
        q, y, d = QuadrotorParams(tau_l=h), x64.copy(), h / n
        f = lambda y: _continuous_numpy(y, u64, q)
        for _ in range(n):
            k1 = f(y)
            k2 = f(y + 0.5 * d * k1)
            k3 = f(y + 0.5 * d * k2)
            y = y + (d / 6) * (k1 + 2 * k2 + 2 * k3 + f(y + d * k3))
        return y

    def error(integrator, h):
        return np.linalg.norm(np.asarray(integrator(x, u, QuadrotorParams(tau_l=h)), np.float64) - reference(h))

    np.testing.assert_allclose(np.asarray(continuous(x, u, Q)), _continuous_numpy(x64, u64, Q), rtol=1e-5, atol=1e-6)
    ratio_mid = error(step_midpoint, 0.2) / error(step_midpoint, 0.1)  # measured 7.4
    ratio_rk4 = error(step, 0.4) / error(step, 0.2)  # measured 29
    assert 5.0 < ratio_mid < 12.0, ratio_mid
    assert 16.0 < ratio_rk4 < 48.0, ratio_rk4


@pytest.mark.parametrize("mpc", RK4_SLOW_MIDPOINT, ids=["rk4", "midpoint"])
def test_inputs_never_leave_the_box(mpc):
    x0 = _starts(16, 0, radius=20.0)  # far goals: saturating inputs
    goals = jnp.asarray(np.random.default_rng(1).uniform(-20, 20, (16, 4)) * [1, 1, 0.1, 0.2] + [0, 0, 4, 0],
                        jnp.float32)
    _, us, _ = fly_many(x0, goals, 60, Q, mpc)
    assert np.all(np.abs(np.asarray(us)) <= U_MAX)
    assert np.max(np.abs(np.asarray(us)) / U_MAX) > 0.95  # the box was reached: the check means something


@pytest.mark.parametrize("mpc", RK4_SLOW_MIDPOINT, ids=["rk4", "midpoint"])
def test_reaches_static_goals_from_random_starts_and_holds_them(mpc):
    """48 starts (8 seeds x 6), 10 s: once 5 s have passed the drone holds its goal within 5 cm and
    2 deg of yaw for the next 5 s (issue 26's bar). With the terminal term's floor at 0.01 the yaw
    input chattered at hover (a settled drone swung to +8 and -7 deg); with the default floor the
    worst of 144 starts over 24 seeds was 1.2 deg and 9 mm with either model (docs/mpc.md)."""
    x0 = jnp.concatenate([_starts(6, s) for s in range(2, 10)])
    goals = jnp.tile(jnp.array([[0.0, 0.0, 4.0, 0.0]]), (48, 1))
    xs, _, _ = fly_many_optimised(x0, goals, 200, Q, mpc)  # the drone itself integrates with RK4
    late = np.asarray(xs[:, 100:])  # from 5 s to 10 s
    pos_err = np.linalg.norm(late[..., :3] - np.asarray(goals[:, None, :3]), axis=-1)
    yaw_err = np.degrees(np.abs((late[..., 8] + np.pi) % (2 * np.pi) - np.pi))
    assert pos_err.max() < 0.05 and yaw_err.max() < 2.0, (pos_err.max(), yaw_err.max())


def test_warm_start_needs_fewer_iterations():
    goal = jnp.array([0.0, 0.0, 4.0, 0.0])
    xs, _, s = fly(hover_state(jnp.array([2.0, 1.0, 4.0]), 0.3), goal, 10, Q, M)
    _, warm = solve(s.z, xs[-1], goal, Q, M, iterations=40)
    _, cold = solve(jnp.zeros_like(s.z), xs[-1], goal, Q, M, iterations=40)
    target = float(cold[M.iterations - 1])  # what a cold start reaches within the budget
    n_warm = int(np.argmax(np.asarray(warm) <= target)) + 1
    assert np.asarray(warm).min() <= target and n_warm < M.iterations // 2, (n_warm, target)


def test_vmapped_solves_equal_single_solves():
    x0 = _starts(4, 3)
    goals = jnp.asarray(np.random.default_rng(4).normal(size=(4, 4)) + [0, 0, 4, 0], jnp.float32)
    states = jax.vmap(lambda _: init_solver(M))(jnp.arange(4))
    u_b, s_b = jax.jit(jax.vmap(mpc_step, in_axes=(0, 0, 0, None, None)), static_argnums=(3, 4))(states, x0, goals, Q, M)
    one = jax.jit(mpc_step, static_argnums=(3, 4))
    for i in range(4):
        u, s = one(init_solver(M), x0[i], goals[i], Q, M)
        np.testing.assert_allclose(u_b[i], u, rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(s_b.z[i], s.z, rtol=1e-5, atol=1e-5)


@pytest.fixture(scope="module")
def converged():
    """Starts, goals and the closed loop of the RK4 MPC run to convergence (200 iterations)."""
    x0 = _starts(4, 5)
    goals = jnp.tile(jnp.array([[0.0, 0.0, 4.0, 0.0]]), (4, 1))
    return x0, goals, fly_many(x0, goals, 80, Q, RK4.replace(iterations=200))[:2]


@pytest.mark.parametrize("mpc", RK4_SLOW_MIDPOINT, ids=["rk4", "midpoint"])
def test_fixed_budget_close_to_converged_reference(mpc, converged):
    """Realised cost within 10% of the RK4 MPC run to convergence (200 iterations)."""
    x0, goals, (xr, ur) = converged
    xs, us, _ = fly_many(x0, goals, 80, Q, mpc)
    for i in range(4):
        c = float(closed_loop_cost(xs[i], us[i], goals[i]))
        c_ref = float(closed_loop_cost(xr[i], ur[i], goals[i]))
        assert c <= 1.10 * c_ref, (c, c_ref)


@pytest.mark.parametrize("goal", [[0.1, 0.05, 4.02, 0.05], [0.2, -0.1, 3.95, -0.1], [-0.15, 0.1, 4.0, 0.08]])
def test_small_offsets_fly_like_lqr(goal):
    goal = jnp.asarray(goal, jnp.float32)
    x0 = hover_state(jnp.array([0.0, 0.0, 4.0]), 0.0)
    xs, us, _ = fly(x0, goal, 60, Q, M)
    xl, ul = closed_loop_lqr(x0, goal, 60, Q)
    assert np.all(np.abs(np.asarray(ul)) < U_MAX)  # no saturation: the comparison is fair
    offset = float(jnp.linalg.norm(goal[:3] - x0[:3]))
    dev = np.linalg.norm(np.asarray(xs[:, :3] - xl[:, :3]), axis=1).max()
    # 1 s horizon with the paper's normalised terminal term vs infinite-horizon LQR: close, not equal
    assert dev < 0.25 * offset, dev / offset
    assert float(jnp.linalg.norm(xs[-1, :3] - goal[:3])) < 0.02


def test_closed_loop_cost_differentiable_in_goal():
    x0 = hover_state(jnp.array([1.0, -1.0, 4.0]), 0.2)

    def f(goal):
        xs, us, _ = closed_loop(x0, goal, 20, Q, M)
        return closed_loop_cost(xs, us, goal)

    g = jax.jit(jax.grad(f))(jnp.array([0.0, 0.0, 4.0, 0.0]))
    assert np.all(np.isfinite(np.asarray(g))) and float(jnp.max(jnp.abs(g))) > 0


def test_non_finite_inputs_hover_and_keep_state():
    s = init_solver(M).replace(z=jnp.ones((M.horizon, 4)))
    u, s2 = jax.jit(mpc_step)(s, hover_state(jnp.zeros(3), 0.0).at[0].set(jnp.nan), jnp.zeros(4))
    assert np.all(np.asarray(u) == 0) and np.all(np.asarray(s2.z) == 1)


def test_bad_params():
    with pytest.raises(ValueError, match="MPCParams.horizon"):
        MPCParams(horizon=0)
    assert tuple(INTEGRATORS) == INTEGRATOR_NAMES  # the names the check allows are the models there are
    with pytest.raises(ValueError, match=r"MPCParams.integrator must be one of \('rk4', 'midpoint'\), got 'euler'"):
        MPCParams(integrator="euler")
    with pytest.raises(ValueError, match=r"MPCParams.terminal_floor must be finite and in \(0.0, inf\]"):
        MPCParams(terminal_floor=0.0)
    with pytest.raises(ValueError, match="QuadrotorParams.max_vz"):
        QuadrotorParams(max_vz=-1.0)


def test_batch_split_over_two_devices_equals_one_device():
    """batch_mpc_step over 2 (forced host) devices gives each drone the one-device solution."""
    import os
    import subprocess
    import sys
    import textwrap

    script = textwrap.dedent("""
        import jax, jax.numpy as jnp, numpy as np
        assert jax.local_device_count() == 2
        from jaxclass.mpc import MPCParams, QuadrotorParams, batch_mpc_step, init_solver, mpc_step
        q, m = QuadrotorParams(), MPCParams(horizon=5, iterations=3)
        x = 0.3 * jax.random.normal(jax.random.PRNGKey(0), (6, 9))
        g = jax.random.normal(jax.random.PRNGKey(1), (6, 4))
        s = jax.vmap(lambda _: init_solver(m))(jnp.arange(6))
        u2, s2 = batch_mpc_step(q, m)(s, x, g)
        assert len(u2.sharding.device_set) == 2
        u1, s1 = jax.jit(jax.vmap(lambda s, x, g: mpc_step(s, x, g, q, m)))(s, x, g)
        np.testing.assert_allclose(np.asarray(u2), np.asarray(u1), rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(np.asarray(s2.z), np.asarray(s1.z), rtol=1e-5, atol=1e-6)
        u3, _ = batch_mpc_step(q, m)(jax.tree_util.tree_map(lambda a: a[:5], s), x[:5], g[:5])  # odd batch: one device
        np.testing.assert_allclose(np.asarray(u3), np.asarray(u1[:5]), rtol=1e-5, atol=1e-6)
        print("SPLIT-OK")
    """)
    env = dict(os.environ, XLA_FLAGS=f"{os.environ.get('XLA_FLAGS', '')} --xla_force_host_platform_device_count=2",
               JAX_PLATFORMS="cpu")
    p = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and "SPLIT-OK" in p.stdout, p.stdout[-2000:] + p.stderr[-2000:]
