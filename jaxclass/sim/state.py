"""Changing state of one episode, and the observation the policy sees (chex pytrees).

Arrays are unbatched (one episode); batch with `jax.vmap`. `M = EnvParams.max_targets`,
`C = EnvParams.num_classes`. Positions are in the world frame (m), angles in rad.
Padded slots have `active == False` and take part in nothing.
"""

from __future__ import annotations

import chex


@chex.dataclass
class EnvState:
    drone_pos: chex.Array  # (2,) m, world frame, at the fixed altitude EnvParams.drone_altitude
    drone_yaw: chex.Array  # () rad, in [-pi, pi)
    drone_vel: chex.Array  # (2,) m/s, world frame, displacement of the last step / dt
    target_pos: chex.Array  # (M, 2) m, centre of each cylinder's base
    target_vel: chex.Array  # (M, 2) m/s
    target_heading: chex.Array  # (M,) rad, direction the class marks face
    target_static: chex.Array  # (M,) bool, static targets never move (fixed obstacles)
    target_class: chex.Array  # (M,) int32 ground truth in [0, C)
    target_image: chex.Array  # (M,) int32, which held-out digit image of its class a target shows (observation_model="cnn")
    target_goal: chex.Array  # (M, 2) m, walker goal (unused with constant velocity)
    target_desired_speed: chex.Array  # (M,) m/s, walkers' desired speed (0 for static targets)
    active: chex.Array  # (M,) bool, real targets
    belief: chex.Array  # (M, C) class beliefs, rows sum to 1
    classified: chex.Array  # (M,) bool, sticky: max(belief) > b_max was reached
    measurement: chex.Array  # (M, C) classifier output of the last step (uniform if unseen)
    last_view: chex.Array  # (M, 2) view (bearing rad, log distance) at each target's last fused reading (jaxclass.sim.fusion)
    view_seen: chex.Array  # (M,) bool, the target has had a reading fused (its last_view is set)
    evidence: chex.Array  # (M, C) pooled log-reading of each target (fusion_pool "mean" / "best"; zeros with "product")
    evidence_weight: chex.Array  # (M,) weight of the pooled reading (0 before any informative reading)
    views: chex.Array  # (M,) distinct views fused so far (summed novelty; EnvParams.min_views)
    quad_state: chex.Array  # (9,) quadrotor state (jaxclass.mpc.dynamics); unused by the first-order drone
    mpc_z: chex.Array  # (mpc_horizon, 4) MPC warm start; (0, 4) with the first-order drone
    time_step: chex.Array  # () int32 steps since reset
    episode_return: chex.Array  # () float32, undiscounted return so far


@chex.dataclass
class Observation:
    features: chex.Array  # (M, EnvParams.obs_dim) per-target features, drone frame
    mask: chex.Array  # (M,) bool, True for real targets
