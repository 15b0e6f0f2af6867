#!/bin/bash
# Issue 25 item 3: centralised critic vs the mean of the drones' values, at equal budget.
# From the shipped attention_team (stage 2), seed S, 163,840 team steps on 10-40 targets, lr 1e-4 (stage 2's recipe),
# critic "mean" (today's) and "pooled" (centralised), training seeds 53S (mean) / 54S (pooled).
# Round 1 (one core each): mean s0 and pooled s0; round 2: mean s1 and pooled s1.
cd /work/main && source /work/venv/bin/activate
run() {  # critic seed core
  python -m jaxclass.train --preset distill --network attention_team --env num_drones=2 \
    --net init_from=attention_team --net init_seed=$2 --net critic=$1 --teacher '' --distill-steps 0 \
    --phases 163840:10:40 --learning-rate 1e-4 --seed $([ $1 = mean ] && echo 53 || echo 54)$2 --closing-episodes 0 \
    --cpu-cores $3 --out /work/runs/critic/$1_s$2 > /work/runs/critic/$1_s$2.log 2>&1
}
for S in 0 1; do
  run mean $S 0 &
  run pooled $S 1 &
  wait
done
