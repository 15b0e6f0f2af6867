#!/bin/bash
# Issue 28, written 2026-12-23 15:05 UTC, after run.sh's training and before any of its evaluations had finished (no
# result of set 6813 seen). Does the 2-layer network keep gaining from more PPO? docs/results/capacity/run2.sh: 4 layers
# buy nothing over 2 in one stage; here the same 2 layers get a second pair of stages:
#   wide_r3b_sS: run.sh's wide_r3_sS + the same 20-40 stage (1,015,808 steps, lr 1e-4 linear to 0, training seed 1001 + S)
#                + the same 1-40 stage (196,608 steps, lr 1e-4 linear to 0, training seed 1003 + S)
# Both run with the batched form that has the layers (nets/attention_batched.py, committed 14:50; run.sh's 20-40 stages
# ran before it, by jax.vmap, its 1-40 stages after it; the two forms agree to 1e-5, tested).
# Episodes: run.sh's set (seed 6813, 120 per cell), 20 / 40 targets, both dynamics, so each arm is paired with its
# start (run.sh's evaluation of wide_r3_sS on the same episodes).
# SECOND-STAGE LEAD: the 2-seed mean of wide_r3b - wide_r3 >= +0.5 at 20 AND 40 cv and >= -0.5 at 20 AND 40 sf.
# Nothing ships from this run (set 6813 has been seen by then): a lead gets a fresh set and the ship rule after.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/wide_round3
stage() {  # FROM PHASES SEED CORE OUT
  taskset -c $4 python -m jaxclass.train --preset distill --network attention --net init_from=$1 --net init_seed=0 \
    --net mlp_layers=2 --net mlp_width=256 --teacher '' --distill-steps 0 --phases $2 --learning-rate 1e-4 \
    --closing-episodes 0 --last-chunk whole --seed $3 --cpu-cores $4 --out $RUN/$5 >> $RUN/$5.log 2>&1
}
case "$1" in
  core)  # S: seed S on core S, then its evaluation
    stage $RUN/wide_r3_s$2 1015808:20:40 $((1001 + $2)) $2 wide_r3b_20_40_s$2
    stage $RUN/wide_r3b_20_40_s$2 196608:1:40 $((1003 + $2)) $2 wide_r3b_s$2
    for D in constant_velocity social_forces; do
      taskset -c $2 python -m jaxclass.evaluate --policy $RUN/wide_r3b_s$2 --targets 20,40 --episodes 120 --seed 6813 \
        --dynamics $D --out $RUN/second$2-$D > $RUN/second$2-$D.log 2>&1
    done ;;
esac
