"""The groups of `EnvParams`: frozen settings, one concern each, with the paper's defaults.

`EnvParams` holds one of each (`params.camera.focal_px`); every field is also read and set by its flat
name (`params.focal_px`, `EnvParams(focal_px=500)`, `--env focal_px=500`), as before the groups
(`FLAT_NAMES`). Each group checks its own fields when it is built, and each error names the field as
users set it, `EnvParams.<field>`; the checks across groups (a bound set by another group's field,
the observation model's own) are `EnvParams`'s.
"""

from __future__ import annotations

import dataclasses
import math

from jaxclass.features import FEATURE_SETS
from jaxclass.mpc.params import MPCParams, QuadrotorParams
from jaxclass.sim.goal_walkers import GoalWalkerParams
from jaxclass.sim.social_forces import SocialForceParams
from jaxclass.validate import check_choice, check_float, check_int, check_type

DRONE_MODELS = ("first_order", "quadrotor")
DYNAMICS = ("constant_velocity", "social_forces", "goal_walkers")
FUSIONS = ("conflation", "novel_view")  # jaxclass.sim.fusion
FUSION_POOLS = ("product", "mean", "best")  # jaxclass.sim.fusion.pool
OWNER = "EnvParams"  # the class every group's error names: the field as users set it


def _positive(group, *names) -> None:
    for name in names:
        check_float(group, name, 0.0, math.inf, open_lo=True, owner=OWNER)


def _non_negative(group, *names) -> None:
    for name in names:
        check_float(group, name, 0.0, math.inf, owner=OWNER)


@dataclasses.dataclass(frozen=True)
class EpisodeParams:
    """Targets per episode, classes, time and the classification threshold (paper §V-B); belief randomisation on reset (§V-C)."""

    max_targets: int = 12  # padding size of every per-target array
    min_targets: int = 1  # target count per episode ~ U{min_targets..max_targets}
    num_classes: int = 2  # paper §V-B: red / blue
    dt: float = 0.25  # s, tau_h (paper §V-B)
    max_steps: int = 400  # 100 s at dt = 0.25 s (paper §V-B)
    b_max: float = 0.95  # classification threshold on max(belief) (paper §V-B)
    randomize_beliefs: bool = False  # random initial beliefs below b_max (for training)

    def __post_init__(self) -> None:
        check_int(self, "max_targets", 1, 1000, owner=OWNER)
        check_int(self, "min_targets", 1, self.max_targets, hi_name="max_targets", owner=OWNER)
        check_int(self, "num_classes", 2, 10_000, owner=OWNER)
        check_int(self, "max_steps", 1, 10**9, owner=OWNER)
        _positive(self, "dt")
        check_float(self, "b_max", 1.0 / self.num_classes, 1.0, open_lo=True, open_hi=True, lo_text="1/num_classes",
                    owner=OWNER)
        check_type(self, "randomize_beliefs", bool, "a bool", owner=OWNER)


@dataclasses.dataclass(frozen=True)
class RewardParams:
    """Weights of the reward terms, paper eq. (5) and §V-B."""

    w_J: float = 100.0  # all targets classified
    w_l: float = 5.0  # per newly classified target
    w_H: float = 1.0  # per unit of normalised-entropy decrease
    w_t: float = 0.3  # time penalty per step
    w_a: float = 0.01  # per m + rad of commanded displacement

    def __post_init__(self) -> None:
        _non_negative(self, "w_J", "w_l", "w_H", "w_t", "w_a")


@dataclasses.dataclass(frozen=True)
class WorldParams:
    """The arena and its targets: sizes, speeds, static share, collisions, target dynamics."""

    arena_size: float = 50.0  # m, square arena [0, L] x [0, L] with walls
    target_radius: float = 0.6  # m
    target_height: float = 1.8  # m
    target_speed_mean: float = 1.0  # m/s, per-axis speed is drawn around this ...
    target_speed_std: float = 0.3  # m/s
    target_speed_max: float = 1.5  # m/s, ... and clipped here (paper §V-B)
    static_fraction: float = 0.2  # probability that a target is static (paper §V-C)
    physics_substeps: int = 2  # collision substeps per dt (no tunnelling, see docs/api.md)
    separation_iters: int = 1  # Jacobi passes that push overlapping targets apart
    dynamics: str = "constant_velocity"  # or "social_forces" / "goal_walkers": walkers to random goals (docs/dynamics.md)
    goal_radius: float = 0.5  # m, a walker within this distance of its goal gets a new one (both walker models)
    social: SocialForceParams = SocialForceParams()
    walkers: GoalWalkerParams = GoalWalkerParams()

    def __post_init__(self) -> None:
        _positive(self, "arena_size", "target_radius", "target_height", "target_speed_max", "goal_radius")
        _non_negative(self, "target_speed_mean", "target_speed_std")
        check_float(self, "static_fraction", 0.0, 1.0, owner=OWNER)
        check_int(self, "physics_substeps", 1, 64, owner=OWNER)
        check_int(self, "separation_iters", 0, 64, owner=OWNER)
        check_choice(self, "dynamics", DYNAMICS, owner=OWNER)
        check_type(self, "social", SocialForceParams, "a SocialForceParams", owner=OWNER)
        check_type(self, "walkers", GoalWalkerParams, "a GoalWalkerParams", owner=OWNER)


@dataclasses.dataclass(frozen=True)
class DroneParams:
    """The drone: speed and turn limits, camera height and pitch, its model (first-order or the quadrotor flown by the MPC)."""

    v_max: float = 2.0  # m/s per horizontal axis (paper §V-B)
    yaw_rate_max: float = math.radians(60.0)  # rad/s (paper §V-B)
    drone_altitude: float = 4.0  # m, camera height above the ground
    camera_pitch: float = math.radians(35.0)  # rad, downward tilt of the optical axis
    drone_model: str = "first_order"  # or "quadrotor": the MPC flies the quadrotor model (paper §IV-C)
    quad: QuadrotorParams = QuadrotorParams()  # quadrotor model (drone_model="quadrotor")
    mpc: MPCParams = MPCParams()  # its MPC; dt / quad.tau_l control steps per policy step

    def __post_init__(self) -> None:
        _positive(self, "v_max", "yaw_rate_max", "drone_altitude")
        check_float(self, "camera_pitch", 0.0, math.pi / 2, open_hi=True, owner=OWNER)
        check_choice(self, "drone_model", DRONE_MODELS, owner=OWNER)
        if not isinstance(self.quad, QuadrotorParams) or not isinstance(self.mpc, MPCParams):
            raise ValueError("EnvParams.quad and EnvParams.mpc must be QuadrotorParams and MPCParams")


@dataclasses.dataclass(frozen=True)
class CameraParams:
    """The pinhole camera (paper §V-A)."""

    focal_px: float = 400.0  # px
    image_width: int = 640  # px
    image_height: int = 480  # px
    near_m: float = 0.1  # m, points closer to the image plane are not projected

    def __post_init__(self) -> None:
        _positive(self, "focal_px", "near_m")
        check_int(self, "image_width", 1, 100_000, owner=OWNER)
        check_int(self, "image_height", 1, 100_000, owner=OWNER)


@dataclasses.dataclass(frozen=True)
class ClassifierParams:
    """The black-box classifier model driven by the projected trapezoid (paper §V-A), a pose library, or
    another registered observation model."""

    min_area_px: float = 2000.0  # px^2, smaller trapezoids are not detected (paper §VII-A: B_a)
    area_ref_px: float = 40000.0  # px^2, area at which evidence saturates (~3 m frontal)
    skew_gain: float = 1.0  # exp(-skew_gain * skew) on the evidence
    p_max: float = 0.8  # true-class probability of a perfect view
    outside_penalty: float = 0.1  # evidence factor when the trapezoid leaves the image
    error_rate: float = 0.05  # probability that a detection points to a wrong class
    pose_library: str = ""  # path of a pose-library .npz: if set, readings come from it (paper §VII-A)
    # "synthetic": the trapezoid model above; "cnn": a CNN reads each target's digit from the
    # camera's rendered crop (jaxclass.perception, docs/perception.md; classes = digits 0..C-1)
    observation_model: str = "synthetic"

    def __post_init__(self) -> None:  # p_max's bound and the observation model: EnvParams (across groups)
        _positive(self, "area_ref_px")
        _non_negative(self, "min_area_px", "skew_gain")
        check_float(self, "outside_penalty", 0.0, 1.0, owner=OWNER)
        check_float(self, "error_rate", 0.0, 1.0, owner=OWNER)
        check_type(self, "pose_library", str, "a path string ('' for the synthetic model)", owner=OWNER)


@dataclasses.dataclass(frozen=True)
class PerceptionParams:
    """The CNN observation model: crops, camera blur and noise, weights, calibration and its reading rule (docs/perception.md)."""

    crop_px: int = 16  # px, side of the crop the CNN reads
    camera_blur_px: float = 1.5  # px, Gaussian blur of the camera at its own resolution
    sensor_noise: float = 0.5  # std of the sensor noise per image pixel (ink contrast = 1)
    cnn_weights: str = ""  # path of the CNN's weights (.npz); "" = the shipped ones
    cnn_max_reads: int = 8  # targets read per step, the nearest detectable ones (a cap on the CNN's work)
    # the CNN's softmax temperature: its weights' fitted calibration (CNNConfig.temperature, fitted on
    # a validation split; docs/perception.md) unless cnn_calibrated=False (the raw scores, as the
    # paper reads its detector), times cnn_temperature (an extra hand-set factor, 1 = none)
    cnn_calibrated: bool = True
    # what a CNN reading puts on each digit: "top" (the paper's rule: the top score on its digit, the
    # rest spread evenly) or "softmax" (the CNN's own scores over the digits; jaxclass.perception.reading)
    cnn_reading: str = "top"
    cnn_temperature: float = 1.0

    def __post_init__(self) -> None:
        check_int(self, "crop_px", 4, 128, owner=OWNER)
        check_int(self, "cnn_max_reads", 1, 1000, owner=OWNER)
        check_float(self, "cnn_temperature", 0.0, 1000.0, open_lo=True, owner=OWNER)
        check_float(self, "camera_blur_px", 0.0, 100.0, owner=OWNER)
        check_float(self, "sensor_noise", 0.0, 100.0, owner=OWNER)
        check_type(self, "cnn_weights", str, "a path string ('' for the shipped weights)", owner=OWNER)
        check_type(self, "cnn_calibrated", bool, "a bool", owner=OWNER)
        check_choice(self, "cnn_reading", ("top", "softmax"), owner=OWNER)


@dataclasses.dataclass(frozen=True)
class BeliefParams:
    """How readings are fused into beliefs (jaxclass.sim.fusion): conflation (paper eq. 2) and its variants."""

    # "conflation": every reading counts fully (paper eq. 2); "novel_view": a reading counts by how
    # far the view of its target moved since that target's last fused reading (weighted conflation)
    fusion: str = "conflation"
    fusion_angle: float = math.radians(30.0)  # rad of bearing around a target that make one new view
    fusion_log_distance: float = math.log(2.0)  # change of log distance that makes one new view
    # how the weighted readings of a target combine: "product" (conflation, paper eq. 2: evidence adds
    # up), "mean" (information-weighted geometric mean: never more certain than the readings on
    # average) or "best" (the most informative reading); the two last for detectors whose errors repeat
    fusion_pool: str = "product"
    fusion_info_power: float = 1.0  # "mean" / "best": a reading weighs w * I ** power, I its information
    # distinct views (summed novelty, jaxclass.sim.fusion.view_novelty) a target needs before its
    # belief may classify it; 1 = the paper's rule (its first reading may)
    min_views: float = 1.0

    def __post_init__(self) -> None:
        check_choice(self, "fusion", FUSIONS, owner=OWNER)
        check_choice(self, "fusion_pool", FUSION_POOLS, owner=OWNER)
        check_float(self, "min_views", 0.0, 100.0, owner=OWNER)
        check_float(self, "fusion_info_power", 0.0, 100.0, owner=OWNER)
        check_float(self, "fusion_angle", 0.0, 2 * math.pi, open_lo=True, owner=OWNER)
        check_float(self, "fusion_log_distance", 0.0, 100.0, open_lo=True, owner=OWNER)


@dataclasses.dataclass(frozen=True)
class TeamParams:
    """A team of drones sharing one belief per target (jaxclass.sim.team)."""

    num_drones: int = 1  # drones sharing one team belief per target; 1 = the paper's single drone
    drone_separation: float = 2.0  # m, least horizontal distance kept between two drones

    def __post_init__(self) -> None:
        check_int(self, "num_drones", 1, 64, owner=OWNER)
        check_float(self, "drone_separation", 0.0, 100.0, owner=OWNER)


@dataclasses.dataclass(frozen=True)
class ObservationParams:
    """How a target's row of the observation is scaled and which columns it has (jaxclass.features)."""

    obs_pos_scale: float = 10.0  # m, relative positions are divided by this
    obs_vel_scale: float = 2.0  # m/s, relative velocities are divided by this
    # which columns a target's row has (jaxclass.features): "paper" (the paper's 9, body frame) or
    # "arena" (those and 6 more: the target's and the drone's place in the arena, the drone's yaw)
    features: str = "paper"

    def __post_init__(self) -> None:
        _positive(self, "obs_pos_scale", "obs_vel_scale")
        check_choice(self, "features", tuple(FEATURE_SETS), owner=OWNER)


# group name -> its class, in the order EnvParams holds them
GROUPS = {
    "episode": EpisodeParams,
    "reward": RewardParams,
    "world": WorldParams,
    "drone": DroneParams,
    "camera": CameraParams,
    "classifier": ClassifierParams,
    "perception": PerceptionParams,
    "belief": BeliefParams,
    "team": TeamParams,
    "observation": ObservationParams,
}
# every flat field name -> the group that holds it
FLAT_NAMES = {f.name: group for group, cls in GROUPS.items() for f in dataclasses.fields(cls)}
