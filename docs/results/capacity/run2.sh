#!/bin/bash
# Issue 28, written 2026-12-23 13:10-13:12 UTC after run.sh's results (PPO CAPACITY LEAD true: wide_ppo - plain
# +1.65 / +1.10 cv, +0.37 / +1.32 sf, 2 seeds), committed before these runs started.
# Does more capacity buy more? The same PPO stage with 4 residual layers instead of 2 (width 256), same starts,
# seeds and episodes: wide4_ppo_sS = attention_exit seed S + 4 layers + 1,015,808 PPO steps on 20-40, seed 99(5+S).
# DOSE LEAD (written before): the 2-seed mean of wide4_ppo - wide_ppo >= +0.5 at 20 AND 40 cv, >= -0.5 at 20 / 40 sf.
# Nothing ships from this (the ship rule's lone and 5 / 10 cells are not run here).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/capacity
S=$1
taskset -c $S python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
  --net init_seed=$S --net mlp_layers=4 --net mlp_width=256 --teacher '' --distill-steps 0 --phases 1015808:20:40 \
  --learning-rate 1e-4 --closing-episodes 0 --seed 99$((5 + S)) --cpu-cores $S --out $RUN/wide4_ppo_s$S \
  >> $RUN/wide4_ppo_s$S.log 2>&1
for D in constant_velocity social_forces; do
  taskset -c $S python -m jaxclass.evaluate --policy $RUN/wide4_ppo_s$S --targets 20,40 --episodes 120 --seed 6811 \
    --dynamics $D --out $RUN/eval-wide4_ppo_s$S-$D > $RUN/eval-wide4_ppo_s$S-$D.log 2>&1
done
