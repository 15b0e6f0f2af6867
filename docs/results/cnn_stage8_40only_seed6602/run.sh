#!/bin/bash
# Issue 24, written 2026-12-21 20:57, before stage 8's training starts.
# Stage 8: the shipped attention_cnn (stage 5) + 1,015,808 CNN-in-the-loop PPO steps on 40 targets only (stage 5's
# recipe, its environment at power 4, one change: --phases 1015808:40:40), constant velocity, seeds 640 / 641. Why:
# of the extra stages tried only stage 5 (a narrower count range, 20-40 instead of 5-40) bought anything at 40 targets
# (+1.4 to +2.9 points); more steps (stage 4), a longer value horizon (6) and the run-time power in training (7) bought
# nothing. The bar that is still missed is at 40 targets, so this stage trains there only.
#   python -m jaxclass.train --config CARD_CONFIG --net init_from=attention_cnn --net init_seed=S --seed 64S \
#     --num-seeds 1 --phases 1015808:40:40 --closing-episodes 0 --cpu-cores S --out /work/runs/s8/s8_sS
# (CARD_CONFIG: the "config" entry of jaxclass/pretrained/attention_cnn.json written to a file; it records num_seeds 2,
# the two seeds of the shipped run, so --num-seeds 1: one seed per process, as in stages 1-7. Added 21:12 after a
# first start trained two seeds per process; restarted, nothing measured.)
# Set: seed 6602 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed; every policy at
# the shipped default operating point in force when the evaluation runs (the card's fusion_info_power: 6, or what the
# seed-6601 rule of docs/results/cnn_operating_point_seed6601/run.sh makes it; the same for both policies).
# Rule (stage 7's): stage 8 ships as attention_cnn iff, on this set, its right % at 75 s (mean of its 2 seeds) is >=
# stage 5's at 40 targets under both dynamics and not below stage 5's by more than 1 point at 5, 10 and 20 under either
# dynamics, and its wrong % at 75 s is under 3 at every count under both dynamics. Otherwise stage 5 stays.
cd /work/main && source /work/venv/bin/activate
MODE=${1:-eval}
if [ "$MODE" = train ]; then
  mkdir -p /work/runs/s8
  python3 -c "import json; json.dump(json.load(open('jaxclass/pretrained/attention_cnn.json'))['config'], open('/work/runs/s8/card_config.json', 'w'), indent=1)"
  for S in 0 1; do
    python -m jaxclass.train --config /work/runs/s8/card_config.json --net init_from=attention_cnn --net init_seed=$S \
      --seed 64$S --num-seeds 1 --phases 1015808:40:40 --closing-episodes 0 --cpu-cores $S --out /work/runs/s8/s8_s$S \
      > /work/runs/s8/train-s$S.log 2>&1 &
  done
  wait
  exit
fi
# Beside them (added 21:15, before the evaluation; not part of the rule): the synthetic-trained `attention` at the same
# operating point, to check the bar that attention_cnn has the most right labels of every method at 10-40.
P=attention_cnn,/work/runs/s8/s8_s0,/work/runs/s8/s8_s1,attention
POWER=${POWER:-9}  # the default after the seed-6601 rule
for D in constant_velocity social_forces; do
  C=$([ $D = constant_velocity ] && echo 0 || echo 1)
  taskset -c $C python -m jaxclass.evaluate --policy $P --env fusion_info_power=$POWER --targets 5,10,20,40 \
    --episodes 120 --seed 6602 --dynamics $D --out /work/runs/s8/eval-$D > /work/runs/s8/eval-$D.log 2>&1 &
done
wait
