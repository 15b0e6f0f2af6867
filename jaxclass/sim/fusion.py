"""How much of a reading the belief update counts (`EnvParams.fusion`, issue 24).

Conflation (paper eq. 2) treats every reading as independent evidence. A learned detector's
mistakes are not independent: the same digit seen from nearly the same pose a quarter of a
second later is misread the same way, and conflating two such readings of 0.6 already passes
b_max = 0.95 with ten classes. The paper's weighted conflation (§IV-A, last paragraph: weights
as powers) gives the remedy a form: each reading is fused as p ** w, with

    w = min(1, sqrt((d_angle / fusion_angle) ** 2 + (d_log_dist / fusion_log_distance) ** 2))

where (d_angle, d_log_dist) is how far the view of the target (the drone's bearing in the
target's frame, rad; log of the distance, m) has moved since that target's last fused reading;
the first reading of a target counts fully. So a hovering drone reading a standing target learns
nothing new after its first frame, and a view that sweeps `fusion_angle` around a target (or
changes its distance by the factor exp(fusion_log_distance)) counts as one more independent
reading, however many frames it took. "conflation" (the default) is the paper's rule, w = 1.

`EnvParams.fusion_pool` says how the weighted readings of one target combine. "product" is
(weighted) conflation: the evidence of every reading adds up, as it should when the readings'
errors are independent (the paper's synthetic model). A learned detector reads one image per
target, so its errors are not independent across views: an image it reads as a 7 is read as a 7
from most poses, and the product of several 0.6 readings of that 7 passes b_max. "mean" keeps the
weighted geometric mean of the readings instead, each weighted by w times its information
I = 1 - H(p) / log C raised to `fusion_info_power` (a near-uniform reading of a far target weighs
nothing; a higher power lets the confident readings dominate the mean), so the belief is never
more certain than the readings are on average: a label needs readings that pass b_max on their
own, on the whole. "best" keeps the single most informative reading (times w). With one reading
both equal the product; from the belief's starting point (uniform, or randomised for training)
the pooled log-reading is added, so `evidence` (the pooled log-reading, (M, C)) and
`evidence_weight` (its weight, (M,)) are all the state they need.

`EnvParams.min_views` asks for confirmation: a target is classified only once the novelties of
its fused readings add up to `min_views` distinct views (`EnvState.views`), whatever the fusion, so
one view's confident misread (a partly hidden digit, an unlucky pose) cannot end the episode's
decision for that target alone. The default, 1, is the paper's: the first reading may classify.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.sim.conflation import conflate, normalized_entropy
from jaxclass.sim.params import EnvParams

_TINY = 1e-30


def view_of(drone_pos: jnp.ndarray, target_pos: jnp.ndarray, target_heading: jnp.ndarray) -> jnp.ndarray:
    """(M, 2) view of each target: bearing of the drone in the target's frame (rad, 0 = straight
    in front of its marked face), and log of the horizontal distance (log m, floored at 1 cm).
    World-frame inputs: drone (2,), targets (M, 2) and headings (M,)."""
    d = drone_pos[None, :] - target_pos
    bearing = jnp.arctan2(d[:, 1], d[:, 0]) - target_heading
    bearing = (bearing + jnp.pi) % (2 * jnp.pi) - jnp.pi
    dist = jnp.sqrt(jnp.sum(d * d, axis=-1) + 1e-4)
    return jnp.stack([bearing, jnp.log(dist)], axis=-1)


def view_novelty(view: jnp.ndarray, last_view: jnp.ndarray, seen: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """(M,) how far each target's view moved since its last fused reading, in units of one new
    view, capped at 1 (module docstring); 1 for a target never read before (`seen` False)."""
    d_angle = (view[:, 0] - last_view[:, 0] + jnp.pi) % (2 * jnp.pi) - jnp.pi
    d_dist = view[:, 1] - last_view[:, 1]
    novelty = jnp.sqrt(jnp.square(d_angle / params.fusion_angle) + jnp.square(d_dist / params.fusion_log_distance))
    return jnp.where(seen, jnp.minimum(novelty, 1.0), 1.0)


def fusion_weight(view: jnp.ndarray, last_view: jnp.ndarray, seen: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """(M,) weight in [0, 1] of this step's reading of each target (see the module docstring):
    1 everywhere with the paper's rule; with "novel_view", the view's novelty (`view_novelty`)."""
    if params.fusion == "conflation":
        return jnp.ones(view.shape[:-1], view.dtype)
    return view_novelty(view, last_view, seen, params)


def pool(belief: jnp.ndarray, evidence: jnp.ndarray, evidence_weight: jnp.ndarray, probs: jnp.ndarray,
         weight: jnp.ndarray, params: EnvParams) -> tuple[jnp.ndarray, jnp.ndarray, jnp.ndarray]:
    """Fuse this step's readings `probs` (M, C), counted `weight` (M,), into the beliefs by
    `params.fusion_pool` (module docstring). Returns (belief, evidence, evidence_weight); the last
    two are unchanged by "product". A reading with weight 0 (or no information) changes nothing."""
    if params.fusion_pool == "product":
        return conflate(belief, probs, weight), evidence, evidence_weight
    log_p = jnp.log(jnp.maximum(probs, _TINY))
    w = weight * jnp.clip(1.0 - normalized_entropy(probs), 0.0, 1.0) ** params.fusion_info_power
    if params.fusion_pool == "mean":
        total = evidence_weight + w
        frac = jnp.where(total > 0, w / jnp.where(total > 0, total, 1.0), 0.0)
        new_evidence = evidence + frac[:, None] * (log_p - evidence)
    else:  # "best"
        total = jnp.maximum(evidence_weight, w)
        new_evidence = jnp.where((w > evidence_weight)[:, None], log_p, evidence)
    logits = jnp.log(jnp.maximum(belief, _TINY)) + new_evidence - evidence
    return jax.nn.softmax(logits, axis=-1), new_evidence, total


FUSION_FIELDS = ("belief", "evidence", "evidence_weight", "last_view", "view_seen", "views")  # of EnvState


def fuse_readings(fusion: dict, probs: jnp.ndarray, detected: jnp.ndarray, view: jnp.ndarray, fuse: jnp.ndarray,
                  params: EnvParams) -> dict:
    """One camera's readings `probs` (M, C) (`detected` (M,), taken from `view`, `view_of`) fused
    into the targets where `fuse` (active and not yet classified): the per-target fusion state
    {FUSION_FIELDS} after them. The one-drone step calls it once, a team's step once per drone."""
    weight = fusion_weight(view, fusion["last_view"], fusion["view_seen"], params)
    belief, evidence, evidence_weight = pool(fusion["belief"], fusion["evidence"], fusion["evidence_weight"], probs,
                                             weight, params)
    fused = fuse & detected
    return {
        "belief": jnp.where(fuse[:, None], belief, fusion["belief"]),
        "evidence": jnp.where(fuse[:, None], evidence, fusion["evidence"]),
        "evidence_weight": jnp.where(fuse, evidence_weight, fusion["evidence_weight"]),
        "last_view": jnp.where(fused[:, None], view, fusion["last_view"]),
        "view_seen": fusion["view_seen"] | fused,
        "views": fusion["views"] + jnp.where(fused, view_novelty(view, fusion["last_view"], fusion["view_seen"],
                                                                   params), 0.0),
    }


def newly_classified(state, fusion: dict, params: EnvParams) -> jnp.ndarray:
    """(M,) classified flags after the fusion: sticky, and set where the belief passes b_max once
    the target has `min_views` distinct views."""
    confirmed = fusion["views"] >= params.min_views - 1e-6
    return state.classified | (state.active & confirmed & (jnp.max(fusion["belief"], axis=-1) > params.b_max))
