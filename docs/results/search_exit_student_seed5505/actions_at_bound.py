"""Why the search-DAgger students cover less: the share of action components at the [-1, 1] bound and the planar
speed command, on 256 reset states of 30 targets, of the students' start (attention_ft40), the student and attention
(`python docs/results/search_exit_student_seed5505/actions_at_bound.py`; output in actions_at_bound.txt)."""
from pathlib import Path

import jax
import numpy as np

from jaxclass.policies.by_name import resolve_policies
from jaxclass.sim import EnvParams, reset

STUDENT = Path(__file__).parent / "trained"  # the run's policy.npz and config.json (the run folder was /work/runs/sx/s0)
env = EnvParams(min_targets=30, max_targets=30)
keys = jax.random.split(jax.random.PRNGKey(123), 256)
obs, st = jax.vmap(reset, in_axes=(0, None))(keys, env)
for named in resolve_policies(f"attention_ft40,{STUDENT},attention"):
    for i, pol in enumerate(named.policies):
        a = jax.jit(jax.vmap(lambda k, o, s: pol(k, o, s, env)))(keys, obs, st)
        a = np.asarray(a)
        print(named.name, i, "mean |a|", np.round(np.abs(a).mean(0), 3), "at bound", np.round((np.abs(a) > 0.98).mean(0), 3),
              "planar speed", round(float(np.linalg.norm(a[:, :2], axis=1).mean()), 3))
