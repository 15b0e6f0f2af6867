"""Polyak averaging of the student's weights over a distillation (`DistillConfig.weight_average`,
jaxclass/ppo/distill.py): the average is the exponential moving average of the live parameters,
recomputed here in NumPy update by update; the live student learns exactly as without it; the PPO
phases start from the average; the live weights are kept beside; a resumed run is exact."""

import json

import jax
import numpy as np
import pytest

from conftest import interrupt_after
from jaxclass import nets, train
from jaxclass.cli import train as train_cli
from jaxclass.policies import load_policy
from jaxclass.ppo import DistillConfig, Phase, PPOConfig, checkpoint
from jaxclass.ppo.distill import AveragedDistillState, DistillState, distilled_params, make_distiller, polyak
from jaxclass.sim import EnvParams, reset, step_batch
from jaxclass.train.loop import LIVE_STUDENT, POLICY

DECAY = 0.6
UPDATES = 4


def test_polyak_hand_worked():
    avg = {"w": np.array([1.0, 2.0], np.float32), "b": np.float32(-4.0)}
    new = polyak(avg, {"w": np.array([3.0, 6.0], np.float32), "b": np.float32(4.0)}, 0.75)
    np.testing.assert_allclose(np.asarray(new["w"]), [1.5, 3.0])
    np.testing.assert_allclose(float(new["b"]), -2.0)
    assert new["w"].dtype == np.float32


def _distiller(decay):
    config = PPOConfig(phases=(Phase(10**5, 1, 3),), num_envs=8, rollout_steps=8, minibatch_size=32, num_epochs=1,
                       updates_per_chunk=UPDATES)
    distill = DistillConfig(teacher="handcrafted", steps=UPDATES * 64, learning_rate=1e-2, weight_average=decay)
    env = EnvParams(min_targets=1, max_targets=3, max_steps=20)
    net_init, apply = nets.make("deepsets")
    teacher = (lambda obs, state, params: np.int32(0),
               lambda key, obs, state, params, c: (jax.numpy.array([0.6, -0.4, 0.3]), c + 1))
    return make_distiller(config, distill, env, reset, step_batch, apply, net_init, env.obs_dim, *teacher)


@pytest.fixture(scope="module")
def runs():
    """The same stage, from the same key, with and without the average, one update at a time."""
    out = {}
    for decay in (0.0, DECAY):
        d = _distiller(decay)
        ds, update = jax.jit(d.init)(jax.random.PRNGKey(3)), jax.jit(d.update)
        states, metrics = [ds], []
        for _ in range(UPDATES):
            ds, m = update(ds)
            states.append(ds)
            metrics.append(m)
        out[decay] = states, metrics
    return out


def test_the_average_is_the_moving_average_of_the_live_weights(runs):
    states, metrics = runs[DECAY]
    assert isinstance(states[-1], AveragedDistillState)
    leaves = lambda tree: [np.asarray(x, np.float64) for x in jax.tree_util.tree_leaves(tree)]
    want = leaves(states[0].params)  # the average starts at the stage's initial weights
    for k, ds in enumerate(states[1:]):
        want = [DECAY * a + (1 - DECAY) * p for a, p in zip(want, leaves(ds.params))]
        for got, w in zip(leaves(ds.avg_params), want):
            np.testing.assert_allclose(got, w, rtol=1e-5, atol=1e-6)
        gap = np.sqrt(sum(np.sum((a - p) ** 2) for a, p in zip(leaves(ds.avg_params), leaves(ds.params))))
        np.testing.assert_allclose(float(metrics[k]["average_gap"]), gap, rtol=1e-4)
        assert gap > 0.0  # the student moved: the average trails it
    assert distilled_params(states[-1]) is states[-1].avg_params


def test_the_live_student_learns_exactly_as_without_the_average(runs):
    plain, averaged = runs[0.0][0][-1], runs[DECAY][0][-1]
    assert type(plain) is DistillState and distilled_params(plain) is plain.params
    for x, y in zip(jax.tree_util.tree_leaves(plain.params), jax.tree_util.tree_leaves(averaged.params)):
        np.testing.assert_array_equal(np.asarray(x), np.asarray(y))
    assert "average_gap" not in runs[0.0][1][0]


@pytest.mark.parametrize("bad", [1.0, -0.1, float("nan"), "0.9"])
def test_bad_decay_names_the_field(bad):
    with pytest.raises(ValueError, match=r"DistillConfig.weight_average must be"):
        DistillConfig(teacher="handcrafted", steps=10, weight_average=bad)


def test_the_flag_sets_it_and_the_settings_round_trip():
    ap = train_cli.make_parser()
    args = ap.parse_args(["--teacher", "handcrafted", "--distill-steps", "4096", "--weight-average", "0.95"])
    cfg = train_cli.config_from_args(args, ap)
    assert cfg.distill.weight_average == 0.95
    assert type(cfg).from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
    assert train.TrainConfig().distill.weight_average == 0.0  # off by default: the recorded runs unchanged


# test_distill's TINY with the average (nearly 1: the average stays at the warm start's weights, far from the
# live student's) and a PPO phase that cannot move the weights it starts from
TINY = train.TrainConfig().with_flags(phases=(Phase(2 * 512, 1, 2),), num_envs=16, rollout_steps=32, minibatch_size=256,
                                      num_epochs=1, updates_per_chunk=1, network="deepsets", teacher="handcrafted",
                                      distill_steps=3 * 512, distill_learning_rate=1e-2, learning_rate=1e-12,
                                      weight_average=0.999)


def _leaves(path):
    return [np.asarray(x) for x in jax.tree_util.tree_leaves(load_policy(path).params)]


@pytest.mark.slow  # a distillation and a PPO phase compiled, run twice (about 56 s on a slow CPU)
def test_ppo_starts_from_the_average_and_the_live_weights_are_kept(tmp_path):
    full, lines = tmp_path / "full", []
    train.run(TINY, full, log=lambda msg, **_: lines.append(msg))
    final, live = _leaves(full / POLICY), _leaves(full / LIVE_STUDENT / POLICY)
    start = [np.asarray(x) for x in jax.tree_util.tree_leaves(
        nets.make("deepsets").init(jax.random.split(train.seed_keys(TINY, -1)[0], 3)[0], TINY.env.obs_dim))]
    # the average: 0.999^3 of the start (the fresh network of the stage's key) plus 0.3% of the student's path
    moved = max(np.max(np.abs(a - b)) for a, b in zip(live, start))
    assert moved > 1e-3
    assert max(np.max(np.abs(a - b)) for a, b in zip(final, start)) < 0.01 * moved
    assert any("live student" in m for m in lines)

    cut = tmp_path / "cut"  # Ctrl-C inside the distillation: the average resumes with the rest
    with pytest.raises(KeyboardInterrupt):
        train.run(TINY, cut, log=interrupt_after("[distill", 2))
    assert checkpoint.read_meta(cut / "checkpoint.npz")["phase"] == -1
    train.run(TINY, cut, resume=True, log=lambda *a, **k: None)
    for a, b in zip(final + live, _leaves(cut / POLICY) + _leaves(cut / LIVE_STUDENT / POLICY)):
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-7)
