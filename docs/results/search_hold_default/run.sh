#!/bin/bash
# Issue 28, written 2026-12-24 04:25 UTC, before any run below and before set 6835 exists anywhere.
# Why: hold_probe/ found the cheap search (8 x 12, raw) +1.9 / +3.2 points better at 20 / 40 cv with held
# perturbations (one per sequence, held for perturb_steps) than with white ones (one per step), at the same cost. The
# search is the upper reference; its default is 16 x 24 with white perturbations. Does hold lift the default
# search too?
# Two arms, the default search (samples 16, horizon 24) around attention_exit (its two seeds, each searched around, as
# search_ceiling_6819/), perturb_space=raw as there, perturb_shape white vs hold; fresh set 6835, 60 episodes per cell,
# 20 / 40 constant-velocity targets, % classified at 75 s; one AMD EPYC core per arm.
# RULE: `Search.perturb_shape` defaults to "hold" iff hold - white >= +1.0 at 20 AND 40 targets here (the cheap search
# already passed it on set 6830); else the default stays "white" and this is reported as measured.
cd /work/main && source /work/venv/bin/activate
RUN=/work/runs/search_hold_default
mkdir -p $RUN
SHAPE=$1; C=${2:-0}
taskset -c $C python -m jaxclass.evaluate --policy search --search-prior attention_exit --search perturb_space=raw \
  --search perturb_shape=$SHAPE --targets 20,40 --episodes 60 --seed 6835 --dynamics constant_velocity \
  --out $RUN/search_$SHAPE > $RUN/search_$SHAPE.log 2>&1
# Added 04:25 UTC: the hold arm's first start (04:26) came too early (a waiting script's pattern was wrong) and ran
# beside label_noise.py on core 0; it was stopped within a minute, before any figure existed, and queued again unchanged.
# Added 04:30 UTC, before either arm has a figure: what the RULE's "default" means, made exact. Every config
# written so far (train's teacher_settings, evaluate's --search) names only the fields it changes, so a new Search
# default would silently change what an old run's teacher was on --resume. If the rule passes, the new default is
# therefore the evaluation reference's (`evaluate --policy search`, `benchmarks/search_cost.py`), and the DAgger
# teacher's default stays "white" (train records perturb_shape explicitly from then on); if it fails nothing changes.
