#!/bin/bash
# Issue 28, written 2026-12-22 04:42 UTC, before this run starts and before its evaluation set exists anywhere.
# docs/results/exit_gain_weight_seed6801/ found gain-weighted DAgger labels a lead on one seed (gain_s0: +3.0 / +2.1
# over uniform labels at 20 / 40 cv, +2.3 / +2.5 over its start). This is its second seed: the same command from
# attention_exit's seed 1 (the training seed 981):
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit --net init_seed=1 \
#     --teacher search --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 \
#     --teacher-setting perturb_space=raw --label-weight search_gain --distill-steps 262144 \
#     --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 981 --closing-episodes 0
# It runs in pieces across sessions (`bash run.sh train`, stopping after 20 updates; `bash run.sh resume` continues
# from the committed checkpoint in partial/; the checkpoint resumes exactly, tests/test_distill.py).
# Ship rule, two-seed mean of gain_s0 (docs/results/exit_gain_weight_seed6801/trained_gain_s0) and gain_s1, on a set
# nobody has looked at: seed 6803, 120 episodes per cell, 5/10/20/40 targets, both dynamics; lone targets seed 6804,
# 800 episodes per seed and dynamics. Replace attention_exit's weights iff (a) >= attention_exit + 1 at 20 AND at 40
# cv, (b) not more than 0.5 below it at 20 / 40 sf, (c) not more than 1.5 below `attention` at 5 and 10 under both
# dynamics, (d) each seed misses at most 4 of 800 lone targets under each dynamics. Otherwise attention_exit stays.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/exit_gain
HERE=docs/results/exit_gain_weight_s1
mkdir -p $RUN
if [ "$1" = train ]; then
  taskset -c 0 python -m jaxclass.train --preset distill --network attention --net init_from=attention_exit \
    --net init_seed=1 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --teacher-setting perturb_space=raw --label-weight search_gain --distill-steps 262144 \
    --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 981 --cpu-cores 0 \
    --closing-episodes 0 --stop-after 20 --out $RUN/gain_s1 >> $RUN/train_gain_s1.log 2>&1
  exit
fi
if [ "$1" = resume ]; then  # from the committed piece: copy it to the run folder, continue
  [ -f $RUN/gain_s1/checkpoint.npz ] || { mkdir -p $RUN/gain_s1 && cp $HERE/partial/* $RUN/gain_s1/; }
  taskset -c ${2:-0} python -m jaxclass.train --resume $RUN/gain_s1 --cpu-cores ${2:-0} >> $RUN/train_gain_s1.log 2>&1
  exit
fi
OUT=$RUN/ship
P=attention,attention_exit,docs/results/exit_gain_weight_seed6801/trained_gain_s0,$RUN/gain_s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  ( taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 800 --seed 6804 --dynamics $D \
      --out $OUT-one-$D > $OUT-one-$D.log 2>&1
    taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 120 --seed 6803 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 ) &
done
wait
