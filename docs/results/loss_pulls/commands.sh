#!/bin/bash
# 2026-12-23 22:10 UTC: scripts/loss_pulls.py at today's attention_exit seed 0 (the start of round 4 and of the
# distill_levers arms), the same kind of states as label_noise.py's (64 episodes x 6 snapshots, seed 0), one AMD EPYC
# core beside a training run (niced; 5.5 min). A diagnostic, no rule: which term of a round's loss moves the mean.
# (The script as first run here had the same arithmetic; the committed one only moved the jit and the minibatch check.)
python scripts/loss_pulls.py --targets 20,40 --episodes 64 --snapshots 6 --minibatch 64 --out exit_s0
