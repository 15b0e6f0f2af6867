"""The gymnax adapter (jaxclass/wrappers/gymnax_env.py): steps exactly as `jaxclass.sim.step` for
the same keys, terminated vs truncated, gymnax's LogWrapper and FlattenObservationWrapper, vmap and
jit without retracing, finite outputs (a jumanji-style smoke check)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

gymnax = pytest.importorskip("gymnax")
from gymnax.wrappers.purerl import FlattenObservationWrapper, LogWrapper  # noqa: E402

from jaxclass.sim import EnvParams, reset, step  # noqa: E402
from jaxclass.wrappers import GymnaxEnv  # noqa: E402

PARAMS = EnvParams(max_targets=3, min_targets=1, max_steps=12)  # short episodes: resets happen in 40 steps


def _actions(n, seed=0):
    return jax.random.uniform(jax.random.PRNGKey(seed), (n, 3), minval=-1.0, maxval=1.0)


@jax.jit
def _roll_both(key):
    """40 steps of the adapter and of jaxclass.sim.step with the same keys and actions."""
    env = ENV
    gp = env.default_params
    k0, k_run = jax.random.split(key)
    obs_g, s_g = env.reset(k0, gp)
    obs_s, s_s = reset(k0, PARAMS)

    def body(carry, xs):
        s_g, s_s = carry
        k, a = xs
        og, s_g, rg, tg, trg, _ = env.step(k, s_g, a, gp)
        os_, s_s, rs, ts, trs, _ = step(k, s_s, a, PARAMS)
        return (s_g, s_s), (og["features"], os_.features, og["mask"], os_.mask.astype(jnp.float32), rg, rs, tg, ts,
                            trg, trs)

    return jax.lax.scan(body, (s_g, s_s), (jax.random.split(k_run, 40), _actions(40)))[1], (obs_g, obs_s)


ENV = GymnaxEnv(PARAMS)


def test_steps_exactly_as_the_simulator():
    (fg, fs, mg, ms, rg, rs, tg, ts, trg, trs), (obs_g, obs_s) = _roll_both(jax.random.PRNGKey(3))
    np.testing.assert_array_equal(np.asarray(obs_g["features"]), np.asarray(obs_s.features))
    for a, b in ((fg, fs), (mg, ms), (rg, rs), (tg, ts), (trg, trs)):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert np.asarray(tg).any() or np.asarray(trg).any()  # an episode ended: the auto-reset was compared too
    assert not np.any(np.asarray(tg) & np.asarray(trg))  # never both
    assert np.all(np.isfinite(np.asarray(fg))) and np.all(np.isfinite(np.asarray(rg)))


def test_log_and_flatten_wrappers_vmap_and_jit_once():
    env = LogWrapper(FlattenObservationWrapper(GymnaxEnv(PARAMS, observation="array")))
    gp = env.default_params
    n = 4
    obs, state = jax.vmap(env.reset, in_axes=(0, None))(jax.random.split(jax.random.PRNGKey(0), n), gp)
    assert obs.shape == (n, PARAMS.max_targets * (PARAMS.obs_dim + 1))
    traces = []

    @jax.jit
    def one(state, key, action):
        traces.append(1)
        return jax.vmap(env.step, in_axes=(0, 0, 0, None))(jax.random.split(key, n), state, action, gp)

    ended = 0
    for t in range(30):
        obs, state, reward, term, trunc, info = one(state, jax.random.PRNGKey(t), _actions(n, t))
        assert np.all(np.isfinite(np.asarray(obs))) and np.all(np.isfinite(np.asarray(reward)))
        ended += int(np.sum(np.asarray(info["returned_episode"])))
    assert len(traces) == 1  # no retracing
    assert ended > 0 and np.all(np.isfinite(np.asarray(info["returned_episode_returns"])))
    assert np.all(np.asarray(info["returned_episode_lengths"])[np.asarray(info["returned_episode_valid"])] >= 1)


def test_spaces_and_bad_settings():
    for observation, shape in (("array", (3, PARAMS.obs_dim + 1)), ("flat", (3 * (PARAMS.obs_dim + 1),))):
        env = GymnaxEnv(PARAMS, observation=observation)
        obs, _ = env.reset(jax.random.PRNGKey(0))
        assert env.observation_space(env.default_params).shape == shape == obs.shape
        assert env.observation_space(env.default_params).contains(obs)
    env = GymnaxEnv(PARAMS)
    assert env.action_space().shape == (3,) and env.num_actions == 3
    assert set(env.observation_space().spaces) == {"features", "mask"}
    with pytest.raises(ValueError, match="GymnaxEnv.observation must be one of"):
        GymnaxEnv(PARAMS, observation="image")
    with pytest.raises(ValueError, match="GymnaxEnv.params must be"):
        GymnaxEnv({"max_targets": 3})
