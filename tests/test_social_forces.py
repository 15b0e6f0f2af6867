"""Social-force dynamics: a lone walker reaches its goal, two walkers pass without overlap, walls repel."""

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.sim import EnvParams
from jaxclass.sim.randomize import reached
from jaxclass.sim.social_forces import SocialForceParams, forces, social_step

P = SocialForceParams()
R = EnvParams().target_radius  # m
GOAL_RADIUS = EnvParams().goal_radius  # m
L = 50.0


def _walk(pos, vel, goal, speed, steps, dt=0.05):
    active = jnp.ones(pos.shape[0], bool)

    def body(c, _):
        p, v = c
        p, v = social_step(p, v, goal, speed, active, dt, L, R, P)
        return (p, v), p

    return jax.jit(lambda p, v: jax.lax.scan(body, (p, v), None, length=steps))(pos, vel)


def test_lone_walker_reaches_goal_at_its_desired_speed():
    pos, goal = jnp.array([[10.0, 25.0]]), jnp.array([[30.0, 25.0]])
    (p, v), ps = _walk(pos, jnp.zeros((1, 2)), goal, jnp.array([1.2]), 400)  # 20 s
    d = np.linalg.norm(np.asarray(ps) - np.asarray(goal), axis=-1)[:, 0]
    t_reach = np.argmax(d < GOAL_RADIUS) * 0.05
    assert bool(reached(ps[-1], goal, GOAL_RADIUS).all()) or d.min() < GOAL_RADIUS
    assert 16.0 < t_reach < 19.0, t_reach  # 20 m at 1.2 m/s plus a 0.5 s relaxation
    speed = np.linalg.norm(np.diff(np.asarray(ps)[:, 0], axis=0), axis=-1) / 0.05
    assert speed.max() <= P.speed_cap * 1.2 + 1e-4


def test_two_walkers_heading_at_each_other_do_not_overlap():
    pos = jnp.array([[10.0, 25.0], [30.0, 25.05]])
    goal = jnp.array([[30.0, 25.0], [10.0, 25.0]])
    vel = jnp.array([[1.0, 0.0], [-1.0, 0.0]])
    _, ps = _walk(pos, vel, goal, jnp.array([1.2, 1.2]), 600)
    ps = np.asarray(ps)
    gap = np.linalg.norm(ps[:, 0] - ps[:, 1], axis=-1)
    assert gap.min() > 2 * 0.6, gap.min()  # they swerved: never closer than two target radii
    assert ps[-1, 0, 0] > 25 and ps[-1, 1, 0] < 15  # and passed each other


def test_walls_repel():
    pos = jnp.array([[0.3, 25.0], [25.0, 49.8]])
    f = forces(pos, jnp.zeros((2, 2)), pos, jnp.zeros(2), jnp.ones(2, bool), L, R, P)
    assert float(f[0, 0]) > 10.0 and float(f[1, 1]) < -10.0
    far = forces(jnp.array([[25.0, 25.0]]), jnp.zeros((1, 2)), jnp.array([[25.0, 25.0]]), jnp.zeros(1),
                 jnp.ones(1, bool), L, R, P)
    assert float(jnp.max(jnp.abs(far))) < 1e-6


def test_repulsion_follows_the_targets_radius():
    """b is measured between surfaces of EnvParams.target_radius bodies: fatter targets, same
    centre distance, push harder (by exp(2 dr / sigma), b does not depend on the radius)."""
    pos = jnp.array([[20.0, 25.0], [22.0, 25.0]])
    f = lambda radius: forces(pos, jnp.zeros((2, 2)), pos, jnp.zeros(2), jnp.ones(2, bool), L, radius, P)
    thin, fat = np.asarray(f(0.6)), np.asarray(f(0.8))
    assert fat[0, 0] < thin[0, 0] < 0.0  # walker 0 pushed away from walker 1 (to -x), harder when fat
    np.testing.assert_allclose(fat[0, 0] / thin[0, 0], np.exp(2 * 0.2 / P.sigma), rtol=1e-4)


def test_inactive_walkers_take_no_part():
    pos = jnp.array([[20.0, 25.0], [20.5, 25.0]])
    f_with = forces(pos, jnp.zeros((2, 2)), pos + 5.0, jnp.ones(2), jnp.array([True, False]), L, R, P)
    f_alone = forces(pos[:1], jnp.zeros((1, 2)), pos[:1] + 5.0, jnp.ones(1), jnp.array([True]), L, R, P)
    np.testing.assert_allclose(f_with[0], f_alone[0], rtol=1e-6)
    assert np.all(np.asarray(f_with[1]) == 0)


def test_simulator_with_social_forces():
    """EnvParams(dynamics="social_forces"): walkers head for goals, get new ones, stay apart."""
    from conftest import roll_targets
    from jaxclass.sim import EnvParams

    p = EnvParams(max_targets=8, min_targets=8, dynamics="social_forces", static_fraction=0.0)
    s, ps, vs, goals, r = roll_targets(p)  # 75 s
    goal0 = np.asarray(s.target_goal)
    assert np.all(np.isfinite(ps)) and np.all(np.isfinite(np.asarray(r)))
    assert ps.min() >= p.target_radius - 1e-4 and ps.max() <= p.arena_size - p.target_radius + 1e-4
    # walkers move toward their goal: the distance to the first goal shrinks at first
    d0 = np.linalg.norm(ps[0] - goal0, axis=-1)
    d20 = np.linalg.norm(ps[20] - goal0, axis=-1)
    assert np.mean(d20 < d0) > 0.9
    assert (goals != goal0[None]).any()  # some reached their goal and got a new one
    speed = np.linalg.norm(vs, axis=-1)
    assert speed.max() <= P.speed_cap * p.target_speed_max + 1e-4
    d = np.linalg.norm(ps[:, :, :, None] - ps[:, :, None, :], axis=-1)
    d[:, :, np.arange(8), np.arange(8)] = np.inf
    assert d.min() > 2 * p.target_radius - 0.05, d.min()
