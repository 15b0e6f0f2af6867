"""Novel-view fusion (`EnvParams(fusion="novel_view")`, `jaxclass.sim.fusion`): hand-worked views
and weights, and inside the step: a repeated view counts once, a new view counts again, and the
paper's rule is conflation of every reading."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from conftest import make_state
from jaxclass.sim import EnvParams, conflate, transition
from jaxclass.sim.env import StepNoise
from jaxclass.sim.fusion import fusion_weight, view_of

NOVEL = EnvParams(max_targets=2, error_rate=0.0, fusion="novel_view")


def test_view_by_hand():
    targets = jnp.array([[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]])
    v = np.asarray(view_of(jnp.array([10.0, 0.0]), targets, jnp.array([0.0, math.pi / 2, math.pi])))
    # in front of the first (bearing 0); 90 deg to the right of the second (heading +y);
    # behind the third, seen from (10, 0): atan2(-1, 9) - pi, wrapped
    np.testing.assert_allclose(v[0], [0.0, math.log(10.0)], atol=1e-5)
    np.testing.assert_allclose(v[1], [-math.pi / 2, math.log(10.0)], atol=1e-5)
    np.testing.assert_allclose(v[2], [math.atan2(-1.0, 9.0) + math.pi, math.log(math.hypot(9.0, 1.0))], atol=1e-5)


def test_weights_by_hand():
    a, r = NOVEL.fusion_angle, NOVEL.fusion_log_distance
    last = jnp.zeros((6, 2))
    view = jnp.array([[0.0, 0.0], [0.5 * a, 0.0], [0.0, r], [0.3 * a, 0.4 * r], [2 * math.pi - 0.5 * a, 0.0],
                      [0.0, 0.0]])
    seen = jnp.array([True, True, True, True, True, False])
    w = np.asarray(fusion_weight(view, last, seen, NOVEL))
    # same view: 0; half the angle: 0.5; the distance scale: 1; a 3-4-5 step: 0.5; the angle wraps; unseen: 1
    np.testing.assert_allclose(w, [0.0, 0.5, 1.0, 0.5, 0.5, 1.0], atol=1e-5)
    np.testing.assert_array_equal(np.asarray(fusion_weight(view, last, seen, EnvParams())), np.ones(6))
    with pytest.raises(ValueError, match=r"EnvParams.fusion must be one of \('conflation', 'novel_view'\)"):
        EnvParams(fusion="average")
    with pytest.raises(ValueError, match="EnvParams.fusion_angle must be finite and in"):
        EnvParams(fusion_angle=0.0)


_step = jax.jit(transition)


def _hover(params, state, steps):
    """Beliefs of target 0 after each of `steps` steps of a hovering drone (no random draws)."""
    noise = StepNoise(wrong_u=jnp.ones(params.max_targets))
    out = []
    for _ in range(steps):
        state, *_ = _step(state, jnp.zeros(3), noise, params)
        out.append(np.asarray(state.belief[0]))
    return state, out


@pytest.mark.parametrize("fusion", ["conflation", "novel_view"])
def test_a_repeated_view_counts_once_with_novel_view_fusion(fusion):
    """A standing target 6 m in front of a hovering drone: the paper's rule fuses every frame;
    novel-view fusion the first frame only (the belief then stays), until the view changes."""
    params = NOVEL.replace(fusion=fusion, b_max=0.999)
    state = make_state(params, drone_pos=(20.0, 25.0), targets=[{"pos": (26.0, 25.0), "heading": math.pi, "cls": 1}])
    state, beliefs = _hover(params, state, 3)
    first = np.asarray(state.measurement[0])
    assert first[1] > 0.5  # the target was read
    np.testing.assert_allclose(beliefs[0], first, rtol=1e-5)  # from uniform, one reading is the reading
    if fusion == "conflation":
        np.testing.assert_allclose(beliefs[1], np.asarray(conflate(first, first)), rtol=1e-5)
        assert beliefs[2][1] > beliefs[1][1] > beliefs[0][1]
    else:
        np.testing.assert_allclose(beliefs[2], beliefs[0], rtol=1e-6)
        assert bool(state.view_seen[0]) and not bool(state.view_seen[1])  # padding takes no part
        # the drone moves round the target by the angle scale: one more full reading
        a = params.fusion_angle
        moved = state.replace(drone_pos=jnp.array([26.0 - 6.0 * math.cos(a), 25.0 + 6.0 * math.sin(a)]),
                              drone_yaw=jnp.asarray(-a, jnp.float32))
        moved, after = _hover(params, moved, 1)
        p = np.asarray(moved.measurement[0])
        assert p[1] > 0.5
        np.testing.assert_allclose(after[0], np.asarray(conflate(beliefs[0], p)), rtol=1e-4)


def _top(p, c=10):
    """The paper's reading rule by hand: p on digit 0, the rest spread evenly."""
    return np.array([p] + [(1 - p) / (c - 1)] * (c - 1))


def _info(p):
    """1 - H(p) / log C in plain NumPy."""
    return 1.0 + float(np.sum(p * np.log(p))) / math.log(p.size)


def _fuse_all(pool_name, readings, prior=None, weights=None):
    """Pool `readings` (one target, one per step) with `jaxclass.sim.fusion.pool`; returns the
    belief after each."""
    from jaxclass.sim.fusion import pool
    params = EnvParams(num_classes=10, fusion_pool=pool_name)
    c = 10
    belief = jnp.full((1, c), 1.0 / c) if prior is None else jnp.asarray(prior)[None]
    ev, ew = jnp.zeros((1, c)), jnp.zeros(1)
    out = []
    for i, p in enumerate(readings):
        w = jnp.ones(1) if weights is None else jnp.asarray([weights[i]])
        belief, ev, ew = pool(belief, ev, ew, jnp.asarray(p, jnp.float32)[None], w, params)
        out.append(np.asarray(belief[0]))
    return out


def test_pooling_by_hand():
    """Mean pooling is the information-weighted geometric mean of the readings (computed here in
    NumPy), best keeps the most informative one, product is conflation; one reading is the reading."""
    a, b = _top(0.9), np.roll(_top(0.6), 3)  # b reads digit 3
    for name in ("product", "mean", "best"):
        np.testing.assert_allclose(_fuse_all(name, [a])[0], a, rtol=1e-5)
    ia, ib = _info(a), _info(b)
    logit = (ia * np.log(a) + ib * np.log(b)) / (ia + ib)
    expect = np.exp(logit) / np.exp(logit).sum()
    np.testing.assert_allclose(_fuse_all("mean", [a, b])[1], expect, rtol=1e-4)
    np.testing.assert_allclose(_fuse_all("best", [a, b])[1], a, rtol=1e-5)  # b is less informative
    np.testing.assert_allclose(_fuse_all("best", [b, a])[1], a, rtol=1e-5)
    np.testing.assert_allclose(_fuse_all("product", [a, b])[1], a * b / np.sum(a * b), rtol=1e-5)
    # a non-uniform starting belief multiplies the pooled reading
    prior = np.linspace(1.0, 2.0, 10) / np.linspace(1.0, 2.0, 10).sum()
    got = _fuse_all("mean", [a, b], prior=prior)[1]
    np.testing.assert_allclose(got, prior * expect / np.sum(prior * expect), rtol=1e-4)


@pytest.mark.parametrize("name", ["mean", "best"])
def test_a_repeated_reading_never_passes_what_it_says_alone(name):
    """The failure the pools are for: readings of 0.6 on the same wrong digit. Conflation passes
    b_max = 0.95 after two; mean and best pooling stay at 0.6 however many there are, and a
    uniform reading (a far target) changes nothing."""
    wrong = np.roll(_top(0.6), 7)
    assert np.max(_fuse_all("product", [wrong, wrong])[1]) > 0.95
    beliefs = _fuse_all(name, [wrong] * 6 + [np.full(10, 0.1)])
    for bel in beliefs:
        np.testing.assert_allclose(bel, wrong, rtol=1e-4)
    # a zero-weight reading (a repeated view under novel-view fusion) changes nothing either
    np.testing.assert_allclose(_fuse_all(name, [wrong, _top(0.99)], weights=[1.0, 0.0])[1], wrong, rtol=1e-4)
    with pytest.raises(ValueError, match=r"EnvParams.fusion_pool must be one of \('product', 'mean', 'best'\)"):
        EnvParams(fusion_pool="max")


def test_mean_pooling_inside_the_step():
    """In `transition`: a hovering drone's identical readings of a standing target leave the belief
    at the first reading with mean pooling (the paper's rule keeps multiplying them), and the
    pooled evidence is the log of that reading."""
    params = NOVEL.replace(fusion="conflation", fusion_pool="mean", b_max=0.999)
    state = make_state(params, drone_pos=(20.0, 25.0), targets=[{"pos": (26.0, 25.0), "heading": math.pi, "cls": 1}])
    state, beliefs = _hover(params, state, 3)
    first = np.asarray(state.measurement[0])
    assert first[1] > 0.5
    for bel in beliefs:
        np.testing.assert_allclose(bel, first, rtol=1e-5)
    np.testing.assert_allclose(np.asarray(state.evidence[0]), np.log(first), rtol=1e-5)
    assert float(state.evidence_weight[0]) > 0 and float(state.evidence_weight[1]) == 0.0  # padding
