"""Do two DAgger students from the same start move the same way? (run from the repository root: python
docs/results/label_noise_seed0/shift_correlation.py; output in shift_correlation.txt). The uniform- and gain-weighted-
label students of docs/results/exit_gain_weight_seed6801/ share their start (start_s0) and training seed (980): at
label_noise.py's states, the correlation of their mean shifts says whether a round's move is mostly common to the
recipe (a pull both students feel) or mostly their own (each following its own labels' noise)."""
import sys

import jax
import numpy as np

sys.path.insert(0, ".")
from scripts import label_noise as L  # noqa: E402
from jaxclass.sim import EnvParams, observe  # noqa: E402

R = "docs/results/exit_gain_weight_seed6801"
SETTINGS = dict(samples=8, horizon=12, perturb_space="raw")
trained, search = L.build(f"{R}/start_s0", 0, SETTINGS)
students = {k: L.build(f"{R}/trained_{k}_s0", 0, SETTINGS)[1].net_params for k in ("uniform", "gain")}
base = trained.env if trained.env is not None else EnvParams()
for n in (20, 40):
    env = base.replace(min_targets=n, max_targets=n, dynamics="constant_velocity")
    key = jax.random.fold_in(jax.random.PRNGKey(0), n)
    flat = L.live_states(key, search, env, 64, 40, 6)
    obs = jax.vmap(observe, in_axes=(0, None))(flat, env)
    mu = lambda p: np.asarray(jax.vmap(lambda f, k: search.apply(p, f, k)[0])(obs.features, obs.mask), np.float64)
    m0 = mu(search.net_params)
    for space, f in (("raw", lambda m: m), ("inside the box", lambda m: np.clip(m, -1, 1))):
        du, dg = f(mu(students["uniform"])) - f(m0), f(mu(students["gain"])) - f(m0)
        eu, eg = np.mean(np.sum(du ** 2, 1)), np.mean(np.sum(dg ** 2, 1))
        common = np.mean(np.sum(du * dg, 1))
        print(f"{n} targets, {space}: E||dmu||^2 uniform {eu:.4f}, gain {eg:.4f}; E<du, dg> {common:.4f}, "
              f"correlation {common / np.sqrt(eu * eg):.3f}; E||du - dg||^2 {np.mean(np.sum((du - dg) ** 2, 1)):.4f}")
