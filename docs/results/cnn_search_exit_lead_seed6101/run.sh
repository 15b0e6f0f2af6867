#!/bin/bash
# Issue 24 (right labels at 40 targets), a lead for the next CNN fine-tune: do the raw-label expert iteration's
# coverage gains (docs/search.md, "Expert iteration with unbiased labels": +7.7 points over attention at 40 cv targets
# on the synthetic model) carry over when the CNN reads the crops? Its seed 0 (synthetic-trained, never met the CNN)
# beside the synthetic-trained `attention` (the start of every shipped `attention_cnn` stage) and `attention_cnn`
# (stage 5, 4M CNN steps), all under the CNN, mean pool, information power 6 (attention_cnn's operating point).
# Written 2026-12-18 14:40, before running. Set nobody has looked at: seed 6101, 40 episodes per cell, 20 and 40
# constant-velocity targets, content-keyed, first-order drone, right / wrong % at 75 s.
# Rule: the raw student is a better start for a CNN fine-tune (the next session's stage 1 from it, against stage 1
# from attention: 70.2 right at 40 on seed 9001) iff it labels at least 3 points more of 40 targets right than
# `attention` here with no more wrong labels (+0.5 points at most). Reported whatever the rule says.
cd /work/main && source /work/venv/bin/activate
P=attention,attention_cnn,docs/results/search_exit_raw_seed5707/trained
taskset -c ${1:-0} python -m jaxclass.evaluate --policy $P --observation-model cnn --env fusion_pool=mean \
  --env fusion_info_power=6 --targets 20,40 --episodes 40 --seed 6101 --dynamics constant_velocity \
  --out /work/runs/cx/eval > /work/runs/cx/eval.log 2>&1
