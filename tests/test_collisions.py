"""Elastic rebounds: conservation laws, no overlap, no escape, no tunnelling, padding neutral."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.sim import EnvParams
from jaxclass.sim.collisions import rebound_pairs
from jaxclass.sim.randomize import reset_state
from jaxclass.sim.targets import move_targets

P = EnvParams(max_targets=40, static_fraction=0.0)


def _run(params, pos, vel, static, active, steps):
    """Positions and velocities after each of `steps` policy steps, (steps, M, 2) each."""

    def body(carry, _):
        p, v, h = carry
        p, v, h = move_targets(p, v, h, static, active, params)
        return (p, v, h), (p, v)

    heading = jnp.zeros(pos.shape[0])
    _, (ps, vs) = jax.lax.scan(body, (pos, vel, heading), None, length=steps)
    return ps, vs


run = jax.jit(_run, static_argnums=(0, 5))


def kinetic(v):
    return 0.5 * np.sum(np.asarray(v, np.float64) ** 2, axis=(-1, -2))


def test_head_on_pair_exchanges_velocities():
    pos = jnp.array([[20.0, 25.0], [22.0, 25.0]])
    vel = jnp.array([[1.0, 0.0], [-0.5, 0.0]])
    ps, vs = run(EnvParams(max_targets=2), pos, vel, jnp.zeros(2, bool), jnp.ones(2, bool), 8)
    np.testing.assert_allclose(vs[-1], [[-0.5, 0.0], [1.0, 0.0]], atol=1e-5)
    assert float(ps[-1, 0, 0]) < float(ps[-1, 1, 0])  # order kept: no passing through


@pytest.mark.parametrize("seed", range(5))
def test_oblique_two_body_conserves_momentum_and_energy(seed):
    rng = np.random.default_rng(seed)
    # contact configuration: centres 1.1 m apart (overlapping), approaching
    ang = rng.uniform(0, 2 * np.pi)
    n = np.array([np.cos(ang), np.sin(ang)])
    pos = jnp.asarray(np.stack([[25, 25], [25, 25] + 1.1 * n]), jnp.float32)
    vel = jnp.asarray(np.stack([n * rng.uniform(0.5, 1.5), -n * rng.uniform(0.5, 1.5)]) + rng.normal(0, 0.5, (2, 2)),
                      jnp.float32)
    new = rebound_pairs(pos, vel, jnp.zeros(2, bool), jnp.ones(2, bool), EnvParams(max_targets=2))
    np.testing.assert_allclose(np.sum(new, 0), np.sum(vel, 0), atol=1e-5)  # momentum
    np.testing.assert_allclose(kinetic(new), kinetic(vel), rtol=1e-5)  # energy
    # after the impulse they separate along the normal
    assert float(jnp.dot(new[1] - new[0], jnp.asarray(n, jnp.float32))) > 0


def test_static_obstacle_reflects_and_does_not_move():
    pos = jnp.array([[20.0, 25.0], [22.0, 25.0]])
    vel = jnp.array([[1.0, 0.0], [0.0, 0.0]])
    static = jnp.array([False, True])
    ps, vs = run(EnvParams(max_targets=2), pos, vel, static, jnp.ones(2, bool), 12)
    np.testing.assert_allclose(ps[:, 1], np.broadcast_to([22.0, 25.0], ps[:, 1].shape))
    np.testing.assert_allclose(vs[-1, 0], [-1.0, 0.0], atol=1e-5)


def test_no_tunnelling_at_top_speed():
    """Two targets at the largest closing speed (both axes at the cap) stay ordered."""
    vmax = P.target_speed_max
    pos = jnp.array([[10.0, 10.0], [14.0, 14.0]])
    vel = jnp.array([[vmax, vmax], [-vmax, -vmax]])
    ps, _ = run(EnvParams(max_targets=2), pos, vel, jnp.zeros(2, bool), jnp.ones(2, bool), 10)
    d = np.linalg.norm(np.asarray(ps[:, 0] - ps[:, 1]), axis=-1)
    assert d.min() >= 2 * P.target_radius - 0.05
    proj = np.sum((np.asarray(ps[:, 1] - ps[:, 0])) * np.array([1, 1]), -1)
    assert np.all(proj > 0)


@pytest.fixture(scope="module")
def long_run():
    """8 episodes of 40 moving targets for 2000 steps (500 s)."""
    states = jax.vmap(reset_state, in_axes=(0, None))(jax.random.split(jax.random.PRNGKey(0), 8), P)
    ps, vs = jax.vmap(run, in_axes=(None, 0, 0, 0, 0, None))(
        P, states.target_pos, states.target_vel, states.target_static, states.active, 2000
    )
    return states, np.asarray(ps), np.asarray(vs)


def test_energy_conserved_and_nothing_escapes_in_long_runs(long_run):
    states, ps, vs = long_run
    active = np.asarray(states.active)
    ke0 = kinetic(np.asarray(states.target_vel) * active[..., None])
    ke = kinetic(vs * active[:, None, :, None])  # (E, T)
    np.testing.assert_allclose(ke, np.broadcast_to(ke0[:, None], ke.shape), rtol=1e-4)
    r, L = P.target_radius, P.arena_size
    sel = ps[np.broadcast_to(active[:, None, :], ps.shape[:3])]
    assert sel.min() >= r - 1e-4 and sel.max() <= L - r + 1e-4


def test_no_overlap_stays_in_long_runs(long_run):
    """Crowded arenas (40 targets) may pinch a target for one step; no overlap outlives it.

    Separation is one Jacobi pass per substep (docs/api.md, "Collisions"), so a three-body
    pinch can leave a transient overlap of a few cm that the next step resolves.
    """
    states, ps, _ = long_run
    active = np.asarray(states.active)
    d = np.linalg.norm(ps[:, :, :, None, :] - ps[:, :, None, :, :], axis=-1)
    m = active.shape[1]
    pair = active[:, None, :, None] & active[:, None, None, :] & ~np.eye(m, dtype=bool)
    depth = np.where(pair, 2 * P.target_radius - d, -np.inf)
    # collisions happened (so the check means something)
    assert (depth > -0.05).sum() > 100
    # a pinch's overlap is at most what a pair closes in one substep, both at the top speed
    # (per-axis clip, so sqrt(2) x target_speed_max each); measured 0.03-0.11 m over seeds and XLA
    # optimisation levels (the trajectories are chaotic: rounding decides which pinches occur)
    closing = 2 * np.sqrt(2) * P.target_speed_max * P.dt / P.physics_substeps
    assert depth.max() <= closing, (depth.max(), closing)
    overlapped = depth > 0.01
    assert not (overlapped[:, 1:] & overlapped[:, :-1]).any(), "an overlap lasted two steps"


def test_padding_neither_moves_nor_collides():
    p = EnvParams(max_targets=3)
    pos = jnp.array([[20.0, 25.0], [21.0, 25.0], [20.5, 25.0]])  # padded slot sits between them
    vel = jnp.array([[1.0, 0.0], [-1.0, 0.0], [3.0, 3.0]])
    active = jnp.array([True, True, False])
    ps, vs = run(p, pos, vel, jnp.zeros(3, bool), active, 4)
    np.testing.assert_allclose(ps[-1, 2], [20.5, 25.0])
    np.testing.assert_allclose(vs[-1, 2], [3.0, 3.0])
    # the two active ones collided with each other only (exchange of velocities)
    np.testing.assert_allclose(vs[-1, :2], [[-1.0, 0.0], [1.0, 0.0]], atol=1e-5)
