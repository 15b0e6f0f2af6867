#!/usr/bin/env bash
# The evaluations behind docs/results.md (paper §VI, Fig. 5), on the shipped policies.
# Every method flies the same episodes (same --seed); tens of minutes on 2 CPU cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=docs/results
M=attention,deepsets,lstm,single_target,single_target_nearest,handcrafted,random
# % classified at 75 s for 1-40 targets, simultaneous observations and classification speed at
# 30 targets; constant velocity (seen in training) and social forces (unseen); first-order drone
# (the dynamics named: the shipped attention policy records its training environment, constant velocity)
python -m jaxclass.evaluate --policy "$M" --episodes 50 --dynamics constant_velocity,social_forces --out "$OUT/first_order"
# the same at 30 targets with the MPC-flown quadrotor, and the goal-seeking walkers (also unseen)
python -m jaxclass.evaluate --policy "$M" --episodes 50 --targets 30 --drone mpc --dynamics constant_velocity,social_forces \
    --out "$OUT/mpc"
python -m jaxclass.evaluate --policy "$M" --episodes 50 --targets 10,30 --dynamics goal_walkers --out "$OUT/goal_walkers"
# the planner that uses the simulator (a reference, slow: it simulates 8 candidate flights of 6 s per second)
python -m jaxclass.evaluate --policy planner,attention,single_target_nearest --episodes 50 --targets 5,10,20 \
    --dynamics constant_velocity --out "$OUT/planner"
python docs/scripts/plot_learning_curves.py
