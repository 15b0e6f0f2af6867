"""The attention policy's batched form (one hand-written backward pass) against vmap + autodiff."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from benchmarks.nets_throughput import with_autodiff_formulas
from jaxclass import nets
from jaxclass.features import NUM_FEATURES
from jaxclass.ppo.batch_apply import batch_apply


def _plain_apply(config):
    """The per-observation policy with every custom VJP replaced by autodiff of its formula."""
    return with_autodiff_formulas(nets.make("attention", config)[1])


@pytest.mark.parametrize("heads,head_dim,m", [(4, 16, 6)])  # the default sizes
def test_batched_values_and_gradients_match_vmap_of_autodiff(heads, head_dim, m):
    config = nets.AttentionConfig(num_heads=heads, head_dim=head_dim, log_std_min=-1.0, log_std_max=0.5)
    init, apply = nets.make("attention", config)
    b = 9

    @jax.jit
    def setup(key):  # one compile for all the draws
        k0, k1, k2, k3, k4 = jax.random.split(key, 5)
        params = init(k0, NUM_FEATURES)
        # perturb every parameter so no gradient is trivially zero (seeds, scales, heads)
        leaves, tree = jax.tree.flatten(params)
        params = jax.tree.unflatten(tree, [x + 0.3 * jax.random.normal(k, x.shape)
                                           for x, k in zip(leaves, jax.random.split(k1, len(leaves)))])
        features = 2.0 * jax.random.normal(k2, (b, m, NUM_FEATURES))
        mask = jax.random.uniform(k3, (b, m)) < 0.6
        mask = mask.at[0].set(False).at[1].set(True).at[2].set(jnp.arange(m) == 0)  # none, all, one real
        kc = jax.random.split(k4, 3)
        cts = [jax.random.normal(kc[0], (b, 3)), jax.random.normal(kc[1], (b, 3)), jax.random.normal(kc[2], (b,))]
        return params, features, mask, cts

    params, features, mask, cts = setup(jax.random.PRNGKey(0))

    def outputs_and_grad(fn):  # one compile: the outputs and the gradient of a weighted sum of them
        def f(p):
            mean, log_std, value = fn(p, features, mask)
            return jnp.sum(mean * cts[0]) + jnp.sum(log_std * cts[1]) + jnp.sum(value * cts[2]), (mean, log_std, value)
        (_, out), grad = jax.jit(jax.value_and_grad(f, has_aux=True))(params)
        return jax.device_get(out), jax.device_get(grad)

    want_out, want = outputs_and_grad(jax.vmap(_plain_apply(config), in_axes=(None, 0, 0)))
    got_out, got = outputs_and_grad(apply.batched)
    for g, w in zip(got_out, want_out):
        np.testing.assert_allclose(g, w, rtol=1e-5, atol=1e-5)
    # some log-stds must be clipped, some not, so both branches of the clip gradient are checked
    log_std = np.asarray(want_out[1])
    assert np.any(log_std == config.log_std_min) or np.any(log_std == config.log_std_max)
    assert np.any((log_std > config.log_std_min) & (log_std < config.log_std_max))

    assert jax.tree.structure(got) == jax.tree.structure(want)
    scale = max(float(np.max(np.abs(x))) for x in jax.tree.leaves(want))
    for (path, g), w in zip(jax.tree_util.tree_leaves_with_path(got), jax.tree.leaves(want)):
        assert g.shape == w.shape, path
        np.testing.assert_allclose(g, w, rtol=1e-4, atol=1e-5 * scale, err_msg=jax.tree_util.keystr(path))


def test_batched_gradient_is_finite_with_no_real_target_anywhere():
    init, apply = nets.make("attention")
    params = init(jax.random.PRNGKey(0), NUM_FEATURES)
    features = jnp.full((3, 4, NUM_FEATURES), 1e3)
    mask = jnp.zeros((3, 4), bool)
    g = jax.jit(jax.grad(lambda p: jnp.sum(apply.batched(p, features, mask)[2])))(params)
    g = jax.device_get(g)
    assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves(g))
    # the value still depends on the PMA seed (the pooled vector is the seed), so it has a gradient
    assert np.max(np.abs(g["pma"]["seed"])) > 0


def test_learner_uses_the_batched_form_where_a_network_has_one():
    _, attention = nets.make("attention")
    _, deepsets = nets.make("deepsets")
    assert batch_apply(attention) is attention.batched
    assert not hasattr(deepsets, "batched")
    params = nets.make("deepsets")[0](jax.random.PRNGKey(0), NUM_FEATURES)
    f = jax.random.normal(jax.random.PRNGKey(1), (2, 3, NUM_FEATURES))
    mask = jnp.ones((2, 3), bool)
    want = jax.vmap(deepsets, in_axes=(None, 0, 0))(params, f, mask)
    for g, w in zip(batch_apply(deepsets)(params, f, mask), want):
        np.testing.assert_allclose(g, w, rtol=1e-6)
