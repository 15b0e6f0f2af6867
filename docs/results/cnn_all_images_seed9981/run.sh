#!/bin/bash
# Issue 24 item 2, written before the new CNN's training ended (started 00:33, 2026-12-18).
# Question: does a detector trained on all 1,197 training images (the 200 of the calibration split included) label
# more targets right than the shipped one (997 images)? On clean 8x8 images an RBF SVM misreads 11 / 600 held-out
# images trained on the 997 and 7 / 600 trained on all 1,197: the training set, not the network, bounds the detector.
# New CNN: python scripts/train_digit_cnn.py --val-per-class 0 --out runs/cnnall/cnn_all_s0.npz (the shipped recipe,
# seed 0, no images kept out); its softmax temperature is the shipped sibling's (same recipe, seed 0, fit split,
# T = 1.11, fitted on the calibration split), transferred: scripts/calibrate_digit_cnn.py --temperature-from.
# Set: seed 9981 (never used), 120 episodes per cell, 5/10/20/40 targets, both dynamics, content-keyed; attention_cnn at
# its shipped operating point (fusion_info_power 6), attention and handcrafted beside it.
# Rule: the new CNN ships as the default weights iff, for attention_cnn on this set, (a) its wrong % at 75 s averaged
# over the 8 cells is below the shipped CNN's, (b) its right % at 75 s at 40 targets is not below the shipped CNN's
# under either dynamics, and no cell's right % falls by more than 1 point, and (c) the ECE of its readings on
# held-out crops is under 2%. Otherwise the shipped CNN stays and this is reported.
cd /work/main && source /work/venv/bin/activate
P=attention_cnn,attention,handcrafted
W=${1:-shipped}   # shipped | all
CORE=${2:-1}      # the core it runs on
DYN=${3:-"constant_velocity social_forces"}
ENV="--env fusion_info_power=6"
[ $W = all ] && ENV="$ENV --env cnn_weights=/work/runs/cnnall/cnn_all_s0.npz"
for D in $DYN; do
  taskset -c $CORE python -m jaxclass.evaluate --policy $P $ENV --targets 5,10,20,40 --episodes 120 \
    --seed 9981 --dynamics $D --out /work/runs/cnnall/eval-$W-$D > /work/runs/cnnall/eval-$W-$D.log 2>&1 &
  wait
done
