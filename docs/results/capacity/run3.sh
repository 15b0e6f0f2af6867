#!/bin/bash
# Issue 28, written 2026-12-23 13:52-13:54 UTC after run.sh's and run2.sh's results, committed before these runs.
# Do the two small levers add? The arena columns (arena_features/: +0.35 / +0.43 cv over plain) and 2 layers
# (run.sh: +1.65 / +1.10 cv over plain) in one network: wide_arena_ppo_sS = attention_exit seed S + 2 layers
# (width 256) + --env features=arena + the same 20-40 PPO stage, seed 99(5+S); control wide_ppo_sS (same, paper columns).
# COMBINED LEAD (written before): the 2-seed mean of wide_arena_ppo - wide_ppo >= +0.5 at 20 AND 40 cv, >= -0.5 at
# 20 / 40 sf. Reported beside attention_exit; nothing ships from this (no lone / 5 / 10 cells; the session ends).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/capacity
S=$1
taskset -c $S python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
  --net init_seed=$S --net mlp_layers=2 --net mlp_width=256 --env features=arena --teacher '' --distill-steps 0 \
  --phases 1015808:20:40 --learning-rate 1e-4 --closing-episodes 0 --seed 99$((5 + S)) --cpu-cores $S \
  --out $RUN/wide_arena_ppo_s$S >> $RUN/wide_arena_ppo_s$S.log 2>&1
for D in constant_velocity social_forces; do
  taskset -c $S python -m jaxclass.evaluate --policy $RUN/wide_arena_ppo_s$S --targets 20,40 --episodes 120 \
    --seed 6811 --dynamics $D --out $RUN/eval-wide_arena_ppo_s$S-$D > $RUN/eval-wide_arena_ppo_s$S-$D.log 2>&1
done
