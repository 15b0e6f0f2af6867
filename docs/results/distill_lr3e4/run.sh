#!/bin/bash
# Issue 28, written 2026-12-23 22:01 UTC, before this run starts and before its evaluation set exists anywhere.
# Why: in docs/results/distill_levers/ a distillation lr of 3e-5 (for the recipe's 1e-4) moved the student's mean a
# third as far as the control's round and learned none of the teacher's signal (label_noise beta -0.06 / +0.06 at
# 20 / 40 targets against the control's 0.24 / 0.29; distill_levers/label_noise/tables.txt), and classified -0.08 /
# -0.88 at 20 / 40 cv. 1e-4 was never compared with a larger rate in the search rounds. The other side, one factor:
#   lr3e4_s0: round 4 seed 0's recipe (distill_levers/run.sh's `round`, same start attention_exit seed 0, training
#             seed 1005) with --distill-learning-rate 3e-4, then the same 1-40 stage (seed 1007).
# Control: docs/results/round4/r4_140_s0, as in distill_levers. One core; the round takes ~85 min: if the session
# ends first, the last checkpoint is committed in partial_lr3e4_s0/ and `run.sh lr 0` resumes it exactly.
# Fresh set: seed 6823, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6824, 800.
# LEAD rule (as distill_levers'): a lead iff (arm + stage) - r4_140_s0 >= +1.0 at 20 AND 40 cv on these episodes and
# it misses at most 4 of 800 lone targets under each dynamics. A lead gets its second seed, then the ship rule
# (docs/results/ship_rule.py) on a fresh set. attention_exit reported beside, no rule.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/distill_lr3e4
HERE=docs/results/distill_lr3e4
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
  local arm=$1 core=$2; shift 2
  taskset -c $core python -m jaxclass.train --preset distill --network attention --net init_from=$RUN/$arm \
    --net init_seed=0 --teacher '' --distill-steps 0 --phases 196608:1:40 --learning-rate 1e-4 --closing-episodes 0 \
    --last-chunk whole --seed 1007 --cpu-cores $core --out $RUN/${arm}_140 "$@" >> $RUN/${arm}_140.log 2>&1
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6824 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6823 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
# Added 2026-12-23 22:03 UTC, before any result of lr3e4_s0 exists (its first chunk still running): its second seed
# runs now on the other core, so that a lead is not a session late. lr3e4_s1 is round 4 SEED 1's recipe (start
# attention_exit seed 1, training seeds 1006 / 1008) with the same one factor; its control is docs/results/round4/
# r4_140_s1. The LEAD rule above is decided on seed 0 alone, as written. If seed 0 is a lead, seed 1 is its second
# seed and the ship rule (docs/results/ship_rule.py, the two seeds' mean against attention_exit) is applied on a
# FURTHER fresh set, seed 6825 (120/cell) / lone 6826 (800), not on 6823 / 6824. If seed 0 is not a lead, seed 1 is
# reported beside its own control on 6823 / 6824, with no rule.
case "$1" in
  lr)    round lr3e4_s0 $2 --distill-learning-rate 3e-4 && stage lr3e4_s0 $2 ;;  # CORE (the later flag wins)
  lr1)   round lr3e4_s1 $2 --distill-learning-rate 3e-4 --net init_seed=1 --seed 1006 \
           && stage lr3e4_s1 $2 --seed 1008 ;;  # CORE: round 4 seed 1's recipe (start seed 1, seeds 1006 / 1008)
  eval)  # after the stage
    evalpart 0 $RUN/lr3e4_s0_140,$R4/r4_140_s0 part0 &
    evalpart 1 $RUN/lr3e4_s1_140,$R4/r4_140_s1,attention_exit part1 &  # seed 1 and its control (22:03 addition)
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# State at the end of 2026-12-23's session (added 23:31 UTC, no result looked at): lr3e4_s0's round and stage done
# and committed here (lr3e4_s0/, lr3e4_s0_140/ if the stage finished in time); lr3e4_s1 stopped at 40 of 65 updates,
# its checkpoint in partial_lr3e4_s1/ (`run.sh lr1 1` resumes it exactly, then its stage). In a fresh checkout
# without /work/runs, copy the committed folders first: mkdir -p $RUN && cp -r $HERE/lr3e4_s0_140 $RUN/ (the eval
# reads $RUN/...; a policy folder's policy.npz + config.json are what evaluate needs).
# Added 2026-12-24 00:44 UTC, lr3e4_s1's stage done, no evaluation yet: core 0 now holds distill_value's vhead round,
# so `eval` ran as its parts one after the other on core 1 (`run.sh evalseq`: part0 then part1, the same commands
# and episodes as `eval`, then the same four merges).
if [ "$1" = evalseq ]; then
  evalpart 1 $RUN/lr3e4_s0_140,$R4/r4_140_s0 part0
  evalpart 1 $RUN/lr3e4_s1_140,$R4/r4_140_s1,attention_exit part1
  for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
    python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
  done
fi
