#!/bin/bash
# 2026-12-23: label_noise.py's beta of the two seed-0 arms (docs/search.md, "Averaging the student's weights"), one AMD
# EPYC core, beside a training run; a diagnostic, no rule. The labels are attention_exit seed 0's at seed 0, the same
# as docs/results/label_noise_seed0/ (not committed again); tables.txt is the printed tables.
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
W=docs/results/weight_average
for S in ema_s0 live_s0; do
  python scripts/label_noise.py --policy attention_exit --student $W/$S $A --out exit_to_$S
done
