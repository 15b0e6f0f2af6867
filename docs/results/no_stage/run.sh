#!/bin/bash
# Issue 28, written 2026-12-24 07:12 UTC, before sets 6840 / 6841 and 6842 / 6843 exist anywhere (6840 / 6841 had been registered
# for hold_round3's fourth round, which this replaces, see hold_round3/run.sh's last note; nothing ran on them).
# Why (exploratory, on hold_round3's set 6838 after its verdict, explore/ here): every held round so far was followed
# by the 1-40 PPO stage (196,608 steps at lr 1e-4, added for lone targets). On set 6838, paired, the stage COST at 20
# targets cv in 3 of 4 rounds: h2_s0 79.00 / 53.46 -> h2_s0_140 78.33 / 52.46, h2_s1 79.33 / 52.94 -> 78.54 / 53.27,
# h3_s0 80.54 / 52.60 -> 78.54 / 52.58, h3_s1 78.54 / 52.15 -> 78.54 / 51.88 (mean -0.87 / -0.24); and the round-only
# h3_sS miss 2 / 1 of 800 lone targets cv, 2 / 2 sf (the ship rule allows 4): the stage is no longer needed for them.
# A. The round-only policies hold_round3/h3_s0, h3_s1 (round 3 without its stage; chosen before set 6840 exists,
#    not after comparing on it) under the ship rule (docs/results/ship_rule.py) against attention_exit on fresh set
#    6840 (120 eps/cell, 5/10/20/40, both dynamics; lone 6841, 800): (a) >= +1 at 20 AND 40 cv, (b) not more than 0.5
#    below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed <= 4 of 800 lone missed.
#    h3_s0_140 / h3_s1_140 beside (the stage's cost, paired, no rule).
# B. A fourth held round from each round-only h3_sS, with no stage after it (h4n_sS: hold_round3's round recipe
#    unchanged, training seed 1021 + S), under the same rule on fresh set 6842 / 6843, h3_sS beside.
#    If A passes, attention_exit ships h3_s0 / h3_s1; B is then judged against those (the rule against the shipped one).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/no_stage
HERE=docs/results/no_stage
H3=docs/results/hold_round3
mkdir -p $RUN
round() {  # S
  local arm=h4n_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$H3/h3_s$1 \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1021 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICIES OUT SET ONESET
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed $5 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed $4 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
merge() {  # SUB/: SUB/eval-... from SUB/part0-... / SUB/part1-...
  for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
    python -m jaxclass.evaluate --merge $RUN/$1part0-$S,$RUN/$1part1-$S --out $RUN/$1eval-$S
  done
}
case "$1" in
  evalA)
    mkdir -p $RUN/A
    evalpart 0 $H3/h3_s0,attention,$H3/h3_s0_140 A/part0 6840 6841 &
    evalpart 1 $H3/h3_s1,attention_exit,$H3/h3_s1_140 A/part1 6840 6841 &
    wait; merge A/ ;;
  train) round $2 ;;  # S (= its core)
  evalB)  # after both rounds; attention_exit is whatever ships then
    mkdir -p $RUN/B
    evalpart 0 $RUN/h4n_s0,attention,$H3/h3_s0 B/part0 6842 6843 &
    evalpart 1 $RUN/h4n_s1,attention_exit,$H3/h3_s1 B/part1 6842 6843 &
    wait; merge B/ ;;
esac
# Added 07:23 UTC: A ran 07:13-07:21 (both cores), then B's two rounds started. RESULT A
# (rules_output_A.txt): h3_s0 / h3_s1 2-seed mean 80.65 / 53.67 cv vs attention_exit 79.21 / 52.30: (a) +1.44 / +1.36,
# (b) sf +2.17 / +1.47, (c) holds, (d) 0 / 0 cv and 0 / 1 sf lone missed -> SHIP: attention_exit is now h3_s0 / h3_s1
# (the previous weights in previous_attention_exit/). The stage's cost did not repeat here at 20 targets: h3_sS_140
# beside, mean 80.84 / 52.59: the stage's effect vs the round alone +0.19 / -1.08 here, -0.87 / -0.24 on 6838.
# Added 08:08 UTC: B's rounds ran 07:21-07:59 (112-117 labelled steps/s per core), evaluated 07:59-08:08
# against the newly shipped attention_exit (= h3_s0 / h3_s1). RESULT B (rules_output_B.txt): h4n 2-seed mean 80.62 /
# 53.75 cv vs attention_exit 79.96 / 53.06: (a) +0.67 / +0.69 fails, (b) sf -0.79 / -0.61 fails, (d) h4n_s1 misses
# 6 of 800 lone sf targets (attention itself 5 on this set) -> attention_exit stays (h3). The shipped weights on this
# third set: 79.96 / 53.06 cv (h3_s0 81.12, h3_s1 78.79 at 20).
