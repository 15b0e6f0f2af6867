#!/bin/bash
# Issue 28 item 2, the fix the last run's diagnosis pointed to (docs/search.md, "Expert iteration around the
# student"): the search perturbs in the network's output space (`--teacher-setting perturb_space=raw`: it flies
# clip(mean + delta) and labels mean + delta, where "box" flew and labelled clip(clip(mean) + delta), one-sided at a
# bound). Everything else as docs/results/search_exit_student_seed5505/run.sh (same start, budget, targets, seed 910),
# so perturb_space is the one change:
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention_ft40 --net init_seed=0 \
#     --teacher search --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 \
#     --teacher-setting perturb_space=raw --distill-steps 131072 --distill-learning-rate 1e-4 --phases 4096:20:40 \
#     --learning-rate 1e-5 --seed 910 --closing-episodes 0 --out /work/runs/sr/s0
# One seed (one core; the other runs CI). Written 2026-12-18 11:00, before the run.
# Held-out set nobody has looked at: seed 5707, 40 episodes per cell, 5/10/20/40 targets, both dynamics,
# content-keyed, first-order drone, synthetic model, % classified at 75 s; one target: seed 5708, 400 episodes.
# Beside it: attention, attention_ft40 (the start; mean of its 2 seeds, spread reported) and the "box" student of
# the last run (docs/results/search_exit_student_seed5505/trained), on the same episodes.
# Rule (unchanged: a lead worth a second seed): the raw student is at least attention_ft40 + 2 points at 20 AND at
# 40 constant-velocity targets. Secondary, reported whatever the rule says: raw against box student at 20 / 40
# (did removing the bias recover what the box run lost?) and the share of its action components at the bound
# (actions_at_bound.py on 256 reset states of 30 targets: ft40 36-47%, box student 0.8-4.7%).
cd /work/main && source /work/venv/bin/activate
MODE=${1:-eval}
if [ "$MODE" = train ]; then
  mkdir -p /work/runs/sr
  taskset -c 0 python -m jaxclass.train --preset distill --network attention --net init_from=attention_ft40 \
    --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --teacher-setting perturb_space=raw --distill-steps 131072 \
    --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 910 --closing-episodes 0 \
    --out /work/runs/sr/s0 > /work/runs/sr/train-s0.log 2>&1
  exit
fi
# Seed 0 met the rule (cv 20 / 40: +2.0 / +2.8 against ft40's mean), so the second seed, from ft40's seed 1
# (written 2026-12-18 12:45, started then; resumed from its committed checkpoint where a session ends first):
if [ "$MODE" = train1 ]; then
  taskset -c 1 python -m jaxclass.train --preset distill --network attention --net init_from=attention_ft40 \
    --net init_seed=1 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --teacher-setting perturb_space=raw --distill-steps 131072 \
    --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 911 --closing-episodes 0 \
    --out /work/runs/sr/s1 > /work/runs/sr/train-s1.log 2>&1
  exit
fi
# Seed 1 (sr/s1, finished from resume_s1 in session 15), alone on the same episodes, then merged into the folders
# above (method "s1" beside "s0"): `bash run.sh eval1` (both dynamics side by side, one per core).
if [ "$MODE" = eval1 ]; then
  OUT1=/work/runs/sr/eval1
  for D in constant_velocity social_forces; do
    C=$([ $D = constant_velocity ] && echo 0 || echo 1)
    ( taskset -c $C python -m jaxclass.evaluate --policy /work/runs/sr/s1 --targets 5,10,20,40 --episodes 40 \
        --seed 5707 --dynamics $D --out $OUT1-$D > $OUT1-$D.log 2>&1
      taskset -c $C python -m jaxclass.evaluate --policy /work/runs/sr/s1 --targets 1 --episodes 400 --seed 5708 \
        --dynamics $D --out $OUT1-one-$D > $OUT1-one-$D.log 2>&1 ) &
  done
  wait
  for D in constant_velocity social_forces; do
    for S in "" one-; do
      python -m jaxclass.evaluate --merge docs/results/search_exit_raw_seed5707/$S$D,$OUT1-$S$D --out $OUT1-merged-$S$D
    done
  done
  exit
fi
# How it was run (12:20-12:45): the three policies already trained (this P without the last) on core 1 while seed 0
# finished, then seed 0 alone on the same content-keyed episodes, merged per dynamics (`evaluate --merge`); in the
# results, "trained" is the box student and "s0" the raw student.
OUT=/work/runs/sr/eval
P=attention,attention_ft40,docs/results/search_exit_student_seed5505/trained,/work/runs/sr/s0
D=${2:-constant_velocity}
C=${3:-0}
taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 5707 \
  --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 400 --seed 5708 \
  --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1
