"""Static settings of the quadrotor model and its MPC (frozen, hashable)."""

from __future__ import annotations

import dataclasses
import math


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
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"QuadrotorParams.{f.name} must be finite and > 0, got {v!r}")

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

    def __post_init__(self):
        for name in ("horizon", "iterations"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 10_000:
                raise ValueError(f"MPCParams.{name} must be an int in [1, 10000], got {v!r}")
        for name in ("learning_rate", "w_u", "w_g", "w_track", "w_vel"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise ValueError(f"MPCParams.{name} must be finite and >= 0, got {v!r}")
        if self.learning_rate <= 0:
            raise ValueError(f"MPCParams.learning_rate must be > 0, got {self.learning_rate}")

    def replace(self, **changes) -> "MPCParams":
        return dataclasses.replace(self, **changes)
