"""Quadrotor (MAV) model of Zhu & Alonso-Mora, RA-L 2019, discretised with RK4 at tau_l.

State x = (p (3), v (3), roll, pitch, yaw), world frame z up (m, m/s, rad).
Input u = (roll command, pitch command, vertical-velocity command, yaw-rate command).
    p'     = v
    vx'    = g (cos(yaw) tan(pitch) + sin(yaw) tan(roll)) - drag_x vx
    vy'    = g (sin(yaw) tan(pitch) - cos(yaw) tan(roll)) - drag_y vy
    vz'    = (vz_gain u_vz - vz) / vz_tau
    roll'  = (roll_gain u_roll - roll) / roll_tau
    pitch' = (pitch_gain u_pitch - pitch) / pitch_tau
    yaw'   = u_yawrate
(pitching nose-down, positive pitch, accelerates forward; rolling right, positive roll,
accelerates to the right, -y in a left-handed body y). See docs/mpc.md.
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.mpc.params import QuadrotorParams

STATE_DIM, INPUT_DIM = 9, 4


def continuous(x: jnp.ndarray, u: jnp.ndarray, p: QuadrotorParams) -> jnp.ndarray:
    v = x[3:6]
    roll, pitch, yaw = x[6], x[7], x[8]
    c, s = jnp.cos(yaw), jnp.sin(yaw)
    tr, tp = jnp.tan(roll), jnp.tan(pitch)
    ax = p.g * (c * tp + s * tr) - p.drag_x * v[0]
    ay = p.g * (s * tp - c * tr) - p.drag_y * v[1]
    az = (p.vz_gain * u[2] - v[2]) / p.vz_tau
    droll = (p.roll_gain * u[0] - roll) / p.roll_tau
    dpitch = (p.pitch_gain * u[1] - pitch) / p.pitch_tau
    return jnp.concatenate([v, jnp.stack([ax, ay, az, droll, dpitch, u[3]])])


def step(x: jnp.ndarray, u: jnp.ndarray, p: QuadrotorParams) -> jnp.ndarray:
    """One RK4 step of tau_l seconds (input held constant). RK4 rather than RK2: the attitude
    time constants (~0.23 s) are only 4.6 steps long, and RK4's error there is ~100x smaller for
    2x the cost, which is small next to the solver's."""
    h = p.tau_l
    k1 = continuous(x, u, p)
    k2 = continuous(x + 0.5 * h * k1, u, p)
    k3 = continuous(x + 0.5 * h * k2, u, p)
    k4 = continuous(x + h * k3, u, p)
    return x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)


def step_midpoint(x: jnp.ndarray, u: jnp.ndarray, p: QuadrotorParams) -> jnp.ndarray:
    """One explicit-midpoint (RK2) step of tau_l seconds: half RK4's model evaluations, second
    order. The MPC's default prediction model (`MPCParams.integrator`): the solver
    differentiates 20 of these per Adam iteration, so it halves the solve; the simulated drone
    itself always integrates with `step` (RK4)."""
    h = p.tau_l
    return x + h * continuous(x + 0.5 * h * continuous(x, u, p), u, p)


INTEGRATORS = {"rk4": step, "midpoint": step_midpoint}


def hover_state(pos, yaw) -> jnp.ndarray:
    """At rest at `pos` (3,) m with heading `yaw` rad."""
    return jnp.concatenate([jnp.asarray(pos, jnp.float32), jnp.zeros(5), jnp.asarray(yaw, jnp.float32)[None]])
