#!/bin/bash
# Issue 28, written 2026-12-24 13:26 UTC, while round5's rounds train, before round5 is evaluated, and before sets
# 6852 / 6853 exist anywhere.
# Why: halfrate/ (half the distillation rate over twice the labels) was +0.85 / +0.78 at 20 / 40 cv over the paired
# 1x round from the same start; round5 is a 1x round from halfrate's hr_sS. One more round from round5's r5_sS (its
# verdict whatever it is: the chain h3 -> hr -> r5 -> r6 accumulates), with halfrate's recipe.
# START: round5/r5_sS (committed there after round5's evaluation). RECIPE: halfrate's round (524,288 labelled steps at
# distillation lr 5e-5, 8 x 12 held teacher, no stage after; ~76 min per core alone), training seed 1027 + S. Spans
# sessions: partial checkpoints in partial_r6_sS/ (`run.sh train S` resumes exactly).
# RULE (docs/results/ship_rule.py): r6_s0 / r6_s1's mean against attention_exit (the weights shipped when evaluated)
# on fresh set 6852 (120 eps/cell, 5/10/20/40, both dynamics; lone 6853, 800): (a) >= +1 at 20 AND 40 cv, (b) not
# more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed <= 4 of 800 lone
# missed. r5_sS beside (the round's paired gain; no rule).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/round6
HERE=docs/results/round6
mkdir -p $RUN
start() { echo docs/results/round5/r5_s$1; }  # S
round() {  # S (= its core)
  local arm=r6_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$(start $1) \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 524288 --distill-learning-rate 5e-5 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1027 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6853 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6852 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
R6=$HERE; [ -f $RUN/r6_s0/policy.npz ] && R6=$RUN
case "$1" in
  train) echo "start: $(start $2)" >> $RUN/r6_s$2.log; round $2 ;;  # S
  eval)  # after both seeds' rounds; attention_exit is whatever ships then
    evalpart 0 $R6/r6_s0,attention,$(start 0) part0 &
    evalpart 1 $R6/r6_s1,attention_exit,$(start 1) part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 15:29 UTC: both rounds ran 14:37-15:28 from r5_sS (114-122 labelled steps/s per core) and were stopped at the
# session's end; partial checkpoints (90 of 129 updates, both seeds) committed in partial_r6_sS/; nothing looked at.
# Next: `run.sh train S` for S = 0, 1 (resumes them, ~22 min per core), then `run.sh eval` and check_rules.py.
# Added 16:25 UTC: both rounds resumed 15:42 from the partials (110-127 labelled steps/s per core), finished 16:10;
# evaluated 16:10-16:19. RESULT (rules_output.txt): r6 2-seed mean 80.67 / 54.81 cv vs attention_exit 80.19 / 53.48:
# (a) +0.48 / +1.33 fails (at 20); (b) sf -0.42 / +1.51, (c), (d) hold (lone at most 1 of 800) -> attention_exit
# stays. r5 beside (its start): 80.18 / 54.15 cv, so this round added +0.49 / +0.67 (sf -0.66 / +1.40).
# The shipped weights on this set: 80.19 / 53.48. partial_r6_sS/ removed (r6_sS/ hold the whole round; train.log =
# the partial's log + the resumed one).
