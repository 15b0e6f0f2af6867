"""Conflation (paper eq. 2) and normalised entropy against NumPy references and algebraic laws."""

import jax
import jax.numpy as jnp
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from jaxclass.sim import conflate, entropy, normalized_entropy


def dist(c):
    return arrays(np.float64, (c,), elements=st.floats(0.01, 1.0)).map(lambda x: x / x.sum())


def np_conflate(b, p, w=1.0):
    x = b * p**w
    return x / x.sum()


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 6).flatmap(lambda c: st.tuples(dist(c), dist(c), dist(c))))
def test_commutative_associative_and_matches_numpy(ps):
    a, b, c = (jnp.asarray(x, jnp.float32) for x in ps)
    np.testing.assert_allclose(conflate(a, b), conflate(b, a), atol=1e-6)
    np.testing.assert_allclose(conflate(conflate(a, b), c), conflate(a, conflate(b, c)), atol=1e-5)
    np.testing.assert_allclose(conflate(a, b), np_conflate(ps[0], ps[1]), atol=1e-5)


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 6).flatmap(lambda c: st.tuples(dist(c), dist(c))), st.floats(0.0, 3.0))
def test_uniform_identity_and_weighted_form(ps, w):
    b, p = (jnp.asarray(x, jnp.float32) for x in ps)
    c = b.shape[0]
    u = jnp.full(c, 1.0 / c)
    np.testing.assert_allclose(conflate(b, u), b, atol=1e-6)  # uniform measurement: no change
    np.testing.assert_allclose(conflate(u, p), p, atol=1e-6)  # uniform prior: the measurement
    np.testing.assert_allclose(conflate(b, p, w), np_conflate(ps[0], ps[1], w), atol=1e-5)
    np.testing.assert_allclose(conflate(b, p, 0.0), b, atol=1e-6)
    np.testing.assert_allclose(conflate(b, p, 2.0), conflate(conflate(b, p), p), atol=1e-5)


def test_batched_weights_broadcast():
    b = jnp.array([[0.5, 0.5], [0.5, 0.5]])
    p = jnp.array([[0.8, 0.2], [0.8, 0.2]])
    out = conflate(b, p, jnp.array([1.0, 0.0]))
    np.testing.assert_allclose(out, [[0.8, 0.2], [0.5, 0.5]], atol=1e-6)


def fuse_n(b, p, n):
    return jax.jit(lambda b, p: jax.lax.fori_loop(0, n, lambda _, x: conflate(x, p), b))(b, p)


def test_finite_and_normalised_after_thousands_of_fusions():
    b = jnp.array([1 / 3, 1 / 3, 1 / 3])
    strong = jnp.array([0.98, 0.01, 0.01])
    for p in (strong, jnp.array([0.0, 1.0, 0.0])):  # also an exact zero
        x = fuse_n(b, p, 3000)
        assert bool(jnp.all(jnp.isfinite(x)))
        np.testing.assert_allclose(float(x.sum()), 1.0, atol=1e-5)
    # and it can still move back after saturating
    x = fuse_n(b, strong, 3000)
    y = conflate(x, jnp.array([0.01, 0.98, 0.01]), 5000.0)
    assert int(jnp.argmax(y)) == 1


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 8).flatmap(dist))
def test_entropy_bounds_and_reference(p):
    c = p.shape[0]
    h = float(normalized_entropy(jnp.asarray(p, jnp.float32)))
    assert 0.0 <= h <= 1.0
    ref = -np.sum(p * np.log(p)) / np.log(c)
    np.testing.assert_allclose(h, ref, atol=1e-5)


def test_entropy_extremes():
    assert float(normalized_entropy(jnp.full(5, 0.2))) == 1.0
    assert float(normalized_entropy(jnp.array([1.0, 0.0, 0.0]))) == 0.0
    np.testing.assert_allclose(float(entropy(jnp.array([0.5, 0.5]))), np.log(2), rtol=1e-6)
