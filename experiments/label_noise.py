"""How much of a DAgger label from the search teacher is signal and how much the luck of its draws (issue 28).

The DAgger stages of docs/search.md label each visited state with the search around the student
(`jaxclass.policies.search`, raw space): label = student mean + delta, delta the first step of the chosen plan. The
student can only learn E[delta | state]; the rest of delta is noise it must average away over many states. This
script measures the two at states the student itself visits: N episodes per target count flown by the student's
Gaussian (as DAgger's second half flies), snapshots every `--every` steps, and at each live snapshot R searches with
independent keys (fresh plans: the "previous plan" candidate is the prior itself, where DAgger's is the last plan
shifted). Per label kind (argmax: what DAgger uses; `mppi T`: the candidates' mean weighted by softmax(z / T) of
their standardised scores, `Search.combine`, from the same candidates and scores), per target count:
- total  E||delta||^2: the imitation loss per label of a student that is its prior (sum over the 3 components);
- noise  E[sum_c var_r(delta_c)]: the unbiased variance over the R repeats at one state;
- signal E||mean_r delta||^2 - noise / R: an unbiased estimate of ||E[delta | state]||^2, what a student can learn;
- snr    signal / noise: a student that averages k labels at one state sees the signal against noise / k, so it
  needs about 1 / snr labels per state before the two are equal;
- and with gain weights (each repeat weighted by its gain, as `--label-weight search_gain`, or by its square),
  argmax only; the weights are normalised per state, where DAgger normalises them per minibatch (so states where
  the search found more also count more there: not measured here).
With `--student` (a policy trained from this one, e.g. one DAgger round later): how far its mean moved at the same
states and how much of that lies along the teacher's signal (`distilled`). Also the share of searches whose best
candidate is one of the two unperturbed ones (delta = 0 at the first step).

    python experiments/label_noise.py --policy attention --targets 20,40 --episodes 32 --repeats 8 --out DIR

Writes DIR/label_noise.json (the table) and DIR/labels_N.npz (every delta and gain, to weigh them otherwise
later) and prints the table; names the machine. A diagnostic, not a benchmark: no timing claims.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from jaxclass.policies.networks import load_policy, load_shipped
from jaxclass.policies.search import around
from jaxclass.ppo.losses import sample_action
from jaxclass.sim import EnvParams, observe, reset, step_no_reset


def build(policy: str, seed_index: int, settings: dict):
    trained = load_shipped(policy) if "/" not in policy else load_policy(Path(policy) / "policy.npz")
    search = around(trained, **settings)[seed_index]
    return trained, search


def snapshots(key, search, env: EnvParams, episodes: int, every: int, count: int):
    """States the student visits (its Gaussian samples), every `every` steps, `count` times: a stacked EnvState
    (count, episodes) and whether each episode was still running."""
    def act(k, obs):
        mean, log_std, _ = search.apply(search.net_params, obs.features, obs.mask)
        return sample_action(k, mean, log_std)

    def one_step(carry, k):
        obs, s, done = carry
        k_a, k_s = jax.random.split(k)
        nobs, ns, _, term, trunc, _ = step_no_reset(k_s, s, act(k_a, obs), env)
        keep = lambda a, b: jnp.where(done, a, b)
        ns = jax.tree_util.tree_map(keep, s, ns)
        nobs = jax.tree_util.tree_map(keep, obs, nobs)
        return (nobs, ns, done | term | trunc), None

    def segment(carry, k):
        carry, _ = jax.lax.scan(one_step, carry, jax.random.split(k, every))
        return carry, (carry[1], carry[2])

    def run(k):
        k0, k1 = jax.random.split(k)
        obs, s = reset(k0, env)
        _, (states, done) = jax.lax.scan(segment, (obs, s, jnp.bool_(False)), jax.random.split(k1, count))
        return states, done

    states, done = jax.jit(jax.vmap(run))(jax.random.split(key, episodes))
    return states, ~done  # (episodes, count, ...)


def live_states(key, search, env: EnvParams, episodes: int, every: int, count: int):
    """`snapshots` flattened to one batch of the states whose episode was still running."""
    states, live = snapshots(key, search, env, episodes, every, count)
    flat = jax.tree_util.tree_map(lambda x: x.reshape((x.shape[0] * x.shape[1],) + x.shape[2:]), states)
    idx = np.nonzero(np.asarray(live).reshape(-1))[0]
    return jax.tree_util.tree_map(lambda x: x[idx], flat)


def labels(key, search, state, env: EnvParams, temperatures):
    """One search at `state` as `Search.plan` makes it: the first-step delta of the argmax plan, of each
    temperature's weighted plan, and the argmax plan's gain."""
    k_eps, k_sim = jax.random.split(key)
    p = search.perturb_steps
    # the prior, a fresh "previous plan" (zeros) and the random sequences (of the search's perturb_shape)
    cands = jnp.concatenate([jnp.zeros((2, p, 3)), search.random_sequences(k_eps)])
    scores = search.scores(k_sim, state, env, cands)
    best = jnp.argmax(scores)
    z = (scores - jnp.max(scores)) / (jnp.std(scores) + 1e-6)
    mppi = [jnp.tensordot(jax.nn.softmax(z / t), cands, axes=1)[0] for t in temperatures]
    return cands[best, 0], jnp.stack(mppi), scores[best] - scores[0], best < 2


def moments(delta, weight=None):
    """delta (S, R, 3) -> total, noise, signal (module docstring) over the S states; `weight` (S, R) >= 0 weighs
    the repeats (states with zero total weight are left out)."""
    d = np.asarray(delta, np.float64)
    if weight is None:
        w = np.ones(d.shape[:2])
    else:
        w = np.asarray(weight, np.float64)
    keep = w.sum(1) > 0
    d, w = d[keep], w[keep]
    wn = w / w.sum(1, keepdims=True)
    mean = np.einsum("sr,src->sc", wn, d)
    total = float(np.mean(np.einsum("sr,src->s", wn, d ** 2)))
    # unbiased weighted variance (reliability weights): sum w (d - mean)^2 / (1 - sum w^2)
    v1 = np.einsum("sr,src->s", wn, (d - mean[:, None]) ** 2)
    eff = 1.0 - np.sum(wn ** 2, axis=1)
    ok = eff > 1e-9
    noise_s = np.where(ok, v1 / np.where(ok, eff, 1.0), 0.0)
    noise = float(np.mean(noise_s[ok]))
    # E||weighted mean||^2 = ||E delta||^2 + noise * sum wn^2
    signal_s = np.sum(mean ** 2, axis=1)[ok] - noise_s[ok] * np.sum(wn ** 2, axis=1)[ok]
    signal = float(np.mean(signal_s))
    se = lambda x: float(np.std(x, ddof=1) / np.sqrt(len(x))) if len(x) > 1 else float("nan")
    return dict(total=total, noise=noise, signal=signal, snr=signal / noise if noise > 0 else float("nan"),
                signal_se=se(signal_s), noise_se=se(noise_s[ok]), states=int(keep.sum()))


def moments_per_state(d, w):
    """Each state's unbiased signal term (`moments`), for states with positive total weight and > 1 effective repeat."""
    wn = w / w.sum(1, keepdims=True)
    mean = np.einsum("sr,src->sc", wn, d)
    v1 = np.einsum("sr,src->s", wn, (d - mean[:, None]) ** 2)
    eff = np.maximum(1.0 - np.sum(wn ** 2, axis=1), 1e-9)
    return np.sum(mean ** 2, axis=1) - v1 / eff * np.sum(wn ** 2, axis=1)


def table(d_arg, d_mppi, gain, temperatures) -> dict:
    """The rows of one target count (module docstring) from the searches' deltas (S, R, 3), (S, R, T, 3) and
    gains (S, R)."""
    g = np.maximum(np.asarray(gain, np.float64), 0.0)
    row = {"argmax": moments(d_arg), "argmax, gain-weighted": moments(d_arg, g),
           "argmax, gain^2-weighted": moments(d_arg, g ** 2)}
    for i, t in enumerate(temperatures):
        row[f"mppi T={float(t)}"] = moments(np.asarray(d_mppi)[:, :, i])
    row["share unperturbed"] = float(np.mean(np.all(np.asarray(d_arg) == 0.0, axis=-1)))
    row["mean gain"] = float(np.mean(g))
    return row


def distilled(delta, dmu, weight=None) -> dict:
    """How much of the teacher's signal a student learned: `dmu` (S, 3) the student's mean minus its start's at the
    states, `delta` (S, R, 3) the start's labels there. beta = E<dmu, m> / E||m||^2 (m the true E[delta | state];
    <dmu, mean_r delta> and the signal estimate are both unbiased for it); `explained` = beta^2 ||m||^2 / E||dmu||^2,
    the share of the student's shift along the teacher's signal."""
    d = np.asarray(delta, np.float64)
    w = np.ones(d.shape[:2]) if weight is None else np.asarray(weight, np.float64)
    keep = w.sum(1) > 0
    m = moments(d, w)
    wn = w[keep] / w[keep].sum(1, keepdims=True)
    dot_s = np.einsum("sc,sc->s", np.asarray(dmu, np.float64)[keep], np.einsum("sr,src->sc", wn, d[keep]))
    dot = float(np.mean(dot_s))
    shift = float(np.mean(np.sum(np.asarray(dmu, np.float64) ** 2, axis=1)))
    beta = dot / m["signal"] if m["signal"] > 0 else float("nan")
    # s.e. of the ratio of two means over states (delta method), the signal's own error included
    sig_s = moments_per_state(d[keep], w[keep])
    beta_se = float(np.std(dot_s - beta * sig_s, ddof=1) / np.sqrt(len(dot_s)) / m["signal"]) if m["signal"] > 0 else float("nan")
    return dict(shift=shift, beta=beta, beta_se=beta_se, explained=beta * dot / shift if shift > 0 else float("nan"))


def show(n: int, row: dict, states: int, repeats: int) -> None:
    print(f"{n} targets: {states} live states x {repeats} searches, {row.get('seconds', '?')} s; "
          f"unperturbed best {100 * row['share unperturbed']:.1f}%, mean gain {row['mean gain']:.3f}")
    print(f"  {'label':24s} {'total':>8s} {'noise':>8s} {'signal':>8s} {'+- s.e.':>8s} {'snr':>8s}")
    for k, m in row.items():
        if isinstance(m, dict) and "total" in m:
            print(f"  {k:24s} {m['total']:8.4f} {m['noise']:8.4f} {m['signal']:8.4f} {m['signal_se']:8.4f} "
                  f"{m['snr']:8.4f}")
    for k, m in row.get("student", {}).items():
        print(f"  student vs {k:13s} shift E||dmu||^2 {m['shift']:.4f}, beta {m['beta']:.3f} +- {m['beta_se']:.3f}, "
              f"explained {m['explained']:.3f}")


def student_rows(d_arg, gain, dmu) -> dict:
    g = np.maximum(np.asarray(gain, np.float64), 0.0)
    return {"argmax": distilled(d_arg, dmu), "gain-weighted": distilled(d_arg, dmu, g)}


def reanalyse(folder: Path) -> None:
    """The table again from a run's saved labels (after a change to what the table shows)."""
    result = json.loads((folder / "label_noise.json").read_text())
    for n, old in result["counts"].items():
        z = np.load(folder / f"labels_{n}.npz")
        row = table(z["argmax"], z["mppi"], z["gain"], z["temperatures"])
        if "dmu" in z:
            row["student"] = student_rows(z["argmax"], z["gain"], z["dmu"])
        row["seconds"] = old.get("seconds")
        result["counts"][n] = row
        show(int(n), row, z["argmax"].shape[0], z["argmax"].shape[1])
    (folder / "label_noise.json").write_text(json.dumps(result, indent=1))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="attention", help="a shipped name or a run folder")
    ap.add_argument("--seed-index", type=int, default=0, help="which training seed of the policy")
    ap.add_argument("--student-seed-index", type=int, default=0, help="which training seed of --student")
    ap.add_argument("--targets", default="20,40")
    ap.add_argument("--dynamics", default="constant_velocity")
    ap.add_argument("--episodes", type=int, default=32)
    ap.add_argument("--every", type=int, default=40, help="steps between snapshots (dt 0.25 s)")
    ap.add_argument("--snapshots", type=int, default=6)
    ap.add_argument("--repeats", type=int, default=8)
    ap.add_argument("--temperatures", default="0.5,1.0")
    ap.add_argument("--samples", type=int, default=8, help="the search's sequences per plan (DAgger's teacher: 8)")
    ap.add_argument("--horizon", type=int, default=12, help="its simulated steps per sequence (DAgger's teacher: 12)")
    ap.add_argument("--perturb-shape", default="white", choices=("white", "hold"),
                    help="the search's perturbations in time (Search.perturb_shape; DAgger's teacher so far: white)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--student", help="a run folder or shipped name trained from --policy's seed: how much of the "
                                      "teacher's signal at these states its mean moved along (`distilled`)")
    ap.add_argument("--reanalyse", action="store_true", help="only redo the table from --out's saved labels")
    a = ap.parse_args(argv)
    if a.reanalyse:
        return reanalyse(a.out)
    if a.repeats < 2:
        ap.error("--repeats must be at least 2 (the noise is a variance over repeats)")
    temps = [float(t) for t in a.temperatures.split(",") if t]
    settings = dict(samples=a.samples, horizon=a.horizon, perturb_space="raw")  # DAgger's teacher: 8 x 12
    if a.perturb_shape != "white":  # recorded only where it differs, so the older tables' settings read the same
        settings["perturb_shape"] = a.perturb_shape
    built = dict(settings, perturb_shape=a.perturb_shape)  # always given: Search's own default is "hold" now
    trained, search = build(a.policy, a.seed_index, built)
    if a.student:
        student = build(a.student, a.student_seed_index, built)[1]  # its own network (a wider one too)
    base = trained.env if trained.env is not None else EnvParams()
    result = dict(policy=a.policy, seed_index=a.seed_index, student=a.student, search=settings, dynamics=a.dynamics,
                  episodes=a.episodes, every=a.every, snapshots=a.snapshots, repeats=a.repeats, seed=a.seed,
                  machine=dict(cpu=platform.processor() or platform.machine(), platform=platform.platform(),
                               jax=jax.__version__), counts={})
    print(f"label noise of the search teacher {settings} around {a.policy} (seed {a.seed_index}), "
          f"{a.dynamics}; JAX {jax.__version__} on {platform.platform()}")
    for n in [int(t) for t in a.targets.split(",")]:
        t0 = time.perf_counter()
        env = base.replace(min_targets=n, max_targets=n, dynamics=a.dynamics)
        key = jax.random.fold_in(jax.random.PRNGKey(a.seed), n)
        flat = live_states(key, search, env, a.episodes, a.every, a.snapshots)
        num_live = jax.tree_util.tree_leaves(flat)[0].shape[0]
        keys = jax.random.split(jax.random.fold_in(key, 1), (num_live, a.repeats))
        per = jax.vmap(jax.vmap(lambda k, s: labels(k, search, s, env, temps), in_axes=(0, None)))
        d_arg, d_mppi, gain, _ = jax.jit(per)(keys, flat)
        row = table(d_arg, d_mppi, gain, temps)
        extra = {}
        if a.student:
            obs = jax.vmap(observe, in_axes=(0, None))(flat, env)
            mu = lambda net: jax.vmap(lambda f, k: net.apply(net.net_params, f, k)[0])(obs.features, obs.mask)
            extra["dmu"] = np.asarray(mu(student) - mu(search))
            row["student"] = student_rows(d_arg, gain, extra["dmu"])
        row["seconds"] = round(time.perf_counter() - t0, 1)
        result["counts"][str(n)] = row
        a.out.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(a.out / f"labels_{n}.npz", argmax=np.asarray(d_arg), mppi=np.asarray(d_mppi),
                            gain=np.asarray(gain), temperatures=np.asarray(temps), **extra)
        show(n, row, num_live, a.repeats)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "label_noise.json").write_text(json.dumps(result, indent=1))
    print(f"wrote {a.out / 'label_noise.json'}")


if __name__ == "__main__":
    main()
