"""The simulator with the MPC-flown quadrotor (EnvParams.drone_model = "quadrotor")."""


import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.policies import make_handcrafted
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams, step_batch
from conftest import OPTIMISED, reset_batch

P = EnvParams(max_targets=4, drone_model="quadrotor")


@pytest.mark.slow
def test_quadrotor_rollout_is_finite_and_inside_the_arena():
    n = 32
    keys = jax.random.split(jax.random.PRNGKey(0), n)
    _, s = reset_batch(keys, P)
    assert s.mpc_z.shape == (n, P.mpc.horizon, 4)

    @jax.jit
    def roll(s, key):
        def body(s, k):
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (n, 3), minval=-1.5, maxval=1.5)
            a = jnp.where(jax.random.uniform(jax.random.fold_in(ka, 1), (n, 3)) < 0.02, jnp.nan, a)
            obs, s, r, *_ = step_batch(jax.random.split(ks, n), s, a, P)
            return s, (r, s.drone_pos, s.quad_state)
        return jax.lax.scan(body, s, jax.random.split(key, 60))

    s, (r, pos, quad) = roll(s, jax.random.PRNGKey(1))
    assert np.all(np.isfinite(np.asarray(r))) and np.all(np.isfinite(np.asarray(quad)))
    assert np.all((np.asarray(pos) >= 0) & (np.asarray(pos) <= P.arena_size))
    np.testing.assert_allclose(np.asarray(quad[..., :2]), np.asarray(pos), atol=1e-5)  # one pose, two views


@pytest.mark.slow
def test_same_policy_flies_both_drones_and_loses_little():
    policy = make_handcrafted(3.0)
    key = jax.random.PRNGKey(0)
    frac = {}
    # whole episodes with the MPC in every step: runtime-bound, so XLA's full optimisation
    episodes = jax.jit(run_episodes.__wrapped__, static_argnums=(1, 2, 3, 4), compiler_options=OPTIMISED)
    for model in ("first_order", "quadrotor"):
        s = episodes(key, policy, P.replace(drone_model=model), 32)
        frac[model] = float(np.sum(s["num_classified"]) / np.sum(s["num_targets"]))
    # measured: 1.00 first-order, 0.97 quadrotor (64 episodes)
    assert frac["first_order"] > 0.9 and frac["quadrotor"] > frac["first_order"] - 0.1, frac


def test_bad_drone_model():
    with pytest.raises(ValueError, match="EnvParams.drone_model must be one of"):
        EnvParams(drone_model="helicopter")
