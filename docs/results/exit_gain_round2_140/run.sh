#!/bin/bash
# Issue 28, written 2026-12-22 09:45 UTC, before these runs start and before their evaluation set exists anywhere.
# Round 2's two seeds (docs/results/exit_gain_round2/trained_round2, docs/results/exit_gain_round3/round2_s1) met the
# ship rule's (a)-(c) on set 6807 but failed (d): seed 0 missed 6 of 800 lone constant-velocity targets. The remedy
# that shipped the stage-3 weights in the same case (docs/results/exit_ppo2040_stage3_seed6707/): a short last stage
# that also meets lone targets, 196,608 PPO steps (48 updates) on 1-40 targets, lr 1e-4 -> 0 linear, new training
# seeds 98{5,6}:
#   python -m jaxclass.train --preset distill --network attention --net init_from=ROUND2_SEED_S --net init_seed=0 \
#     --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --seed 98{5,6} --closing-episodes 0
# Set nobody has looked at: seed 6809, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed
# 6810, 800 episodes per seed and dynamics.
# Rule (exit_gain_round3's ship rule, unchanged): the two seeds' mean replaces attention_exit's weights iff
# (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below
# `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each
# dynamics. Otherwise attention_exit stays. check_rules.py applies it.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_gain_round2_140
mkdir -p $RUN
if [ "$1" = train ]; then
  for S in 0 1; do
    FROM=$([ $S = 0 ] && echo docs/results/exit_gain_round2/trained_round2 || echo docs/results/exit_gain_round3/round2_s1)
    ( taskset -c $S python -m jaxclass.train --preset distill --network attention --net init_from=$FROM \
        --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --seed 98$((5 + S)) \
        --cpu-cores $S --closing-episodes 0 --out $RUN/r2_140_s$S > $RUN/r2_140_s$S.log 2>&1 ) &
  done
  wait
  exit
fi
OUT=$RUN/eval
P=attention,attention_exit,$RUN/r2_140_s0,$RUN/r2_140_s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 800 --seed 6810 --dynamics $D \
      --out $OUT-one-$D > $OUT-one-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6809 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 ) &
done
wait
