"""A network over a batch of observations, in the form the learner differentiates.

A network's `apply` takes one observation. A `jaxclass.nets.Network` may also carry
`apply_batched(params, features (B, M, d), mask (B, M))` computing the same thing for a batch in
one function (the attention policy does, with a hand-written backward pass:
`jaxclass/nets/attention_batched.py`); the learner uses that where it exists and `jax.vmap` of
`apply` otherwise (any plain function included).
"""

from __future__ import annotations

from typing import Callable

import jax

from jaxclass.nets.network import Network


def batch_apply(apply: Callable) -> Callable:
    """(params, features (B, M, d), mask (B, M)) -> (mean (B, 3), log_std (B, 3), value (B,))."""
    if isinstance(apply, Network) and apply.apply_batched is not None:
        return apply.apply_batched
    return jax.vmap(apply, in_axes=(None, 0, 0))
