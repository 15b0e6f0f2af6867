#!/bin/bash
# Issue 28, written 2026-12-24 09:30 UTC, before these rounds start, before nostage_chain's round 3 is finished or
# evaluated, and before sets 6848 / 6849 exist anywhere.
# Why (distill_hold/, docs/search.md "A round taught by held perturbations"): a held-label round moves the student's
# mean mostly along its labels' noise (1-2% of the move explained by the signal); the 4th held round (no_stage B,
# h4n: 262,144 labelled steps at distillation lr 1e-4) added +0.67 / +0.69 at 20 / 40 cv. With a step size halved and
# twice the labelled steps, the drift along the labels' mean stays the same while the noise's random walk shrinks
# (its variance ~ lr^2 x steps, halved): one factor, the rate and length of a round together, at twice a round's cost.
# START: whatever attention_exit ships when nostage_chain's verdict is in (its rules_output.txt, committed before this
# round starts): nc3_sS if it says "ship", else hold_round3/h3_sS (today's attention_exit). A 4th held round from it,
# hold_round3's recipe with --distill-steps 524288 --distill-learning-rate 5e-5 (and nothing else), no stage after,
# training seed 1021 + S (h4n's seeds: paired with h4n when START is h3).
# RULE (docs/results/ship_rule.py): hr_s0 / hr_s1's mean against attention_exit (the weights shipped when evaluated)
# on fresh set 6848 (120 eps/cell, 5/10/20/40, both dynamics; lone 6849, 800): (a) >= +1 at 20 AND 40 cv, (b) not
# more than 0.5 below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed <= 4 of 800 lone
# missed. no_stage/h4n_sS beside (no rule; the 1x round from h3).
# ~75 min per core (two side by side, ~125 labelled steps/s); partial checkpoints in partial_hr_sS/ between
# sessions (`run.sh train S` resumes exactly).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/halfrate
HERE=docs/results/halfrate
mkdir -p $RUN
if grep -q "^ship: replace" docs/results/nostage_chain/rules_output.txt 2>/dev/null; then START=nc3; else START=h3; fi
start() {  # S: the start's folder
  if [ $START = nc3 ]; then echo docs/results/nostage_chain/nc3_s$1; else echo docs/results/hold_round3/h3_s$1; fi
}
round() {  # S (= its core)
  local arm=hr_s$1
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $1 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $1 >> $RUN/$arm.log 2>&1
  else
    taskset -c $1 python -m jaxclass.train --preset distill --network attention --net init_from=$(start $1) \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 524288 --distill-learning-rate 5e-5 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $((1021 + $1)) --cpu-cores $1 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6849 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6848 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
HR=$HERE; [ -f $RUN/hr_s0/policy.npz ] && HR=$RUN
case "$1" in
  train) echo "start: $START ($(start $2))" >> $RUN/hr_s$2.log; round $2 ;;  # S
  eval)  # after both seeds' rounds
    evalpart 0 $HR/hr_s0,attention,docs/results/no_stage/h4n_s0 part0 &
    evalpart 1 $HR/hr_s1,attention_exit,docs/results/no_stage/h4n_s1 part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 12:04 UTC: nostage_chain's verdict was "stay", so START = h3 (both logs say so). Both rounds ran
# 10:17-12:05 at 62-115 labelled steps/s per core (slowed by two clean-clone CI runs beside them); partial
# checkpoints (100 of 129 updates, both seeds) committed in partial_hr_sS/ at the session's end; nothing looked at.
# Next: `run.sh train S` for S = 0, 1 (resumes them), then `run.sh eval` and check_rules.py.
# Added 13:16 UTC: both rounds resumed 12:47 from the partials (109-122 labelled steps/s per core), finished 13:06;
# evaluated 13:08-13:15. RESULT (rules_output.txt): hr 2-seed mean 80.60 / 54.32 cv vs attention_exit 80.54 / 53.80:
# (a) +0.06 / +0.52 fails; (b) sf -0.04 / +0.62, (c), (d) hold (lone at most 3 of 800) -> attention_exit stays.
# h4n beside, paired (same start and seeds, 1x recipe): 79.75 / 53.54 cv, so the halved rate over twice the labels
# is +0.85 / +0.78 over the 1x round here (sf +0.27 / +1.22). The shipped weights on this set: 80.54 / 53.80.
# partial_hr_sS/ removed (hr_sS/ hold the whole round; train.log = the partial's log + the resumed one).
