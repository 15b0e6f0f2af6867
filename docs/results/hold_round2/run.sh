#!/bin/bash
# Issue 28, written 2026-12-24 05:02 UTC, before these runs start and before sets 6836 / 6837 exist anywhere.
# Why: distill_hold/: a round taught by held perturbations learned beta 0.20 / 0.28 of their signal (20 / 40 targets)
# and gained +0.96 / +0.12 cv over its white control, not the lead rule's +1 at both; rounds with white labels gained
# less each time (+2.3, +1.8, +0.8, +0.5). A second held round from the first (expert iteration: the search rebuilt
# around the new student) asks whether held rounds add up where white rounds had stopped.
#   h2_sS: distill_hold's round recipe (perturb_shape=hold, 8 x 12 raw, gain-weighted, 262,144 labelled steps on 20-40,
#          lr 1e-4, one PPO update at 1e-5) from docs/results/distill_hold/hold_sS_140 (round + 1-40 stage), training
#          seed 1013 + S; then the same 1-40 stage, seed 1015 + S. S = 0 on core 0, S = 1 on core 1.
# Fresh set: seed 6836, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6837, 800.
# RULE (docs/results/ship_rule.py, the ship rule of every round): the 2 seeds' mean (h2_s0_140, h2_s1_140) against
# attention_exit: (a) >= +1 at 20 AND 40 cv, (b) not more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below
# attention at 5 / 10 under either dynamics, (d) each seed misses at most 4 of 800 lone targets per dynamics. If it
# passes, attention_exit ships these weights (the previous ones kept here). hold_s0_140 / hold_s1_140 beside, no rule.
# A round takes ~35 min per core on this session's AMD EPYC (120-130 labelled env steps/s); checkpoints in
# partial_h2_sS/ between sessions (`run.sh train S` resumes exactly).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/hold_round2
HERE=docs/results/hold_round2
DH=docs/results/distill_hold
mkdir -p $RUN
round() {  # S
  local arm=h2_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$DH/hold_s$1_140 \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1013 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
stage() {  # S
  taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/h2_s$1 \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed $((1015 + $1)) --cpu-cores $1 --out $RUN/h2_s$1_140 >> $RUN/h2_s$1_140.log 2>&1
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6837 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6836 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  train) round $2 && stage $2 ;;  # S (= its core)
  eval)  # after both seeds' stages
    evalpart 0 $RUN/h2_s0_140,attention,$DH/hold_s0_140 part0 &
    evalpart 1 $RUN/h2_s1_140,attention_exit,$DH/hold_s1_140 part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 05:02 UTC: both rounds started at 05:01, beside a clean-clone .ci/run on the same two cores (slower
# while it runs).
