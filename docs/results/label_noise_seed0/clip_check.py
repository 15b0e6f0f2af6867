"""The shift of each round's student mean, raw and inside the action box, at label_noise.py's states (run from the
repository root: python docs/results/label_noise_seed0/clip_check.py); output in clip_check.txt."""
import sys

import jax
import numpy as np

sys.path.insert(0, ".")
from scripts import label_noise as L  # noqa: E402
from jaxclass.sim import EnvParams, observe  # noqa: E402

SETTINGS = dict(samples=8, horizon=12, perturb_space="raw")
PAIRS = [("attention_exit", "docs/results/exit_gain_round2/trained_round2"),
         ("docs/results/exit_gain_round2/trained_round2", "docs/results/exit_gain_round3/round3_s0")]
for prior, student in PAIRS:
    trained, search = L.build(prior, 0, SETTINGS)
    sp = L.build(student, 0, SETTINGS)[1].net_params
    base = trained.env if trained.env is not None else EnvParams()
    for n in (20, 40):
        env = base.replace(min_targets=n, max_targets=n, dynamics="constant_velocity")
        key = jax.random.fold_in(jax.random.PRNGKey(0), n)
        flat = L.live_states(key, search, env, 64, 40, 6)
        obs = jax.vmap(observe, in_axes=(0, None))(flat, env)
        mu = lambda p: np.asarray(jax.vmap(lambda f, k: search.apply(p, f, k)[0])(obs.features, obs.mask))
        m0, m1 = mu(search.net_params), mu(sp)
        raw = np.mean(np.sum((m1 - m0) ** 2, 1))
        clipped = (np.clip(m1, -1, 1) - np.clip(m0, -1, 1)) ** 2
        print(f"{prior.split('/')[-1]} -> {student.split('/')[-1]}, {n} targets: raw dmu^2 {raw:.4f}, clipped "
              f"{np.mean(np.sum(clipped, 1)):.4f}, share of components past the box: prior {np.mean(np.abs(m0) > 1):.2f}, "
              f"student {np.mean(np.abs(m1) > 1):.2f}; per component clipped {np.mean(clipped, 0).round(4)}")
