"""experiments/label_noise.py: its moments recover a known signal and noise, and its labels are Search.plan's."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.policies.search import Search
from jaxclass.sim import EnvParams, reset
from experiments import label_noise


@pytest.mark.parametrize("seed", range(5))
def test_moments_recover_signal_and_noise(seed):
    """States with a mean delta of std 0.1 per component and repeats of noise std 0.3: signal 3 * 0.01, noise
    3 * 0.09, total their sum; the same (to sampling error) with random reliability weights."""
    rng = np.random.default_rng(seed)
    mu = rng.normal(0.0, 0.1, (4000, 1, 3))
    d = mu + rng.normal(0.0, 0.3, (4000, 8, 3))
    for m in (label_noise.moments(d), label_noise.moments(d, rng.uniform(0.0, 1.0, (4000, 8)))):
        assert m["signal"] == pytest.approx(0.03, abs=0.004)
        assert m["noise"] == pytest.approx(0.27, rel=0.03)
        assert m["total"] == pytest.approx(0.30, rel=0.03)
        assert m["states"] == 4000


def test_moments_weights():
    """Equal weights are no weights; a state whose repeats all weigh 0 is left out; pure noise has ~0 signal."""
    rng = np.random.default_rng(7)
    d = rng.normal(0.0, 1.0, (3000, 4, 3))
    plain, equal = label_noise.moments(d), label_noise.moments(d, np.full((3000, 4), 2.5))
    for k in ("total", "noise", "signal"):
        assert equal[k] == pytest.approx(plain[k], rel=1e-9, abs=1e-12)
    assert abs(plain["signal"]) < 0.1 * plain["noise"]
    w = np.ones((3000, 4))
    w[:1000] = 0.0
    assert label_noise.moments(d, w)["states"] == 2000
    assert label_noise.moments(d, w)["total"] == pytest.approx(label_noise.moments(d[1000:])["total"], rel=1e-9)


@pytest.mark.slow  # a research probe (experiments/), ~20 s; .ci/run runs the slow tests
def test_labels_are_the_plans_first_step():
    """`labels` rebuilds Search.plan (a fresh plan: previous = zeros): same argmax delta, same gain."""
    env = EnvParams(min_targets=3, max_targets=3)
    init, apply = nets.make("attention")
    obs, state = reset(jax.random.PRNGKey(1), env)
    search = Search(apply, init(jax.random.PRNGKey(0), obs.features.shape[-1]), samples=4, horizon=3,
                    perturb_steps=2, replan=2, perturb_space="raw")
    for k in range(3):
        key = jax.random.PRNGKey(10 + k)
        plan, gain = search.plan(key, state, env, jnp.zeros((2, 3)))
        delta, mppi, g, unperturbed = label_noise.labels(key, search, state, env, [0.5])
        np.testing.assert_allclose(np.asarray(delta), np.asarray(plan[0]), atol=1e-6)
        assert float(g) == pytest.approx(float(gain), abs=1e-5) and float(g) >= 0.0
        assert mppi.shape == (1, 3) and bool(unperturbed) == bool(np.all(np.asarray(plan) == 0.0))


def test_distilled_recovers_the_share_learned():
    """A student that moved 0.4 of the way along the true signal, plus an orthogonal-in-law random shift: beta ~ 0.4,
    `explained` the signal part's share of its squared shift."""
    rng = np.random.default_rng(3)
    mu = rng.normal(0.0, 0.1, (6000, 3))
    d = mu[:, None] + rng.normal(0.0, 0.3, (6000, 8, 3))
    other = rng.normal(0.0, 0.04, (6000, 3))
    out = label_noise.distilled(d, 0.4 * mu + other)
    assert out["beta"] == pytest.approx(0.4, abs=0.06)
    share = (0.16 * 0.03) / (0.16 * 0.03 + 3 * 0.04 ** 2)
    assert out["explained"] == pytest.approx(share, abs=0.08)
    assert label_noise.distilled(d, other)["beta"] == pytest.approx(0.0, abs=0.06)
