#!/bin/bash
# Issue 28, written 2026-12-24 22:16 UTC, before nearmiss/ is evaluated and before sets 6856 / 6857 exist anywhere.
# Why: the held chain h3 -> hr -> r5 -> r6 still gains (r6 over its start r5: +0.49 / +0.67 at 20 / 40 cv on set
# 6852; over the shipped weights +0.48 / +1.33). One more round of it, whatever nearmiss/ says of r6.
# START: round6/r6_sS. RECIPE: halfrate's round, as round6 (524,288 labelled steps at distillation lr 5e-5, 8 x 12
# held teacher, no stage after; ~75 min per core alone), training seed 1029 + S. May span sessions: partial
# checkpoints in partial_r7_sS/ (`run.sh train S` resumes exactly).
# RULE (docs/results/ship_rule.py): r7_s0 / r7_s1's mean on nearmiss/'s set (seed 6856, 240 episodes per cell, 5/10/20
# /40, both dynamics; lone 6857, 800 per dynamics), joined to nearmiss/'s table, against the weights shipped when it
# is evaluated: attention_exit's row if nearmiss/ shipped nothing, else the shipped line's 2-seed mean row (what the
# new attention_exit evaluates to on these same episodes: each seed on its own, deterministic); (a) >= +1 at 20 AND
# 40 cv, (b) not more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed
# <= 4 of 800 lone missed. r6_sS beside (the round's paired gain; no rule).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/round7
HERE=docs/results/round7
mkdir -p $RUN
start() { echo docs/results/round6/r6_s$1; }  # S
round() {  # S (= its core)
  local arm=r7_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$(start $1) \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 524288 --distill-learning-rate 5e-5 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1029 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICY PART: nearmiss/run.sh's commands, the same set
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6857 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 240 --seed 6856 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
R7=$HERE; [ -f $RUN/r7_s0/policy.npz ] && R7=$RUN
NM=docs/results/nearmiss; [ -d /work/runs/nearmiss/eval-social_forces ] && NM=/work/runs/nearmiss
case "$1" in
  train) echo "start: $(start $2)" >> $RUN/r7_s$2.log; round $2 ;;  # S
  part0) evalpart 0 $R7/r7_s0 part0 ;;  # after r7_s0's round
  part1) evalpart 1 $R7/r7_s1 part1 ;;  # after r7_s1's round
  merge)  # with nearmiss/'s table (the same episodes)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $NM/eval-$S,$RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 23:55 UTC: both rounds ran 22:26-23:49 / 23:51 from r6_sS (74-109 labelled steps/s per core, one session),
# evaluated 23:49-23:54. nearmiss/ had shipped r6, so the rule is against r6's 2-seed mean row (`check_rules.py DIR
# r6`). RESULT (rules_output.txt): r7 2-seed mean 81.47 / 55.16 cv vs r6 (attention_exit) 81.52 / 54.54: (a) -0.05 /
# +0.61 fails; (b) sf +0.21 / +0.45, (c), (d) hold (lone 1-3 of 800) -> attention_exit stays (r6). Run folders
# committed without their checkpoints (metrics gzipped).
