#!/bin/bash
# Issue 28, written 2026-12-22 05:56 UTC, before this run starts and before its evaluation set exists anywhere.
# A second gain-weighted DAgger round: the student of the first (docs/results/exit_gain_weight_seed6801/trained_gain_s0,
# 76.7 / 51.2 at 20 / 40 cv on set 6801) is the start, and the cheap search is rebuilt around it (the teacher follows
# the student, --teacher-prior student). Everything else as round 1, training seed 982:
#   python -m jaxclass.train --preset distill --network attention \
#     --net init_from=docs/results/exit_gain_weight_seed6801/trained_gain_s0 --net init_seed=0 --teacher search \
#     --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 --teacher-setting perturb_space=raw \
#     --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
#     --learning-rate 1e-5 --seed 982 --closing-episodes 0
# Rule (one seed, so a lead, not a ship): on a set nobody has looked at, seed 6805, 120 episodes per cell, 5/10/20/40
# targets, both dynamics, lone targets seed 6806 (800 episodes per dynamics), round 2 is a lead for a second round iff
# (a) >= its start (trained_gain_s0) + 1 at 20 AND 40 cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) it misses at
# most 4 of 800 lone targets under each dynamics. The bar (80 / 50 at 20 / 40 cv) is reported beside it.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_gain_round2
HERE=docs/results/exit_gain_round2
mkdir -p $RUN
if [ "$1" = train ]; then
  taskset -c ${2:-1} python -m jaxclass.train --preset distill --network attention \
    --net init_from=docs/results/exit_gain_weight_seed6801/trained_gain_s0 --net init_seed=0 --teacher search \
    --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 --teacher-setting perturb_space=raw \
    --label-weight search_gain --distill-steps 262144 --distill-learning-rate 1e-4 --phases 4096:20:40 \
    --learning-rate 1e-5 --seed 982 --cpu-cores ${2:-1} --closing-episodes 0 --out $RUN/round2 >> $RUN/train.log 2>&1
  exit
fi
if [ "$1" = resume ]; then
  taskset -c ${2:-1} python -m jaxclass.train --resume $RUN/round2 --cpu-cores ${2:-1} >> $RUN/train.log 2>&1
  exit
fi
OUT=$RUN/eval
P=attention_exit,docs/results/exit_gain_weight_seed6801/trained_gain_s0,$RUN/round2
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 800 --seed 6806 --dynamics $D \
      --out $OUT-one-$D > $OUT-one-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6805 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 ) &
done
wait
