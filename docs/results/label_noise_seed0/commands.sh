#!/bin/bash
# Issue 28, 2026-12-22: the label-noise diagnostic of docs/search.md ("How much of a DAgger label is signal"), as run
# (a diagnostic with no decision rule; one AMD EPYC core each, beside other runs). tables.txt is
# `python scripts/label_noise.py --out FOLDER --reanalyse` of each folder.
A="--targets 20,40 --episodes 64 --snapshots 6 --every 40 --repeats 8 --seed 0"
python scripts/label_noise.py --policy attention_exit --student docs/results/exit_gain_round2/trained_round2 $A \
  --out exit_to_round2
python scripts/label_noise.py --policy docs/results/exit_gain_round2/trained_round2 \
  --student docs/results/exit_gain_round3/round3_s0 $A --out round2_to_round3
python scripts/label_noise.py --policy docs/results/exit_gain_round3_140/r3_140_s0 $A --out r3_140_s0
B="--targets 20 --episodes 32 --snapshots 6 --every 40 --repeats 8 --seed 0"
python scripts/label_noise.py --policy attention_exit $B --out attention_exit_8x12_32ep
python scripts/label_noise.py --policy attention_exit $B --samples 32 --horizon 24 --out attention_exit_32x24
# the paired round-1 students of docs/results/exit_gain_weight_seed6801/ (same start, same training seed 980)
R=docs/results/exit_gain_weight_seed6801
python scripts/label_noise.py --policy $R/start_s0 --student $R/trained_uniform_s0 $A --out start_to_uniform
python scripts/label_noise.py --policy $R/start_s0 --student $R/trained_gain_s0 $A --out start_to_gain
# and, from the repository root: clip_check.py, shift_correlation.py (their outputs in the .txt beside them)
# the twins again on 4x the states (a fresh draw, seed 1; 20 targets)
C="--targets 20 --episodes 256 --snapshots 6 --every 40 --repeats 8 --seed 1"
python scripts/label_noise.py --policy $R/start_s0 --student $R/trained_uniform_s0 $C --out start_to_uniform_256ep
python scripts/label_noise.py --policy $R/start_s0 --student $R/trained_gain_s0 $C --out start_to_gain_256ep
# round 2 under social-force targets
python scripts/label_noise.py --policy attention_exit --student docs/results/exit_gain_round2/trained_round2 \
  --dynamics social_forces $A --out exit_to_round2_sf
