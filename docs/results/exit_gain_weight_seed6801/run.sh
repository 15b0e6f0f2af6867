#!/bin/bash
# Issue 28, written 2026-12-22 02:51 UTC, before the runs start. Does weighting each DAgger label by what the search
# found there (DistillConfig.label_weight="search_gain": the plan's best score minus the prior's, mean 1 per minibatch,
# capped at 10) distil more of the search than the uniform loss? docs/search.md: the raw-label expert iteration keeps
# about a third of the search's gain, and the cheap search around the current attention_exit still flies 79.6 / 54.4
# at 20 / 40 cv against the student's 74.6 / 46.6 (seed 6505).
# A paired run, one seed: both students start from attention_exit's seed 0 (its shipped weights; the same arrays as
# /work/runs/exit_ppo2040_s3/s0, copied here as start_s0/), the same training seed 980, the same teacher (cheap search
# rebuilt around the student at every update, perturb_space=raw) and budget, 262,144 DAgger steps on 20-40 targets,
# distillation lr 1e-4, then the one PPO update the command requires (lr 1e-5); they differ only in --label-weight:
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit --net init_seed=0 \
#     --teacher search --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 \
#     --teacher-setting perturb_space=raw --label-weight {uniform|search_gain} --distill-steps 262144 \
#     --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 980 --closing-episodes 0
# Set nobody has looked at: seed 6801, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed
# 6802, 800 episodes per policy and dynamics. Policies: attention_exit (both seeds, the shipped reference), start_s0
# (its seed 0 alone, the students' start), uniform_s0, gain_s0. % classified at 75 s.
# Rules (one seed each: nothing ships from this run; both are about what to run next):
#  1. gain weighting is a lead (worth its second seed) iff gain_s0 >= uniform_s0 + 1 at 20 AND at 40 cv, and not
#     more than 0.5 below it at 20 / 40 sf;
#  2. a student is a lead for replacing attention_exit (its second seed next) iff it is >= start_s0 + 1 at 20 AND at
#     40 cv, not more than 0.5 below it at 20 / 40 sf, and misses at most 4 of 800 lone targets under each dynamics.
# Reported whatever the rules say: every cell, both dynamics, lone targets.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_gain
HERE=docs/results/exit_gain_weight_seed6801
mkdir -p $RUN
if [ "$1" = train ]; then
  for W in uniform search_gain; do
    S=$([ $W = uniform ] && echo 0 || echo 1); N=$([ $W = uniform ] && echo uniform_s0 || echo gain_s0)
    ( taskset -c $S python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
        --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
        --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight $W --distill-steps 262144 \
        --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 980 --cpu-cores $S \
        --closing-episodes 0 --out $RUN/$N > $RUN/train_$N.log 2>&1 ) &
  done
  wait; exit
fi
OUT=$RUN/eval
P=attention_exit,$HERE/start_s0,$RUN/uniform_s0,$RUN/gain_s0
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 800 --seed 6802 --dynamics $D \
      --out $OUT-one-$D > $OUT-one-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6801 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 ) &
done
wait
