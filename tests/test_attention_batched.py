"""The attention policy's batched form (one hand-written backward pass) against vmap + autodiff."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from benchmarks.nets_throughput import with_autodiff_formulas
from jaxclass import nets
from jaxclass.features import NUM_FEATURES
from jaxclass.ppo.losses import batch_apply


def _plain_apply(config):
    """The per-observation policy with every custom VJP replaced by autodiff of its formula."""
    return with_autodiff_formulas(nets.make("attention", config).apply)


def _draw(config, b, m, key=jax.random.PRNGKey(0)):
    """Perturbed parameters (no gradient trivially zero), features, a mask with no, all and one
    real target among its rows, and cotangents for the three outputs."""
    init = nets.make("attention", config).init

    @jax.jit
    def setup(key):  # one compile for all the draws
        k0, k1, k2, k3, k4 = jax.random.split(key, 5)
        params = init(k0, NUM_FEATURES)
        leaves, tree = jax.tree_util.tree_flatten_with_path(params)
        # the residual layers after the pooling get a smaller move: at 0.3 they drive every log-std to a bound
        params = jax.tree.unflatten(tree, [x + (0.05 if "mlp" in jax.tree_util.keystr(path) else 0.3)
                                           * jax.random.normal(k, x.shape)
                                           for (path, x), k in zip(leaves, jax.random.split(k1, len(leaves)))])
        features = 2.0 * jax.random.normal(k2, (b, m, NUM_FEATURES))
        mask = jax.random.uniform(k3, (b, m)) < 0.6
        mask = mask.at[0].set(False).at[1].set(True).at[2].set(jnp.arange(m) == 0)  # none, all, one real
        kc = jax.random.split(k4, 3)
        cts = [jax.random.normal(kc[0], (b, 3)), jax.random.normal(kc[1], (b, 3)), jax.random.normal(kc[2], (b,))]
        return params, features, mask, cts

    return setup(key)


def _outputs_and_grad(fn, params, features, mask, cts):
    """One compile: the outputs and the gradient of a weighted sum of them."""
    def f(p):
        mean, log_std, value = fn(p, features, mask)
        return jnp.sum(mean * cts[0]) + jnp.sum(log_std * cts[1]) + jnp.sum(value * cts[2]), (mean, log_std, value)
    (_, out), grad = jax.jit(jax.value_and_grad(f, has_aux=True))(params)
    return jax.device_get(out), jax.device_get(grad)


CONFIG = nets.AttentionConfig(num_heads=4, head_dim=16, log_std_min=-1.0, log_std_max=0.5)  # default sizes
# with residual layers after the pooling (issue 28); _draw perturbs their zero-initialised W_out too
LAYERED = dataclasses.replace(CONFIG, mlp_layers=2, mlp_width=32)


@pytest.fixture(scope="module", params=[CONFIG, LAYERED], ids=["paper", "mlp_layers"])
def reference(request):
    """Draws for 9 observations of 6 targets, and the float32 reference on them: outputs and
    gradient of vmap of the per-observation policy with autodiff of the plain formulas."""
    draws = _draw(request.param, 9, 6)
    return request.param, draws, _outputs_and_grad(jax.vmap(_plain_apply(request.param), in_axes=(None, 0, 0)), *draws)


def test_batched_values_and_gradients_match_vmap_of_autodiff(reference):
    config, draws, (want_out, want) = reference
    got_out, got = _outputs_and_grad(nets.make("attention", config).apply_batched, *draws)
    for g, w in zip(got_out, want_out):
        np.testing.assert_allclose(g, w, rtol=1e-5, atol=1e-5)
    # some log-stds must be clipped, some not, so both branches of the clip gradient are checked
    log_std = np.asarray(want_out[1])
    assert np.any(log_std == CONFIG.log_std_min) or np.any(log_std == CONFIG.log_std_max)
    assert np.any((log_std > CONFIG.log_std_min) & (log_std < CONFIG.log_std_max))

    assert jax.tree.structure(got) == jax.tree.structure(want)
    scale = max(float(np.max(np.abs(x))) for x in jax.tree.leaves(want))
    for (path, g), w in zip(jax.tree_util.tree_leaves_with_path(got), jax.tree.leaves(want)):
        assert g.shape == w.shape, path
        np.testing.assert_allclose(g, w, rtol=1e-4, atol=1e-5 * scale, err_msg=jax.tree_util.keystr(path))


def test_bfloat16_products_stay_close_to_float32():
    """`matmul_dtype="bfloat16"` rounds the 64-wide products' inputs to 8 significant bits
    (relative error 2^-9 each) and accumulates in float32. At initial parameters on unit features
    (the regime training starts in) the outputs stay within 1% of the float32 reference and every
    gradient within 15% (L2, relative); they differ from it by more than float32 rounding, so the
    setting is in effect. (Measured: outputs 0.3%, gradients 0.2-7%; most of the gradient's
    difference is the gradient taken at the slightly different forward activations, through the
    layer norms and softmaxes, not the rounding of the backward products. Far from initial
    parameters, where softmaxes saturate, it grows: 30-50% on the perturbed draws above.)"""
    b, m = 64, 12
    params = nets.make("attention", CONFIG).init(jax.random.PRNGKey(5), NUM_FEATURES)
    k = jax.random.split(jax.random.PRNGKey(6), 5)
    features = jax.random.normal(k[0], (b, m, NUM_FEATURES))
    mask = jnp.arange(m)[None] < jax.random.randint(k[1], (b, 1), 1, m + 1)
    cts = [jax.random.normal(k[2], (b, 3)), jax.random.normal(k[3], (b, 3)), jax.random.normal(k[4], (b,))]
    draws = (params, features, mask, cts)
    want_out, want = _outputs_and_grad(jax.vmap(_plain_apply(CONFIG), in_axes=(None, 0, 0)), *draws)
    net = nets.make("attention", dataclasses.replace(CONFIG, matmul_dtype="bfloat16"))
    got_out, got = _outputs_and_grad(net.apply_batched, *draws)

    def rel(g, w):
        return float(np.linalg.norm(np.asarray(g) - w) / np.linalg.norm(w))

    out_err = [rel(g, w) for g, w in zip(got_out, want_out)]
    assert 1e-4 < max(out_err) < 1e-2, out_err
    grad_err = {}
    for (path, g), w in zip(jax.tree_util.tree_leaves_with_path(got), jax.tree.leaves(want)):
        name = jax.tree_util.keystr(path)
        if name.endswith("['k']['b']"):  # softmax ignores a shift of all logits: zero gradient in exact maths
            assert np.max(np.abs(g)) < 1e-5, name
        else:
            grad_err[name] = rel(g, w)
    assert max(grad_err.values()) < 0.15, grad_err
    # some biases take sums of cotangents that no rounded product touches; every weight's gradient moves
    assert min(v for n, v in grad_err.items() if n.endswith("['w']")) > 1e-4, grad_err
    # the per-observation policy (evaluation, acting) computes in float32 whatever the setting
    plain = jax.jit(jax.vmap(nets.make("attention", CONFIG).apply, in_axes=(None, 0, 0)))
    for g, w in zip(jax.jit(jax.vmap(net.apply, in_axes=(None, 0, 0)))(params, features, mask),
                    plain(params, features, mask)):
        np.testing.assert_array_equal(g, w)


def test_matmul_dtype_must_be_a_known_precision():
    with pytest.raises(ValueError, match=r"AttentionConfig\.matmul_dtype must be one of \('float32', 'bfloat16'\)"):
        nets.AttentionConfig(matmul_dtype="float16")


def test_batched_gradient_is_finite_with_no_real_target_anywhere():
    net = nets.make("attention")
    params = net.init(jax.random.PRNGKey(0), NUM_FEATURES)
    features = jnp.full((3, 4, NUM_FEATURES), 1e3)
    mask = jnp.zeros((3, 4), bool)
    g = jax.jit(jax.grad(lambda p: jnp.sum(net.apply_batched(p, features, mask)[2])))(params)
    g = jax.device_get(g)
    assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves(g))
    # the value still depends on the PMA seed (the pooled vector is the seed), so it has a gradient
    assert np.max(np.abs(g["pma"]["seed"])) > 0


def test_learner_uses_the_batched_form_where_a_network_has_one():
    attention = nets.make("attention")
    _, deepsets = nets.make("deepsets")
    assert batch_apply(attention) is attention.apply_batched
    assert nets.make("deepsets").apply_batched is None  # batched by jax.vmap
    assert batch_apply(attention.apply) is not attention.apply_batched  # a plain function: jax.vmap
    params = nets.make("deepsets").init(jax.random.PRNGKey(0), NUM_FEATURES)
    f = jax.random.normal(jax.random.PRNGKey(1), (2, 3, NUM_FEATURES))
    mask = jnp.ones((2, 3), bool)
    want = jax.vmap(deepsets, in_axes=(None, 0, 0))(params, f, mask)
    for g, w in zip(batch_apply(deepsets)(params, f, mask), want):
        np.testing.assert_allclose(g, w, rtol=1e-6)
