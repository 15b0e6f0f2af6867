#!/bin/bash
# 2026-12-24, written 04:24 UTC after hold_s0_140's verdict (not a lead, +0.96 / +0.12 cv) and before either table
# below exists: label_noise.py's beta of hold_s0's round (before its stage) at the same 384 + 384 states as
# distill_levers/label_noise/ (attention_exit seed 0, seed 0), one AMD EPYC core; a diagnostic, no rule.
#   white: the registered table (the white teacher's signal, to compare with the other arms' betas)
#   hold:  the signal this round was taught (held perturbations): did the round move the mean along it?
# tables.txt is the printed tables, in this order.
cd /work/main && source /work/venv/bin/activate
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
for SHAPE in white hold; do
  taskset -c ${1:-0} python scripts/label_noise.py --policy attention_exit --student /work/runs/distill_hold/hold_s0 $A \
    --perturb-shape $SHAPE --out /work/runs/distill_hold/label_noise/exit_to_hold_s0_$SHAPE
done
