#!/bin/bash
# Issue 28, written 2026-12-23 15:45 UTC, before these runs start and before their evaluation set exists anywhere.
# A fourth gain-weighted round from the attention_exit shipped at 15:40 (round 3 + the 1-40 stage, two seeds;
# docs/results/round3_confirm/), then the same short 1-40 stage. Rounds so far, each over its start: +2.3 / +2.5,
# +1.8 / +0.9, +0.8 / +1.4 at 20 / 40 cv; the bar's 20-target cell (80) is 1.4 points past the shipped 78.6.
#   round4_sS: the gain-weighted DAgger stage of exit_gain_round3/run.sh (262,144 steps on 20-40 targets, search
#              samples 8 / horizon 12 / raw perturbations rebuilt around the student, distillation lr 1e-4, then the
#              one PPO update at lr 1e-5) from attention_exit seed S, training seed 1005 + S
#   r4_140_sS: round4_sS + 196,608 PPO steps on 1-40 targets, lr 1e-4 linear to 0, --last-chunk whole, seed 1007 + S
# A round takes 70-130 min per core: it runs over two sessions, its checkpoints committed in partial_sS/ between them
# (a resume is exact: docs/training.md).
# Fresh set: seed 6817, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6818, 800.
# attention_exit below means the weights shipped 2026-12-23 15:40 (if they are replaced before this evaluates, use
# the copy kept by whatever replaced them).
# SHIP rule (round3_confirm's (a)-(d)): the mean of r4_140_s0 and r4_140_s1 replaces attention_exit's weights iff
# (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below
# `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each
# dynamics. Otherwise attention_exit stays. The bar (80 / 50 at 20 / 40 cv) reported beside it.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/round4
HERE=docs/results/round4
mkdir -p $RUN
round() {  # S
  if [ -f $RUN/round4_s$1/checkpoint.npz ] || [ -f $HERE/partial_s$1/checkpoint.npz ]; then
    [ -f $RUN/round4_s$1/checkpoint.npz ] || { mkdir -p $RUN/round4_s$1 && cp $HERE/partial_s$1/* $RUN/round4_s$1/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/round4_s$1 --cpu-cores $1 >> $RUN/round4_s$1.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
      --net init_seed=$1 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain \
      --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 \
      --closing-episodes 0 --last-chunk whole --seed $((1005 + $1)) --cpu-cores $1 --out $RUN/round4_s$1 \
      >> $RUN/round4_s$1.log 2>&1
  fi
}
stage() {  # S
  taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/round4_s$1 \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed $((1007 + $1)) --cpu-cores $1 --out $RUN/r4_140_s$1 >> $RUN/r4_140_s$1.log 2>&1
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6818 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6817 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  train)  # S: the round (or its resume), then its stage
    round $2 && stage $2 ;;
  eval)  # after both seeds' stages
    evalpart 0 $RUN/r4_140_s0,attention part0 &
    evalpart 1 $RUN/r4_140_s1,attention_exit part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
