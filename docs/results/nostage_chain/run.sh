#!/bin/bash
# Issue 28, written 2026-12-24 08:27 UTC, before these rounds start and before sets 6846 / 6847 exist anywhere.
# Why: no_stage/: the shipped attention_exit is three held-label rounds from the previous weights, the first two each
# followed by the 1-40 PPO stage (196,608 steps at lr 1e-4), the third not; the stage cost -0.34 / -0.66 at 20 / 40 cv
# over two sets (exploratory), and the shipped weights read 79.6 / 53.4 over three fresh sets (bar 80 / 50).
# One factor: the same three rounds with NO stage between them. Round 1 is distill_hold's hold_sS itself (the same
# start, recipe and seed 1005 + S; its committed round-only folder); round 2 (nc2_sS) from it with seed 1013 + S, round
# 3 (nc3_sS) from nc2_sS with seed 1017 + S: the shipped chain's seeds, the stages left out. Recipe: hold_round3's round.
# RULE (docs/results/ship_rule.py): nc3_s0 / nc3_s1's mean against attention_exit (the shipped weights) on fresh set
# 6846 (120 eps/cell, 5/10/20/40, both dynamics; lone 6847, 800): (a) >= +1 at 20 AND 40 cv, (b) not more than 0.5
# below at 20 / 40 sf, (c) not more than 1.5 below attention at 5 / 10, (d) each seed <= 4 of 800 lone missed.
# ~38 min per round per core (two side by side); partial checkpoints in partial_ARM/ between sessions
# (`run.sh train R S` resumes exactly).
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/nostage_chain
HERE=docs/results/nostage_chain
mkdir -p $RUN
round() {  # R S: round R (2 or 3) of seed S on core S
  local arm=nc$1_s$2 from seed
  if [ $1 = 2 ]; then from=docs/results/distill_hold/hold_s$2; seed=$((1013 + $2)); else
    from=$RUN/nc2_s$2; [ -f $from/policy.npz ] || from=$HERE/nc2_s$2; seed=$((1017 + $2)); fi
  if [ -f $RUN/$arm/checkpoint.npz ] || [ -f $HERE/partial_$arm/checkpoint.npz ]; then
    [ -f $RUN/$arm/checkpoint.npz ] || { mkdir -p $RUN/$arm && cp $HERE/partial_$arm/* $RUN/$arm/; }
    taskset -c $2 python -m jaxclass.train --resume $RUN/$arm --cpu-cores $2 >> $RUN/$arm.log 2>&1
  else
    taskset -c $2 python -m jaxclass.train --preset distill --network attention --net init_from=$from \
      --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
      --teacher-setting horizon=12 --teacher-setting perturb_space=raw --teacher-setting perturb_shape=hold \
      --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
      --learning-rate 1e-5 --closing-episodes 0 --last-chunk whole --seed $seed --cpu-cores $2 \
      --out $RUN/$arm >> $RUN/$arm.log 2>&1
  fi
}
evalpart() {  # CORE POLICIES PART
  for D in constant_velocity social_forces; do
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 1 --episodes 800 --seed 6847 --dynamics $D \
      --out $RUN/$3-one-$D > $RUN/$3-one-$D.log 2>&1
    taskset -c $1 python -m jaxclass.evaluate --policy $2 --targets 5,10,20,40 --episodes 120 --seed 6846 \
      --dynamics $D --out $RUN/$3-$D > $RUN/$3-$D.log 2>&1
  done
}
NC=$HERE; [ -f $RUN/nc3_s0/policy.npz ] && NC=$RUN
case "$1" in
  train) round $2 $3 ;;  # R S
  eval)  # after both seeds' round 3
    evalpart 0 $NC/nc3_s0,attention,docs/results/hold_round3/h3_s0 part0 &
    evalpart 1 $NC/nc3_s1,attention_exit,docs/results/hold_round3/h3_s1 part1 &
    wait
    for S in constant_velocity social_forces one-constant_velocity one-social_forces; do
      python -m jaxclass.evaluate --merge $RUN/part0-$S,$RUN/part1-$S --out $RUN/eval-$S
    done ;;
esac
# Added 08:57 UTC: round 2 of both seeds started 08:27 (125 labelled steps/s per core); partial
# checkpoints (50 of 65 updates) committed in partial_nc2_sS/ at the session's end; `run.sh train 2 S` resumes them.
# Added 09:07 UTC: round 2 finished 09:07 for both seeds (nc2_sS committed, partials dropped; not looked at).
# Next: `setsid nohup bash run.sh train 3 S &` for S = 0, 1, then `run.sh eval`.
# Added 10:17 UTC: round 3 ran 09:21-10:07 (106-116 labelled steps/s per core), evaluated 10:07-10:17.
# RESULT (rules_output.txt): nc3 2-seed mean 79.40 / 53.63 cv vs attention_exit 80.02 / 53.71: (a) -0.62 / -0.08
# fails; (b) sf -0.04 / +0.64, (c), (d) hold -> attention_exit stays. The shipped chain's two stages did not cost
# at the end of the chain (h3_sS beside: 80.67 / 54.15 and 79.38 / 53.27). halfrate/ started 10:17 from h3 (this
# verdict is what its run.sh reads).
