#!/bin/bash
# Issue 28, written 2026-12-24 01:43 UTC, before scripts/ensemble_probe.py exists and before its evaluation set
# exists anywhere.
# Why: every one-factor change of the distillation since round 4 is within noise (distill_levers, distill_lr3e4,
# distill_value: -0.9 to +1.2 at 20 / 40 cv against the paired control), and weight averaging was ruled out. Not
# tried: averaging the seeds' ACTIONS. The two training seeds of attention_exit are two students of the same teacher
# whose labels are ~95% noise (label_noise.py); if each seed's mean carries its own share of that noise, the mean of
# the seeds' actions keeps the shared signal and halves the rest, at no training cost (two network passes per step).
# Probe: E2 = the mean of attention_exit's two seeds' deterministic actions (each clip(mean, -1, 1)), flown as one
# policy; E4 = the same over four students (attention_exit s0, s1 and round 4 + stage r4_140_s0, r4_140_s1). Each is
# evaluated beside its members, every member on the same episodes (evaluate's figures for a stacked policy are the
# mean over its seeds).
# Fresh set: seed 6829, 120 episodes per cell, 20 / 40 targets, constant velocity and social forces.
# LEAD rule: E2 is a lead iff E2 - attention_exit (the seeds' mean) >= +1.0 at 20 AND 40 cv. E4 - the mean of its
# four members beside, no rule; sf beside, no rule. A lead gets the full protocol next (5-40 targets, lone targets,
# both dynamics, a further fresh set) before an ensemble is considered as a shipped policy.
# Ran 2026-12-24 01:48-01:57 UTC on core 0 (AMD EPYC) beside a training on core 1: results.json, probe.log; verdict
# in rules_output.txt.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/ensemble_probe
mkdir -p $RUN
taskset -c ${1:-0} python scripts/ensemble_probe.py --episodes 120 --seed 6829 --targets 20,40 \
  --dynamics constant_velocity,social_forces --out $RUN > $RUN/probe.log 2>&1
