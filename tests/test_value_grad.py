"""`DistillConfig.value_grad="head"` (jaxclass/ppo/distill.py): the value loss trains the value head alone; the trunk and
the policy heads learn exactly as with no value loss at all; "all" (the default) is unchanged."""

import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets, train
from jaxclass.cli import train as train_cli
from jaxclass.ppo import DistillConfig, Phase, PPOConfig
from jaxclass.ppo.distill import distill_loss, make_distiller, value_head_only
from jaxclass.sim import EnvParams, reset, step_batch


def _batch(seed=0, n=6):
    env = EnvParams(min_targets=2, max_targets=3)
    obs = jax.vmap(lambda k: reset(k, env)[0])(jax.random.split(jax.random.PRNGKey(seed), n))
    rng = np.random.default_rng(seed)
    return env, dict(features=obs.features, mask=obs.mask, label=jnp.asarray(rng.normal(0, 0.5, (n, 3)), jnp.float32),
                     target=jnp.asarray(rng.normal(0, 3, n), jnp.float32))


def _split(grads):
    """(every leaf but the value head's, the value head's)."""
    rest = {**grads, "heads": {k: v for k, v in grads["heads"].items() if k != "value"}}
    return jax.tree_util.tree_leaves(rest), jax.tree_util.tree_leaves(grads["heads"]["value"])


@pytest.mark.parametrize("network", [pytest.param("attention", marks=pytest.mark.slow), "deepsets"])  # attention: ~25 s
def test_the_value_term_reaches_only_the_value_head(network):
    """'head': the loss is the same number; every gradient but the value head's equals that of the loss without the
    value term (vf_coef 0), and the value head's equals its gradient under 'all' (where the trunk's differs)."""
    env, batch = _batch()
    init, apply = nets.make(network)
    params = init(jax.random.PRNGKey(1), env.obs_dim)
    loss = lambda vg, vf: (lambda p: distill_loss(p, apply, batch, vf, 1000.0, vg)[0])
    head, all_, none = (jax.grad(loss(vg, vf))(params) for vg, vf in (("head", 0.5), ("all", 0.5), ("all", 0.0)))
    assert float(loss("head", 0.5)(params)) == pytest.approx(float(loss("all", 0.5)(params)), rel=1e-6)
    (h_rest, h_value), (a_rest, a_value), (n_rest, _) = _split(head), _split(all_), _split(none)
    for x, y in zip(h_rest, n_rest):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-5, atol=1e-7)
    for x, y in zip(h_value, a_value):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-5, atol=1e-7)
    assert max(float(jnp.max(jnp.abs(x - y))) for x, y in zip(a_rest, n_rest)) > 1e-4  # 'all' does move the trunk


def _distiller(value_grad, vf_coef):
    config = PPOConfig(phases=(Phase(10**5, 1, 3),), num_envs=8, rollout_steps=8, minibatch_size=32, num_epochs=1,
                       updates_per_chunk=2, vf_coef=vf_coef, max_grad_norm=1e9)  # no clip: it would couple the terms
    distill = DistillConfig(teacher="handcrafted", steps=2 * 64, learning_rate=1e-2, value_grad=value_grad)
    env = EnvParams(min_targets=1, max_targets=3, max_steps=20)
    net_init, apply = nets.make("deepsets")
    teacher = (lambda obs, state, params: np.int32(0),
               lambda key, obs, state, params, c: (jnp.array([0.6, -0.4, 0.3]), c + 1))
    return make_distiller(config, distill, env, reset, step_batch, apply, net_init, env.obs_dim, *teacher)


@pytest.mark.slow  # three small distillations compiled (about 45 s on a free core; 88 s beside a training run)
def test_the_distiller_uses_it():
    """Two updates of a small distillation from one key: with 'head', the weights but the value head's are the same
    bit for bit whatever the value loss's coefficient; with 'all' they are not."""
    final = {}
    for vg, vf in (("head", 0.0), ("head", 2.0), ("all", 2.0)):
        d = _distiller(vg, vf)
        final[vg, vf] = jax.jit(lambda k, d=d: d.update_chunk(d.init(k), 2)[0].params)(jax.random.PRNGKey(3))
    (r0, v0), (r2, v2), (a2, _) = (_split(final[k]) for k in (("head", 0.0), ("head", 2.0), ("all", 2.0)))
    for x, y in zip(r0, r2):
        np.testing.assert_array_equal(np.asarray(x), np.asarray(y))
    assert max(float(jnp.max(jnp.abs(x - y))) for x, y in zip(v0, v2)) > 0.0  # the value head did learn
    assert max(float(jnp.max(jnp.abs(x - y))) for x, y in zip(r0, a2)) > 0.0


def test_bad_values_name_the_field_and_the_flag_sets_it():
    with pytest.raises(ValueError, match=r"DistillConfig.value_grad must be 'all' or 'head'"):
        DistillConfig(value_grad="trunk")
    with pytest.raises(ValueError, match=r"params\['heads'\]\['value'\]"):
        value_head_only({"w": jnp.zeros(2)})
    ap = train_cli.make_parser()
    cfg = train_cli.config_from_args(ap.parse_args(["--teacher", "handcrafted", "--distill-steps", "4096",
                                                "--value-grad", "head"]), ap)
    assert cfg.distill.value_grad == "head" and train.TrainConfig().distill.value_grad == "all"
    assert type(cfg).from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
