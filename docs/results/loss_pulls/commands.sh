#!/bin/bash
# 2026-12-23 22:10 UTC: scripts/loss_pulls.py at today's attention_exit seed 0 (the start of round 4 and of the
# distill_levers arms), the same kind of states as label_noise.py's (64 episodes x 6 snapshots, seed 0), one AMD EPYC
# core beside a training run (niced; 5.5 min). A diagnostic, no rule: which term of a round's loss moves the mean.
# (Run with the script before its last tidy: the committed one has the same arithmetic, but jits the mean once per
# batch, takes the three term gradients in one jit and checks the minibatch count first; not re-run with it, for lack of
# a free core. tests/test_loss_pulls.py checks the pull against reverse mode and the terms against the loss.)
python scripts/loss_pulls.py --targets 20,40 --episodes 64 --snapshots 6 --minibatch 64 --out exit_s0
