"""The environment's public functions: `reset`, `step` (with auto-reset), `step_no_reset` and
`transition`, and the step's random draws (`StepNoise`).

One step (docs/api.md): action -> viewpoint -> first-order drone -> targets move and rebound ->
classifier model for every target -> conflation into beliefs -> classified flags -> reward of
eq. (5) -> features -> auto-reset where the episode ended.
"""

from __future__ import annotations

import chex
import jax
import jax.numpy as jnp

from jaxclass.sim import observation_model
from jaxclass.sim.classifier import classify
from jaxclass.sim.fusion import FUSION_FIELDS, fuse_readings, newly_classified, view_of
from jaxclass.sim.drone import (
    fly_quadrotor,
    move_drone,
    sanitize_action,
    viewpoint_displacement,
)
from jaxclass.sim.observation import observe
from jaxclass.sim.params import EnvParams
from jaxclass.sim.randomize import reset_state
from jaxclass.sim.reward import reward as reward_fn
from jaxclass.sim.state import EnvState, Observation
from jaxclass.sim.targets import move_targets, move_walkers


@chex.dataclass
class StepNoise:
    """Every random draw of one step, per target slot: a reading points to a wrong class where
    `wrong_u < error_rate` (the classifier model), `goal_u` places new walker goals (None with
    constant-velocity dynamics). Drawn by `draw_noise`; `transition` is deterministic given it."""

    wrong_u: chex.Array  # (M,) float in [0, 1)
    goal_u: chex.Array | None = None  # (M, 2) float in [0, 1)
    pixel: chex.Array | None = None  # (M, S, S) standard normals: sensor noise (observation_model="cnn")


def draw_noise(key: jax.Array, params: EnvParams) -> StepNoise:
    """One uniform per slot (and two per slot for goals). With JAX's partitionable threefry (the
    default), element i of a 1-D draw does not depend on the length, so padding changes no active
    target's draw."""
    m = params.max_targets
    u = jax.random.uniform(key, (m,))
    goal_u = jax.random.uniform(jax.random.fold_in(key, 1), (m, 2)) if params.has_goals else None
    pixel = None
    if observation_model.get(params.observation_model).pixel_noise:  # the CNN's sensor noise
        pixel = jax.random.normal(jax.random.fold_in(key, 2), (m, params.crop_px, params.crop_px))
    return StepNoise(wrong_u=u, goal_u=goal_u, pixel=pixel)


def reset(key: jax.Array, params: EnvParams = EnvParams()) -> tuple[Observation, EnvState]:
    """Start a domain-randomised episode: returns (obs, state)."""
    state = reset_state(key, params)
    return observe(state, params), state


def move_all_targets(state, goal_u, params: EnvParams):
    """(pos, vel, heading, goal) of every target after one step of `params.dynamics` (walkers draw
    new goals from `goal_u`; constant-velocity targets keep theirs)."""
    if params.has_goals:
        return move_walkers(state.target_pos, state.target_vel, state.target_heading, state.target_goal,
                            state.target_desired_speed, state.target_static, state.active, goal_u, params)
    pos, vel, heading = move_targets(state.target_pos, state.target_vel, state.target_heading, state.target_static,
                                     state.active, params)
    return pos, vel, heading, state.target_goal


def transition(
    state: EnvState, action: jax.Array, noise: StepNoise, params: EnvParams
) -> tuple[EnvState, jax.Array, jax.Array, jax.Array, dict]:
    """One deterministic step given the classifier's random draws; no auto-reset.

    Returns (next_state, reward, terminated, truncated, info). Beliefs of classified targets
    are frozen: the decision is final, so later readings neither change the label nor earn R_H.
    """
    a = sanitize_action(action)
    d_body, dyaw = viewpoint_displacement(a, params)
    if params.drone_model == "quadrotor":
        quad_state, mpc_z, drone_pos, drone_yaw, drone_vel = fly_quadrotor(
            state.quad_state, state.mpc_z, state.drone_pos, state.drone_yaw, d_body, dyaw, params)
    else:
        drone_pos, drone_yaw, drone_vel = move_drone(state.drone_pos, state.drone_yaw, d_body, dyaw, params)
        quad_state, mpc_z = state.quad_state, state.mpc_z
    pos, vel, heading, goal = move_all_targets(state, noise.goal_u, params)
    probs, detected = classify(drone_pos, drone_yaw, pos, heading, state.target_class, state.active, noise.wrong_u,
                               params, state.target_image, noise.pixel)
    fusion = fuse_readings({k: getattr(state, k) for k in FUSION_FIELDS}, probs, detected,
                           view_of(drone_pos, pos, heading), state.active & ~state.classified, params)
    classified = newly_classified(state, fusion, params)
    belief = fusion["belief"]
    r = reward_fn(state.belief, belief, state.classified, classified, state.active, d_body, dyaw, params)
    t = state.time_step + 1
    terminated = jnp.all(classified | ~state.active)
    truncated = (t >= params.max_steps) & ~terminated
    next_state = state.replace(
        drone_pos=drone_pos,
        drone_yaw=drone_yaw,
        drone_vel=drone_vel,
        quad_state=quad_state,
        mpc_z=mpc_z,
        target_pos=pos,
        target_vel=vel,
        target_heading=heading,
        target_goal=goal,
        classified=classified,
        measurement=probs,
        time_step=t,
        episode_return=state.episode_return + r,
        **fusion,
    )
    return next_state, r, terminated, truncated, step_info(state, next_state, detected, params)


def step_info(state, next_state, detected: jax.Array, params: EnvParams) -> dict:
    """The step's `info` (docs/api.md) from the states before and after it and which targets were
    read (`detected`, (M,)); shared by the one-drone and the team step (`jaxclass.sim.team`)."""
    classified, belief, t = next_state.classified, next_state.belief, next_state.time_step
    n_cls = jnp.sum(classified & state.active)
    wrong = classified & state.active & (jnp.argmax(belief, axis=-1) != state.target_class)
    n_targets = jnp.sum(state.active)
    return {
        "num_targets": n_targets.astype(jnp.int32),
        "num_classified": n_cls.astype(jnp.int32),
        "num_misclassified": jnp.sum(wrong).astype(jnp.int32),
        "num_observed_unclassified": jnp.sum(detected & ~state.classified).astype(jnp.int32),
        "time_s": t.astype(jnp.float32) * params.dt,
        "episode_return": next_state.episode_return,
        "episode_length": t,
        "classified_fraction": n_cls / jnp.maximum(n_targets, 1),
    }


def step_no_reset(
    key: jax.Array, state: EnvState, action: jax.Array, params: EnvParams = EnvParams()
) -> tuple[Observation, EnvState, jax.Array, jax.Array, jax.Array, dict]:
    """One step of dt seconds with no auto-reset: (obs, next_state, reward, terminated, truncated,
    info) of the state reached, for code that runs whole episodes (evaluation, rendering). `step`
    with the same key gives the same next state while the episode goes on."""
    next_state, r, terminated, truncated, info = transition(state, action, draw_noise(key, params), params)
    return observe(next_state, params), next_state, r, terminated, truncated, info


def step(
    key: jax.Array, state: EnvState, action: jax.Array, params: EnvParams = EnvParams()
) -> tuple[Observation, EnvState, jax.Array, jax.Array, jax.Array, dict]:
    """Advance one step of dt seconds, auto-resetting finished episodes.

    Returns (obs, state, reward, terminated, truncated, info). When the episode ended, `state`
    and `obs` are those of a fresh episode while `reward`, the flags and `info` describe the
    finished one (`info["done"]`; the `episode_*` entries hold its totals; `info["final_obs"]`
    is the observation of the state reached, before any reset, for bootstrapping on truncation).
    """
    k_noise, k_reset = jax.random.split(key)
    final_obs, next_state, r, terminated, truncated, info = step_no_reset(k_noise, state, action, params)
    done = terminated | truncated
    fresh = reset_state(k_reset, params)
    state_out = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), fresh, next_state)
    obs = jax.tree_util.tree_map(lambda a, b: jnp.where(done, a, b), observe(fresh, params), final_obs)
    info = dict(info, done=done, final_obs=final_obs)
    return obs, state_out, r, terminated, truncated, info
