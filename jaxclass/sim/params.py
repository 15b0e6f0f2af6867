"""Static settings of the simulator: one frozen, hashable dataclass with the paper's defaults.

`EnvParams` is passed to `reset`/`step` as a static argument, so every distinct value compiles
once. Numbers quoted from the paper (§V-A, §V-B, §V-C) are marked; the others are choices that
the paper leaves open, explained in `docs/observation_model.md` and `docs/api.md`.
"""

from __future__ import annotations

import dataclasses
import math

import jax

from jaxclass.mpc.params import MPCParams, QuadrotorParams
from jaxclass import settings
from jaxclass.features import FEATURE_SETS
from jaxclass.validate import check_choice, check_float, check_int
from jaxclass.sim import observation_model
from jaxclass.sim.goal_walkers import GoalWalkerParams
from jaxclass.sim.social_forces import SocialForceParams

DRONE_MODELS = ("first_order", "quadrotor")
DYNAMICS = ("constant_velocity", "social_forces", "goal_walkers")
FUSIONS = ("conflation", "novel_view")  # jaxclass.sim.fusion
FUSION_POOLS = ("product", "mean", "best")  # jaxclass.sim.fusion.pool


@dataclasses.dataclass(frozen=True)
class EnvParams:
    """Settings of one simulated perception environment (units: m, s, rad, px)."""

    # --- episode -------------------------------------------------------------------------------
    max_targets: int = 12  # padding size of every per-target array
    min_targets: int = 1  # target count per episode ~ U{min_targets..max_targets}
    num_classes: int = 2  # paper §V-B: red / blue
    dt: float = 0.25  # s, tau_h (paper §V-B)
    max_steps: int = 400  # 100 s at dt = 0.25 s (paper §V-B)
    b_max: float = 0.95  # classification threshold on max(belief) (paper §V-B)

    # --- reward weights, paper eq. (5) and §V-B ------------------------------------------------
    w_J: float = 100.0  # all targets classified
    w_l: float = 5.0  # per newly classified target
    w_H: float = 1.0  # per unit of normalised-entropy decrease
    w_t: float = 0.3  # time penalty per step
    w_a: float = 0.01  # per m + rad of commanded displacement

    # --- world ---------------------------------------------------------------------------------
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

    # --- drone ---------------------------------------------------------------------------------
    v_max: float = 2.0  # m/s per horizontal axis (paper §V-B)
    yaw_rate_max: float = math.radians(60.0)  # rad/s (paper §V-B)
    drone_altitude: float = 4.0  # m, camera height above the ground
    camera_pitch: float = math.radians(35.0)  # rad, downward tilt of the optical axis

    drone_model: str = "first_order"  # or "quadrotor": the MPC flies the quadrotor model (paper §IV-C)
    quad: QuadrotorParams = QuadrotorParams()  # quadrotor model (drone_model="quadrotor")
    mpc: MPCParams = MPCParams()  # its MPC; dt / quad.tau_l control steps per policy step

    # --- camera and black-box classifier model (paper §V-A) -----------------------------------
    focal_px: float = 400.0  # px
    image_width: int = 640  # px
    image_height: int = 480  # px
    near_m: float = 0.1  # m, points closer to the image plane are not projected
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

    # --- belief fusion (jaxclass.sim.fusion) ---------------------------------------------------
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

    # --- a team of drones (jaxclass.sim.team; issue 25) -----------------------------------------
    num_drones: int = 1  # drones sharing one team belief per target; 1 = the paper's single drone
    drone_separation: float = 2.0  # m, least horizontal distance kept between two drones

    # --- domain randomisation on reset (paper §V-C) -------------------------------------------
    randomize_beliefs: bool = False  # random initial beliefs below b_max (for training)

    # --- observation scaling -------------------------------------------------------------------
    obs_pos_scale: float = 10.0  # m, relative positions are divided by this
    obs_vel_scale: float = 2.0  # m/s, relative velocities are divided by this
    # which columns a target's row has (jaxclass.features): "paper" (the paper's 9, body frame) or
    # "arena" (those and 6 more: the target's and the drone's place in the arena, the drone's yaw)
    features: str = "paper"

    def __post_init__(self) -> None:
        check_int(self, "max_targets", 1, 1000)
        check_int(self, "min_targets", 1, self.max_targets, hi_name="max_targets")
        check_int(self, "num_classes", 2, 10_000)
        check_int(self, "max_steps", 1, 10**9)
        check_int(self, "physics_substeps", 1, 64)
        check_int(self, "separation_iters", 0, 64)
        check_int(self, "num_drones", 1, 64)
        check_int(self, "image_width", 1, 100_000)
        check_int(self, "image_height", 1, 100_000)
        for name in (
            "dt",
            "arena_size",
            "target_radius",
            "target_height",
            "v_max",
            "yaw_rate_max",
            "drone_altitude",
            "focal_px",
            "near_m",
            "area_ref_px",
            "target_speed_max",
            "goal_radius",
            "obs_pos_scale",
            "obs_vel_scale",
        ):
            check_float(self, name, 0.0, math.inf, open_lo=True)
        for name in ("w_J", "w_l", "w_H", "w_t", "w_a", "target_speed_mean", "target_speed_std",
                     "min_area_px", "skew_gain"):
            check_float(self, name, 0.0, math.inf)
        check_float(self, "b_max", 1.0 / self.num_classes, 1.0, open_lo=True, open_hi=True,
                     lo_text="1/num_classes")
        check_float(self, "p_max", 1.0 / self.num_classes, 1.0, open_lo=True, open_hi=True,
                     lo_text="1/num_classes")
        check_float(self, "static_fraction", 0.0, 1.0)
        check_float(self, "error_rate", 0.0, 1.0)
        check_float(self, "outside_penalty", 0.0, 1.0)
        check_float(self, "camera_pitch", 0.0, math.pi / 2, open_hi=True)
        # a registered plug-in (jaxclass.sim.observation_model): "synthetic", "cnn" (jaxclass.perception), ...
        observation_model.get(self.observation_model).check_params(self)
        check_int(self, "crop_px", 4, 128)
        check_int(self, "cnn_max_reads", 1, 1000)
        check_float(self, "cnn_temperature", 0.0, 1000.0, open_lo=True)
        check_float(self, "camera_blur_px", 0.0, 100.0)
        check_float(self, "sensor_noise", 0.0, 100.0)
        self._check_kinds()

    def _check_kinds(self) -> None:
        """Strings, choices, nested settings, flags, and the checks across fields."""
        if not isinstance(self.cnn_weights, str):
            raise ValueError(f"EnvParams.cnn_weights must be a path string ('' for the shipped weights), "
                             f"got {self.cnn_weights!r}")
        if not isinstance(self.pose_library, str):
            raise ValueError(f"EnvParams.pose_library must be a path string ('' for the synthetic model), "
                             f"got {self.pose_library!r}")
        check_choice(self, "fusion", FUSIONS)
        check_choice(self, "features", tuple(FEATURE_SETS))
        check_choice(self, "fusion_pool", FUSION_POOLS)
        check_float(self, "min_views", 0.0, 100.0)
        check_float(self, "fusion_info_power", 0.0, 100.0)
        check_float(self, "drone_separation", 0.0, 100.0)
        check_choice(self, "cnn_reading", ("top", "softmax"))
        check_float(self, "fusion_angle", 0.0, 2 * math.pi, open_lo=True)
        check_float(self, "fusion_log_distance", 0.0, 100.0, open_lo=True)
        check_choice(self, "dynamics", DYNAMICS)
        if not isinstance(self.social, SocialForceParams):
            raise ValueError("EnvParams.social must be a SocialForceParams")
        if not isinstance(self.walkers, GoalWalkerParams):
            raise ValueError("EnvParams.walkers must be a GoalWalkerParams")
        check_choice(self, "drone_model", DRONE_MODELS)
        if not isinstance(self.quad, QuadrotorParams) or not isinstance(self.mpc, MPCParams):
            raise ValueError("EnvParams.quad and EnvParams.mpc must be QuadrotorParams and MPCParams")
        ratio = self.dt / self.quad.tau_l
        if self.drone_model == "quadrotor" and abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(f"EnvParams.dt ({self.dt} s) must be a whole multiple of quad.tau_l ({self.quad.tau_l} s)")
        if not isinstance(self.cnn_calibrated, bool):
            raise ValueError(f"EnvParams.cnn_calibrated must be a bool, got {self.cnn_calibrated!r}")
        if not isinstance(self.randomize_beliefs, bool):
            raise ValueError(f"EnvParams.randomize_beliefs must be a bool, got {self.randomize_beliefs!r}")
        cells = self.placement_cells_per_side**2
        if self.max_targets > cells:
            raise ValueError(
                f"EnvParams.max_targets must be in [1, {cells}] for arena_size={self.arena_size} m "
                f"and target_radius={self.target_radius} m (one target per placement cell), "
                f"got {self.max_targets}"
            )

    # --- derived constants (plain Python, so they stay static under jit) ----------------------
    @property
    def placement_cell(self) -> float:
        """Side of a reset placement cell (m): a target diameter plus a 0.3 m gap."""
        return 2.0 * self.target_radius + 0.3

    @property
    def placement_cells_per_side(self) -> int:
        return int(self.arena_size // self.placement_cell)

    @property
    def has_goals(self) -> bool:
        """Whether targets walk to goals (and draw new ones in the step)."""
        return self.dynamics != "constant_velocity"

    @property
    def max_step_m(self) -> float:
        """Largest commanded displacement per horizontal axis and step (m)."""
        return self.v_max * self.dt

    @property
    def max_dyaw(self) -> float:
        """Largest commanded yaw change per step (rad)."""
        return self.yaw_rate_max * self.dt

    @property
    def control_steps(self) -> int:
        """MPC control periods per policy step (dt / tau_l, 5 by default)."""
        return int(round(self.dt / self.quad.tau_l))

    @property
    def mpc_horizon(self) -> int:
        """Rows of EnvState.mpc_z: the MPC horizon with the quadrotor, 0 with the first-order drone."""
        return self.mpc.horizon if self.drone_model == "quadrotor" else 0

    @property
    def obs_dim(self) -> int:
        """Length of one target's feature vector (`jaxclass.features`, `jaxclass.sim.observation`)."""
        return FEATURE_SETS[self.features]

    def replace(self, **changes) -> "EnvParams":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Every field, nested settings included, ready for JSON (`from_dict` rebuilds it)."""
        return settings.to_dict(self)

    @classmethod
    def from_dict(cls, data) -> "EnvParams":
        """EnvParams from a `to_dict` result; absent fields keep their defaults, unknown ones raise."""
        return settings.from_dict(cls, data)

    def changed_fields(self) -> dict:
        """{field: value} of the top-level fields that differ from the defaults (for logs)."""
        default = EnvParams()
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                if getattr(self, f.name) != getattr(default, f.name)}


# EnvParams is a pytree with no leaves: its value lives in the tree structure, so `jax.jit`
# treats it as static (one compilation per distinct EnvParams) and `jax.vmap(..., in_axes=None)`
# passes it through, with no static_argnums at every call site.
jax.tree_util.register_pytree_node(EnvParams, lambda p: ((), p), lambda p, _: p)
