#!/bin/bash
# Issue 28, written 2026-12-24 02:02 UTC, before either measurement below runs and before set 6830 exists anywhere.
# Why: a DAgger label is the first step of the search's chosen plan, and the plan's perturbations were white
# (a fresh draw at each of its 8 steps): the first step is one of 8 independent draws, most of the plan's effect on
# the score coming from the other 7. label_noise.py measures such a label as ~95% noise (snr 0.053 / 0.052 at 20 /
# 40 targets, argmax, distill_levers/label_noise/tables.txt), and no change of the distillation since has learned
# more of it. Search.perturb_shape="hold" (built 2026-12-24) draws one perturbation per sequence and holds it for
# the 8 steps: the label is then the plan's whole direction.
# Two measurements, one AMD EPYC core:
#   (1) label_noise.py with --perturb-shape hold, every other argument as distill_levers/label_noise/commands.sh
#       (attention_exit seed 0, the same 384 + 384 states, 8 repeats): argmax snr against white's 0.053 / 0.052.
#   (2) the cheap search teacher (samples 8, horizon 12, raw) around attention_exit flown with hold and with white,
#       fresh set 6830, 120 episodes per cell, 20 / 40 constant-velocity targets: % classified at 75 s.
# LEAD rule: hold is a lead for a DAgger round iff (a) its argmax snr >= 2x white's at 20 AND 40 targets
# (>= 0.106 / 0.104) AND (b) the hold search classifies no more than 1.0 point below the white search at 20 AND 40.
# A lead gets a round: round 4 seed 0's recipe with --teacher-setting perturb_shape=hold, against r4_140_s0, with
# distill_levers' lead rule on a fresh set.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/hold_probe
mkdir -p $RUN
C=${1:-0}
taskset -c $C python scripts/label_noise.py --policy attention_exit --targets 20,40 --episodes 64 --snapshots 6 \
  --every 40 --repeats 8 --seed 0 --perturb-shape hold --out $RUN/label_noise_hold > $RUN/label_noise_hold.txt 2>&1
for SHAPE in hold white; do
  taskset -c $C python -m jaxclass.evaluate --policy search --search-prior attention_exit --search samples=8 \
    --search horizon=12 --search perturb_space=raw --search perturb_shape=$SHAPE --targets 20,40 --episodes 120 \
    --seed 6830 --dynamics constant_velocity --out $RUN/search_$SHAPE > $RUN/search_$SHAPE.log 2>&1
done
# Added 02:05 UTC: the first start (02:01) printed white's 20-target table exactly: label_noise.py drew its own
# white candidates instead of the search's. Stopped before any hold figure existed; label_noise.py now takes them
# from Search.random_sequences (white bit-identical to before), and this script was started again unchanged.
