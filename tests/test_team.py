"""A team of drones (`jaxclass.sim.team`, issue 25): K = 1 is today's environment bit for bit,
drones keep their separation, every drone's readings reach the one team belief, teammates are
seen in each drone's frame, and the step is jittable and finite."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.policies import fly_to_viewpoint
from jaxclass.sim import EnvParams, reset, step_no_reset
from jaxclass.sim.team import (DRONE_FIELDS, TeamState, drone_view, keep_apart, mate_features, team_observe,
                               team_reset, team_step, team_step_no_reset)


_reset = jax.jit(team_reset, static_argnums=1)
_step_no_reset = jax.jit(team_step_no_reset, static_argnums=3)


def _assert_same(single, team_state, k=0):
    for name in single.keys():
        a = np.asarray(getattr(single, name))
        b = np.asarray(getattr(team_state, name))
        if name in DRONE_FIELDS:
            b = b[k]
        assert a.dtype == b.dtype and np.array_equal(a, b), name


@pytest.mark.parametrize("params", [
    EnvParams(min_targets=3, max_targets=6),
    pytest.param(EnvParams(min_targets=4, max_targets=4, dynamics="social_forces", fusion="novel_view"),
                 marks=pytest.mark.slow),  # the second case in the slow run (about 18 s on a slow CPU)
], ids=["constant_velocity", "social_forces"])
def test_one_drone_is_todays_environment_bit_for_bit(params):
    """Same keys, same actions: reset, every step's state, reward, flags and observation equal."""
    key = jax.random.PRNGKey(3)
    obs, single = reset(key, params)
    tobs, team = team_reset(key, params)
    _assert_same(single, team)
    np.testing.assert_array_equal(np.asarray(obs.features), np.asarray(tobs.features[0]))
    assert tobs.mates.shape == (1, 0, 6)
    step1 = jax.jit(step_no_reset, static_argnums=3)
    stepk = jax.jit(team_step_no_reset, static_argnums=3)
    for i in range(40):
        k = jax.random.fold_in(key, 100 + i)
        # fly to the nearest target in turn (so beliefs change), with random jitter
        a = fly_to_viewpoint(single, params, jnp.argmax(single.active & ~single.classified))
        a = jnp.clip(a + 0.3 * jax.random.normal(jax.random.fold_in(k, 1), (3,)), -1.0, 1.0)
        obs, single, r, term, trunc, info = step1(k, single, a, params)
        tobs, team, tr, tterm, ttrunc, tinfo = stepk(k, team, a[None], params)
        _assert_same(single, team)
        assert float(r) == float(tr) and bool(term) == bool(tterm) and bool(trunc) == bool(ttrunc)
        np.testing.assert_array_equal(np.asarray(obs.features), np.asarray(tobs.features[0]))
        for name in info:
            np.testing.assert_array_equal(np.asarray(info[name]), np.asarray(tinfo[name]))
    assert float(jnp.max(single.belief)) > 0.5  # the episode did read targets


def test_keep_apart_by_hand_and_at_random():
    params = EnvParams(num_drones=2, drone_separation=2.0)
    # 1 m apart on a line: each moves 0.5 m away
    got = np.asarray(keep_apart(jnp.array([[10.0, 10.0], [11.0, 10.0]]), params))
    np.testing.assert_allclose(got, [[9.5, 10.0], [11.5, 10.0]], atol=1e-5)
    # far apart: untouched
    far = jnp.array([[10.0, 10.0], [20.0, 10.0]])
    np.testing.assert_array_equal(np.asarray(keep_apart(far, params)), np.asarray(far))
    # four drones anywhere in the interior, on one spot included: every pair ends >= 2 m apart (to 2%)
    p4 = params.replace(num_drones=4)
    apart = jax.jit(keep_apart, static_argnums=(1, 2))
    for seed in range(200):
        pos = jax.random.uniform(jax.random.PRNGKey(seed), (4, 2), minval=5.0, maxval=45.0)
        if seed % 4 == 0:
            pos = pos.at[1].set(pos[0])
        if seed % 4 == 1:  # crowded: within a 1 m square
            pos = 20.0 + jax.random.uniform(jax.random.PRNGKey(seed), (4, 2))
        out = np.asarray(apart(pos, p4, 12))
        d = np.linalg.norm(out[:, None] - out[None], axis=-1) + np.eye(4) * 99
        assert d.min() >= 2.0 * 0.98, (seed, d.min())
        assert np.all((out >= 0) & (out <= p4.arena_size))


def _two_facing(params):
    """Two drones 3 m apart, facing each other, and a state from a team reset."""
    _, s = _reset(jax.random.PRNGKey(0), params)
    return s.replace(drone_pos=jnp.array([[20.0, 25.0], [23.0, 25.0]]), drone_yaw=jnp.array([0.0, math.pi]))


def test_drones_flying_at_each_other_keep_their_separation():
    params = EnvParams(num_drones=2, min_targets=1, max_targets=1)
    s = _two_facing(params)
    stepk = _step_no_reset
    closest = 99.0
    for i in range(20):
        _, s, r, *_ = stepk(jax.random.PRNGKey(i), s, jnp.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]), params)
        closest = min(closest, float(jnp.linalg.norm(s.drone_pos[0] - s.drone_pos[1])))
        assert np.isfinite(float(r))
    assert closest >= params.drone_separation - 1e-4
    assert closest < params.drone_separation + 0.1  # they did fly into each other and were stopped


def test_teammates_in_each_drones_frame_by_hand():
    params = EnvParams(num_drones=3)
    _, s = _reset(jax.random.PRNGKey(0), params)
    s = s.replace(drone_pos=jnp.array([[10.0, 10.0], [20.0, 10.0], [10.0, 30.0]]),
                  drone_yaw=jnp.array([math.pi / 2, 0.0, 0.0]), drone_vel=jnp.array([[0.0, 1.0], [0.0, 0.0], [2.0, 0.0]]))
    m = np.asarray(mate_features(s, params))
    assert m.shape == (3, 2, 6)
    # drone 0 faces +y: drone 1 (10 m east) is 10 m to its right (body y = -10), drone 2 20 m ahead
    np.testing.assert_allclose(m[0, 0, :2], [0.0, -1.0], atol=1e-5)
    np.testing.assert_allclose(m[0, 1, :2], [2.0, 0.0], atol=1e-5)
    # relative velocity of drone 2 seen by drone 0: (2, -1) world -> body (-1, -2) / 2
    np.testing.assert_allclose(m[0, 1, 2:4], [-0.5, -1.0], atol=1e-5)
    # relative heading of drone 1 seen by drone 0: -90 deg
    np.testing.assert_allclose(m[0, 0, 4:], [0.0, -1.0], atol=1e-5)
    # drone 1 (facing +x) sees drone 0 10 m behind
    np.testing.assert_allclose(m[1, 0, :2], [-1.0, 0.0], atol=1e-5)


def test_every_drones_reading_reaches_the_team_belief():
    """A target seen only by drone 1 gets drone 1's reading; drone 0, facing away, reads nothing."""
    params = EnvParams(num_drones=2, min_targets=1, max_targets=1, error_rate=0.0, b_max=0.999)
    _, s = _reset(jax.random.PRNGKey(0), params)
    s = s.replace(drone_pos=jnp.array([[20.0, 25.0], [26.0, 20.0]]), drone_yaw=jnp.array([math.pi, math.pi / 2]),
                  target_pos=jnp.array([[26.0, 25.0]]), target_vel=jnp.zeros((1, 2)),
                  target_heading=jnp.array([-math.pi / 2]), target_class=jnp.array([1], jnp.int32))
    _, s1, *_ = _step_no_reset(jax.random.PRNGKey(1), s, jnp.zeros((2, 3)), params)
    assert float(jnp.max(s1.measurement[0, 0])) == pytest.approx(0.5)  # drone 0 sees nothing
    assert float(s1.measurement[1, 0, 1]) > 0.5
    np.testing.assert_allclose(np.asarray(s1.belief[0]), np.asarray(s1.measurement[1, 0]), rtol=1e-5)
    v = drone_view(s1, 1)
    np.testing.assert_array_equal(np.asarray(v.drone_pos), np.asarray(s1.drone_pos[1]))
    assert v.measurement.shape == (1, 2)


@pytest.mark.slow
def test_team_step_jits_once_and_stays_finite():
    params = EnvParams(num_drones=3, min_targets=5, max_targets=5)
    traces = []

    def f(key, state, actions):
        traces.append(1)
        return team_step(key, state, actions, params)

    jf = jax.jit(f)
    _, s = _reset(jax.random.PRNGKey(0), params)
    for i in range(6):
        a = jax.random.uniform(jax.random.PRNGKey(i), (3, 3), minval=-1, maxval=1)
        a = jnp.full((3, 3), jnp.nan, jnp.float32) if i == 2 else a
        obs, s, r, *_ = jf(jax.random.PRNGKey(i), s, a)
        assert isinstance(s, TeamState) and np.isfinite(float(r))
        assert np.all(np.isfinite(np.asarray(obs.features))) and np.all(np.isfinite(np.asarray(s.drone_pos)))
    assert len(traces) == 1
    batched = jax.jit(jax.vmap(lambda k: team_reset(k, params)[1]))(jax.random.split(jax.random.PRNGKey(0), 4))
    assert batched.drone_pos.shape == (4, 3, 2)
    assert team_observe(s, params).features.shape == (3, 5, params.obs_dim)
