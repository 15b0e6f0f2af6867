#!/usr/bin/env bash
# Issue 28, written 2026-12-23 17:55 UTC, before any of these runs and before round 4 (docs/results/round4/) is
# evaluated. Seed 6819 never used before; 60 episodes per cell, constant velocity, 20 and 40 targets, content-keyed
# episodes (every call below flies the same episodes).
#
# Why: the search bar ("search classifies at least 5 points more than the shipped policy at 20 and 40 cv") was
# measured around an older attention_exit (set 6505: 79.9 / 54.5 against 73.9 / 47.0). The shipped student has
# since gained about 4.5 / 5 points by three gain-weighted rounds; how much its own teacher still finds around it
# says (1) whether the search bar still holds against today's policy and (2) whether another cheap-teacher round
# has anything left to distil (a round kept about a third of the teacher's gap so far).
# `attention_exit` below is whatever is shipped when this runs (round 4's weights if round 4's ship rule passes).
#
# Rules (decided here, before the runs), all on the mean over attention_exit's two seeds:
#  (1) search bar: search (default setting 16 x 24, perturb_space raw) >= attention_exit + 5 at 20 AND 40 cv.
#  (2) another cheap round (samples 8, horizon 12) is worth its 85 min per core iff cheap search >= attention_exit
#      + 3 at 20 cv (a third of it is the rule's +1).
#  (3) a round with a larger teacher (32 x 24, 8x the cost per label) is a lead iff its search >= cheap + 2 at 20
#      AND 40 cv.
set -euo pipefail
cd /work/main && source /work/venv/bin/activate
OUT=/work/runs/search_ceiling_6819
mkdir -p $OUT
COMMON="--targets 20,40 --episodes 60 --seed 6819 --dynamics constant_velocity --search-prior attention_exit"
part0() {
  taskset -c 0 python -m jaxclass.evaluate --policy attention_exit,search $COMMON --search samples=8 \
    --search horizon=12 --search perturb_space=raw --out $OUT/cheap_s8_h12 > $OUT/cheap_s8_h12.log 2>&1
  taskset -c 0 python -m jaxclass.evaluate --policy search $COMMON --search samples=16 --search horizon=24 \
    --search perturb_space=raw --out $OUT/s16_h24 > $OUT/s16_h24.log 2>&1
}
part1() {
  taskset -c 1 python -m jaxclass.evaluate --policy search $COMMON --search samples=32 --search horizon=24 \
    --search perturb_space=raw --out $OUT/s32_h24 > $OUT/s32_h24.log 2>&1
}
part0 & part1 & wait
# Added 2026-12-23 18:57 UTC, after the start and before any result existed (only progress bars seen): the cheap
# search took 5 min for its 20-target cell alone, so the 32 x 24 search (8x) would need about 1.5 h for both cells,
# past this session. It was stopped and runs its 20-target cell only:
#   taskset -c 1 python -m jaxclass.evaluate --policy search $COMMON --targets 20 --search samples=32 ...
# (the later --targets overrides COMMON's). Rule (3) is then judged at 20 targets only: failing there decides it;
# passing there leaves it open.
