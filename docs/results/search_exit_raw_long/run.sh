#!/bin/bash
# Issue 28 item 2, a longer budget for the raw-label expert iteration (docs/search.md, "Expert iteration with unbiased
# labels"; its seed 0 is /work/runs/sr/s0 = docs/results/search_exit_raw_seed5707/trained). Does more of the same
# buy more? From that student's own parameters, 98,304 more DAgger steps (24 updates of 4,096) with the search rebuilt
# around the student (same settings, perturb_space=raw), --seed 912, one seed on core 0 while seed 1 of the first run
# finishes on core 1:
#   python -m jaxclass.train --preset distill --network attention --net init_from=/work/runs/sr/s0 --net init_seed=0 \
#     --teacher search --teacher-prior student --teacher-setting samples=8 --teacher-setting horizon=12 \
#     --teacher-setting perturb_space=raw --distill-steps 98304 --distill-learning-rate 1e-4 --phases 4096:20:40 \
#     --learning-rate 1e-5 --seed 912 --closing-episodes 0 --out /work/runs/sl/s0
# Written 2026-12-18 14:30, before the run.
# Held-out set nobody has looked at: seed 5909, 40 episodes per cell, 5/10/20/40 targets, both dynamics,
# content-keyed, first-order drone, synthetic model, % classified at 75 s; one target: seed 5910, 400 episodes.
# Beside it on the same episodes: attention, attention_ft40, the raw student it starts from (sr/s0) and, once
# trained, the first run's seed 1 (sr/s1).
# Rule (a lead worth a second seed): the continued student is at least sr/s0 + 2 points at 20 AND at 40
# constant-velocity targets. Reported whatever the rule says: every cell, both dynamics, and one target.
# Ship rule for the first run's two seeds (sr/s0, sr/s1; written 2026-12-18 14:55, before seed 1 finished or was
# evaluated anywhere). Decided on this set, where neither seed has been looked at (seed 5707 had seed 0's figures
# before seed 1 existed; its two-seed mean is reported, not decisive). Mean of the 2 seeds, % classified at 75 s:
# ship as `attention_exit` (beside `attention` and `attention_ft40`, the way ft40 shipped) iff (a) >= attention_ft40
# + 2 points at 20 AND 40 cv targets, (b) not below attention_ft40 at 20 and 40 sf, (c) within 1.5 points of
# `attention` at 5 and 10 under both dynamics, (d) each seed >= 99.5% of the 400 one-target episodes under both.
cd /work/main && source /work/venv/bin/activate
MODE=${1:-eval}
if [ "$MODE" = train ]; then
  mkdir -p /work/runs/sl
  taskset -c 0 python -m jaxclass.train --preset distill --network attention --net init_from=/work/runs/sr/s0 \
    --net init_seed=0 --teacher search --teacher-prior student --teacher-setting samples=8 \
    --teacher-setting horizon=12 --teacher-setting perturb_space=raw --distill-steps 98304 \
    --distill-learning-rate 1e-4 --phases 4096:20:40 --learning-rate 1e-5 --seed 912 --closing-episodes 0 \
    --out /work/runs/sl/s0 > /work/runs/sl/train-s0.log 2>&1
  exit
fi
OUT=/work/runs/sl/eval
# How it was run: the four policies that existed first (`bash run.sh evalA DYN CORE`), then the continued student
# alone (`bash run.sh evalB DYN CORE`; in the results "s0" / "s1" are the first run's seeds, "exit_long" the
# continued student), merged per dynamics (`evaluate --merge`; content-keyed episodes, so the same
# as one run of all five).
if [ "$MODE" = evalA ]; then P=attention,attention_ft40,/work/runs/sr/s0,/work/runs/sr/s1; SUF=A
elif [ "$MODE" = evalB ]; then P=/work/runs/sl/exit_long; SUF=B  # a link to sl/s0: a name apart from sr/s0
else P=attention,attention_ft40,/work/runs/sr/s0,/work/runs/sr/s1,/work/runs/sl/s0; SUF=; fi
D=${2:-constant_velocity}
C=${3:-0}
taskset -c $C python -m jaxclass.evaluate --policy $P --targets 5,10,20,40 --episodes 40 --seed 5909 \
  --dynamics $D --out $OUT$SUF-$D > $OUT$SUF-$D.log 2>&1
taskset -c $C python -m jaxclass.evaluate --policy $P --targets 1 --episodes 400 --seed 5910 \
  --dynamics $D --out $OUT$SUF-one-$D > $OUT$SUF-one-$D.log 2>&1
# (The link did not give the continued student its own name: evaluate names a folder by its resolved path, so
# evalB's method came out "s0" like sr/s0; rename.py renamed it "exit_long" in evalB's results.json, then the
# merges below were run by hand once evalA had finished.)
if [ "$MODE" = evalB ]; then
  for S in "" one-; do
    python -m jaxclass.evaluate --merge $OUT"A"-$S$D,$OUT"B"-$S$D --out $OUT-$S$D
  done
fi
