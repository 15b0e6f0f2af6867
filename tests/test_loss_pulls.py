"""experiments/loss_pulls.py: its pull on the mean is the exact Jacobian product, and its terms add up to the loss."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.policies.search import Search
from jaxclass.ppo.losses import batch_apply
from jaxclass.ppo.distill import distill_loss
from jaxclass.sim import EnvParams, reset
from experiments import loss_pulls


@pytest.fixture(scope="module")
def small():
    """A small attention network and a batch of 8 states of 3 targets, with labels, gains and value targets."""
    env = EnvParams(min_targets=3, max_targets=3)
    obs = jax.vmap(lambda k: reset(k, env)[0])(jax.random.split(jax.random.PRNGKey(0), 8))
    init, apply = nets.make("attention")
    params = init(jax.random.PRNGKey(1), obs.features.shape[-1])
    rng = np.random.default_rng(2)
    batch = dict(features=obs.features, mask=obs.mask, label=jnp.asarray(rng.normal(0, 0.5, (8, 3)), jnp.float32),
                 weight=jnp.asarray(rng.uniform(0, 1, 8), jnp.float32),
                 target=jnp.asarray(rng.normal(0, 2, 8), jnp.float32))
    return apply, params, batch


@pytest.mark.slow  # a research probe (experiments/), ~20 s; .ci/run runs the slow tests
def test_mean_pull_is_the_jacobian_product(small):
    """E||J g||^2 by the script's central difference against J g from reverse mode, row by row (each mean component's
    gradient at each state dotted with g), for two random directions g."""
    apply, params, batch = small
    mean_of = lambda p: batch_apply(apply)(p, batch["features"], batch["mask"])[0]
    rows = jax.jacobian(mean_of)(params)  # reverse mode through the custom_vjp: leaves (8, 3, *param shape)
    for seed in (3, 4):
        leaves, tree = jax.tree_util.tree_flatten(params)
        keys = jax.random.split(jax.random.PRNGKey(seed), len(leaves))
        g = jax.tree_util.tree_unflatten(tree, [jax.random.normal(k, x.shape) for k, x in zip(keys, leaves)])
        jg = sum(jnp.tensordot(r, d, axes=d.ndim) for r, d in zip(jax.tree_util.tree_leaves(rows),
                                                                   jax.tree_util.tree_leaves(g)))
        exact = float(jnp.mean(jnp.sum(jnp.square(jg), -1)))
        got = loss_pulls.mean_pull(jax.jit(mean_of), params, g)
        assert got == pytest.approx(exact, rel=2e-2)


@pytest.mark.slow  # a research probe (experiments/), ~18 s; .ci/run runs the slow tests
def test_terms_add_up_to_the_loss(small):
    """The three terms' gradients sum to the gradient of the round's loss (vf_coef applied once), the value row is
    vf_coef times the value loss's own gradient, and too few states for two minibatches is a clear error."""
    apply, params, batch = small
    search = Search(apply, params, samples=2, horizon=1, perturb_steps=1, replan=1)
    rows = loss_pulls.pulls(search, batch, 0.05, 4, jax.random.PRNGKey(5))
    loss = lambda p: distill_loss(p, apply, batch, 0.05, 1000.0)
    assert rows["total"]["grad_norm"] == pytest.approx(loss_pulls.norm(jax.grad(lambda p: loss(p)[0])(params)), rel=1e-5)
    vf = jax.grad(lambda p: loss(p)[1]["vf_loss"])(params)
    assert rows["vf_loss"]["grad_norm"] == pytest.approx(0.05 * loss_pulls.norm(vf), rel=1e-5)
    assert rows["total"]["minibatches"] == 2 and rows["vf_loss"]["trunk_norm"] > 0.0
    with pytest.raises(ValueError, match="--minibatch"):
        loss_pulls.pulls(search, batch, 0.05, 5, jax.random.PRNGKey(5))
