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
