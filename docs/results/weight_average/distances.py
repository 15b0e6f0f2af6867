"""L2 distances between the weights of each seed's start (attention_exit seed S), live student (the round's own end,
RUN/ema_sS/live_student) and Polyak average (RUN/ema_sS, after its one PPO update): python distances.py [RUN]."""
import sys
from pathlib import Path

import jax
import numpy as np

from jaxclass.policies import load_policy
from jaxclass.policies.networks import load_shipped

run = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent)
flat = lambda params, s: np.concatenate([np.ravel(np.asarray(x)[s]) for x in jax.tree_util.tree_leaves(params)])
for s in (0, 1):
    if not (run / f"ema_s{s}" / "policy.npz").exists():
        continue
    start = flat(load_shipped("attention_exit").params, s)
    live = flat(load_policy(run / f"ema_s{s}" / "live_student" / "policy.npz").params, 0)
    avg = flat(load_policy(run / f"ema_s{s}" / "policy.npz").params, 0)
    d = lambda a, b: float(np.linalg.norm(a - b))
    print(f"seed {s}: |start| {np.linalg.norm(start):.2f}; |live - start| {d(live, start):.3f}, "
          f"|average - start| {d(avg, start):.3f}, |average - live| {d(avg, live):.3f}")
