"""`step_batch` equals `jax.vmap(step)`, on both its reset paths."""

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.sim import EnvParams, step, step_batch
from conftest import reset_batch

P = EnvParams(max_targets=5)
N = 16


@pytest.fixture(scope="module")
def batch():
    _, s = reset_batch(jax.random.split(jax.random.PRNGKey(0), N), P)
    return s


@pytest.mark.parametrize("n_ending, capacity", [(0, 4), (3, 4), (4, 4), (9, 4), (9, None)])
def test_equals_vmap_step(batch, n_ending, capacity):
    t = np.zeros(N, np.int32)
    t[:n_ending] = P.max_steps - 1  # these episodes hit the time limit now
    s = batch.replace(time_step=jnp.asarray(np.random.default_rng(n_ending).permutation(t)))
    keys = jax.random.split(jax.random.PRNGKey(1), N)
    actions = jax.random.uniform(jax.random.PRNGKey(2), (N, 3), minval=-1, maxval=1)
    want = jax.jit(jax.vmap(step, in_axes=(0, 0, 0, None)))(keys, s, actions, P)
    got = jax.jit(step_batch, static_argnums=(3, 4))(keys, s, actions, P, capacity)
    assert int(want[5]["done"].sum()) == n_ending
    chex.assert_trees_all_close(got, want, rtol=0, atol=0)


@pytest.mark.slow  # a long scan compiled twice (about 25 s on a slow CPU); the short ones stay in the default run
def test_long_rollout_equals_vmap_step(batch):
    def roll(f):
        def body(s, k):
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (N, 3), minval=-1, maxval=1)
            out = f(jax.random.split(ks, N), s, a)
            return out[1], (out[2], out[5]["done"])
        return jax.jit(lambda s: jax.lax.scan(body, s, jax.random.split(jax.random.PRNGKey(3), 450)))(batch)

    want = roll(lambda k, s, a: jax.vmap(step, in_axes=(0, 0, 0, None))(k, s, a, P))
    got = roll(lambda k, s, a: step_batch(k, s, a, P, 2))
    assert int(want[1][1].sum()) >= N  # every episode ended at least once
    chex.assert_trees_all_close(got, want, rtol=0, atol=0)


def test_bad_capacity():
    _, s = reset_batch(jax.random.split(jax.random.PRNGKey(0), 4), P)
    with pytest.raises(ValueError, match="reset_capacity must be in"):
        step_batch(jax.random.split(jax.random.PRNGKey(0), 4), s, jnp.zeros((4, 3)), P, 5)
