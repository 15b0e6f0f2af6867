"""A network over a batch of observations, in the form the learner differentiates.

A network's `apply` takes one observation. It may also offer `apply.batched(params, features
(B, M, d), mask (B, M))` computing the same thing for a batch in one function (the attention
policy does, with a hand-written backward pass: `jaxclass/nets/attention_batched.py`); the
learner uses that where it exists and `jax.vmap` of `apply` otherwise.
"""

from __future__ import annotations

from typing import Callable

import jax


def batch_apply(apply: Callable) -> Callable:
    """(params, features (B, M, d), mask (B, M)) -> (mean (B, 3), log_std (B, 3), value (B,))."""
    batched = getattr(apply, "batched", None)
    return batched if batched is not None else jax.vmap(apply, in_axes=(None, 0, 0))
