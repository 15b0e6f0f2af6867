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
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.params import EnvParams


def view_of(drone_pos: jnp.ndarray, target_pos: jnp.ndarray, target_heading: jnp.ndarray) -> jnp.ndarray:
    """(M, 2) view of each target: bearing of the drone in the target's frame (rad, 0 = straight
    in front of its marked face), and log of the horizontal distance (log m, floored at 1 cm).
    World-frame inputs: drone (2,), targets (M, 2) and headings (M,)."""
    d = drone_pos[None, :] - target_pos
    bearing = jnp.arctan2(d[:, 1], d[:, 0]) - target_heading
    bearing = (bearing + jnp.pi) % (2 * jnp.pi) - jnp.pi
    dist = jnp.sqrt(jnp.sum(d * d, axis=-1) + 1e-4)
    return jnp.stack([bearing, jnp.log(dist)], axis=-1)


def fusion_weight(view: jnp.ndarray, last_view: jnp.ndarray, seen: jnp.ndarray, params: EnvParams) -> jnp.ndarray:
    """(M,) weight in [0, 1] of this step's reading of each target (see the module docstring):
    1 everywhere with the paper's rule; with "novel_view", 1 for a target never read before
    (`seen` False) and the view's novelty since `last_view` otherwise."""
    if params.fusion == "conflation":
        return jnp.ones(view.shape[:-1], view.dtype)
    d_angle = (view[:, 0] - last_view[:, 0] + jnp.pi) % (2 * jnp.pi) - jnp.pi
    d_dist = view[:, 1] - last_view[:, 1]
    novelty = jnp.sqrt(jnp.square(d_angle / params.fusion_angle) + jnp.square(d_dist / params.fusion_log_distance))
    return jnp.where(seen, jnp.minimum(novelty, 1.0), 1.0)
