#!/usr/bin/env bash
# Issue 24: the search with the CNN in the loop, around the shipped attention_cnn (its environment: CNN, mean pool,
# power 6), as a reference for the untried lever (a search-labelled DAgger with the CNN in the loop). Written
# 2026-12-21 19:37 before the run; a one-episode probe on seed 6506 had been seen (87.5% of 40 right, 1.25% wrong)
# and showed the cost (about 90 s for one episode per seed on this 2-core AMD EPYC, compile included).
# Seed 6507 (new), 16 episodes (time), 40 constant-velocity targets. No ship decision: a measurement of whether the
# teacher such a DAgger would have is above the bar (80% of 40 right, under 3% wrong) and by how much.
set -euo pipefail
python -m jaxclass.evaluate --policy attention_cnn,search --search-prior attention_cnn --targets 40 --episodes 16 \
    --seed 6507 --dynamics constant_velocity --search samples=8 --search horizon=12 --search perturb_space=raw \
    --out docs/results/cnn_search_ceiling_seed6507
