#!/bin/bash
# 2026-12-23: label_noise.py's beta of the two arms (a diagnostic, no rule; one AMD EPYC core, beside the other arm's
# run or evaluation). The labels are attention_exit seed 0's at seed 0, those of docs/results/label_noise_seed0/.
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
for K in k1 k4; do
  python scripts/label_noise.py --policy attention_exit --student /work/runs/repeats/$K $A --out exit_to_$K
done
