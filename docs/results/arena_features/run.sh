#!/bin/bash
# Issue 28, written 2026-12-23 11:40-11:42 UTC, committed before these runs started.
# Does the policy lack where things are in the arena? The search that labels DAgger simulates the true arena (walls,
# rebounds), the paper's features are body-frame only: a target about to rebound, or a wall behind the drone, is not
# in them. EnvParams.features = "arena" (jaxclass.features) appends 6 columns per target row: the target's and the
# drone's position in the arena (world frame, walls at -1 / 1) and the drone's yaw (cos, sin); a policy trained on the
# paper's 9 columns starts a 15-column network exactly (jaxclass.train.warm_start.with_new_inputs: zero weights).
# Paired test, each arm a PPO stage on the bar's counts (the exit_ppo2040 recipe: 1,015,808 steps on 20-40 targets,
# lr 1e-4 linear to 0), from attention_exit seed S, training seed 99(5+S) in both arms (same episodes and keys):
#   arena_sS: --env features=arena
#   plain_sS: the paper's features (the control: what the same stage gains without the columns)
# Episodes: seed 6811 (120 per cell, 20 / 40 targets, both dynamics; 5 / 10 only if a ship rule needs them) and lone
# targets seed 6812 (800 per seed and dynamics); attention_exit was evaluated on them (exit_gain_round3_140/, part0)
# and is merged in; no policy trained here has been evaluated on them.
# FEATURE LEAD (written before): the 2-seed mean of arena - plain is >= +0.5 at 20 AND 40 cv and >= -0.5 at 20 AND 40 sf.
# SHIP rule (exit_gain_round3's, unchanged): the mean of arena_s0 and arena_s1 replaces attention_exit iff (a) >=
# attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below
# `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each
# dynamics. (A shipped arena policy would need evaluate to use its recorded environment: it does, from the policy file.)
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/arena_features
mkdir -p $RUN
N=1015808
train() {  # ARM S CORE
  extra=""; [ "$1" = arena ] && extra="--env features=arena"
  taskset -c $3 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
    --net init_seed=$2 --teacher '' --distill-steps 0 --phases $N:20:40 --learning-rate 1e-4 $extra \
    --closing-episodes 0 --seed 99$((5 + $2)) --cpu-cores $3 --out $RUN/$1_s$2 >> $RUN/$1_s$2.log 2>&1
}
evalarm() {  # ARM S CORE
  for D in constant_velocity social_forces; do
    taskset -c $3 python -m jaxclass.evaluate --policy $RUN/$1_s$2 --targets 20,40 --episodes 120 --seed 6811 \
      --dynamics $D --out $RUN/eval-$1_s$2-$D > $RUN/eval-$1_s$2-$D.log 2>&1
  done
  for D in constant_velocity social_forces; do
    taskset -c $3 python -m jaxclass.evaluate --policy $RUN/$1_s$2 --targets 1 --episodes 800 --seed 6812 \
      --dynamics $D --out $RUN/one-$1_s$2-$D > $RUN/one-$1_s$2-$D.log 2>&1
  done
}
case "$1" in
  seed)  # S CORE: both arms of seed S on one core, then their evaluations
    train arena $2 $3; train plain $2 $3; evalarm arena $2 $3; evalarm plain $2 $3 ;;
esac
