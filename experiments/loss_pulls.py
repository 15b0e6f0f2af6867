"""Which term of a DAgger round's loss moves the student's mean (issue 28, docs/search.md "Which loss term moves").

A round's loss (jaxclass/ppo/distill.py) is bc (the gain-weighted imitation of the search's labels) + NLL (teaches
the std; the mean is stopped there) + vf_coef x the value loss, and the network's three heads read one shared trunk
(jaxclass/nets/heads.py): the NLL and value terms move the trunk, so the mean, too. docs/search.md ("How much of a
DAgger label is signal") found each round moving the mean 6-12x the teacher's whole signal, almost none of it along the
signal. This script measures, at states the student visits (`label_noise.live_states`: its Gaussian flown, snapshots)
with one search label each (`label_noise.labels`, the DAgger teacher 8 x 12, raw space; label = mean + delta, weight =
the gain), and as value target the search's score of the prior's own sequence (discounted reward over the horizon +
the critic after it: a TD(horizon) target, where a round uses TD(lambda) of its rollout; the value loss printed beside
shows whether its size is a round's, ~2.5-10 in the committed metrics), the gradient g_k of each term k over the
whole batch (the systematic part that adds up over a round; the minibatch noise is printed beside) and its pull on
the mean: E_states ||J g_k||^2, J the mean's Jacobian in the parameters at a state (a central difference), raw and as an Adam step
would scale it (g_k / sqrt(v), v the squared total gradient averaged over minibatches: Adam's second moment). Also
each term's share of the trunk's gradient norm.

    python experiments/loss_pulls.py --policy attention --targets 20,40 --episodes 32 --out DIR

Writes DIR/loss_pulls.json and prints the table; a diagnostic, no timing claims.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from label_noise import build, labels, live_states  # noqa: E402

from jaxclass.compat import TEACHER_PERTURB_SHAPE  # noqa: E402
from jaxclass.ppo.losses import batch_apply  # noqa: E402
from jaxclass.ppo.distill import distill_loss  # noqa: E402
from jaxclass.sim import EnvParams, observe  # noqa: E402

TERMS = ("bc_loss", "nll", "vf_loss")
HEADS = ("mean", "log_std", "value")


def norm(tree) -> float:
    return float(jnp.sqrt(sum(jnp.sum(jnp.square(x)) for x in jax.tree_util.tree_leaves(tree))))


def trunk(grads: dict) -> dict:
    """The gradient without the three heads' parameters (the part every head shares)."""
    heads = grads.get("heads", {})
    if set(HEADS) <= set(heads):
        return {k: v for k, v in grads.items() if k != "heads"}
    raise ValueError(f"loss_pulls: the network's parameters have no heads {HEADS} under 'heads'; keys {list(grads)}")


def mean_pull(mean_of, params, g) -> float:
    """E_states ||J g||^2, J the Jacobian of the network's mean at each state in its parameters (`mean_of(params) ->
    (S, 3)`, jitted once by the caller): how far a step along g moves the mean, squared. A central difference (the
    attention's custom_vjp has no jvp); J g is linear in g, so a step of 1e-3 of the parameters' norm is within
    float32's reach and far from the network's curvature."""
    h = 1e-3 * norm(params) / max(norm(g), 1e-30)
    step = lambda sign: jax.tree_util.tree_map(lambda p, d: p + sign * h * d, params, g)
    jg = (mean_of(step(1.0)) - mean_of(step(-1.0))) / (2.0 * h)
    return float(jnp.mean(jnp.sum(jnp.square(jg), -1)))


def pulls(search, batch: dict, vf_coef: float, minibatch: int, key) -> dict:
    """The module docstring's rows for one batch of states."""
    apply, params = search.apply, search.net_params
    n = batch["label"].shape[0]
    if n < 2 * minibatch:
        raise ValueError(f"loss_pulls: {n} live states make fewer than 2 minibatches of --minibatch {minibatch}; "
                         f"use more --episodes / --snapshots or a smaller --minibatch")
    term = lambda p, b, k: (vf_coef if k == "vf_loss" else 1.0) * distill_loss(p, apply, b, vf_coef, 1000.0)[1][k]
    term_grad, values = jax.jit(lambda p, b: ({k: jax.grad(term)(p, b, k) for k in TERMS},
                                              distill_loss(p, apply, b, vf_coef, 1000.0)[1]))(params, batch)
    idx = np.asarray(jax.random.permutation(key, n))[: (n // minibatch) * minibatch].reshape(-1, minibatch)
    total_grad = jax.jit(jax.grad(lambda p, b: distill_loss(p, apply, b, vf_coef, 1000.0)[0]))
    mb_grads = [total_grad(params, jax.tree_util.tree_map(lambda x, i=i: x[i], batch)) for i in idx]
    v = jax.tree_util.tree_map(lambda *g: jnp.mean(jnp.stack([x ** 2 for x in g]), 0), *mb_grads)
    # the minibatch noise of the total gradient: its spread around the whole-batch gradient
    full = jax.tree_util.tree_map(lambda *g: sum(g), *term_grad.values())
    noise = float(np.mean([norm(jax.tree_util.tree_map(lambda a, b: a - b, g, full)) for g in mb_grads]))
    mean_of = jax.jit(lambda p: batch_apply(apply)(p, batch["features"], batch["mask"])[0])
    pull = lambda g: mean_pull(mean_of, params, g)
    adam = lambda g: jax.tree_util.tree_map(lambda a, s: a / (jnp.sqrt(s) + 1e-8), g, v)
    rows = {}
    for k, g in term_grad.items():
        rows[k] = dict(value=float(values[k]), grad_norm=norm(g), trunk_norm=norm(trunk(g)), pull=pull(g),
                       adam_pull=pull(adam(g)))
    rows["total"] = dict(value=float(values["loss"]), grad_norm=norm(full), trunk_norm=norm(trunk(full)),
                         pull=pull(full), adam_pull=pull(adam(full)), minibatch_noise_norm=noise,
                         minibatches=int(idx.shape[0]))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--policy", default="attention", help="a shipped name or a run folder")
    ap.add_argument("--seed-index", type=int, default=0)
    ap.add_argument("--targets", default="20,40")
    ap.add_argument("--episodes", type=int, default=32)
    ap.add_argument("--every", type=int, default=40)
    ap.add_argument("--snapshots", type=int, default=6)
    ap.add_argument("--vf-coef", type=float, default=0.05, help="the round's (the distill preset's) vf_coef")
    ap.add_argument("--minibatch", type=int, default=64, help="states per minibatch for Adam's second moment")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args(argv)
    settings = dict(samples=8, horizon=12, perturb_space="raw")  # DAgger's teacher
    trained, search = build(a.policy, a.seed_index, dict(settings, perturb_shape=TEACHER_PERTURB_SHAPE))
    base = trained.env if trained.env is not None else EnvParams()
    result = dict(policy=a.policy, seed_index=a.seed_index, search=settings, vf_coef=a.vf_coef, episodes=a.episodes,
                  every=a.every, snapshots=a.snapshots, seed=a.seed, machine=dict(
                      cpu=platform.processor() or platform.machine(), platform=platform.platform(),
                      jax=jax.__version__), counts={})
    print(f"loss pulls at {a.policy} (seed {a.seed_index}), teacher {settings}, vf_coef {a.vf_coef}; "
          f"JAX {jax.__version__} on {platform.platform()}")
    for n in [int(t) for t in a.targets.split(",")]:
        env = base.replace(min_targets=n, max_targets=n)
        key = jax.random.fold_in(jax.random.PRNGKey(a.seed), n)
        flat = live_states(key, search, env, a.episodes, a.every, a.snapshots)
        num = jax.tree_util.tree_leaves(flat)[0].shape[0]
        keys = jax.random.split(jax.random.fold_in(key, 1), num)
        prior_score = jax.vmap(lambda k, s: search.scores(jax.random.split(k)[1], s, env,
                                                          jnp.zeros((1, search.perturb_steps, 3)))[0])
        delta, _, gain, _ = jax.jit(jax.vmap(lambda k, s: labels(k, search, s, env, (0.5,))))(keys, flat)
        target = jax.jit(prior_score)(keys, flat)
        obs = jax.vmap(observe, in_axes=(0, None))(flat, env)
        mean = batch_apply(search.apply)(search.net_params, obs.features, obs.mask)[0]
        batch = dict(features=obs.features, mask=obs.mask, label=mean + delta, weight=gain, target=target)
        rows = pulls(search, batch, a.vf_coef, a.minibatch, jax.random.fold_in(key, 2))
        result["counts"][str(n)] = dict(states=num, **rows)
        print(f"{n} targets, {num} live states ({rows['total']['minibatches']} minibatches of {a.minibatch}):")
        print(f"  {'term':8s} {'value':>9s} {'|g|':>9s} {'|g trunk|':>10s} {'pull':>10s} {'adam pull':>10s}")
        for k, r in rows.items():
            print(f"  {k:8s} {r['value']:9.4f} {r['grad_norm']:9.4f} {r['trunk_norm']:10.4f} {r['pull']:10.3e} "
                  f"{r['adam_pull']:10.3e}")
        print(f"  minibatch noise of the total gradient (mean norm of a minibatch's minus the batch's): "
              f"{rows['total']['minibatch_noise_norm']:.4f}")
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "loss_pulls.json").write_text(json.dumps(result, indent=1))
    print(f"wrote {a.out / 'loss_pulls.json'}")


if __name__ == "__main__":
    main()
