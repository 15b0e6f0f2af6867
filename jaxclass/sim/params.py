"""Static settings of the simulator: one frozen, hashable dataclass in groups, with the paper's defaults.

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
from jaxclass.sim.param_groups import (FLAT_NAMES, GROUPS, BeliefParams, CameraParams, ClassifierParams, DroneParams,
                                       EpisodeParams, ObservationParams, PerceptionParams, RewardParams, TeamParams,
                                       WorldParams)
from jaxclass.sim.social_forces import SocialForceParams

DRONE_MODELS = ("first_order", "quadrotor")
DYNAMICS = ("constant_velocity", "social_forces", "goal_walkers")
FUSIONS = ("conflation", "novel_view")  # jaxclass.sim.fusion
FUSION_POOLS = ("product", "mean", "best")  # jaxclass.sim.fusion.pool


# the flat fields in the order files record them (to_dict): the order of the fields before the groups
FIELD_ORDER = ('max_targets', 'min_targets', 'num_classes', 'dt', 'max_steps', 'b_max', 'w_J', 'w_l', 'w_H', 'w_t',
               'w_a', 'arena_size', 'target_radius', 'target_height', 'target_speed_mean', 'target_speed_std',
               'target_speed_max', 'static_fraction', 'physics_substeps', 'separation_iters', 'dynamics',
               'goal_radius', 'social', 'walkers', 'v_max', 'yaw_rate_max', 'drone_altitude', 'camera_pitch',
               'drone_model', 'quad', 'mpc', 'focal_px', 'image_width', 'image_height', 'near_m', 'min_area_px',
               'area_ref_px', 'skew_gain', 'p_max', 'outside_penalty', 'error_rate', 'pose_library',
               'observation_model', 'crop_px', 'camera_blur_px', 'sensor_noise', 'cnn_weights', 'cnn_max_reads',
               'cnn_calibrated', 'cnn_reading', 'cnn_temperature', 'fusion', 'fusion_angle', 'fusion_log_distance',
               'fusion_pool', 'fusion_info_power', 'min_views', 'num_drones', 'drone_separation',
               'randomize_beliefs', 'obs_pos_scale', 'obs_vel_scale', 'features')


@dataclasses.dataclass(frozen=True, init=False)
class EnvParams:
    """Settings of one simulated perception environment (units: m, s, rad, px), in groups
    (`jaxclass.sim.param_groups`); every field is also read, set and saved by its flat name."""

    flat_settings = True  # jaxclass.settings saves, loads and assigns it by flat names (to_dict, from_dict)
    FLAT_GROUP = FLAT_NAMES  # flat field name -> its group

    # every field lives in one group (jaxclass.sim.param_groups) and is read by its flat name too
    episode: EpisodeParams = EpisodeParams()
    reward: RewardParams = RewardParams()
    world: WorldParams = WorldParams()
    drone: DroneParams = DroneParams()
    camera: CameraParams = CameraParams()
    classifier: ClassifierParams = ClassifierParams()
    perception: PerceptionParams = PerceptionParams()
    belief: BeliefParams = BeliefParams()
    team: TeamParams = TeamParams()
    observation: ObservationParams = ObservationParams()

    def __init__(self, **settings_given) -> None:
        """Groups by name (`camera=CameraParams(...)`) and fields by their flat names (`focal_px=500`, set
        on top of the groups); then every field is checked."""
        groups = {}
        for name, cls in GROUPS.items():
            given = settings_given.pop(name, None)
            if given is not None and not isinstance(given, cls):
                raise ValueError(f"EnvParams.{name} must be a {cls.__name__}, got {given!r}")
            groups[name] = cls() if given is None else given
        unknown = sorted(set(settings_given) - set(FLAT_NAMES))
        if unknown:
            raise TypeError(f"EnvParams got unknown field(s) {unknown}; known: groups {sorted(GROUPS)} and the fields "
                            f"{sorted(FLAT_NAMES)}")
        changes = {}
        for name, value in settings_given.items():
            changes.setdefault(FLAT_NAMES[name], {})[name] = value
        for name, fields in changes.items():
            groups[name] = dataclasses.replace(groups[name], **fields)
        for name, group in groups.items():
            object.__setattr__(self, name, group)
        self.__post_init__()

    def __getattr__(self, name: str):
        """A field by its flat name (`params.focal_px` is `params.camera.focal_px`)."""
        group = FLAT_NAMES.get(name)
        if group is None:
            raise AttributeError(f"EnvParams has no field {name!r}")
        return getattr(object.__getattribute__(self, group), name)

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
        """A copy with some fields (flat names) or groups changed (validated again)."""
        return EnvParams(**{name: getattr(self, name) for name in GROUPS}, **changes)

    def to_dict(self) -> dict:
        """Every field by its flat name in `FIELD_ORDER`, nested settings included, ready for JSON (the
        format files have always recorded; `from_dict` rebuilds it)."""
        return {name: settings.to_dict(v) if dataclasses.is_dataclass(v := getattr(self, name)) else v
                for name in FIELD_ORDER}

    @classmethod
    def from_dict(cls, data, where: str = "EnvParams") -> "EnvParams":
        """EnvParams from a `to_dict` result (flat names), or groups by name (JSON objects of their fields);
        absent fields keep their defaults, unknown ones raise naming the known ones."""
        if isinstance(data, cls):
            return data
        if not isinstance(data, dict):
            raise ValueError(f"{where} must be a JSON object of EnvParams fields, got {data!r}")
        unknown = sorted(set(data) - set(FLAT_NAMES) - set(GROUPS))
        if unknown:
            raise ValueError(f"unknown {where} field(s) {unknown}; known: {sorted(FLAT_NAMES)} (or the groups "
                             f"{sorted(GROUPS)})")
        kwargs = {}
        for name, value in data.items():
            cls_ = GROUPS.get(name) or type(getattr(EnvParams(), name))
            kwargs[name] = (settings.from_dict(cls_, value, f"{where}.{name}")
                            if name in GROUPS or dataclasses.is_dataclass(cls_) else value)
        return cls(**kwargs)

    def changed_fields(self) -> dict:
        """{field: value} of the fields (flat names) that differ from the defaults (for logs)."""
        default = EnvParams()
        return {name: getattr(self, name) for name in FIELD_ORDER if getattr(self, name) != getattr(default, name)}


# EnvParams is a pytree with no leaves: its value lives in the tree structure, so `jax.jit`
# treats it as static (one compilation per distinct EnvParams) and `jax.vmap(..., in_axes=None)`
# passes it through, with no static_argnums at every call site.
jax.tree_util.register_pytree_node(EnvParams, lambda p: ((), p), lambda p, _: p)
