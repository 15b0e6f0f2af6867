"""AttentionConfig.mlp_layers (issue 28): residual layers between the pooling and the heads that
start at zero, so a warm start flies exactly as the policy it copies, and that do change the
output once trained; their config errors; a policy file with them round-trips."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import files, nets
from jaxclass.policies import load_policy
from jaxclass.policies.networks import load_shipped, save_policy
from jaxclass.ppo.losses import batch_apply
from jaxclass.sim import EnvParams, observe, reset
from jaxclass.train import warm_started

P = EnvParams(min_targets=4, max_targets=10)


def _obs(seed):
    _, s = reset(jax.random.PRNGKey(seed), P)
    return observe(s, P)


def test_warm_start_with_layers_acts_as_the_shipped_policy():
    config = nets.AttentionConfig(init_from="attention", init_seed=1, mlp_layers=2, mlp_width=32)
    init, apply = nets.make("attention", config)
    params = warm_started(init, config)(jax.random.PRNGKey(0), P.obs_dim)
    assert sorted(params["mlp"]) == ["layer0", "layer1"] and params["mlp"]["layer0"]["in"]["w"].shape == (64, 32)
    base = load_shipped("attention")
    base_params = jax.tree_util.tree_map(lambda x: x[1], base.params)
    _, base_apply = nets.make("attention", base.network_config)
    for seed in range(3):
        o = _obs(seed)
        jax.tree_util.tree_map(lambda a, b: np.testing.assert_allclose(np.asarray(a), np.asarray(b), atol=1e-6),
                               apply(params, o.features, o.mask), base_apply(base_params, o.features, o.mask))
    o = _obs(5)
    g = jax.grad(lambda p: jnp.sum(apply(p, o.features, o.mask)[0]))(params)
    assert np.max(np.abs(np.asarray(g["mlp"]["layer1"]["out"]["w"]))) > 1e-6  # learnable from the first update
    moved = jax.tree_util.tree_map(lambda x: x, params)
    moved["mlp"]["layer1"]["out"]["w"] = jnp.full_like(params["mlp"]["layer1"]["out"]["w"], 0.05)
    assert not np.allclose(np.asarray(apply(moved, o.features, o.mask)[0]),
                           np.asarray(apply(params, o.features, o.mask)[0]), atol=1e-4)


def test_layers_batched_form_agrees_with_apply():
    """The learner's batched form (hand-written backward pass) has the layers: its output equals the
    per-observation policy's (gradients: tests/test_attention_batched.py)."""
    net = nets.make("attention", nets.AttentionConfig(mlp_layers=1, mlp_width=16))
    assert net.apply_batched is not None
    params = net.init(jax.random.PRNGKey(1), P.obs_dim)
    params["mlp"]["layer0"]["out"]["w"] = 0.1 * jax.random.normal(jax.random.PRNGKey(2), (16, 64))
    obs = [_obs(s) for s in range(3)]
    f, m = jnp.stack([o.features for o in obs]), jnp.stack([o.mask for o in obs])
    mean = batch_apply(net)(params, f, m)[0]
    for i, o in enumerate(obs):
        np.testing.assert_allclose(np.asarray(mean[i]), np.asarray(net.apply(params, o.features, o.mask)[0]), atol=1e-6)


@pytest.mark.parametrize("field, value, message", [
    ("mlp_layers", -1, r"AttentionConfig.mlp_layers must be .*\[0, 16\]"),
    ("mlp_layers", 17, r"AttentionConfig.mlp_layers must be .*\[0, 16\]"),
    ("mlp_width", 0, r"AttentionConfig.mlp_width must be .*\[1, 4096\]"),
])
def test_bad_layer_settings(field, value, message):
    with pytest.raises(ValueError, match=message):
        nets.AttentionConfig(**{field: value})


def test_policy_file_with_layers_round_trips(tmp_path):
    config = nets.AttentionConfig(mlp_layers=1, mlp_width=8)
    net = nets.make("attention", config)
    params = net.init(jax.random.PRNGKey(4), P.obs_dim)
    params["mlp"]["layer0"]["out"]["w"] = jnp.ones((8, 64)) * 0.01
    path = tmp_path / files.POLICY_FILE
    save_policy(path, "attention", P.obs_dim, jax.tree_util.tree_map(lambda x: x[None], params), config, env=P)
    back = load_policy(path)
    assert back.network_config.mlp_layers == 1
    np.testing.assert_array_equal(np.asarray(back.params["mlp"]["layer0"]["out"]["w"][0]),
                                  np.asarray(params["mlp"]["layer0"]["out"]["w"]))


def test_a_wide_policy_warm_starts_with_its_layers(tmp_path):
    """init_from a run with layers copies them (fine-tuning keeps what they learned); a network
    without them, or with another count, is refused with one line."""
    config = nets.AttentionConfig(mlp_layers=2, mlp_width=8)
    net = nets.make("attention", config)
    params = net.init(jax.random.PRNGKey(6), P.obs_dim)
    params["mlp"]["layer1"]["out"]["w"] = jnp.full((8, 64), 0.02)
    run = tmp_path / "wide"
    run.mkdir()
    save_policy(run / files.POLICY_FILE, "attention", P.obs_dim, jax.tree_util.tree_map(lambda x: x[None], params),
                config, env=P)
    again = nets.AttentionConfig(mlp_layers=2, mlp_width=8, init_from=str(run))
    init, apply = nets.make("attention", again)
    started = warm_started(init, again)(jax.random.PRNGKey(0), P.obs_dim)
    o = _obs(7)
    np.testing.assert_allclose(np.asarray(apply(started, o.features, o.mask)[0]),
                               np.asarray(net.apply(params, o.features, o.mask)[0]), atol=1e-6)
    for layers, message in ((0, "has 2 residual layers"), (1, r"do not fit .*residual layers")):
        other = nets.AttentionConfig(mlp_layers=layers, mlp_width=8, init_from=str(run))
        with pytest.raises(ValueError, match=message):
            warm_started(nets.make("attention", other).init, other)(jax.random.PRNGKey(0), P.obs_dim)
