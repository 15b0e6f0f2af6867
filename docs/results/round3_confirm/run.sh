#!/bin/bash
# Issue 28, written 2026-12-23 15:20 UTC, before set 6815 / 6816 exists anywhere.
# Round 3 + the 1-40 stage (docs/results/exit_gain_round3_140/r3_140_s0, _s1) failed the ship rule on set 6811 by 0.2
# at 20 cv (+0.81 / +1.67 over attention_exit). On set 6813 (docs/results/wide_round3/, where they were references)
# they are +1.63 / +1.45. A second look at a policy that failed once is a second test, so this one asks more:
# SHIP rule: the mean of r3_140_s0 and r3_140_s1 replaces attention_exit's weights iff, on the fresh set below,
# (a) >= attention_exit + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below
# `attention` at 5 / 10 targets under either dynamics, (d) each seed misses at most 4 of 800 lone targets under each
# dynamics; AND (e) pooled over the three sets it has been measured on (6811, 6813, 6815: 360 episodes per cell,
# the mean of the three sets' differences) it is >= attention_exit + 1 at 20 AND 40 cv. Otherwise attention_exit stays.
# Fresh set: seed 6815, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6816, 800.
# 2026-12-23 15:40: attention_exit here is the weights shipped before this run's result (kept in
# docs/results/round3_confirm/previous_attention_exit/); round3_confirm's rule replaced them by r3_140_s0 / s1
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/round3_confirm
mkdir -p $RUN
R3=docs/results/exit_gain_round3_140
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6816 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6815 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  core0) evalpart 0 $R3/r3_140_s0,attention part0 ;;
  core1) evalpart 1 $R3/r3_140_s1,attention_exit part1 ;;
  merge)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
