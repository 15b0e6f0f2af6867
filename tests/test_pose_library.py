"""Pose-library observation model: built from the synthetic model, it reads the same at grid poses."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass.sim import EnvParams, reset, step
from jaxclass.sim.classifier import classify
from jaxclass.sim.pose_library import relative_pose
from scripts.build_pose_library import build_library

D = np.linspace(1.0, 15.0, 29)
B = np.radians(np.linspace(-60, 60, 25))
ORI = np.radians(np.linspace(-180, 180, 37))


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    path = tmp_path_factory.mktemp("lib") / "lib.npz"
    np.savez(path, **build_library(EnvParams(), D, B, ORI))
    return str(path)


def _target_at(i, j, k):
    d, b, o = D[i], B[j], ORI[k]
    pos = np.array([d * np.cos(b), d * np.sin(b)], np.float32) + 20.0
    heading = np.arctan2(-(pos[1] - 20.0), -(pos[0] - 20.0)) + o
    return pos, np.float32(heading)


def test_readings_match_synthetic_model_at_grid_poses(library):
    synth = EnvParams(max_targets=1, error_rate=0.0)
    lib = synth.replace(pose_library=library)
    rng = np.random.default_rng(0)
    drone = jnp.array([20.0, 20.0])
    hits = 0
    for _ in range(60):
        i, j, k = rng.integers(len(D)), rng.integers(len(B)), rng.integers(len(ORI))
        pos, heading = _target_at(i, j, k)
        cls = jnp.array([rng.integers(2)], jnp.int32)
        args = (drone, jnp.asarray(0.0), jnp.asarray(pos)[None], jnp.asarray([heading]), cls, jnp.ones(1, bool),
                jnp.ones(1))
        p_syn, det_syn = classify(*args, synth)
        p_lib, det_lib = classify(*args, lib)
        np.testing.assert_allclose(p_lib, p_syn, atol=1e-4)
        assert bool(det_lib[0]) == bool(det_syn[0])
        hits += int(det_syn[0])
    assert hits > 5  # some grid poses carried evidence: the comparison covers more than uniforms
    d, b, o = relative_pose(drone, jnp.asarray(0.0), jnp.asarray(pos)[None], jnp.asarray([heading]))
    np.testing.assert_allclose([float(d[0]), float(b[0]), float(o[0])],
                               [D[i], B[j], (ORI[k] + np.pi) % (2 * np.pi) - np.pi], atol=1e-4)


def test_occlusion_still_applies(library):
    p = EnvParams(max_targets=2, error_rate=0.0, pose_library=library)
    pos = jnp.array([[23.0, 20.0], [24.2, 20.0]])  # the second right behind the first
    probs, det = classify(jnp.array([20.0, 20.0]), jnp.asarray(0.0), pos, jnp.array([np.pi, np.pi]),
                          jnp.array([0, 0]), jnp.ones(2, bool), jnp.ones(2), p)
    assert bool(det[0]) and not bool(det[1])
    np.testing.assert_allclose(probs[1], 0.5)


def test_step_with_library_under_jit(library):
    p = EnvParams(max_targets=4, pose_library=library)
    _, s = reset(jax.random.PRNGKey(0), p)
    out = jax.jit(step)(jax.random.PRNGKey(1), s, jnp.zeros(3), p)
    assert all(bool(jnp.all(jnp.isfinite(x))) for x in jax.tree_util.tree_leaves(out[1]))
