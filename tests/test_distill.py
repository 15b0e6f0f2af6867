"""Distillation by DAgger (jaxclass/ppo/distill.py): the student learns the teacher's actions, the
teacher's share of control falls as scheduled, and the training CLI runs it before PPO with exact
resume across the stage boundary."""

import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from conftest import interrupt_after, reset_batch
from jaxclass import nets, train
from jaxclass.cli import train as train_cli
from jaxclass.ppo import DistillConfig, Phase, PPOConfig, checkpoint
from jaxclass.ppo.distill import make_distiller
from jaxclass.evaluation.rollout import run_episodes, run_network_episodes
from jaxclass.policies import network_policies
from jaxclass.sim import EnvParams, reset, step_batch

TARGET = jnp.array([0.6, -0.4, 0.3])


def constant_teacher():
    """A teacher whose action does not depend on the observation (the student must learn it), with
    a memory that counts the steps of its episode (it must restart with every episode)."""
    init = lambda obs, state, params: jnp.int32(0)
    act = lambda key, obs, state, params, c: (TARGET, c + 1)
    return init, act


@pytest.fixture(scope="module")
def distilled():
    config = PPOConfig(phases=(Phase(10**5, 1, 3),), num_envs=16, rollout_steps=16, minibatch_size=64, num_epochs=2,
                       updates_per_chunk=12)
    distill = DistillConfig(teacher="handcrafted", steps=12 * 256, learning_rate=1e-2)
    # episodes of 50 steps, never ended early (nothing is ever classified)
    env = EnvParams(min_targets=1, max_targets=3, max_steps=50, min_area_px=1e12)
    net_init, apply = nets.make("deepsets")
    t_init, t_act = constant_teacher()
    d = make_distiller(config, distill, env, reset, step_batch, apply, net_init, env.obs_dim, t_init, t_act)
    ds = jax.jit(d.init)(jax.random.PRNGKey(0))
    ds, metrics = jax.jit(d.update_chunk)(ds)
    return (config, distill), env, apply, ds, jax.tree_util.tree_map(np.asarray, metrics)


def test_student_learns_the_teacher_action(distilled):
    _, env, apply, ds, metrics = distilled
    assert metrics["bc_loss"][-1] < 0.1 * metrics["bc_loss"][0]
    obs, _ = reset_batch(jax.random.split(jax.random.PRNGKey(5), 32), env)
    mean, log_std, _ = jax.vmap(apply, in_axes=(None, 0, 0))(ds.params, obs.features, obs.mask)
    np.testing.assert_allclose(np.asarray(mean), np.broadcast_to(np.asarray(TARGET), mean.shape), atol=0.1)
    # the NLL term shrinks the std towards the (small) imitation error
    assert float(jnp.mean(log_std)) < -0.5 - 0.2
    assert np.all(np.isfinite(metrics["loss"]))


def test_teacher_share_falls_to_zero_halfway(distilled):
    (config, distill), *_, metrics = distilled
    beta = metrics["beta"]
    steps_before = np.arange(len(beta)) * config.steps_per_update
    np.testing.assert_allclose(beta, np.clip(1 - steps_before / (0.5 * distill.steps), 0, 1), atol=1e-6)
    assert metrics["teacher_share"][0] == 1.0 and metrics["teacher_share"][-1] == 0.0
    assert 0.0 < metrics["teacher_share"][3] < 1.0


def test_teacher_memory_restarts_with_each_episode(distilled):
    (config, _), *_, ds, _ = distilled
    steps = config.updates_per_chunk * config.rollout_steps  # 192 steps of 50-step episodes
    np.testing.assert_array_equal(np.asarray(ds.teacher_carry), np.full(config.num_envs, steps % 50))


def _self_teacher(apply, params):
    """A teacher that acts with `params`' own clipped mean: labels of zero imitation error for those parameters."""
    init = lambda obs, state, env: jnp.int32(0)
    act = lambda key, obs, state, env, c: (jnp.clip(apply(params, obs.features, obs.mask)[0], -1.0, 1.0), c)
    return init, act


@pytest.mark.slow  # its own distiller compiled (about 30 s); the train-level test_search one runs beside it in CI
def test_a_teacher_around_the_student_follows_its_updates():
    """`teacher_for`: the teacher is rebuilt around the student's parameters of each update (expert iteration: the
    search around the student). One gradient step per update, so each update's imitation loss is measured with the
    parameters its labels came from: zero for a self-teacher that follows the student, although the value loss moves
    the shared layers, and so the actions, away from where they started (a teacher frozen at the first parameters
    would be that far from the student)."""
    config = PPOConfig(phases=(Phase(10**5, 1, 3),), num_envs=8, rollout_steps=8, minibatch_size=64, num_epochs=1,
                       updates_per_chunk=6, vf_coef=1.0)
    distill = DistillConfig(teacher="handcrafted", steps=6 * 64, learning_rate=3e-2)
    env = EnvParams(min_targets=1, max_targets=3, max_steps=50, min_area_px=1e12)
    net_init, apply = nets.make("deepsets")
    params0 = net_init(jax.random.PRNGKey(0), env.obs_dim)
    d = make_distiller(config, distill, env, reset, step_batch, apply, net_init, env.obs_dim,
                       *_self_teacher(apply, params0), teacher_for=lambda p: _self_teacher(apply, p))
    ds, metrics = jax.jit(d.update_chunk)(jax.jit(d.init)(jax.random.PRNGKey(1), params0))
    bc = np.asarray(metrics["bc_loss"])
    assert np.all(bc < 1e-8), bc
    # on the states the rollout reached, the actions moved by 2e-4 to 8e-4 (squared, 4 initial seeds): a label of
    # the first parameters would cost that much, over 10^4 times the imitation loss measured
    act = lambda p: jnp.clip(jax.vmap(apply, in_axes=(None, 0, 0))(p, ds.obs.features, ds.obs.mask)[0], -1.0, 1.0)
    moved = float(jnp.mean(jnp.sum(jnp.square(act(ds.params) - act(params0)), axis=-1)))
    assert moved > 1e-5, moved


@pytest.mark.slow  # two whole-episode rollouts compiled (about 27 s on a slow CPU)
def test_network_episodes_match_run_episodes():
    env = EnvParams(min_targets=3, max_targets=3)
    init, _ = nets.make("deepsets")
    params = init(jax.random.PRNGKey(1), env.obs_dim)
    a = run_network_episodes(jax.random.PRNGKey(2), "deepsets", params, env, 4)
    stacked = jax.tree_util.tree_map(lambda x: x[None], params)
    b = run_episodes(jax.random.PRNGKey(2), network_policies("deepsets", stacked)[0], env, 4, True)
    np.testing.assert_array_equal(np.asarray(a["classified_series"]), np.asarray(b["classified_series"]))
    np.testing.assert_allclose(np.asarray(a["episode_return"]), np.asarray(b["episode_return"]), rtol=1e-5)


# test_train_cli's TINY plus distillation: the PPO phase's compilation is shared with those tests
TINY = train.TrainConfig().with_flags(phases=(Phase(4 * 512, 1, 2),), num_envs=16, rollout_steps=32, minibatch_size=256,
                                      num_epochs=1, updates_per_chunk=1, network="deepsets", teacher="handcrafted",
                                      distill_steps=2 * 512)


def _params(out):
    fresh = train.build(TINY, TINY.ppo.phases[0])[0]
    return checkpoint.load(out / "checkpoint.npz", fresh(train.seed_keys(TINY, 0)))[0]


@pytest.mark.slow
def test_cli_distills_then_trains_and_resumes_exactly(tmp_path, monkeypatch):
    full = tmp_path / "full"
    lines = []
    train.run(TINY, full, log=lambda msg, **_: lines.append(msg))
    rows = [json.loads(x) for x in (full / "metrics.jsonl").read_text().splitlines()]
    assert [r["phase"] for r in rows] == [0, 0, 1, 1, 1, 1]
    assert "bc_loss" in rows[0] and "pg_loss" in rows[2]
    assert sum(m.startswith("[distill") for m in lines) == 2

    cut = tmp_path / "cut"
    with pytest.raises(KeyboardInterrupt):
        train.run(TINY, cut, log=interrupt_after("[distill", 2))
    assert checkpoint.read_meta(cut / "checkpoint.npz")["phase"] == -1
    train.run(TINY, cut, resume=True, log=lambda *a, **k: None)
    for x, y in zip(jax.tree_util.tree_leaves(_params(full)), jax.tree_util.tree_leaves(_params(cut))):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-6, atol=1e-7)

    # Ctrl-C between the stages, while the PPO phase compiles: the distillation's last checkpoint
    # stands (not the distilled state under the PPO phase's name) and the run resumes exactly
    between, real = tmp_path / "between", train.compiled.build_stage

    def interrupted(config, stage):
        if not stage.is_distill:
            raise KeyboardInterrupt
        return real(config, stage)

    monkeypatch.setattr(train.compiled, "build_stage", interrupted)
    with pytest.raises(KeyboardInterrupt):
        train.run(TINY, between, log=lambda *a, **k: None)
    monkeypatch.setattr(train.compiled, "build_stage", real)
    assert checkpoint.read_meta(between / "checkpoint.npz")["phase"] == -1
    train.run(TINY, between, resume=True, log=lambda *a, **k: None)
    for x, y in zip(jax.tree_util.tree_leaves(_params(full)), jax.tree_util.tree_leaves(_params(between))):
        np.testing.assert_allclose(np.asarray(x), np.asarray(y), rtol=1e-6, atol=1e-7)


def test_teacher_must_be_named():
    with pytest.raises(ValueError, match="DistillConfig.teacher must name a policy"):
        DistillConfig(steps=100)
    with pytest.raises(ValueError, match="DistillConfig.teacher must be 'handcrafted', 'search' or a shipped policy"):
        train.build_distill(train.TrainConfig(ppo=PPOConfig(phases=(Phase(100, 1, 2),)),
                                              distill=DistillConfig(teacher="nobody", steps=100)))


def test_cli_unknown_teacher_exits_2():
    import subprocess
    import sys
    p = subprocess.run([sys.executable, "-m", "jaxclass.train", "--teacher", "nobody", "--distill-steps", "100"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "DistillConfig.teacher must be 'handcrafted', 'search' or a shipped policy" in p.stderr


def test_label_weights_have_mean_one_and_a_cap():
    """`label_weight="search_gain"`: raw gains -> weights of mean 1 over the minibatch, capped, hand-worked."""
    from jaxclass.ppo.config import GAIN_WEIGHT_CAP
    from jaxclass.ppo.distill import label_weights

    np.testing.assert_allclose(np.asarray(label_weights(jnp.array([0.0, 1.0, 3.0]))), [0.0, 0.75, 2.25], rtol=1e-6)
    big = np.asarray(label_weights(jnp.array([100.0] + [0.0] * 19)))  # one state with all the gain: 20 -> the cap
    assert big[0] == GAIN_WEIGHT_CAP and np.all(big[1:] == 0.0)
    assert np.all(np.asarray(label_weights(jnp.zeros(4))) == 0.0)  # nothing found: nothing to imitate
    # a non-finite or negative gain counts as none, and never turns the loss into NaN
    np.testing.assert_allclose(np.asarray(label_weights(jnp.array([jnp.nan, -1.0, 2.0, jnp.inf]))),
                               [0.0, 0.0, 4.0, 0.0])  # raw [0, 0, 2, 0], mean 0.5


def _alternating_teacher():
    """A teacher that labels TARGET on even steps of its episode with weight 1 and -TARGET on odd steps with
    weight 0: a uniform loss learns their mean (about 0), a weighted one learns TARGET."""
    init = lambda obs, state, params: (jnp.int32(0), jnp.float32(0.0))

    def act(key, obs, state, params, c):
        even = c[0] % 2 == 0
        return jnp.where(even, 1.0, -1.0) * TARGET, (c[0] + 1, jnp.where(even, 1.0, 0.0))

    return init, act


@pytest.mark.parametrize("weighted", [False, True])
def test_weighted_labels_teach_only_where_they_weigh(weighted):
    config = PPOConfig(phases=(Phase(10**5, 1, 3),), num_envs=16, rollout_steps=16, minibatch_size=64, num_epochs=2,
                       updates_per_chunk=12)
    distill = DistillConfig(teacher="search", steps=12 * 256, learning_rate=1e-2,
                            label_weight="search_gain" if weighted else "uniform")
    env = EnvParams(min_targets=1, max_targets=3, max_steps=50, min_area_px=1e12)
    net_init, apply = nets.make("deepsets")
    t_init, t_act = _alternating_teacher()
    d = make_distiller(config, distill, env, reset, step_batch, apply, net_init, env.obs_dim, t_init, t_act,
                       teacher_weight=(lambda c: c[1]) if weighted else None)
    ds, metrics = jax.jit(d.update_chunk)(jax.jit(d.init)(jax.random.PRNGKey(0)))
    obs, _ = reset_batch(jax.random.split(jax.random.PRNGKey(5), 32), env)
    mean = np.asarray(jax.vmap(apply, in_axes=(None, 0, 0))(ds.params, obs.features, obs.mask)[0])
    want = np.asarray(TARGET) if weighted else np.zeros(3)
    np.testing.assert_allclose(mean, np.broadcast_to(want, mean.shape), atol=0.15)
    if weighted:  # the mean raw weight of the visited steps: half of them weigh 1
        np.testing.assert_allclose(np.asarray(metrics["teacher_gain"]), 0.5, atol=0.02)
    assert np.all(np.isfinite(np.asarray(metrics["loss"])))


def test_label_weight_is_checked_before_anything_compiles():
    with pytest.raises(ValueError, match="DistillConfig.label_weight must be 'uniform' or 'search_gain'"):
        DistillConfig(teacher="search", steps=10, label_weight="gain")
    with pytest.raises(ValueError, match="label_weight='search_gain' weighs the 'search' teacher's labels"):
        DistillConfig(teacher="handcrafted", steps=10, label_weight="search_gain")
    config = PPOConfig(phases=(Phase(100, 1, 2),), num_envs=4, rollout_steps=4, minibatch_size=16)
    net_init, apply = nets.make("deepsets")
    env = EnvParams()
    with pytest.raises(ValueError, match="needs teacher_weight"):
        make_distiller(config, DistillConfig(teacher="search", steps=10, label_weight="search_gain"), env, reset,
                       step_batch, apply, net_init, env.obs_dim, *constant_teacher())
    ap = train_cli.make_parser()
    args = ap.parse_args(["--teacher", "search", "--distill-steps", "4096", "--label-weight", "search_gain"])
    cfg = train_cli.config_from_args(args, ap)
    assert cfg.distill.label_weight == "search_gain" and type(cfg).from_dict(cfg.to_dict()) == cfg
