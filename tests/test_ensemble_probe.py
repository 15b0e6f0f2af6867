"""experiments/ensemble_probe.py: the ensemble flies the mean of its members' actions, and its episodes run."""

import jax
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.policies.networks import NetworkPolicy
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams, reset
from experiments.ensemble_probe import MeanOfActions


def _members(count):
    env = EnvParams(min_targets=3, max_targets=3)
    obs, state = reset(jax.random.PRNGKey(0), env)
    init, apply = nets.make("attention")
    pols = [NetworkPolicy("attention", None, apply, init(jax.random.PRNGKey(10 + i), obs.features.shape[-1]))
            for i in range(count)]
    return env, obs, state, pols


def test_mean_of_actions_is_the_members_mean():
    env, obs, state, pols = _members(3)
    key = jax.random.PRNGKey(5)
    each = np.stack([np.asarray(p(key, obs, state, env)) for p in pols])
    assert np.ptp(each, axis=0).max() > 1e-3  # the members differ, so the mean is a real test
    np.testing.assert_allclose(np.asarray(MeanOfActions(tuple(pols))(key, obs, state, env)), each.mean(0), atol=1e-6)
    np.testing.assert_allclose(np.asarray(MeanOfActions((pols[0],))(key, obs, state, env)), each[0], atol=1e-7)


@pytest.mark.slow  # a research probe (experiments/), ~14 s; .ci/run runs the slow tests
def test_an_ensemble_of_one_flies_its_member():
    env, _, _, pols = _members(1)
    key = jax.random.PRNGKey(3)
    a = run_episodes(key, pols[0], env.replace(max_steps=20), 2)
    b = run_episodes(key, MeanOfActions((pols[0],)), env.replace(max_steps=20), 2)
    for k in a:
        np.testing.assert_allclose(np.asarray(a[k]), np.asarray(b[k]), atol=1e-5, err_msg=k)
