"""The black-box classifier model (paper §V-A): ordering of evidence and its failure cases."""

import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.sim import EnvParams
from jaxclass.sim.classifier import classify, evidence, project_trapezoids

P = EnvParams(max_targets=3)
DRONE = jnp.array([20.0, 25.0])


def _classify(params, targets, yaw=0.0, u=None, cls=None):
    """targets: list of (x, y, heading); returns probs (M, C), detected (M,)."""
    m = params.max_targets
    pos = np.full((m, 2), -100.0, np.float32)
    heading = np.zeros(m, np.float32)
    active = np.zeros(m, bool)
    for i, (x, y, h) in enumerate(targets):
        pos[i], heading[i], active[i] = (x, y), h, True
    cls = np.zeros(m, np.int32) if cls is None else np.asarray(cls, np.int32)
    noise = jnp.full((m,), 0.5) if u is None else jnp.asarray(u, jnp.float32)
    probs, det = classify(DRONE, jnp.asarray(yaw), jnp.asarray(pos), jnp.asarray(heading), jnp.asarray(cls),
                          jnp.asarray(active), noise, params)
    return np.asarray(probs), np.asarray(det)


def true_prob(params, x, y, heading, **kw):
    probs, det = _classify(params, [(x, y, heading)], **kw)
    return probs[0, 0], det[0]


def test_frontal_close_beats_oblique_beats_far():
    frontal_close, d1 = true_prob(P, 24.0, 25.0, np.pi)  # 4 m ahead, facing the drone
    oblique, d2 = true_prob(P, 24.0, 25.0, np.pi - np.radians(60))
    far, d3 = true_prob(P, 32.0, 25.0, np.pi)  # 12 m ahead
    assert d1 and d2 and d3
    assert frontal_close > oblique > 0.5
    assert frontal_close > far > 0.5


def test_from_behind_out_of_view_and_occluded_give_uniform():
    behind, det_b = true_prob(P, 24.0, 25.0, 0.0)  # faces away from the drone
    out, det_o = true_prob(P, 16.0, 25.0, 0.0)  # behind the drone, facing it
    probs, det = _classify(P, [(23.0, 25.0, np.pi), (24.2, 25.0, np.pi)])  # second hidden by first
    assert not det_b and not det_o and det[0] and not det[1]
    np.testing.assert_allclose([behind, out, probs[1, 0]], 0.5)
    assert probs[0, 0] > 0.5


def test_too_close_is_penalised_for_leaving_the_image():
    close, _ = true_prob(P, 21.5, 25.0, np.pi)  # 1.5 m: the plate does not fit the image
    ok, _ = true_prob(P, 24.0, 25.0, np.pi)
    assert close < ok


def test_evidence_matches_formula_on_a_frontal_view():
    trap = project_trapezoids(DRONE, jnp.asarray(0.0), jnp.array([[24.0, 25.0]]), jnp.array([np.pi]), P)
    assert float(trap.skew[0]) < 1e-4  # frontal: both vertical sides have the same length
    # hand computation: the plate's corners, projected with the pinhole model
    f, cx, cy = P.focal_px, P.image_width / 2, P.image_height / 2
    cp, sp = np.cos(P.camera_pitch), np.sin(P.camera_pitch)

    def px(x, y, z):
        rx, ry, rz = x - 20.0, y - 25.0, z - P.drone_altitude
        depth = cp * rx - sp * rz
        return cx + f * (-ry) / depth, cy + f * (-sp * rx - cp * rz) / depth

    (u0, v0), (u1, _), (_, v3) = px(24, 25.6, 0), px(24, 24.4, 0), px(24, 25.6, P.target_height)
    # a frontal plate is a true trapezoid: the top and bottom edges are horizontal
    _, v2 = px(24, 24.4, P.target_height)
    u3, _ = px(24, 25.6, P.target_height)
    u2, _ = px(24, 24.4, P.target_height)
    area = 0.5 * (abs(u1 - u0) + abs(u2 - u3)) * abs(v0 - v3)
    np.testing.assert_allclose(float(trap.area[0]), area, rtol=1e-4)
    e = float(evidence(trap, P)[0])
    np.testing.assert_allclose(e, min(area / P.area_ref_px, 1.0), rtol=1e-4)
    p_top, _ = true_prob(P, 24.0, 25.0, np.pi)
    np.testing.assert_allclose(p_top, 0.5 + (P.p_max - 0.5) * e, rtol=1e-5)


def test_error_rate_gives_wrong_readings():
    p = P.replace(error_rate=0.3)
    right, _ = _classify(p, [(24.0, 25.0, np.pi)], u=[0.5, 0.5, 0.5])
    wrong, _ = _classify(p, [(24.0, 25.0, np.pi)], u=[0.1, 0.5, 0.5])
    assert right[0, 0] > 0.5 and wrong[0, 1] > 0.5
    np.testing.assert_allclose(wrong[0, 1], right[0, 0], rtol=1e-6)  # same confidence, wrong class


@pytest.mark.parametrize("c", [3, 5])
def test_many_classes(c):
    p = EnvParams(max_targets=3, num_classes=c, error_rate=0.5)
    probs, det = _classify(p, [(24.0, 25.0, np.pi), (26.0, 21.0, np.pi)], cls=[c - 1, 1, 0])
    np.testing.assert_allclose(probs.sum(-1), 1.0, rtol=1e-6)
    assert det[0] and probs[0].argmax() == c - 1 and probs[0, c - 1] > 1.0 / c
    # wrong readings are spread over all the other classes
    us = np.linspace(0.0, 0.5, 200, endpoint=False)
    reads = [
        _classify(p, [(24.0, 25.0, np.pi)], u=[u, 0.5, 0.5], cls=[0, 0, 0])[0][0].argmax() for u in us[::10]
    ]
    assert set(reads) == set(range(1, c))
