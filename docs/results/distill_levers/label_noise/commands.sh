#!/bin/bash
# 2026-12-23 21:35-21:55: label_noise.py's beta of the control's round (round4_s0) and the two arms' rounds (before their
# stages), one AMD EPYC core beside an evaluation on the other; a diagnostic, no rule. All three from today's
# attention_exit seed 0 at the same states (seed 0): the labels are the same in each run (labels_N.npz: the same deltas and gains, each with its own student shift dmu);
# tables.txt is the three printed tables, in this order.
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
for S in docs/results/round4/round4_s0 docs/results/distill_levers/lr3e5_s0 docs/results/distill_levers/mlp2_s0; do
  python scripts/label_noise.py --policy attention_exit --student $S $A --out exit_to_$(basename $S)
done
