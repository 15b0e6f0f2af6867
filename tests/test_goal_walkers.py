"""Goal-seeking walkers (velocity choice with collision look-ahead): contracts and hand cases."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.sim import EnvParams
from jaxclass.sim.goal_walkers import GoalWalkerParams, time_to_collision, walker_step
from jaxclass.sim.randomize import reached

P = GoalWalkerParams()
GOAL_RADIUS = EnvParams().goal_radius  # m
R = 0.6  # m, target radius


def _walk(pos, vel, goal, speed, walking, steps, dt=0.05):
    pos, vel, goal, speed = (jnp.asarray(x, jnp.float32) for x in (pos, vel, goal, speed))
    walking = jnp.asarray(walking)

    @jax.jit
    def run(pos, vel):
        def body(c, _):
            p, v = walker_step(*c, goal, speed, walking, jnp.ones_like(walking), dt, R, P)
            return (p, v), p
        return jax.lax.scan(body, (pos, vel), None, length=steps)

    (p, v), ps = run(pos, vel)
    return np.asarray(p), np.asarray(v), np.asarray(ps)


def test_time_to_collision_against_dense_sampling():
    rng = np.random.default_rng(0)
    rel_pos = rng.uniform(-6, 6, (400, 2)).astype(np.float32)
    rel_vel = rng.uniform(-2, 2, (400, 2)).astype(np.float32)
    reach = 1.5
    got = np.asarray(time_to_collision(jnp.asarray(rel_pos), jnp.asarray(rel_vel), reach))
    t = np.linspace(0, 20, 20001)
    d = np.linalg.norm(rel_pos[:, None, :] + t[None, :, None] * rel_vel[:, None, :], axis=-1)
    inside0 = d[:, 0] <= reach
    approaching = np.sum(rel_pos * rel_vel, -1) < 0
    first = np.where((d <= reach).any(1), t[np.argmax(d <= reach, axis=1)], np.inf)
    # outside at t = 0: the first sampled time within reach (to the sampling step)
    out = ~inside0 & (first < 20)
    np.testing.assert_allclose(got[out], first[out], atol=2e-3)
    assert np.all(np.isinf(got[~inside0 & np.isinf(first)]))
    # inside at t = 0: 0 when approaching, inf when moving apart
    assert np.all(got[inside0 & approaching] == 0.0) and np.all(np.isinf(got[inside0 & ~approaching]))
    assert out.sum() > 30 and (~inside0 & np.isinf(first)).sum() > 30  # both kinds were drawn


def test_lone_walker_reaches_goal_at_its_desired_speed():
    p, v, ps = _walk([[5.0, 5.0], [40.0, 40.0]], [[0.0, 0.0]] * 2, [[25.0, 5.0], [0.0, 0.0]], [1.2, 0.0],
                     [True, False], steps=400)
    d = np.linalg.norm(ps[:, 0] - np.array([25.0, 5.0]), axis=-1)
    arrive = np.argmax(d < GOAL_RADIUS) * 0.05
    assert 16.5 < arrive < 19.0, arrive  # 20 m at 1.2 m/s after a 0.8 s ramp-up, straight line
    np.testing.assert_allclose(ps[:, 0, 1], 5.0, atol=1e-4)
    np.testing.assert_array_equal(ps[:, 1], np.broadcast_to([40.0, 40.0], ps[:, 1].shape))  # not walking
    assert bool(reached(jnp.asarray(ps[int(arrive / 0.05) + 1, 0:1]), jnp.asarray([[25.0, 5.0]]), GOAL_RADIUS)[0])


def test_two_walkers_heading_at_each_other_pass_without_touching():
    p, v, ps = _walk([[10.0, 20.0], [30.0, 20.0]], [[1.2, 0.0], [-1.2, 0.0]], [[30.0, 20.0], [10.0, 20.0]],
                     [1.2, 1.2], [True, True], steps=700)
    gap = np.linalg.norm(ps[:, 0] - ps[:, 1], axis=-1)
    assert gap.min() > 2 * R + 0.5 * P.clearance, gap.min()  # no overlap, and the clearance is (mostly) kept
    assert np.abs(ps[:, :, 1] - 20.0).max() > 0.5  # they swerved
    np.testing.assert_allclose(p, [[30.0, 20.0], [10.0, 20.0]], atol=GOAL_RADIUS + 0.2)  # and arrived


def test_walker_goes_around_a_static_target():
    p, v, ps = _walk([[10.0, 20.0], [20.0, 20.0]], [[0.0, 0.0]] * 2, [[30.0, 20.0], [20.0, 20.0]], [1.0, 0.0],
                     [True, False], steps=600)
    gap = np.linalg.norm(ps[:, 0] - ps[:, 1], axis=-1)
    assert gap.min() > 2 * R, gap.min()
    assert np.linalg.norm(p[0] - [30.0, 20.0]) < GOAL_RADIUS + 0.2


@pytest.mark.parametrize("field, value", [("horizon_s", 0.0), ("num_headings", 0), ("accel", float("nan")),
                                          ("max_deviation", 4.0)])
def test_bad_parameters_are_named(field, value):
    with pytest.raises(ValueError, match=f"GoalWalkerParams.{field}"):
        GoalWalkerParams(**{field: value})


def test_simulator_with_goal_walkers():
    """EnvParams(dynamics="goal_walkers"): walkers head for goals, get new ones, stay inside and apart."""
    from conftest import roll_targets
    from jaxclass.sim import EnvParams

    p = EnvParams(max_targets=8, min_targets=8, dynamics="goal_walkers", static_fraction=0.25)
    s, ps, vs, goals, r = roll_targets(p)  # 75 s
    goal0 = np.asarray(s.target_goal)
    walking = np.asarray(s.active & ~s.target_static)
    # per-axis initial speeds: |v0| can exceed the desired speed (capped at target_speed_max)
    bound = np.maximum(np.asarray(s.target_desired_speed), np.linalg.norm(np.asarray(s.target_vel), axis=-1))
    assert np.all(np.isfinite(ps)) and np.all(np.isfinite(np.asarray(r)))
    assert ps.min() >= p.target_radius - 1e-4 and ps.max() <= p.arena_size - p.target_radius + 1e-4
    d0 = np.linalg.norm(ps[0] - goal0, axis=-1)[walking]
    d20 = np.linalg.norm(ps[20] - goal0, axis=-1)[walking]
    assert np.mean(d20 < d0) > 0.9
    assert (goals != goal0[None]).any()
    assert np.all(np.linalg.norm(vs, axis=-1) <= bound[None] + 1e-4)  # never faster than desired (or at start)
    d = np.linalg.norm(ps[:, :, :, None] - ps[:, :, None, :], axis=-1)
    d[:, :, np.arange(8), np.arange(8)] = np.inf
    assert d.min() > 2 * p.target_radius - 0.05, d.min()
