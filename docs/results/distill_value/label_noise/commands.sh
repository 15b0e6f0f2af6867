#!/bin/bash
# 2026-12-24, written 01:13 UTC before either round had finished: label_noise.py's beta of each arm's round (before
# its stage) at the same 384 + 384 states as distill_levers/label_noise/ (today's attention_exit seed 0, seed 0), one
# AMD EPYC core beside a training or evaluation on the other; a diagnostic, no rule (run.sh). The control's round
# (round4_s0) is in distill_levers/label_noise/exit_to_round4_s0. tables.txt is the printed tables, in this order.
cd /work/main && source /work/venv/bin/activate
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
for S in "$@"; do  # vhead_s0 and / or vf0_s0
  taskset -c 0 python scripts/label_noise.py --policy attention_exit --student /work/runs/distill_value/$S $A \
    --out /work/runs/distill_value/label_noise/exit_to_$S
done
