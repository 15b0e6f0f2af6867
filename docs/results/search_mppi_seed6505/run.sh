#!/usr/bin/env bash
# Issue 28: score-weighted (MPPI-style) labels for the DAgger around `attention_exit`. Written 2026-12-21, after the
# cheap argmax search of ../search_ceiling_seed6505 was seen (79.9 / 54.5 around a student at 73.9 / 47.0 on this set)
# and before any of these runs.
#
# Why: the cheap teacher is 6-7.5 points above its own student, and more DAgger steps with it bought +0.5 / +2.3: the
# gap is in the distillation, not in the teacher. An argmax label is the luckiest of 8 noisy sequences; the student's
# squared loss averages such labels, and winners that point different ways cancel. A label that is already the
# score-weighted mean of every candidate (`--search temperature=T`, jaxclass/policies/search.py `combine`) is what a
# squared loss can follow, if the search that flies it is not worse.
#
# Rule (decided here): MPPI labels are a lead for a DAgger trial iff search(cheap, temperature T) around
# attention_exit classifies at least argmax cheap - 1 point at 20 and at 40 constant-velocity targets on this set
# (seed 6505, 40 episodes, the same episodes). T from {0.5, 1.0} (not tuned further): the one with the higher mean of
# the two counts among those that pass.
set -euo pipefail
OUT=docs/results/search_mppi_seed6505
COMMON="--targets 20,40 --episodes 40 --seed 6505 --dynamics constant_velocity --search-prior attention_exit
        --search samples=8 --search horizon=12 --search perturb_space=raw"
for T in 0.5 1.0; do
    python -m jaxclass.evaluate --policy search $COMMON --search temperature=$T --out $OUT/cheap_T$T
done
