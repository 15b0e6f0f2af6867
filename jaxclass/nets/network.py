"""`Network`: what `jaxclass.nets.make` returns, an explicit type rather than a function with
attributes.

`init(key, obs_dim) -> params`; `apply(params, features (M, d), mask (M,)) -> (mean (3,),
log_std (3,), value)` for one observation; `apply_batched(params, features (B, M, d), mask (B, M))`
the same for a batch where the network has its own batched form (the attention policy's
hand-written backward pass, `jaxclass/nets/attention_batched.py`), else None; `apply_one(params,
target_features (d,))` where the network reads a single target (the single-target MLP), else None.

A `Network` is called as its `apply`, and unpacks as `init, apply = nets.make(name)` (plain
functions, the form every caller used before it had a type). Give the learner the `Network`
itself (`make_trainer(..., network, ...)`) so that it uses the batched form
(`jaxclass.ppo.losses.batch_apply`); a plain `apply` is batched by `jax.vmap`.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Optional


@dataclasses.dataclass(frozen=True, eq=False)
class Network:
    init: Callable
    apply: Callable
    apply_batched: Optional[Callable] = None
    apply_one: Optional[Callable] = None

    def __call__(self, params, features, mask):
        return self.apply(params, features, mask)

    def __iter__(self):
        return iter((self.init, self.apply))
