#!/bin/bash
# Issue 28, written 2026-12-24 13:08 UTC, before halfrate's evaluation on set 6848 finished or was looked at, and
# before sets 6850 / 6851 exist anywhere.
# Why: held-label rounds keep adding about +0.5 to +0.7 at 20 / 40 cv each (hold_round2, no_stage B's h4n); the
# shipped weights read 79.4 / 53.4 over three fresh sets (bar 80 / 50). One more held round from the best policy we
# have, to see whether the chain still adds.
# START (choose_start.py, applied to halfrate's committed results): hr_sS if halfrate's rule said ship (then
# attention_exit); else the best by 20 + 40 cv on set 6848 of attention_exit (hold_round3/h3_sS), halfrate/hr_sS and
# no_stage/h4n_sS. RECIPE: the 1x held round (no_stage B's h4n: 262,144 labelled steps at distillation lr 1e-4, 8 x 12
# held teacher, no stage after; ~40 min per core), training seed 1025 + S. The 1x and not halfrate's 2x recipe so that
# round, evaluation and a CI check fit in one session, whichever recipe halfrate favoured.
# RULE (docs/results/ship_rule.py): r5_s0 / r5_s1's mean against attention_exit (the weights shipped when evaluated)
# on fresh set 6850 (120 eps/cell, 5/10/20/40, both dynamics; lone 6851, 800): (a) >= +1 at 20 AND 40 cv, (b) not
# more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed <= 4 of 800 lone
# missed. START_sS beside (the round's paired gain; no rule).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/round5
HERE=docs/results/round5
mkdir -p $RUN
START=$(python $HERE/choose_start.py docs/results/halfrate)
start() {  # S: the start's folder
  case $START in
    hr) echo docs/results/halfrate/hr_s$1 ;;
    h4n) echo docs/results/no_stage/h4n_s$1 ;;
    *) echo docs/results/hold_round3/h3_s$1 ;;
  esac
}
round() {  # S (= its core)
  local arm=r5_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$(start $1) \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1025 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6851 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6850 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
R5=$HERE; [ -f $RUN/r5_s0/policy.npz ] && R5=$RUN
case "$1" in
  train) echo "start: $START ($(start $2))" >> $RUN/r5_s$2.log; round $2 ;;  # S
  eval)  # after both seeds' rounds; attention_exit is whatever ships then
    evalpart 0 $R5/r5_s0,attention,$(start 0) part0 &
    evalpart 1 $R5/r5_s1,attention_exit,$(start 1) part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 14:17 UTC: START = hr (choose_start.py: halfrate's mean had the highest 20 + 40 cv sum on set 6848). Both
# rounds ran 13:16-14:08 (89-115 labelled steps/s per core), evaluated 14:08-14:16. RESULT (rules_output.txt): r5
# 2-seed mean 80.37 / 53.59 cv vs attention_exit 80.38 / 53.19: (a) -0.00 / +0.41 fails; (b) sf +0.77 / +0.59, (c),
# (d) hold (lone at most 2 of 800) -> attention_exit stays. hr_sS beside: 80.19 / 53.40 cv, so this round added
# +0.18 / +0.20 over its start. The shipped weights on this set: 80.38 / 53.19.
