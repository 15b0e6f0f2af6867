#!/usr/bin/env bash
# Issue 28: how far can a search around the shipped student `attention_exit` go? (the ceiling of a DAgger teacher)
# Written 2026-12-21 before any of these runs. Seed 6505 never used before; 40 episodes per cell, constant velocity,
# 20 and 40 targets, content-keyed episodes (every call below flies the same episodes).
#
# Why: `attention_exit` is the student of a search around itself with cheap labels (samples 8, horizon 12,
# perturb_space raw). Its next lever (docs/search.md) is a larger search per label, at 2-8x the DAgger's cost
# (4-8 h per seed on this CPU). A student stays at or below its teacher, so measure the teacher first.
#
# Rule (decided here, before the runs): a DAgger with a larger search as teacher (--teacher-prior student,
# label setting L, perturb_space raw) is a lead worth its cost iff search(L) around attention_exit classifies
#   (a) at least 80 / 50 % of 20 / 40 constant-velocity targets at 75 s (the bar), and
#   (b) at least 3 points more than search(cheap: samples 8, horizon 12) at both counts.
# L = the cheapest setting (samples x horizon) that meets it. If none does, a DAgger around this student with
# these searches is not a route to the bar, and that is what gets recorded.
set -euo pipefail
OUT=docs/results/search_ceiling_seed6505
COMMON="--targets 20,40 --episodes 40 --seed 6505 --dynamics constant_velocity --search-prior attention_exit"
python -m jaxclass.evaluate --policy attention_exit,search $COMMON --search samples=8 --search horizon=12 \
    --search perturb_space=raw --out $OUT/cheap_s8_h12
python -m jaxclass.evaluate --policy search $COMMON --search samples=16 --search horizon=24 \
    --search perturb_space=raw --out $OUT/s16_h24
python -m jaxclass.evaluate --policy search $COMMON --search samples=32 --search horizon=24 \
    --search perturb_space=raw --out $OUT/s32_h24
python -m jaxclass.evaluate --policy search $COMMON --search samples=32 --search horizon=48 \
    --search perturb_space=raw --out $OUT/s32_h48
# Added after the runs: the 32x48 call was run at 20 targets only (--targets 20), for time; by (b) it fails at 20
# (82.2 against cheap + 3 = 82.9) whatever its 40-target cell gives.
