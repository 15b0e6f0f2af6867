#!/bin/bash
# Issue 28 item 4 (fair comparisons), the last baseline: DeepSets trained with the whole recipe at the attention
# policy's budget (the shipped deepsets_distill is the previous recipe, 3M DAgger + 4M PPO at a constant rate,
# 4M steps short). Written 2026-12-18 before either training run started.
#   train: python -m jaxclass.train --preset distill --network deepsets --seed 72S --out /work/runs/ds/s{S}
#          (S = 0, 1; one per core), 11,005,952 steps, as attention and lstm_distill
#   ship:  scripts/export_pretrained.py /work/runs/ds/s0 /work/runs/ds/s1 deepsets_recipe (a baseline: shipped
#          whatever it scores, so that every learned row is at equal training)
# Set: seed 5303 (never used), 40 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed,
# first-order drone, synthetic model, % classified at 75 s. The question is the ranking: does DeepSets at the
# attention policy's training come level with attention (within 2 s.e.) in any cell at 10-40, and where does it
# sit against lstm_distill?
cd /work/main && source /work/venv/bin/activate
MODE=${1:-eval}   # train S | eval
if [ "$MODE" = train ]; then
  S=$2
  taskset -c $S python -m jaxclass.train --preset distill --network deepsets --seed 72$S --out /work/runs/ds/s$S \
    > /work/runs/ds/train-s$S.log 2>&1
  exit
fi
P=attention,lstm_distill,deepsets_recipe,deepsets_distill,handcrafted
# Added 04:50, before any result: on this session's Xeon the recipe ran at 1,300-1,800 env steps/s per core (about
# 100 min per seed, two side by side), so seed 1 was stopped at 2.7M steps (its checkpoint kept for --resume) and
# seed 0 finished alone. `eval1` evaluates seed 0's run folder on the same set, as a measurement; shipping waits
# for seed 1 (`python -m jaxclass.train --resume /work/runs/ds/s1`, or `train 1` afresh).
# Added 2026-12-18 09:57, after the fact: at 08:41, when seed 1 had finished and before any of its figures were seen,
# the shipped two-seed deepsets_recipe was run alone on the same content-keyed episodes (`evalr` below) (the other methods' figures are eval1's, unchanged; its seed 0
# must reproduce eval1's /work/runs/ds/s0 column), to spare the cores the four methods already measured.
[ "$MODE" = evalr ] && P=deepsets_recipe
[ "$MODE" = eval1 ] && P=attention,lstm_distill,/work/runs/ds/s0,deepsets_distill,handcrafted
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 5303 \
    --dynamics $D --out /work/runs/ds/eval-$D > /work/runs/ds/eval-$D.log 2>&1 &
done
wait
