"""The layout of one target's observation features: named columns shared by the simulator
(`jaxclass.sim.observation` writes them) and the networks that read particular columns (the
single-target and LSTM policies pick targets by distance and classified flag). A constants-only
module below both layers, so neither imports the other. Body frame: x forward, y left.
"""

REL_POS = slice(0, 2)  # (target - drone) position / EnvParams.obs_pos_scale
REL_VEL = slice(2, 4)  # (target - drone) velocity / EnvParams.obs_vel_scale
FACING = slice(4, 6)  # (cos, sin) of target heading - drone yaw
BELIEF_ENTROPY = 6  # normalised entropy of the belief, [0, 1]
MEASUREMENT_ENTROPY = 7  # normalised entropy of the current measurement, 1 if unseen
CLASSIFIED = 8  # classified flag, 0 or 1
NUM_FEATURES = 9  # EnvParams.obs_dim with EnvParams.features = "paper"

# EnvParams.features = "arena" appends where things are in the arena (world frame, the arena's
# centre at 0, its walls at -1 and 1), which the body-frame columns above leave out: the policy
# then knows a target's rebound coming and a wall behind it (issue 28).
TARGET_ARENA = slice(9, 11)  # target position (x, y) / (arena_size / 2) - 1, in [-1, 1]
DRONE_ARENA = slice(11, 13)  # drone position (x, y) / (arena_size / 2) - 1, the same on every row
DRONE_YAW = slice(13, 15)  # (cos, sin) of the drone's yaw: how the body frame lies in the arena
NUM_ARENA_FEATURES = 15
FEATURE_SETS = {"paper": NUM_FEATURES, "arena": NUM_ARENA_FEATURES}  # EnvParams.features -> obs_dim

# a team of drones (jaxclass.sim.team writes them, the team network reads them): one teammate in a drone's
# body frame, relative position / obs_pos_scale (2), relative velocity / obs_vel_scale (2), (cos, sin) of
# the yaw difference (2)
MATE_DIM = 6
