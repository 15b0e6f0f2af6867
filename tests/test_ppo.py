"""PPO: GAE, loss terms and the KL rule against hand computations; learning on a toy env."""

import jax
import jax.numpy as jnp
import numpy as np
import optax
import pytest

import toy_env
from jaxclass import nets
from jaxclass.ppo import Batch, Phase, PPOConfig, gae, make_optimizer, make_trainer, ppo_loss, update_kl_coef
from jaxclass.features import NUM_FEATURES


def _gae_python(r, v, nv, term, trunc, gamma, lam):
    T = len(r)
    adv = np.zeros(T)
    nxt = 0.0
    for t in reversed(range(T)):
        boot = 0.0 if term[t] else nv[t]
        delta = r[t] + gamma * boot - v[t]
        carry = 0.0 if (term[t] or trunc[t]) else nxt
        adv[t] = delta + gamma * lam * carry
        nxt = adv[t]
    return adv, adv + v


@pytest.mark.parametrize("seed", range(3))
def test_gae_matches_python_loop(seed):
    rng = np.random.default_rng(seed)
    T, N = 50, 4
    r, v, nv = (rng.normal(size=(T, N)).astype(np.float32) for _ in range(3))
    term = rng.random((T, N)) < 0.1
    trunc = (rng.random((T, N)) < 0.1) & ~term
    adv, tgt = gae(jnp.asarray(r), jnp.asarray(v), jnp.asarray(nv), jnp.asarray(term), jnp.asarray(trunc), 0.97, 0.9)
    for i in range(N):
        a, t = _gae_python(r[:, i], v[:, i], nv[:, i], term[:, i], trunc[:, i], 0.97, 0.9)
        np.testing.assert_allclose(adv[:, i], a, rtol=1e-4, atol=1e-5)
        np.testing.assert_allclose(tgt[:, i], t, rtol=1e-4, atol=1e-5)


def test_kl_coefficient_rule():
    c = jnp.float32(0.2)
    assert float(update_kl_coef(c, 0.05, 0.01)) == pytest.approx(0.3)  # > 2 target: x1.5
    assert float(update_kl_coef(c, 0.004, 0.01)) == pytest.approx(0.1)  # < target / 2: x0.5
    assert float(update_kl_coef(c, 0.01, 0.01)) == pytest.approx(0.2)
    assert float(update_kl_coef(c, 0.02, 0.01)) == pytest.approx(0.2)  # boundaries keep it


def test_loss_terms_by_hand():
    """A 'network' whose outputs are its parameters, so every term can be computed by hand."""
    rng = np.random.default_rng(0)
    B = 6
    params = {"mean": jnp.asarray(rng.normal(size=3), jnp.float32), "log_std": jnp.asarray([-0.3, 0.1, 0.2]),
              "value": jnp.float32(0.7)}

    def apply(p, features, mask):
        return p["mean"], p["log_std"], p["value"] + features[0, 0]

    feats = rng.normal(size=(B, 1, NUM_FEATURES)).astype(np.float32)
    action = rng.normal(size=(B, 3)).astype(np.float32)
    old_mean = rng.normal(size=(B, 3)).astype(np.float32) * 0.3
    old_ls = np.full((B, 3), -0.2, np.float32)
    old_lp = (-0.5 * ((action - old_mean) / np.exp(old_ls)) ** 2 - old_ls - 0.5 * np.log(2 * np.pi)).sum(-1)
    adv = rng.normal(size=B).astype(np.float32)
    target = rng.normal(size=B).astype(np.float32) * 3
    batch = Batch(features=jnp.asarray(feats), mask=jnp.ones((B, 1), bool), action=jnp.asarray(action),
                  log_prob=jnp.asarray(old_lp), old_mean=jnp.asarray(old_mean), old_log_std=jnp.asarray(old_ls),
                  advantage=jnp.asarray(adv), target=jnp.asarray(target))
    kl_coef, eps, vf_coef, vf_clip, ent_coef = 0.3, 0.2, 0.5, 2.0, 0.01
    total, aux = ppo_loss(params, apply, batch, kl_coef, eps, vf_coef, vf_clip, ent_coef)
    m, ls, v0 = (np.asarray(params[k], np.float64) for k in ("mean", "log_std", "value"))
    lp = (-0.5 * ((action - m) / np.exp(ls)) ** 2 - ls - 0.5 * np.log(2 * np.pi)).sum(-1)
    ratio = np.exp(lp - old_lp)
    a = (adv - adv.mean()) / (adv.std() + 1e-8)
    pg = -np.mean(np.minimum(ratio * a, np.clip(ratio, 1 - eps, 1 + eps) * a))
    kl = np.mean(np.sum(ls - old_ls + (np.exp(2 * old_ls) + (old_mean - m) ** 2) / (2 * np.exp(2 * ls)) - 0.5, -1))
    vf = np.mean(np.minimum((v0 + feats[:, 0, 0] - target) ** 2, vf_clip))
    ent = np.sum(ls + 0.5 * (1 + np.log(2 * np.pi)))
    np.testing.assert_allclose(float(aux["pg_loss"]), pg, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(float(aux["kl"]), kl, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(float(aux["vf_loss"]), vf, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(float(aux["entropy"]), ent, rtol=1e-5)
    np.testing.assert_allclose(float(total), pg + kl_coef * kl + vf_coef * vf - ent_coef * ent, rtol=1e-4, atol=1e-6)
    assert vf < np.mean((v0 + feats[:, 0, 0] - target) ** 2)  # the clamp was active for some samples


def _train(env_reset, env_step, config, chunks, env_params=None, net="single_target"):
    init, apply = nets.make(net)
    tr = make_trainer(config, env_params, env_reset, apply, init, NUM_FEATURES, step=env_step)
    ts = jax.jit(tr.init)(jax.random.PRNGKey(0))
    chunk = jax.jit(tr.update_chunk)
    out = []
    for _ in range(chunks):
        ts, m = chunk(ts)
        out.append({k: np.asarray(v) for k, v in m.items()})
    return ts, {k: np.concatenate([o[k] for o in out]) for k in out[0]}


def test_learns_toy_env():
    config = PPOConfig(num_envs=32, rollout_steps=32, minibatch_size=256, num_epochs=4,
                       learning_rate=1e-3, max_grad_norm=1.0, updates_per_chunk=10)
    _, m = _train(toy_env.reset, toy_env.step, config, 4)
    ret = m["episode_return"]
    # random actions: the walk rarely reaches the target; mean return about -20 x mean distance
    rng = jax.random.PRNGKey(1)
    _, s = jax.vmap(toy_env.reset)(jax.random.split(rng, 512))
    total = jnp.zeros(512)
    for t in range(toy_env.HORIZON):
        a = jax.random.uniform(jax.random.fold_in(rng, t), (512, 3), minval=-1, maxval=1)
        _, s, r, *_ = jax.vmap(toy_env.step)(jax.random.split(jax.random.fold_in(rng, 100 + t), 512), s, a)
        total = total + r  # episodes here all last the horizon or end early; an upper bound on random
    random_return = float(jnp.mean(total))
    assert np.nanmean(ret[-5:]) > np.nanmean(ret[:5]) + 3.0
    assert np.nanmean(ret[-5:]) > random_return + 5.0
    assert np.all(np.isfinite(m["loss"]))


def _adam_step_sizes(config, steps):
    """|update| of a one-parameter problem with a constant gradient over `steps` optimiser steps:
    Adam's normalised step is 1 for a constant gradient, so each |update| is that step's learning rate."""
    opt = make_optimizer(config)
    params = {"w": jnp.zeros(())}
    state = opt.init(params)
    grads = {"w": jnp.float32(0.05)}  # under the clip norm 0.1: unclipped

    def body(state, _):
        upd, state = opt.update(grads, state, params)
        return state, jnp.abs(upd["w"])

    return np.asarray(jax.lax.scan(body, state, None, length=steps)[1])


@pytest.mark.parametrize("schedule", ["linear", "cosine"])
def test_learning_rate_schedule_by_hand(schedule):
    # 2 phases of 3 and 2 updates, 4 minibatches x 2 epochs each: 40 optimiser steps in all
    config = PPOConfig(phases=(Phase(3 * 64, 1, 2), Phase(2 * 64, 1, 1)), num_envs=8, rollout_steps=8,
                       minibatch_size=16, num_epochs=2, learning_rate=1e-3, lr_schedule=schedule,
                       lr_end_factor=0.1)
    assert config.ppo_updates == 5
    n = 40
    frac = np.minimum(np.arange(n + 10), n) / n
    if schedule == "linear":
        want = 1e-3 * (1.0 - 0.9 * frac)
    else:
        want = 1e-3 * (0.1 + 0.9 * 0.5 * (1.0 + np.cos(np.pi * frac)))
    got = _adam_step_sizes(config, n + 10)
    np.testing.assert_allclose(got, want, rtol=2e-3)  # Adam's eps = 1e-5 against |g| = 0.05
    assert got[-1] < 0.11e-3 and got[0] > 0.99e-3  # it did anneal, and stays at the end value


def test_constant_learning_rate_keeps_its_optimiser_state():
    config = PPOConfig(learning_rate=2e-4)
    np.testing.assert_allclose(_adam_step_sizes(config, 5), 2e-4, rtol=2e-3)
    # the state of earlier releases' checkpoints: clip, then Adam with no schedule counter
    state = make_optimizer(config).init({"w": jnp.zeros(())})
    plain = optax.chain(optax.clip_by_global_norm(0.1), optax.adam(2e-4, eps=1e-5)).init({"w": jnp.zeros(())})
    assert jax.tree_util.tree_structure(state) == jax.tree_util.tree_structure(plain)


def test_trainer_reports_the_scheduled_learning_rate():
    config = PPOConfig(phases=(Phase(4 * 1024, 1, 1),), num_envs=32, rollout_steps=32, minibatch_size=256,
                       num_epochs=2, learning_rate=1e-3, lr_schedule="linear", updates_per_chunk=4)
    _, m = _train(toy_env.reset, toy_env.step, config, 1)
    np.testing.assert_allclose(m["learning_rate"], 1e-3 * (1.0 - np.arange(4) / 4), rtol=1e-5)
    assert np.all(np.isfinite(m["loss"]))


@pytest.mark.parametrize("field,value,match", [("lr_schedule", "exp", "lr_schedule must be one of"),
                                               ("lr_end_factor", 1.5, "lr_end_factor")])
def test_bad_learning_rate_schedule(field, value, match):
    with pytest.raises(ValueError, match=match):
        PPOConfig(**{field: value})
