"""Static settings of the simulator: one frozen, hashable dataclass in groups, with the paper's defaults.

`EnvParams` is passed to `reset`/`step` as a static argument, so every distinct value compiles
once. Numbers quoted from the paper (§V-A, §V-B, §V-C) are marked; the others are choices that
the paper leaves open, explained in `docs/observation_model.md` and `docs/api.md`.
"""

from __future__ import annotations

import dataclasses

import jax

from jaxclass import settings
from jaxclass.features import FEATURE_SETS
from jaxclass.validate import check_float
from jaxclass.sim import observation_model
from jaxclass.sim.param_groups import (FLAT_NAMES, GROUPS, BeliefParams, CameraParams, ClassifierParams, DroneParams,
                                       EpisodeParams, ObservationParams, PerceptionParams, RewardParams, TeamParams,
                                       WorldParams)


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
        """The checks across groups (each group checks its own fields, `jaxclass.sim.param_groups`)."""
        check_float(self, "p_max", 1.0 / self.num_classes, 1.0, open_lo=True, open_hi=True,
                    lo_text="1/num_classes")
        # a registered plug-in (jaxclass.sim.observation_model): "synthetic", "cnn" (jaxclass.perception), ...
        observation_model.get(self.observation_model).check_params(self)
        ratio = self.dt / self.quad.tau_l
        if self.drone_model == "quadrotor" and abs(ratio - round(ratio)) > 1e-6:
            raise ValueError(f"EnvParams.dt ({self.dt} s) must be a whole multiple of quad.tau_l ({self.quad.tau_l} s)")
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
