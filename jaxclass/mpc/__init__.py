"""Jitted gradient-based MPC flying the Zhu & Alonso-Mora quadrotor model (paper §IV-C, eq. 6)."""

from jaxclass.mpc.batch import batch_mpc_step
from jaxclass.mpc.dynamics import INTEGRATORS, continuous, hover_state, step, step_midpoint
from jaxclass.mpc.params import MPCParams, QuadrotorParams
from jaxclass.mpc.solver import (
           SolverState,
           closed_loop,
           closed_loop_cost,
           init_solver,
           mpc_step,
           solve,
)

__all__ = ["MPCParams", "batch_mpc_step", "QuadrotorParams", "SolverState", "closed_loop", "closed_loop_cost", "continuous",
           "hover_state", "init_solver", "mpc_step", "solve", "step", "step_midpoint", "INTEGRATORS"]
