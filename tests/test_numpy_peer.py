"""The benchmark's NumPy peer computes the same transition as the JAX simulator."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from benchmarks import numpy_env
from jaxclass.sim import EnvParams, StepNoise, observe, step, transition
from conftest import reset_batch


def _mid_episode_states(params, n, steps, seed):
    """States after `steps` random steps: collisions, beliefs and classifications under way."""
    def run(key):
        k0, key = jax.random.split(key)
        _, s = reset_batch(jax.random.split(k0, n), params)

        def body(s, k):
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (n, 3), minval=-1, maxval=1)
            _, s, *_ = jax.vmap(step, in_axes=(0, 0, 0, None))(jax.random.split(ks, n), s, a, params)
            return s, None

        return jax.lax.scan(body, s, jax.random.split(key, steps))[0]

    return jax.jit(run)(jax.random.PRNGKey(seed))


@pytest.mark.parametrize(
    "params",
    [EnvParams(), pytest.param(EnvParams(max_targets=40, min_targets=30), marks=pytest.mark.slow),  # 25 s to compile
     EnvParams(num_classes=3, error_rate=0.3)],
    ids=["default", "crowded", "3-class"],
)
def test_transition_matches_jax(params):
    n = 256
    s = _mid_episode_states(params, n, 40, seed=params.max_targets)
    rng = np.random.default_rng(0)
    action = rng.uniform(-1.2, 1.2, (n, 3)).astype(np.float32)
    action[::17, 0] = np.nan
    u = rng.random((n, params.max_targets)).astype(np.float32)
    s_j, r_j, term_j, trunc_j, info_j = jax.jit(jax.vmap(transition, in_axes=(0, 0, 0, None)))(
        s, jnp.asarray(action), StepNoise(wrong_u=jnp.asarray(u)), params)
    state_np = {k: np.asarray(v) for k, v in s.items()}
    s_n, r_n, term_n, trunc_n, info_n = numpy_env.transition(state_np, action, u, params)
    for k in ("drone_pos", "drone_yaw", "drone_vel", "target_pos", "target_vel", "belief", "measurement"):
        np.testing.assert_allclose(np.asarray(s_j[k]), s_n[k], atol=2e-4, err_msg=k)
    heading_err = np.angle(np.exp(1j * (np.asarray(s_j.target_heading) - s_n["target_heading"])))
    assert np.abs(heading_err).max() < 1e-4
    # discrete outcomes may only differ on a knife edge (a reading exactly at b_max): allow none here
    np.testing.assert_array_equal(np.asarray(s_j.classified), s_n["classified"])
    np.testing.assert_array_equal(np.asarray(info_j["num_observed_unclassified"]), info_n["num_observed_unclassified"])
    np.testing.assert_allclose(np.asarray(r_j), r_n, atol=1e-3)
    np.testing.assert_array_equal(np.asarray(term_j), term_n)
    np.testing.assert_array_equal(np.asarray(trunc_j), trunc_n)
    # some readings carried evidence, so the comparison covers the classifier, not just uniforms
    assert info_n["num_observed_unclassified"].sum() > 0
    feats_n, mask_n = numpy_env.observe(s_n, params)
    o = jax.vmap(observe, in_axes=(0, None))(s_j, params)
    np.testing.assert_allclose(np.asarray(o.features), feats_n, atol=5e-4)
    np.testing.assert_array_equal(np.asarray(o.mask), mask_n)


def test_numpy_reset_and_step_are_valid():
    p = EnvParams()
    rng = np.random.default_rng(1)
    s = numpy_env.reset(rng, 64, p)
    pos = np.where(s["active"][..., None], s["target_pos"], np.nan)
    d = np.linalg.norm(pos[:, :, None] - pos[:, None], axis=-1)
    d[:, np.arange(p.max_targets), np.arange(p.max_targets)] = np.inf
    assert np.nanmin(d) >= 2 * p.target_radius
    for _ in range(p.max_steps + 1):
        obs, s, r, term, trunc, info = numpy_env.step(rng, s, rng.uniform(-1, 1, (64, 3)), p)
    assert np.all(np.isfinite(obs[0])) and np.all(s["time_step"] <= p.max_steps)
