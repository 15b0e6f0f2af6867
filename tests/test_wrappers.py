"""Gymnasium bridge: check_env, same episodes as the functional API, vector = per-env."""

import jax
import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from jaxclass.sim import EnvParams, reset, step  # noqa: E402
from jaxclass.wrappers import GymEnv, GymVectorEnv  # noqa: E402
from jaxclass.wrappers.gym_env import flatten_obs  # noqa: E402

P = EnvParams(max_targets=3, max_steps=40)
jstep = jax.jit(step, static_argnums=3)


def _actions(n, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (n, 3)).astype(np.float32)


def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env
    env = GymEnv(P, render_mode="rgb_array")
    check_env(env, skip_render_check=False)


def test_gym_episode_equals_functional_api():
    env = GymEnv(P)
    obs, _ = env.reset(seed=7)
    key = jax.random.PRNGKey(7)
    k_reset, key = jax.random.split(key)
    f_obs, state = reset(k_reset, P)
    np.testing.assert_allclose(obs, flatten_obs(f_obs.features, f_obs.mask), atol=1e-5)
    for t, a in enumerate(_actions(P.max_steps)):
        obs, r, term, trunc, info = env.step(a)
        key, k = jax.random.split(key)
        f_obs, state, f_r, f_term, f_trunc, f_info = jstep(k, state, a, P)
        shown = f_info["final_obs"] if (bool(f_term) or bool(f_trunc)) else f_obs
        np.testing.assert_allclose(obs, flatten_obs(shown.features, shown.mask), atol=1e-6)
        assert r == pytest.approx(float(f_r), abs=1e-5) and term == bool(f_term) and trunc == bool(f_trunc)
        if term or trunc:
            break
    assert term or trunc  # max_steps = 40: the episode ended inside the loop
    assert info["episode_length"] == t + 1


def test_vector_env_equals_per_env_functional():
    n = 4
    venv = GymVectorEnv(n, P)
    obs, _ = venv.reset(seed=3)
    key = jax.random.PRNGKey(3)
    k_reset, key = jax.random.split(key)
    states = [reset(k, P)[1] for k in jax.random.split(k_reset, n)]
    acts = _actions(60, seed=1)
    saw_done = False
    for t in range(60):
        a = np.tile(acts[t], (n, 1)) * np.linspace(0.5, 1.0, n)[:, None]
        obs, r, term, trunc, info = venv.step(a)
        key, k = jax.random.split(key)
        for i, ki in enumerate(jax.random.split(k, n)):
            o, states[i], ri, te, tr, inf = jstep(ki, states[i], a[i], P)
            np.testing.assert_allclose(obs[i], flatten_obs(o.features, o.mask), atol=1e-5)
            assert r[i] == pytest.approx(float(ri), abs=1e-4) and term[i] == bool(te) and trunc[i] == bool(tr)
            if info["_final_obs"][i]:
                saw_done = True
                np.testing.assert_allclose(info["final_obs"][i], flatten_obs(inf["final_obs"].features,
                                                                             inf["final_obs"].mask), atol=1e-5)
    assert saw_done


def test_render_frame():
    env = GymEnv(P, render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (400, 400, 3) and img.dtype == np.uint8 and img.std() > 5


def test_vector_env_returns_writable_arrays():
    venv = GymVectorEnv(2, P)
    venv.reset(seed=0)
    obs, r, term, trunc, info = venv.step(np.zeros((2, 3), np.float32))
    for a in (obs, r, term, trunc, info["final_obs"]):
        assert a.flags.writeable
