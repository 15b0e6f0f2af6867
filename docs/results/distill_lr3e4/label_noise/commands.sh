#!/bin/bash
# 2026-12-24 01:13 UTC, after lr3e4_s0's verdict (not a lead): label_noise.py's beta of its round (before its stage)
# at the same 384 + 384 states as distill_levers/label_noise/ (today's attention_exit seed 0, seed 0), to set beside
# lr 3e-5's and the control's there; a diagnostic, no rule. One AMD EPYC core beside a training on the other.
cd /work/main && source /work/venv/bin/activate
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
taskset -c 0 python scripts/label_noise.py --policy attention_exit --student /work/runs/distill_lr3e4/lr3e4_s0 $A \
  --out /work/runs/distill_lr3e4/label_noise/exit_to_lr3e4_s0
