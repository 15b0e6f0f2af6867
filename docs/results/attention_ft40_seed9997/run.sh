#!/bin/bash
# Issue 28, written before it runs (23:20). The 1-40 fine-tune (ft40, runs/ft40/sS; docs/training.md "Fine-tuning on
# 1-40 targets") failed its ship rule on seed 9990 (+1.6 < +2 at 20 cv targets) and passed the same rule's terms on
# seed 9995, where it was a reference beside the search-DAgger students. A powered third set decides, nobody has looked
# at it: seed 9997, 120 episodes per cell, 20 and 40 targets (the cells the rule failed on), both dynamics.
# Rule: ft40 ships, under its own name (attention_ft40; replacing `attention` would change every policy fine-tuned from
# it, the search's prior and every table of docs/results.md, left to a later session), iff on this set (mean of its 2
# seeds) it is >= attention + 2 points at 20 and at 40 constant-velocity targets and not below attention at 20 and 40
# social-force targets. (5/10 targets and one target were within the rule on both earlier sets.)
cd /work/main && source /work/venv/bin/activate
OUT=/work/runs/ft40/confirm
P=attention,/work/runs/ft40/s0,/work/runs/ft40/s1
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --targets 20,40 --episodes 120 --seed 9997 \
      --dynamics $D --out $OUT-$D > $OUT-$D.log 2>&1 &
done
wait
