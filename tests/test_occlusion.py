"""Line of sight: hand-worked cases and a brute-force cross-check of the ray-cylinder test."""

import jax
import jax.numpy as jnp
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from jaxclass.sim import EnvParams
from jaxclass.sim.camera import camera_centre
from jaxclass.sim.occlusion import line_of_sight, segment_hits_cylinder

P = EnvParams(max_targets=4)
R, H = P.target_radius, P.target_height
CAM = camera_centre(jnp.array([10.0, 25.0]), P)  # (10, 25, 4 m)


def los(targets, active=None):
    pos = jnp.asarray(targets, jnp.float32)
    act = jnp.ones(pos.shape[0], bool) if active is None else jnp.asarray(active)
    return np.asarray(line_of_sight(CAM, pos, act, P))


def test_target_right_behind_another_is_hidden():
    # Ray to (19.5, 25, 0.9) enters the front cylinder's radius at x = 17.4 m, where it is
    # 4 - (7.4 / 9.5) * 3.1 = 1.59 m high, below the 1.8 m top: blocked.
    assert los([[18.0, 25.0], [19.5, 25.0]]).tolist() == [True, False]


def test_target_far_behind_is_seen_over_the_top():
    # Ray to (30, 25, 0.9) is 4 - (7.4 / 20) * 3.1 = 2.85 m high at x = 17.4 m: above the top.
    assert los([[18.0, 25.0], [30.0, 25.0]]).tolist() == [True, True]


def test_target_beside_another_is_seen():
    # 1.5 m to the side: the ray's horizontal distance to the other axis is > r everywhere.
    assert los([[18.0, 25.0], [19.5, 26.5]]).tolist() == [True, True]


def test_padding_never_occludes():
    targets = [[18.0, 25.0], [19.5, 25.0], [14.0, 25.0], [16.0, 25.0]]
    # slot 0 is padding sitting exactly on the ray to slot 1
    vis = los(targets, active=[False, True, False, False])
    assert vis[1]


def test_target_does_not_occlude_itself():
    assert los([[18.0, 25.0]] + [[-100.0, -100.0]] * 3, active=[True, False, False, False])[0]


def _brute_force(start, end, axis, n=20001):
    s = np.linspace(0.0, 1.0, n)[:, None]
    pts = start + s * (end - start)
    inside = (np.hypot(pts[:, 0] - axis[0], pts[:, 1] - axis[1]) <= R) & (pts[:, 2] >= 0) & (pts[:, 2] <= H)
    return inside.any(), inside


hits = jax.jit(lambda a, b, c: segment_hits_cylinder(a, b, c, R, H))


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
)
def test_segment_test_matches_dense_sampling(a, b):
    start = np.array([a[0], a[1], a[2] + 1.0])
    end = np.array([b[0], b[1], b[2] + 1.0])
    axis = np.zeros(2)
    any_hit, inside = _brute_force(start, end, axis)
    got = bool(hits(jnp.asarray(start, jnp.float32), jnp.asarray(end, jnp.float32), jnp.asarray(axis, jnp.float32)))
    if any_hit == got:
        return
    # disagreement only for grazing segments, where sampling misses a sliver: check margins
    s = np.linspace(0.0, 1.0, 20001)[:, None]
    pts = start + s * (end - start)
    margin = np.minimum(R - np.hypot(pts[:, 0], pts[:, 1]), np.minimum(pts[:, 2], H - pts[:, 2]))
    assert abs(margin.max()) < 1e-3, (start, end, got, margin.max())
