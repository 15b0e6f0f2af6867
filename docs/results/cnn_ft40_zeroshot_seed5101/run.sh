#!/bin/bash
# Issue 24, lead for the coverage at 40 targets (2026-12-18, before it ran). A measurement, not a ship decision.
# Question: with the CNN in the loop at the shipped operating point (mean pool, fusion_info_power 6), does
# attention_ft40 (the synthetic policy fine-tuned on 1-40 targets, better coverage at 40 on the synthetic model)
# start from a better place than attention, the start of the shipped attention_cnn's CNN stages? If it labels
# clearly more of 40 targets right than attention zero-shot (at least 3 points), CNN-in-the-loop stages from ft40
# are worth their cores; otherwise that lead is dropped.
# Set: seed 5101 (never used), 40 episodes per cell, 20 and 40 targets, constant velocity, content-keyed;
# every policy in attention_cnn's recorded environment (the first policy's), power 6.
cd /work/main && source /work/venv/bin/activate
CORE=${1:-0}
D=${2:-constant_velocity}
taskset -c $CORE python -m jaxclass.evaluate --policy attention_cnn,attention_ft40,attention --env fusion_info_power=6 \
  --targets 20,40 --episodes 40 --seed 5101 --dynamics $D --out /work/runs/ft40z/eval-$D > /work/runs/ft40z/eval-$D.log 2>&1
