"""Domain randomisation on reset (paper §V-C)."""

import jax
import numpy as np
import pytest

from jaxclass.sim import EnvParams, reset


@pytest.fixture(scope="module", params=[EnvParams(), EnvParams(max_targets=40, min_targets=30, randomize_beliefs=True)])
def batch(request):
    p = request.param
    _, s = jax.jit(jax.vmap(reset, in_axes=(0, None)), static_argnums=1)(jax.random.split(jax.random.PRNGKey(3), 2000), p)
    return p, jax.tree_util.tree_map(np.asarray, s)


def test_counts_uniform_in_range(batch):
    p, s = batch
    n = s.active.sum(1)
    assert n.min() == p.min_targets and n.max() == p.max_targets
    counts = np.bincount(n - p.min_targets, minlength=p.max_targets - p.min_targets + 1)
    expected = len(n) / len(counts)
    assert np.all(np.abs(counts - expected) < 5 * np.sqrt(expected))
    # active slots come first
    assert np.all(np.diff(s.active.astype(int), axis=1) <= 0)


def test_targets_inside_and_not_overlapping(batch):
    p, s = batch
    r = p.target_radius
    pos = np.where(s.active[..., None], s.target_pos, np.nan)
    assert np.nanmin(pos) >= r and np.nanmax(pos) <= p.arena_size - r
    d = np.linalg.norm(pos[:, :, None] - pos[:, None], axis=-1)
    d[:, np.arange(p.max_targets), np.arange(p.max_targets)] = np.inf
    assert np.nanmin(d) >= 2 * r
    assert np.all((s.drone_pos >= 0) & (s.drone_pos <= p.arena_size))


def test_velocities_static_subset_and_headings(batch):
    p, s = batch
    act = s.active
    speed = np.abs(s.target_vel[act])
    assert speed.max() <= p.target_speed_max + 1e-6
    static = s.target_static[act]
    assert abs(static.mean() - p.static_fraction) < 0.03
    assert np.all(s.target_vel[act][static] == 0)
    moving = ~static
    np.testing.assert_allclose(np.abs(s.target_vel[act][moving]).mean(), p.target_speed_mean, atol=0.03)
    h = np.arctan2(s.target_vel[act][moving][:, 1], s.target_vel[act][moving][:, 0])
    np.testing.assert_allclose(np.cos(s.target_heading[act][moving] - h), 1.0, atol=1e-5)
    # classes roughly balanced
    np.testing.assert_allclose(np.bincount(s.target_class[act]) / act.sum(), 1.0 / p.num_classes, atol=0.03)


def test_beliefs(batch):
    p, s = batch
    np.testing.assert_allclose(s.belief.sum(-1), 1.0, rtol=1e-5)
    assert s.belief.max() < p.b_max
    if p.randomize_beliefs:
        assert s.belief[s.active].std() > 0.01
    else:
        np.testing.assert_allclose(s.belief, 1.0 / p.num_classes)
    assert not s.classified.any() and np.all(s.time_step == 0)
