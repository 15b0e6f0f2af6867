#!/bin/bash
# Issue 28, written 2026-12-24 15:45 UTC, while round6's rounds finish, before round6 is evaluated, and before sets
# 6854 / 6855 exist anywhere.
# Why: from the shipped weights (hold_round3/h3_sS) with the same seeds (1021 + S), the 1x held round (no_stage/h4n_sS:
# 262,144 labelled steps at distillation lr 1e-4) and halfrate's round (hr_sS: 524,288 at 5e-5) read 79.75 / 53.54
# and 80.60 / 54.32 at 20 / 40 cv on set 6848: halving the rate over twice the labels gained +0.85 / +0.78. The
# labels are mostly noise (snr ~0.05, docs/search.md); a smaller step over more labels keeps the drift along their
# mean and shrinks the noise's random walk (variance ~ lr^2 x steps). The next point of that curve: a quarter of the
# rate over four times the labels, one factor (the rate and length together) at four times a 1x round's cost.
# START: hold_round3/h3_sS (the shipped attention_exit's folders), as h4n and hr, so the three are paired: 1x / 2x / 4x.
# RECIPE: hold_round3's held round with --distill-steps 1048576 --distill-learning-rate 2.5e-5 (and nothing else), no
# stage after, training seed 1021 + S. ~146 min per core at ~120 labelled steps/s: spans sessions, partial checkpoints
# in partial_qr_sS/ (`run.sh train S` resumes exactly).
# RULE (docs/results/ship_rule.py): qr_s0 / qr_s1's mean against attention_exit (the weights shipped when evaluated)
# on fresh set 6854 (120 eps/cell, 5/10/20/40, both dynamics; lone 6855, 800): (a) >= +1 at 20 AND 40 cv, (b) not
# more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed <= 4 of 800 lone
# missed. Beside (no rule, the curve): halfrate/hr_sS and no_stage/h4n_sS on the same set; check_rules.py prints the
# 2-seed means' differences qr - hr and hr - h4n at 20 / 40 under both dynamics.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/quarterrate
HERE=docs/results/quarterrate
mkdir -p $RUN
start() { echo docs/results/hold_round3/h3_s$1; }  # S
round() {  # S (= its core)
  local arm=qr_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$(start $1) \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 1048576 --distill-learning-rate 2.5e-5 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1021 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6855 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6854 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
QR=$HERE; [ -f $RUN/qr_s0/policy.npz ] && QR=$RUN
H=docs/results
case "$1" in
  train) echo "start: $(start $2)" >> $RUN/qr_s$2.log; round $2 ;;  # S
  eval)  # after both seeds' rounds; attention_exit is whatever ships then
    evalpart 0 $QR/qr_s0,attention,$H/halfrate/hr_s0,$H/no_stage/h4n_s0 part0 &
    evalpart 1 $QR/qr_s1,attention_exit,$H/halfrate/hr_s1,$H/no_stage/h4n_s1 part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
  # The same evaluation split so that it can start as each round ends (added 19:25, regrouped 19:47 before any of it
  # ran; see the notes at the end): part0 then part1c on core 0 after qr_s0's round, part1a then part1b on core 1
  # after qr_s1's, then merge4. Same policies, episodes and commands as `eval`; only the grouping differs.
  part0)  evalpart $2 $QR/qr_s0,attention,$H/halfrate/hr_s0,$H/no_stage/h4n_s0 part0 ;;  # CORE
  part1a) evalpart $2 $QR/qr_s1 part1a ;;  # CORE
  part1b) evalpart $2 attention_exit,$H/halfrate/hr_s1 part1b ;;  # CORE
  part1c) evalpart $2 $H/no_stage/h4n_s1 part1c ;;  # CORE
  part0a) evalpart $2 $QR/qr_s0,attention part0a ;;  # CORE (added 20:55: part0 in two halves, one per core)
  part0b) evalpart $2 $H/halfrate/hr_s0,$H/no_stage/h4n_s0 part0b ;;  # CORE
  merge5)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0a-$S,$RUN/part0b-$S,$RUN/part1a-$S,$RUN/part1b-$S,$RUN/part1c-$S \
        --out $RUN/eval-$S
    done ;;
  merge4)
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1a-$S,$RUN/part1b-$S,$RUN/part1c-$S --out $RUN/eval-$S
    done ;;
esac
# Added 17:40 UTC: both rounds ran 16:23-17:35 from h3_sS, stopped at a checkpoint for this session's benchmark and CI:
# partial checkpoints committed in partial_qr_sS/ (seed 0 at 80, seed 1 at 60 of 257 updates; seed 1 was paused
# 16:45-16:58 for a speed probe); nothing looked at. This machine ran them at 62-70 labelled steps/s per core (round6,
# an hour before, 110-127); from 16:58 (seed 0) and 17:13 (seed 1) glibc's heap trimming was switched off inside the
# live processes (gdb: mallopt, what jaxclass.host_heap now does at the CLIs' start; it changes no number the run
# computes) and they ran at ~98. Next: `run.sh train S` for S = 0, 1 (resumes them; 177 / 197 updates left, ~110 / 120 min per core at
# 100-120 steps/s), then `run.sh eval` and check_rules.py.
# Added 19:25 UTC (next session): resumed both rounds at 18:57 from the partials (71-97 labelled steps/s per core,
# keep_heap on, no faults: the machine is slow tonight). qr_s0 should end ~21:05 and qr_s1 ~21:27, so the evaluation
# starts as each round ends (the part0 / part1b / part1a / merge3 cases above, the same evaluation grouped
# differently) instead of after both. Nothing of the rounds looked at.
# Added 19:47 UTC: regrouped (before any evaluation ran) so that the two cores end together: qr_s0's round
# should end ~21:23 and qr_s1's ~21:31 (87-93 steps/s).
# Added 20:25 UTC: the rounds slowed (82-89 steps/s): qr_s0 should end ~21:27, qr_s1 ~21:38, too late for the whole
# evaluation this session. As each round ends: part1c, part1b on core 0, part1a on core 1; part0 (and merge4,
# check_rules.py) next session.
# Added 20:55 UTC: the rounds sped up again (s0 ~21:23, s1 ~21:29): once core 0 has done part1c, part1b and core 1
# part1a, part0 runs as part0a / part0b, one per core, then merge5 and check_rules.py, if that fits this session.
# Added 21:33 UTC: qr_s0 ended 21:16, qr_s1 21:24 (both resumed runs also printed a 16-episode closing table: --resume
# did not keep --closing-episodes 0, fixed since in jaxclass.train; it changes no number here). Evaluated 21:16-21:31
# (part1c, part1b on core 0; part1a, then part0a / part0b one per core), merge5, check_rules.py (rules_output.txt):
# (a) +1.50 / +0.28 at 20 / 40 cv fails at 40 -> attention_exit stays. The curve: qr - hr -0.52 / +0.04 cv.
