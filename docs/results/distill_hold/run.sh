#!/bin/bash
# Issue 28, written 2026-12-24 02:08 UTC, while docs/results/hold_probe/ runs (its 20-target label_noise table
# printed, nothing else), before set 6831 / 6832 exists anywhere. Runs only if hold_probe's LEAD rule says lead.
# Why: hold_probe/: with Search.perturb_shape="hold" (one perturbation per sequence, held for its 8 steps) the
# first-step label is the plan's whole direction; at 20 targets label_noise.py measured its argmax snr 0.31 against
# white's 0.053 (the rest of the rule: hold_probe/run.sh).
#   hold_s0: round 4 seed 0's recipe (distill_levers/run.sh's `round`: start attention_exit seed 0, training seeds
#            1005 / 1007, cheap search teacher 8 x 12 raw, gain-weighted labels) with --teacher-setting
#            perturb_shape=hold, one factor; then the same 1-40 stage.
# Control: docs/results/round4/r4_140_s0, as in distill_levers. A round takes ~85 min on one core; checkpoints in
# partial_hold_s0/ between sessions (`run.sh hold CORE` resumes exactly).
# Fresh set: seed 6831, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6832, 800.
# LEAD rule (as distill_levers'): a lead iff (hold_s0 + stage) - r4_140_s0 >= +1.0 at 20 AND 40 cv on these episodes
# and it misses at most 4 of 800 lone targets under each dynamics. A lead gets its second seed (round 4 seed 1's
# recipe against r4_140_s1), then the ship rule (docs/results/ship_rule.py) on a further fresh set.
# label_noise.py's beta of the round at distill_levers/label_noise/'s states beside, no rule (with white labels'
# table, to compare with the other arms').
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/distill_hold
HERE=docs/results/distill_hold
R4=docs/results/round4
mkdir -p $RUN
round() {  # ARM CORE EXTRA-FLAGS...
  local arm=$1 core=$2; shift 2
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $core python -m jaxclass.train --resume $RUN/$arm --cpu-cores $core >> $RUN/$arm.log 2>&1
  else
    taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain \
      --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 \
      --closing-episodes 0 --last-chunk whole --seed 1005 --cpu-cores $core --out $RUN/$arm "$@" \
      >> $RUN/$arm.log 2>&1
  fi
}
stage() {  # ARM CORE
  local arm=$1 core=$2
  taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/$arm \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed 1007 --cpu-cores $core --out $RUN/${arm}_140 >> $RUN/${arm}_140.log 2>&1
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6832 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6831 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
case "$1" in
  hold) round hold_s0 $2 --teacher-setting perturb_shape=hold && stage hold_s0 $2 ;;  # CORE
  eval)  # after the stage, one core
    evalpart ${2:-0} $RUN/hold_s0_140,$R4/r4_140_s0,attention_exit part0
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S --out $RUN/eval-$S
    done ;;
esac
# Added 2026-12-24 03:37 UTC, hold_s0's round under update 10 of 65 and no figure of it seen: rounds run at ~130
# labelled env steps/s per core on this machine today (52-60 before), so the lead's second seed and the ship rule fit
# this session. hold_s1 (round 4 seed 1's recipe, start attention_exit seed 1, training seeds 1006 / 1008, with
# perturb_shape=hold) is trained on core 1 now, beside, before hold_s0's verdict. It is evaluated only if hold_s0 is
# a lead: then `eval1` puts hold_s1_140 beside its control r4_140_s1 on set 6831 / 6832 (no rule, as distill_lr3e4's
# seed 1), and `ship` applies the ship rule (docs/results/ship_rule.py: the 2 seeds' mean against attention_exit,
# attention beside) on a further fresh set, seed 6833, 120 episodes per cell; lone targets seed 6834, 800
# (ship_check_rules.py). If hold_s0 is not a lead, hold_s1 is committed unevaluated.
round1() {  # CORE
  local arm=hold_s1 core=$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $core python -m jaxclass.train --resume $RUN/$arm --cpu-cores $core >> $RUN/$arm.log 2>&1
  else
    taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
      --net init_seed=1 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain \
      --teacher-setting perturb_shape=hold \
      --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 \
      --closing-episodes 0 --last-chunk whole --seed 1006 --cpu-cores $core --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
stage1() {  # CORE
  taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/hold_s1 \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed 1008 --cpu-cores $1 --out $RUN/hold_s1_140 >> $RUN/hold_s1_140.log 2>&1
}
shippart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6834 --dynamics $D \
      --out $RUN/ship/$3-one-$D > $RUN/ship/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6833 \
      --dynamics $D --out $RUN/ship/$3-$D > $RUN/ship/$3-$D.log 2>&1
  done
}
case "$1" in
  hold1) round1 $2 && stage1 $2 ;;  # CORE
  eval1) evalpart ${2:-1} $RUN/hold_s1_140,$R4/r4_140_s1 part1 ;;  # set 6831 / 6832, beside with no rule
  ship)  # both cores: a part each, then the merges
    mkdir -p $RUN/ship
    shippart 0 $RUN/hold_s0_140,attention part0 &
    shippart 1 $RUN/hold_s1_140,attention_exit part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/ship/part0-$S,$RUN/ship/part1-$S --out $RUN/ship/eval-$S
    done ;;
esac
