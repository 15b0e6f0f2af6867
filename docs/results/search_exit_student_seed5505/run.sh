#!/bin/bash
# Issue 28 item 2, expert iteration proper: DAgger with the cheap search (samples 8, horizon 12) rebuilt at every
# update around the student itself (`--teacher-prior student`), not around the shipped attention policy (the fixed
# prior's run, docs/results/search_dagger_seed9995/, pulled its students back to that prior: -4.9 / -5.2 points at
# 20 / 40 cv against their start). Same student, budget and targets as that run so that the prior is the one change:
#   python -m jaxclass.train --preset distill --network attention --net init_from=attention_ft40 --net init_seed=0 \
#     --teacher search --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 \
#     --distill-steps 131072 --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 910 \
#     --closing-episodes 0 --out /work/runs/sx/s0
# One seed this session (the other core trains DeepSets seed 1 for item 4). Written 2026-12-18 07:40, before the run.
# Held-out set nobody has looked at: seed 5505, 40 episodes per cell, 5/10/20/40 targets, both dynamics,
# content-keyed, first-order drone, synthetic model, % classified at 75 s; one target: seed 5506, 400 episodes.
# Rule (a lead worth a second seed and then the ship rule of search_dagger_seed9995): the student is at least
# attention_ft40 (its start; the mean of its 2 seeds, its seed spread reported) + 2 points at 20 AND at 40
# constant-velocity targets. Otherwise the search's labels at this budget add nothing the student had not, and
# item 2 is reported as measured (not trained further at this budget).
cd /work/main && source /work/venv/bin/activate
MODE=${1:-eval}
if [ "$MODE" = train ]; then
  mkdir -p /work/runs/sx
  taskset -c 0 python -m jaxclass.train --preset distill --network attention --net init_from=attention_ft40 \
    --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --distill-steps 131072 --distill-learning-rate 1e-4 --phases 4096:20:40 \
    --learning-rate 1e-5 --seed 910 --closing-episodes 0 --out /work/runs/sx/s0 > /work/runs/sx/train-s0.log 2>&1
  exit
fi
OUT=/work/runs/sx/eval
P=attention,attention_ft40,/work/runs/sx/s0
D=${2:-constant_velocity}
C=${3:-0}
taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 5505 \
  --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1
taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 400 --seed 5506 \
  --dynamics $D --out $OUT-one-$D > $OUT-one-$D.log 2>&1
