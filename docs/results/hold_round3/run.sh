#!/bin/bash
# Issue 28, written 2026-12-24 06:17 UTC, before these runs start and before sets 6838 / 6839 (and 6840 / 6841)
# exist anywhere.
# Why: hold_round2/: a second held-label round + stage from each distill_hold seed reached 79.08 / 53.51 cv (2-seed
# mean) vs attention_exit 77.98 / 53.02 on set 6836: +1.10 / +0.49, the ship rule's (a) short at 40; over its own
# start (hold_sS_140 on the same set) the round added +0.50 / +0.89. Whether a third held round keeps adding is the
# question; it is the cheapest lever left (one round per core, ~35 min on this AMD EPYC).
#   h3_sS: hold_round2's round recipe unchanged (perturb_shape=hold, 8 x 12 raw, gain-weighted, 262,144 labelled steps
#          on 20-40, lr 1e-4, one PPO update at 1e-5) from docs/results/hold_round2/h2_sS_140, training seed 1017 + S;
#          then the same 1-40 stage, seed 1019 + S. S = 0 on core 0, S = 1 on core 1.
# Fresh set: seed 6838, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6839, 800.
# RULE (docs/results/ship_rule.py, the ship rule of every round): the 2 seeds' mean (h3_s0_140, h3_s1_140) against
# attention_exit: (a) >= +1 at 20 AND 40 cv, (b) not more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below
# attention at 5 / 10 under either dynamics, (d) each seed misses at most 4 of 800 lone targets per dynamics. If it
# passes, attention_exit ships these weights (the previous ones kept here). h2_s0_140 / h2_s1_140 beside, no rule.
# THEN (registered now too): if round 3 does not ship, a fourth held round from h3_sS_140 (`run.sh train4 S`, seeds
# 1021 + S / stage 1023 + S, same recipe) under the same rule on fresh set 6840 / 6841 (`run.sh eval4`), h3 beside.
# If round 3 ships, round 4 is not run this session.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/hold_round3
HERE=docs/results/hold_round3
mkdir -p $RUN
round() {  # S ARM FROM SEED
  local arm=$2
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$3 \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $4 --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
stage() {  # S ARM SEED
  taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/$2 \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed $3 --cpu-cores $1 --out $RUN/$2_140 >> $RUN/$2_140.log 2>&1
}
evalpart() {  # CORE POLICIES PART SET ONESET
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed $5 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed $4 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
merge() {  # SUB ('' or r4/): SUBeval-... from SUBpart0-... / SUBpart1-...
  for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
    python -m jaxclass.evaluate --merge $RUN/$1part0-$S,$RUN/$1part1-$S --out $RUN/$1eval-$S
  done
}
R2=docs/results/hold_round2
case "$1" in
  train) round $2 h3_s$2 $R2/h2_s$2_140 $((1017 + $2)) && stage $2 h3_s$2 $((1019 + $2)) ;;  # S (= its core)
  eval)  # after both seeds' stages
    evalpart 0 $RUN/h3_s0_140,attention,$R2/h2_s0_140 part0 6838 6839 &
    evalpart 1 $RUN/h3_s1_140,attention_exit,$R2/h2_s1_140 part1 6838 6839 &
    wait; merge '' ;;
  train4) round $2 h4_s$2 $RUN/h3_s$2_140 $((1021 + $2)) && stage $2 h4_s$2 $((1023 + $2)) ;;
  eval4)  # into r4/
    mkdir -p $RUN/r4
    evalpart 0 $RUN/h4_s0_140,attention,$RUN/h3_s0_140 r4/part0 6840 6841 &
    evalpart 1 $RUN/h4_s1_140,attention_exit,$RUN/h3_s1_140 r4/part1 6840 6841 &
    wait; merge r4/ ;;
esac
# Added 07:07 UTC: both rounds and stages ran 06:18-07:02 alone on the two cores (122-128 labelled steps/s);
# evaluated 07:02-07:06. RESULT (rules_output.txt): 2-seed mean 78.54 / 52.23 cv vs attention_exit 78.04 / 52.12:
# (a) +0.50 / +0.10 fails; (b)-(d) hold -> attention_exit stays. Over its start h2_sS_140 on the same set (78.44 /
# 52.87 mean) the third round added +0.10 / -0.64: held rounds have stopped adding, as white rounds did.
# Added 07:12 UTC: the fourth round registered above is NOT run: exploratory evaluations on set 6838 after
# the verdict (explore/) found the 1-40 stage costing at 20 targets; docs/results/no_stage/run.sh replaces it (sets
# 6840 / 6841 move there, unused so far).
