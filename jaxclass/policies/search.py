"""Search with a policy as its prior (issue 28): an upper reference that reads the true state.

Every `replan` steps the search samples `samples` perturbations of the prior policy: sequence i
adds `noise * eps_i[t]` (eps ~ N(0, 1), per action component, on the [-1, 1] action box) to the
prior's own action for the first `perturb_steps` steps, and the prior alone flies the rest of the
`horizon`. Each sequence is simulated from the true state with `jaxclass.sim.transition`, the
prior closed-loop on the simulated observations, all sequences sharing the classifier's and the
targets' random draws (common random numbers: they differ only by their actions); the score is
the paper's reward (eq. 5) discounted by `gamma` over the simulated steps (zero after the episode
ends) plus, where `bootstrap`, gamma ** horizon times the prior network's value estimate of the
last simulated state (its critic, trained with the same gamma): what the prior would collect
after the horizon. The search then flies the best sequence's perturbations on top of the prior until the
next plan. Sequence 0 is the prior itself and sequence 1 the previous plan's best, shifted by the
steps flown, so the chosen plan never scores below the prior's on the simulated draws. With
`temperature` > 0 it flies instead the candidates' score-weighted mean (`Search.combine`). Each plan's
`gain`, the best score minus the prior's (>= 0, in units of the reward), is kept in the carry: how much
the search found at that state, a DAgger label's weight (`DistillConfig.label_weight`, docs/search.md).
With `repeats` K > 1 each plan is made K times with independent keys (perturbations and simulated
draws) and the search flies their mean, its gain the mean of theirs: a DAgger label whose noise (the
luck of one plan's draws, ~95% of a cheap label: docs/search.md) is cut K times at K times the cost.

Where the perturbation is added (`perturb_space`, a choice the paper does not make; docs/search.md):
"box" flies clip(clip(mean) + delta): at a bound of the box every perturbation that changes the
action moves it inward, so as DAgger labels (issue 28) they are one-sided there and pull a student
off the bound. "raw" adds delta to the network's own mean and returns mean + delta unclipped (the
simulator clips what it flies, `sanitize_action`, so it flies clip(mean + delta)): where the mean is
inside the box both fly the same, and where it is past a bound the label's offset from the mean is
the chosen perturbation itself, as likely outward as inward unless the score prefers one.

The perturbations' shape in time (`perturb_shape`, also left open): "white" draws eps_i[t] independently at
every step; "hold" draws one eps_i per sequence and holds it for all `perturb_steps` steps, so a plan is one
direction of change flown for 2 s. A DAgger label is the chosen plan's FIRST step: under "white" that step is one
of 8 independent draws, most of whose effect on the score comes from the other 7 (the label is ~95% noise,
docs/search.md); under "hold" it is the plan's whole direction. "hold" is the default since 2026-12-24: the
default search classifies +2.4 / +3.8 points more with it at 20 / 40 targets, the cheap one +1.9 / +3.2, at the same
cost (docs/results/search_hold_default/, hold_probe/). The DAgger teacher (`teacher_policy`) keeps "white" as its
default, so every recorded `teacher_settings` means what it meant when it was trained.

Cost per plan: repeats x samples x horizon simulated steps and prior evaluations (batched over samples
and repeats); per step of the episode, that over `replan`. A reference, not a deployable policy: it reads the
true state and simulates the future (as `jaxclass.policies.planner` does).
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass import nets, settings
from jaxclass.policies.networks import load_shipped
from jaxclass.sim import draw_noise, observe, transition
from jaxclass.validate import check_float, check_int

PRIOR = "attention"  # the shipped policy the search samples around by default


@dataclasses.dataclass(frozen=True, eq=False)
class Search:
    """Policy with memory: carry = (perturbations of the current plan (perturb_steps, 3), steps
    flown since it was made, the plan's gain: its best score minus the prior's, >= 0). The prior is
    a network: `apply(net_params, features, mask) -> (mean, log_std, value)` (`jaxclass.nets.make`);
    it acts with its mean plus the plan's perturbation (`perturb_space`: clipped to the box, or raw
    for the simulator to clip)."""

    apply: object
    net_params: dict
    samples: int = 16  # sequences per plan, the prior and the previous plan among them
    horizon: int = 24  # simulated steps per sequence (6 s at dt = 0.25 s)
    perturb_steps: int = 8  # steps of each sequence that carry perturbations (2 s)
    noise: float = 0.3  # std of the perturbations, in units of the [-1, 1] action box
    replan: int = 2  # steps between plans (0.5 s)
    gamma: float = 0.99  # discount of the score (the prior's training discount)
    bootstrap: bool = True  # add the prior's value of the last simulated state
    perturb_space: str = "box"  # "box": clip(clip(mean) + delta); "raw": mean + delta (module docstring)
    temperature: float = 0.0  # 0: fly the best sequence; > 0: their score-weighted mean (`combine`)
    repeats: int = 1  # plans made with independent keys at each replan, their mean flown (module docstring)
    perturb_shape: str = "hold"  # "hold": one draw held for perturb_steps; "white": a draw per step (docstring)
    name: str = "search"
    stateful = True

    def __post_init__(self):
        check_int(self, "samples", 2, 4096)
        check_int(self, "horizon", 1, 10**4)
        check_int(self, "perturb_steps", 1, 10**4)
        check_int(self, "replan", 1, 10**4)
        check_float(self, "noise", 0.0, 2.0)
        check_float(self, "gamma", 0.0, 1.0)
        check_float(self, "temperature", 0.0, 100.0)
        check_int(self, "repeats", 1, 1024)
        if self.perturb_shape not in ("white", "hold"):
            raise ValueError(f"Search.perturb_shape must be 'white' or 'hold', got {self.perturb_shape!r}")
        if self.perturb_space not in ("box", "raw"):
            raise ValueError(f"Search.perturb_space must be 'box' or 'raw', got {self.perturb_space!r}")
        if self.replan > self.perturb_steps:
            raise ValueError(f"Search.replan must be in [1, perturb_steps = {self.perturb_steps}] (the plan's "
                             f"perturbations must last until the next plan), got {self.replan}")
        if self.perturb_steps > self.horizon:
            raise ValueError(f"Search.perturb_steps must be in [1, horizon = {self.horizon}], got {self.perturb_steps}")

    def init(self, obs, state, params):
        return jnp.zeros((self.perturb_steps, 3), jnp.float32), jnp.int32(self.replan), jnp.float32(0.0)

    def _net(self, obs):
        """The prior's raw mean action and its value."""
        mean, _, value = self.apply(self.net_params, obs.features, obs.mask)
        return mean, value

    def _act(self, obs, delta):
        mean = self._net(obs)[0]
        if self.perturb_space == "raw":  # unclipped: the simulator clips what it flies
            return mean + delta
        return jnp.clip(jnp.clip(mean, -1.0, 1.0) + delta, -1.0, 1.0)

    def scores(self, key, state, params, perturbations):
        """Score (module docstring) of each of the (S, perturb_steps, 3) perturbation sequences,
        simulated from `state` with shared random draws: (S,)."""
        keys = jax.random.split(key, self.horizon)
        pad = jnp.zeros((perturbations.shape[0], self.horizon - self.perturb_steps, 3), jnp.float32)
        deltas = jnp.swapaxes(jnp.concatenate([perturbations, pad], axis=1), 0, 1)  # (H, S, 3)

        def one(delta_seq):
            def body(carry, xs):
                s, ret, disc, done = carry
                k, delta = xs
                a = self._act(observe(s, params), delta)
                nxt, r, term, trunc, _ = transition(s, a, draw_noise(k, params), params)
                s = jax.tree_util.tree_map(lambda old, new: jnp.where(done, old, new), s, nxt)
                ret = ret + jnp.where(done, 0.0, disc * r)
                return (s, ret, disc * self.gamma, done | term | trunc), None

            init = (state, jnp.float32(0.0), jnp.float32(1.0), jnp.bool_(False))
            (s, ret, disc, done), _ = jax.lax.scan(body, init, (keys, delta_seq))
            if self.bootstrap:
                ret = ret + jnp.where(done, 0.0, disc * self._net(observe(s, params))[1])
            return ret

        return jax.vmap(one, in_axes=1)(deltas)

    def random_sequences(self, key):
        """The samples - 2 random perturbation sequences of a plan, (samples - 2, perturb_steps, 3): noise x N(0, 1)
        per step ("white") or one draw per sequence held for its perturb_steps steps ("hold")."""
        steps = 1 if self.perturb_shape == "hold" else self.perturb_steps
        eps = self.noise * jax.random.normal(key, (self.samples - 2, steps, 3))
        return jnp.broadcast_to(eps, (self.samples - 2, self.perturb_steps, 3))

    def plan(self, key, state, params, previous):
        """The best of: no perturbation (the prior), `previous` (the last plan, already shifted)
        and samples - 2 random sequences; returns it (perturb_steps, 3) and its gain, the best score
        minus the prior's (sequence 0's): () >= 0."""
        k_eps, k_sim = jax.random.split(key)
        cands = jnp.concatenate([jnp.zeros((1, self.perturb_steps, 3)), previous[None], self.random_sequences(k_eps)])
        scores = self.scores(k_sim, state, params, cands)
        return self.combine(cands, scores), jnp.max(scores) - scores[0]

    def repeated_plan(self, key, state, params, previous):
        """`plan` itself where `repeats` is 1; else the mean of `repeats` plans made with the keys
        `jax.random.split(key, repeats)` (each from the same state and `previous`), and their mean gain."""
        if self.repeats == 1:
            return self.plan(key, state, params, previous)
        plans, gains = jax.vmap(lambda k: self.plan(k, state, params, previous))(jax.random.split(key, self.repeats))
        return jnp.mean(plans, axis=0), jnp.mean(gains)

    def combine(self, cands, scores):
        """The plan from (S, perturb_steps, 3) candidates and their (S,) scores: the best one where
        `temperature` is 0; else their mean weighted by softmax(z / temperature), z the scores
        standardised over the candidates (path-integral / MPPI weights, scale-free): a label that
        averages what every sampled sequence says instead of the luckiest one (docs/search.md)."""
        if self.temperature == 0.0:
            return cands[jnp.argmax(scores)]
        z = (scores - jnp.max(scores)) / (jnp.std(scores) + 1e-6)
        w = jax.nn.softmax(z / self.temperature)
        return jnp.tensordot(w, cands, axes=1)

    def __call__(self, key, obs, state, params, carry):
        current, flown, gain = carry
        need = flown >= self.replan
        shifted = jnp.concatenate([current[self.replan:], jnp.zeros((self.replan, 3))])
        current, gain, flown = jax.lax.cond(need, lambda: (*self.repeated_plan(key, state, params, shifted), jnp.int32(0)),
                                            lambda: (current, gain, flown))
        action = self._act(obs, current[flown])
        return action, (current, flown + 1, gain)

    @staticmethod
    def gain(carry) -> jax.Array:
        """The gain of the plan the last action came from (the carry `__call__` returned)."""
        return carry[2]


SET_NETWORKS = ("attention", "deepsets")
"""Networks a search can take as its prior: a set network with no memory, one agent."""


def around(trained, **settings) -> list[Search]:
    """One `Search` per training seed of `trained` (a `TrainedPolicy` of a `SET_NETWORKS` network), with `settings`."""
    _, apply = nets.make(trained.network, trained.network_config)
    seeds = jax.tree_util.tree_leaves(trained.params)[0].shape[0]
    return [Search(apply, jax.tree_util.tree_map(lambda x, i=i: x[i], trained.params), **settings)
            for i in range(seeds)]


def around_shipped(name: str = PRIOR, **settings) -> list[Search]:
    """One `Search` per training seed of the shipped policy `name`, with `settings`."""

    return around(load_shipped(name), **settings)


SETTINGS = tuple(f.name for f in dataclasses.fields(Search) if f.name not in ("apply", "net_params", "name"))
"""The fields a user sets (`--search`, `--teacher-setting`): all but the prior network and the name."""


def with_settings(search: Search, texts, flag: str) -> Search:
    """`search` with `FIELD=VALUE` texts applied in order (`--search`, `--teacher-setting`); a
    ValueError names `flag`, the field and the settable ones (the prior's network is not one)."""

    for text in texts:
        field = settings.parse_assignment(text, flag)[0][0]
        if field not in SETTINGS:
            raise ValueError(f"{flag}: Search has no field {field!r} to set; settable: {', '.join(SETTINGS)}")
        search = settings.assign(search, text, flag)
    return search
