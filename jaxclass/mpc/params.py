"""Static settings of the quadrotor model and its MPC (frozen, hashable)."""

from __future__ import annotations

import dataclasses
import math

from jaxclass.validate import check_choice, check_float, check_int

INTEGRATOR_NAMES = ("rk4", "midpoint")  # the keys of jaxclass.mpc.dynamics.INTEGRATORS


@dataclasses.dataclass(frozen=True)
class QuadrotorParams:
    """Zhu & Alonso-Mora (RA-L 2019) MAV model, identified for a Parrot Bebop 2."""

    g: float = 9.81  # m/s^2
    drag_x: float = 0.25  # 1/s, linear drag of the horizontal velocity (body x)
    drag_y: float = 0.33  # 1/s (body y)
    roll_gain: float = 1.126
    roll_tau: float = 0.2368  # s
    pitch_gain: float = 1.1075
    pitch_tau: float = 0.2318  # s
    vz_gain: float = 1.227
    vz_tau: float = 0.3367  # s
    max_tilt: float = math.radians(12.0)  # rad, |roll|, |pitch| commands
    max_vz: float = 1.0  # m/s, vertical-velocity command
    max_yaw_rate: float = math.radians(90.0)  # rad/s, yaw-rate command
    tau_l: float = 0.05  # s, control period (paper tau_l), RK4 step

    def __post_init__(self):
        for f in dataclasses.fields(self):
            check_float(self, f.name, 0.0, open_lo=True)

    @property
    def u_max(self) -> tuple[float, float, float, float]:
        """Input box half-widths: roll, pitch (rad), vertical velocity (m/s), yaw rate (rad/s)."""
        return (self.max_tilt, self.max_tilt, self.max_vz, self.max_yaw_rate)


@dataclasses.dataclass(frozen=True)
class MPCParams:
    """Receding-horizon problem (paper eq. 6) and its fixed-budget gradient solver."""

    horizon: int = 20  # steps of tau_l (1 s)
    iterations: int = 10  # Adam steps per solve (fixed: jit-friendly, predictable cost)
    learning_rate: float = 0.1  # Adam step on the unconstrained inputs z (u = u_max tanh z)
    w_u: float = 0.05  # stage input cost, on ||u / u_max||^2
    w_g: float = 10.0  # terminal cost, ||e_N|| / ||e_0|| (paper eq. 6)
    w_track: float = 1.0  # stage tracking cost ||e_k||^2 (position m, yaw rad): shapes the path
    w_vel: float = 1.0  # terminal velocity cost ||v_N||^2: arrive and stop
    # floor of ||e_0|| in the normalised terminal term (m and rad combined): within it the term is
    # w_g ||e_N|| / floor, absolute instead of scale-free, so it stops pulling as hard at 5 cm as at
    # 5 m (a 0.01 floor made the yaw input chatter near the goal, up to 8 deg; docs/mpc.md)
    terminal_floor: float = 1.0
    # the solver's prediction model: "midpoint" (RK2: half the model evaluations, so about half
    # the solve time, the same closed-loop accuracy) or "rk4" (the simulated drone's own
    # integrator, which the drone uses whatever this says; docs/mpc.md)
    integrator: str = "midpoint"

    def __post_init__(self):
        check_choice(self, "integrator", INTEGRATOR_NAMES)
        for name in ("horizon", "iterations"):
            check_int(self, name, 1, 10_000)
        check_float(self, "learning_rate", 0.0, open_lo=True)
        for name in ("w_u", "w_g", "w_track", "w_vel"):
            check_float(self, name, 0.0)
        check_float(self, "terminal_floor", 0.0, open_lo=True)

    def replace(self, **changes) -> "MPCParams":
        return dataclasses.replace(self, **changes)
