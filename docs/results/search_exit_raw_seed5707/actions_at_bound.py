"""The share of action components at the [-1, 1] bound, the planar speed command, and how far past the bound the
networks' raw means sit (past 1.3, one noise std of the search, a "raw" perturbation rarely moves a component
inward), on 256 reset states of 30 targets (the states of ../search_exit_student_seed5505/actions_at_bound.py):
attention_ft40 (the students' start), the "box" and the "raw" students, attention.
`python docs/results/search_exit_raw_seed5707/actions_at_bound.py [RAW_RUN]`; output in actions_at_bound.txt."""
import sys
from pathlib import Path

import jax
import numpy as np

from jaxclass.policies.by_name import resolve_policies
from jaxclass.sim import EnvParams, reset

HERE = Path(__file__).parent
BOX = HERE.parent / "search_exit_student_seed5505" / "trained"
RAW = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "trained"  # the run folder was /work/runs/sr/s0
env = EnvParams(min_targets=30, max_targets=30)
keys = jax.random.split(jax.random.PRNGKey(123), 256)
obs, st = jax.vmap(reset, in_axes=(0, None))(keys, env)
for label, named in zip(["attention_ft40", "box student", "raw student", "attention"],
                        resolve_policies(f"attention_ft40,{BOX},{RAW},attention")):
    for i, pol in enumerate(named.policies):
        mean = np.asarray(jax.jit(jax.vmap(lambda o: pol.apply(pol.params, o.features, o.mask)[0]))(obs))
        a = np.clip(mean, -1.0, 1.0)
        print(f"{label:15s} {i} at bound {np.round((np.abs(a) > 0.98).mean(0), 3)} planar speed "
              f"{np.linalg.norm(a[:, :2], axis=1).mean():.3f} raw |mean| > 1.3 {np.round((np.abs(mean) > 1.3).mean(0), 3)}"
              f" raw |mean| 95th pct {np.round(np.percentile(np.abs(mean), 95, axis=0), 2)}")
