"""A team of K drones classifying the same targets (`EnvParams.num_drones`, issue 25; paper §VIII's
future work).

Every drone has its own pose, camera, occlusion and classifier readings; there is **one team
belief per target**: each step every drone's reading of a target is fused into it, drone 0's
first, as if the readings were shared over a radio link with no loss or delay (docs/team.md).
The reward is the paper's eq. (5) on the team belief (the entropy and classification terms
once, the time penalty once) minus every drone's own motion cost. Two drones are kept at least
`drone_separation` m apart: after moving, drones closer than that are pushed apart along the line
between them, each by half the overlap (a few Jacobi passes, then the arena's walls).

`TeamState` has the fields of `EnvState`; those of a drone (`DRONE_FIELDS`) gain a leading K axis.
`drone_view(state, k)` is the single-drone `EnvState` that drone k sees (its own pose and
readings, the team's targets and beliefs), so every single-drone policy and `observe` work per
drone unchanged. Each drone observes the target set in its own frame, as today, and the set of
its K - 1 teammates (`mate_features`). With K = 1 the team's reset and step are bit-identical to
`jaxclass.sim.reset` / `step_no_reset` for the same keys (tests/test_team.py).
"""

from __future__ import annotations

import chex
import jax
import jax.numpy as jnp

from jaxclass.features import MATE_DIM
from jaxclass.sim.classifier import classify
from jaxclass.sim.drone import fly_quadrotor, move_drone, rotate, sanitize_action, viewpoint_displacement
from jaxclass.sim.env import StepNoise, draw_noise, move_all_targets, step_info
from jaxclass.sim.fusion import FUSION_FIELDS, fuse_readings, newly_classified, view_of
from jaxclass.sim.observation import observe
from jaxclass.sim.params import EnvParams
from jaxclass.sim.randomize import reset_state
from jaxclass.sim.reward import reward as reward_fn
from jaxclass.sim.state import EnvState, Observation

DRONE_FIELDS = ("drone_pos", "drone_yaw", "drone_vel", "quad_state", "mpc_z", "measurement")


@chex.dataclass
class TeamState:
    """One episode of a team: `EnvState`'s fields, those of `DRONE_FIELDS` per drone (K first)."""

    drone_pos: chex.Array  # (K, 2) m, world frame
    drone_yaw: chex.Array  # (K,) rad
    drone_vel: chex.Array  # (K, 2) m/s
    target_pos: chex.Array  # (M, 2) m
    target_vel: chex.Array  # (M, 2) m/s
    target_heading: chex.Array  # (M,) rad
    target_static: chex.Array  # (M,) bool
    target_class: chex.Array  # (M,) int32
    target_image: chex.Array  # (M,) int32
    target_goal: chex.Array  # (M, 2) m
    target_desired_speed: chex.Array  # (M,) m/s
    active: chex.Array  # (M,) bool
    belief: chex.Array  # (M, C) team belief
    classified: chex.Array  # (M,) bool
    measurement: chex.Array  # (K, M, C) each drone's reading of the last step (uniform if unseen)
    last_view: chex.Array  # (M, 2) view at each target's last fused reading, by whichever drone
    view_seen: chex.Array  # (M,) bool
    evidence: chex.Array  # (M, C)
    evidence_weight: chex.Array  # (M,)
    views: chex.Array  # (M,)
    quad_state: chex.Array  # (K, 9)
    mpc_z: chex.Array  # (K, mpc_horizon, 4)
    time_step: chex.Array  # () int32
    episode_return: chex.Array  # () float32


@chex.dataclass
class TeamObservation:
    """What each drone sees: its target set (as `Observation`, K first) and its teammates."""

    features: chex.Array  # (K, M, obs_dim) per-target features in each drone's frame
    mask: chex.Array  # (K, M) bool
    mates: chex.Array  # (K, K - 1, MATE_DIM) teammates in each drone's frame (`mate_features`)
    mate_mask: chex.Array  # (K, K - 1) bool, all True (a fixed team)


def _fields(state) -> dict:
    return {k: getattr(state, k) for k in state.keys()}


def drone_view(state: TeamState, k: int | jax.Array) -> EnvState:
    """The single-drone `EnvState` of drone k: its pose and readings, the team's targets and beliefs."""
    f = _fields(state)
    for name in DRONE_FIELDS:
        f[name] = f[name][k]
    return EnvState(**f)


def drone_views(state: TeamState) -> EnvState:
    """Every drone's `drone_view`, stacked: an `EnvState` with a leading K axis on every field."""
    k = state.drone_pos.shape[0]
    return jax.vmap(lambda i: drone_view(state, i))(jnp.arange(k))


def mate_features(state: TeamState, params: EnvParams) -> jax.Array:
    """(K, K - 1, MATE_DIM) teammates of each drone in its body frame, the others in index order:
    relative position / obs_pos_scale (2), relative velocity / obs_vel_scale (2), relative
    heading (cos, sin)."""
    k = state.drone_pos.shape[0]
    others = jnp.array([[j for j in range(k) if j != i] for i in range(k)], jnp.int32).reshape(k, k - 1)
    yaw = state.drone_yaw[:, None]
    rel_pos = state.drone_pos[others] - state.drone_pos[:, None]
    rel_vel = state.drone_vel[others] - state.drone_vel[:, None]
    rot = jax.vmap(jax.vmap(rotate, in_axes=(0, None)), in_axes=(0, 0))
    rel_heading = state.drone_yaw[others] - yaw
    return jnp.concatenate([rot(rel_pos, -state.drone_yaw) / params.obs_pos_scale,
                            rot(rel_vel, -state.drone_yaw) / params.obs_vel_scale,
                            jnp.cos(rel_heading)[..., None], jnp.sin(rel_heading)[..., None]], -1).astype(jnp.float32)


def team_observe(state: TeamState, params: EnvParams) -> TeamObservation:
    """Each drone's observation (`observe` of its `drone_view`) and its teammates."""
    k = state.drone_pos.shape[0]
    obs = jax.vmap(lambda i: observe(drone_view(state, i), params))(jnp.arange(k))
    return TeamObservation(features=obs.features, mask=obs.mask, mates=mate_features(state, params),
                           mate_mask=jnp.ones((k, k - 1), bool))


def keep_apart(pos: jax.Array, params: EnvParams, passes: int = 4) -> jax.Array:
    """(K, 2) positions with every pair at least `drone_separation` m apart where the arena allows:
    each pass pushes both drones of a close pair apart along their line by half the overlap (a
    pair on the same spot along a direction set by their indices), then keeps them inside the walls."""
    k = pos.shape[0]
    if k == 1 or params.drone_separation == 0.0:
        return pos
    idx = jnp.arange(k)
    fallback = jnp.stack([jnp.cos(idx * 2.399963), jnp.sin(idx * 2.399963)], -1)  # golden angle apart
    for _ in range(passes):
        d = pos[:, None, :] - pos[None, :, :]  # (K, K, 2) from j to i
        dist = jnp.sqrt(jnp.sum(d * d, -1))
        away = jnp.where((dist > 1e-6)[..., None], d / jnp.maximum(dist, 1e-6)[..., None],
                         fallback[:, None, :] - fallback[None, :, :])
        overlap = jnp.where(idx[:, None] != idx[None, :], jnp.maximum(params.drone_separation - dist, 0.0), 0.0)
        pos = jnp.clip(pos + jnp.sum(0.5 * overlap[..., None] * away, axis=1), 0.0, params.arena_size)
    return pos


def team_reset_state(key: jax.Array, params: EnvParams) -> TeamState:
    """A fresh episode: drone 0 and the targets exactly as `reset_state(key)`; drones 1..K-1 at
    uniform positions and yaws of their own stream, kept `drone_separation` apart."""
    s = reset_state(key, params)
    k = params.num_drones
    f = _fields(s)
    for name in DRONE_FIELDS:
        f[name] = f[name][None]
    if k > 1:
        u = jax.random.uniform(jax.random.fold_in(key, 11), (k - 1, 3))
        pos = keep_apart(jnp.concatenate([s.drone_pos[None], u[:, :2] * params.arena_size]), params)
        yaw = jnp.concatenate([s.drone_yaw[None], (2.0 * u[:, 2] - 1.0) * jnp.pi])
        quad = jnp.concatenate([pos, jnp.full((k, 1), params.drone_altitude), jnp.zeros((k, 5)), yaw[:, None]], -1)
        f.update(drone_pos=pos, drone_yaw=yaw, drone_vel=jnp.zeros((k, 2), jnp.float32),
                 quad_state=quad.astype(jnp.float32), mpc_z=jnp.zeros((k,) + s.mpc_z.shape, jnp.float32),
                 measurement=jnp.broadcast_to(s.measurement, (k,) + s.measurement.shape))
    return TeamState(**f)


def team_reset(key: jax.Array, params: EnvParams = EnvParams()) -> tuple[TeamObservation, TeamState]:
    """Start a team episode: (obs, state)."""
    state = team_reset_state(key, params)
    return team_observe(state, params), state


def team_draw_noise(key: jax.Array, params: EnvParams) -> list[StepNoise]:
    """Each drone's classifier draws: drone 0 `draw_noise(key)` (the single drone's), drone k its
    own stream; walkers' goals come from drone 0's draw only."""
    noises = [draw_noise(key, params)]
    for k in range(1, params.num_drones):
        noises.append(draw_noise(jax.random.fold_in(key, 7919 + k), params).replace(goal_u=noises[0].goal_u))
    return noises


def team_transition(state: TeamState, actions: jax.Array, noises: list[StepNoise], params: EnvParams):
    """One deterministic team step: every drone moves by its action (K, 3) (then drones are kept
    apart), the targets move, every drone reads them, and each reading is fused into the team
    belief, drone 0's first. Returns (next_state, reward, terminated, truncated, info) like
    `jaxclass.sim.transition`, whose single-drone step this is at K = 1."""
    k_drones = params.num_drones
    a = sanitize_action(actions)
    moves = [viewpoint_displacement(a[k], params) for k in range(k_drones)]
    new = {name: [] for name in ("pos", "yaw", "vel", "quad", "z")}
    for k in range(k_drones):
        d_body, dyaw = moves[k]
        if params.drone_model == "quadrotor":
            quad, z, p, y, v = fly_quadrotor(state.quad_state[k], state.mpc_z[k], state.drone_pos[k],
                                             state.drone_yaw[k], d_body, dyaw, params)
        else:
            p, y, v = move_drone(state.drone_pos[k], state.drone_yaw[k], d_body, dyaw, params)
            quad, z = state.quad_state[k], state.mpc_z[k]
        for name, val in zip(("pos", "yaw", "vel", "quad", "z"), (p, y, v, quad, z)):
            new[name].append(val)
    drone_pos, drone_yaw, drone_vel = (jnp.stack(new[n]) for n in ("pos", "yaw", "vel"))
    quad_state, mpc_z = jnp.stack(new["quad"]), jnp.stack(new["z"])
    if k_drones > 1:
        apart = keep_apart(drone_pos, params)
        drone_vel = drone_vel + (apart - drone_pos) / params.dt
        quad_state = quad_state.at[:, :2].add(apart - drone_pos) if params.drone_model == "quadrotor" else quad_state
        drone_pos = apart
    pos, vel, heading, goal = move_all_targets(state, noises[0].goal_u, params)
    fuse = state.active & ~state.classified
    fusion = {k: getattr(state, k) for k in FUSION_FIELDS}
    measurements, any_detected = [], jnp.zeros_like(state.active)
    for k in range(k_drones):
        probs, detected = classify(drone_pos[k], drone_yaw[k], pos, heading, state.target_class, state.active,
                                   noises[k].wrong_u, params, state.target_image, noises[k].pixel)
        fusion = fuse_readings(fusion, probs, detected, view_of(drone_pos[k], pos, heading), fuse, params)
        measurements.append(probs)
        any_detected = any_detected | detected
    classified = newly_classified(state, fusion, params)
    belief = fusion["belief"]
    r = reward_fn(state.belief, belief, state.classified, classified, state.active, moves[0][0], moves[0][1], params)
    for k in range(1, k_drones):
        r = r - params.w_a * (jnp.linalg.norm(moves[k][0]) + jnp.abs(moves[k][1]))
    t = state.time_step + 1
    terminated = jnp.all(classified | ~state.active)
    truncated = (t >= params.max_steps) & ~terminated
    next_state = state.replace(
        drone_pos=drone_pos, drone_yaw=drone_yaw, drone_vel=drone_vel, quad_state=quad_state, mpc_z=mpc_z,
        target_pos=pos, target_vel=vel, target_heading=heading, target_goal=goal, classified=classified,
        measurement=jnp.stack(measurements), time_step=t, episode_return=state.episode_return + r, **fusion)
    return next_state, r, terminated, truncated, step_info(state, next_state, any_detected, params)


def team_step_no_reset(key: jax.Array, state: TeamState, actions: jax.Array, params: EnvParams = EnvParams()):
    """One team step with no auto-reset: (obs, next_state, reward, terminated, truncated, info)."""
    next_state, r, terminated, truncated, info = team_transition(state, actions, team_draw_noise(key, params), params)
    return team_observe(next_state, params), next_state, r, terminated, truncated, info


def team_step(key: jax.Array, state: TeamState, actions: jax.Array, params: EnvParams = EnvParams()):
    """One team step with auto-reset, keyed like `jaxclass.sim.step` (`info["final_obs"]`,
    `info["done"]`)."""
    k_noise, k_reset = jax.random.split(key)
    final_obs, next_state, r, terminated, truncated, info = team_step_no_reset(k_noise, state, actions, params)
    done = terminated | truncated
    fresh = team_reset_state(k_reset, params)
    state_out = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), fresh, next_state)
    obs = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), team_observe(fresh, params), final_obs)
    return obs, state_out, r, terminated, truncated, dict(info, done=done, final_obs=final_obs)


def as_single(obs: TeamObservation, k: int) -> Observation:
    """Drone k's target-set observation as a single-drone `Observation`."""
    return Observation(features=obs.features[k], mask=obs.mask[k])


# --- the learner's view of a team (jaxclass.ppo.trainer, network "attention_team") -------------

def learner_observation(state: TeamState, params: EnvParams) -> Observation:
    """The team's observation as one learner input: features (K, M + K - 1, obs_dim + 1) and mask
    (K, M + K - 1). Per drone, its M target rows (`observe`, then a 0 flag column) followed by its
    K - 1 teammate rows (`mate_features` zero-padded to obs_dim, then a 1 flag)."""
    obs = team_observe(state, params)
    k, m = obs.mask.shape
    f = params.obs_dim
    targets = jnp.concatenate([obs.features, jnp.zeros((k, m, 1), jnp.float32)], -1)
    mates = jnp.concatenate([obs.mates, jnp.zeros((k, k - 1, f - MATE_DIM), jnp.float32),
                             jnp.ones((k, k - 1, 1), jnp.float32)], -1)
    return Observation(features=jnp.concatenate([targets, mates], 1), mask=jnp.concatenate([obs.mask, obs.mate_mask], 1))


def learner_reset(key: jax.Array, params: EnvParams) -> tuple[Observation, TeamState]:
    """`team_reset` with the learner's observation."""
    state = team_reset_state(key, params)
    return learner_observation(state, params), state


def learner_step(key: jax.Array, state: TeamState, action: jax.Array, params: EnvParams):
    """`team_step` with the joint action (3K,) drone-major and the learner's observation
    (`info["final_obs"]` too): the form `jaxclass.ppo.make_trainer` takes."""
    actions = action.reshape(params.num_drones, 3)
    k_noise, k_reset = jax.random.split(key)
    nxt, r, terminated, truncated, info = team_transition(state, actions, team_draw_noise(k_noise, params), params)
    done = terminated | truncated
    fresh = team_reset_state(k_reset, params)
    state_out = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), fresh, nxt)
    final_obs = learner_observation(nxt, params)
    obs = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), learner_observation(fresh, params), final_obs)
    return obs, state_out, r, terminated, truncated, dict(info, done=done, final_obs=final_obs)
