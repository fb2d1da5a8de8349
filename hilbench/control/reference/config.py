"""Configuration of the reference DP system (`ReferenceDPConfig`), with per-vessel tunings.

A test case tunes the reference system through its `control: reference:` mapping (which
arrives as `ControlConfig.parameters`; a `reference_dp` key in there is used instead if
present), deep-merged into the defaults of the selected tuning:

    control:
      reference:
        tuning: minerva            # or sf30k; default: chosen from the nominal model's name
        controller: {bandwidth: [0.3, 0.3, 0.3, 0.8]}
        signal: {wild_point_gate: null}   # disable the HiPAP wild-point filter

Every switch a qualification mutant needs (a filter disabled, a correction skipped, an
assumption made instead of a measurement) is a field here; anything subtler is a one-method
override on the block classes. DOF vectors are ordered [surge, sway, heave, yaw] (BODY) or
[north, east, down, yaw] (NED), as named.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, ValidationError

from hilbench.yamlload import InputError, Problem, format_loc

Vec4 = tuple[float, float, float, float]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SignalConfig(_Section):
    """Signal processing in front of the observer (thesis 4.5: wild points, freezes, delays)."""

    wild_point_gate: float | None = Field(
        default=13.8,
        gt=0,
        description="HiPAP innovation gate, squared Mahalanobis distance (chi^2, 2 DOF, "
        "99.9 % = 13.8); null disables wild-point rejection",
    )
    wild_point_max_consecutive: int = Field(
        default=5,
        ge=1,
        description="after this many rejections in a row the fix is accepted (re-lock)",
    )
    freeze_detection: bool = Field(default=True, description="flag a sensor whose value repeats")
    freeze_samples: dict[str, int] = Field(
        default_factory=lambda: {"hipap": 4, "gps": 5, "pressure": 20, "imu": 20, "dvl": 10},
        description="per sensor kind: identical valid samples in a row that mean 'frozen'",
    )
    timeout_detection: bool = Field(default=True, description="flag a sensor that stops delivering")
    timeout_periods: PositiveFloat = Field(
        default=3.0, description="nominal sample periods without a valid message before 'lost'"
    )
    timeout_min: PositiveFloat = Field(default=1.0, description="s, lower bound of every timeout")
    dvl_mounting_correction: bool = Field(
        default=True, description="rotate and lever-arm correct DVL"
    )
    hipap_lever_arm_correction: bool = Field(default=True, description="transponder -> body origin")
    unwrap_heading: bool = Field(
        default=True, description="continuous heading from the compass's n_turns and phi_C"
    )


class ObserverConfig(_Section):
    """Kalman filter noise (standard deviations; SI units, radians)."""

    sigma_hipap: PositiveFloat = Field(default=0.3, description="m, HiPAP north/east")
    sigma_depth: PositiveFloat = Field(default=0.05, description="m, pressure gauge")
    sigma_heading: PositiveFloat = Field(default=0.01, description="rad, compass (0.4 deg, 4.5.4)")
    sigma_yaw_rate: PositiveFloat = Field(default=0.01, description="rad/s, IMU yaw rate")
    sigma_dvl: PositiveFloat = Field(
        default=0.02,
        description="m/s, DVL bottom track per axis; above the sensor's 0.4 cm/s (4.5.5) for "
        "mounting and scale errors. A trade: 0.05 rides out a 5 cm/s DVL bias (fmea dvl-bias) "
        "but follows a drifting HiPAP (fmea hipap-drift) too far; 0.02 the other way round",
    )
    q_force: Vec4 = Field(
        default=(20.0, 20.0, 20.0, 3.0),
        description="N or N m per sqrt(Hz): unmodelled force noise, surge/sway/heave/yaw",
    )
    q_force_unaided: Vec4 = Field(
        default=(60.0, 60.0, 40.0, 6.0),
        description="N or N m per sqrt(Hz): q_force while no DVL aids the velocity. The "
        "model's error at speed (thrust lost to inflow, damping) is then seen only through "
        "the position fixes; with q_force's 20 N the filter trusts its velocity so far that a "
        "move's honest HiPAP fixes are gated as wild points (fmea dvl-lost-during-move)",
    )
    q_bias: Vec4 = Field(
        default=(1.0, 1.0, 1.0, 0.2),
        description="N/sqrt(s) or N m/sqrt(s): bias random walk, north/east/down/yaw",
    )
    bias_estimation: bool = Field(default=True, description="estimate slowly varying force biases")
    reject_frozen: bool = Field(default=True, description="do not fuse a sensor flagged frozen")
    history_window: PositiveFloat = Field(
        default=5.0, description="s kept for fusing late (delayed) measurements at their time t"
    )
    max_prediction_step: PositiveFloat = Field(default=0.05, description="s, Euler sub-step")


class GuidanceConfig(_Section):
    """Third-order reference model (Fossen 2011 eq. 12.11) and path following."""

    omega: Vec4 = Field(
        default=(0.25, 0.25, 0.25, 0.3),
        description="rad/s, reference-model natural frequency N/E/D/yaw",
    )
    zeta: Vec4 = Field(default=(1.0, 1.0, 1.0, 1.0), description="reference-model relative damping")
    max_speed: Vec4 = Field(
        default=(0.5, 0.5, 0.3, 0.2), description="m/s (horizontal as a norm), m/s, rad/s"
    )
    max_acceleration: Vec4 = Field(default=(0.1, 0.1, 0.1, 0.05), description="m/s^2, rad/s^2")
    default_speed: PositiveFloat = Field(default=0.3, description="m/s along a path if none given")
    lookahead: PositiveFloat = Field(default=5.0, description="m, LOS lookahead distance Delta")
    acceptance_radius: PositiveFloat = Field(default=1.0, description="m, switch to the next leg")
    heading_along_path: bool = Field(default=True, description="LOS heading on a path; else keep")


class ControllerConfig(_Section):
    """Nonlinear PID in BODY (Fossen 2011 eq. 12.150), gains by pole placement on the nominal
    model unless given: Kp = M w^2, Kd = 2 zeta w M - D_L, Ki = Kp w / integral_ratio."""

    bandwidth: Vec4 = Field(
        default=(0.3, 0.3, 0.3, 0.8), description="rad/s, closed-loop w per DOF"
    )
    zeta: Vec4 = Field(default=(0.9, 0.9, 0.9, 0.9), description="closed-loop relative damping")
    integral_ratio: PositiveFloat = Field(
        default=10.0, description="w / w_i of the integral action"
    )
    Kp: Vec4 | None = Field(default=None, description="N/m, N m/rad; overrides pole placement")
    Kd: Vec4 | None = Field(default=None, description="N s/m, N m s/rad")
    Ki: Vec4 | None = Field(default=None, description="N/(m s), N m/(rad s)")
    integral_limit: Vec4 = Field(
        default=(150.0, 150.0, 100.0, 30.0), description="N, N m: bound on |Ki z| per DOF"
    )
    anti_windup: bool = Field(default=True, description="clamp and stop integrating when saturated")
    buoyancy_feedforward: bool = Field(default=True, description="compensate W - B in heave")
    damping_feedforward: bool = Field(default=True, description="D(nu_d) nu_d of the nominal model")
    acceleration_feedforward: bool = Field(default=True, description="M a_d of the nominal model")
    reset_integrator_on_mode_change: bool = Field(
        default=True, description="empty the integral on a mode change and while idle or manual"
    )
    use_measured_period: bool = Field(
        default=True,
        description="integrate over the measured step interval, not the nominal period",
    )
    wrap_heading_error: bool = Field(
        default=True,
        description="heading differences (setpoint - heading, the error) to [-pi, pi)",
    )


class AllocationConfig(_Section):
    """Weighted pseudo-inverse with saturation, redistribution and a DOF priority."""

    weights: dict[str, PositiveFloat] = Field(
        default_factory=dict, description="thruster id -> cost weight (default 1)"
    )
    dof_priority: Vec4 = Field(
        default=(1.0, 1.0, 1e4, 1e4),
        description="surge/sway/heave/yaw weight when the demand cannot be met exactly: "
        "heading and depth before horizontal position (an ROV that gives up its heading "
        "spins: yaw damping is small)",
    )
    command_law: Literal["quadratic", "linear"] = Field(
        default="quadratic",
        description="thrust ~ c|c| (a drive taking a shaft-speed command, as hilbench's "
        "thrusters do: n = c n_max, docs/thrusters.md, and Njord's, thesis 4.4) or thrust ~ c",
    )
    reallocate_on_failure: bool = Field(default=True, description="remove a failed thruster")


class AlarmConfig(_Section):
    position_error: PositiveFloat = Field(
        default=3.0, description="m, horizontal |eta_d - eta_hat|"
    )
    heading_error: PositiveFloat = Field(default=0.35, description="rad")
    wild_point_hold: PositiveFloat = Field(
        default=5.0, description="s the wild-point alarm stays up"
    )
    dead_reckoning_limit: PositiveFloat = Field(
        default=120.0,
        description="s of lost position reference after which only heading and depth are held",
    )
    thruster_rated_power: PositiveFloat = Field(default=1500.0, description="W at full command")
    power_limit: PositiveFloat = Field(
        default=6000.0, description="W, estimated total before alarm"
    )
    failure_detection: bool = Field(
        default=True, description="detect a thruster that gives no thrust"
    )
    failure_window: PositiveFloat = Field(default=6.0, description="s of evidence per decision")
    failure_min_impulse: PositiveFloat = Field(
        default=50.0, description="N s of commanded thrust in the window before deciding"
    )
    failure_ratio: float = Field(
        default=0.45, gt=0, lt=1, description="fraction of the commanded thrust found missing"
    )
    thruster_time_constant: float = Field(
        default=0.2,
        ge=0,
        description="s, first-order lag of a thruster's shaft speed behind its command "
        "(the thrusters' data sheet): the thrust the detector expects follows it",
    )


class ReferenceDPConfig(_Section):
    tuning: Literal["minerva", "sf30k", "bluerov2", "generic"] = "generic"
    initial_mode: Literal["dp", "idle"] = "dp"
    signal: SignalConfig = SignalConfig()
    observer: ObserverConfig = ObserverConfig()
    guidance: GuidanceConfig = GuidanceConfig()
    controller: ControllerConfig = ControllerConfig()
    allocation: AllocationConfig = AllocationConfig()
    alarms: AlarmConfig = AlarmConfig()


TUNINGS: dict[str, dict[str, Any]] = {
    # Minerva, Kirkeby master model (A.1.1); 2 hp thrusters (1.1.3), HiPAP ~0.2 m (4.5.2).
    "minerva": {"tuning": "minerva"},
    # SF 30k (A.3): four times the mass, slower loops; 4 hp thrusters (1.1.3).
    "sf30k": {
        "tuning": "sf30k",
        "observer": {"q_force": (60.0, 60.0, 60.0, 20.0), "q_bias": (3.0, 3.0, 3.0, 1.0)},
        "guidance": {"omega": (0.2, 0.2, 0.2, 0.25)},
        "controller": {
            "bandwidth": (0.25, 0.25, 0.25, 1.0),
            "integral_limit": (500.0, 500.0, 500.0, 200.0),
        },
        "alarms": {
            "thruster_rated_power": 3000.0,
            "power_limit": 18000.0,
            "thruster_time_constant": 0.3,  # fixtures/propulsion/sf30k.yaml
        },
    },
    # BlueROV2 (Wu 2018; six T200): 11.5 kg, 0.28 kg m^2 in yaw, 51 N per thruster. The
    # defaults are Minerva's numbers in newtons and are wrong here by the vehicle's size:
    # pole placement at Minerva's 0.8 rad/s gives Kp = M w^2 = 0.18 N m/rad in yaw, which
    # the Munk moment (Y_vdot - X_udot) u v and the tilt of a frame with 2.3 N m/rad of
    # restoring already exceed at 0.1 m/s (the heading wandered +-45 deg in calm water);
    # 150 N of integral is beyond the vehicle's 129 N bollard thrust; 20 N/sqrt(Hz) of force
    # noise is a sixth of it. Scaled to the vehicle, not to any test's result:
    "bluerov2": {
        "tuning": "bluerov2",
        "observer": {
            # the UGPS G2 at 100 m: 0.25 deg per angle = 0.44 m (fixtures/sensors/bluerov2-ugps)
            "sigma_hipap": 0.5,
            # Minerva's / 10 (mass with added mass about 17 kg against Minerva's hundreds)
            "q_force": (2.0, 2.0, 2.0, 0.3),
            "q_force_unaided": (6.0, 6.0, 4.0, 0.6),
            "q_bias": (0.1, 0.1, 0.1, 0.02),
        },
        "controller": {
            # yaw 2 rad/s (Kp 1.1 N m/rad, Kd 1.0 N m s/rad): still under a tenth of the
            # thrusters' 0.1 s lag; horizontal 0.5 rad/s
            "bandwidth": (0.5, 0.5, 0.5, 2.0),
            "integral_limit": (15.0, 15.0, 15.0, 3.0),  # N, N m: about 1/10 of the bollard thrust
        },
        "alarms": {
            "thruster_rated_power": 390.0,  # W, T200 at 16 V and 24 A (Blue Robotics data)
            "power_limit": 1180.0,  # W, 80 % of the 1480 W supply (fixtures/propulsion/bluerov2)
            "thruster_time_constant": 0.1,  # s, fixtures/propulsion/bluerov2.yaml
            # 50 N s is 0.16 s of a Minerva thruster's 317 N bollard thrust (rho D^4 K_T
            # n_max^2); the same 0.16 s of a T200's 51 N is 8 N s
            "failure_min_impulse": 8.0,
        },
    },
    "generic": {"tuning": "generic"},
}


def tuning_for_model(name: str) -> str:
    """Pick a tuning from the nominal model's name ('minerva-kirkeby-master' -> minerva)."""
    key = name.lower().replace(" ", "").replace("_", "").replace("-", "")
    if "minerva" in key:
        return "minerva"
    if "sf30k" in key:
        return "sf30k"
    if "bluerov2" in key:
        return "bluerov2"
    return "generic"


def _deep_merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = (
            _deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
        )
    return out


def config_from_parameters(parameters: dict[str, Any], model_name: str) -> ReferenceDPConfig:
    """Build the configuration from `ControlConfig.parameters`: the overrides themselves (a
    test case's `control: {reference: {...}}`) or, beside other keys, under "reference_dp".

    Raises InputError naming the offending field (e.g. `reference_dp.controller.Kp`).
    """
    raw = parameters.get("reference_dp", parameters)
    if not isinstance(raw, dict):
        raise InputError([Problem("parameters", None, "reference_dp", "must be a mapping")])
    tuning = raw.get("tuning", tuning_for_model(model_name))
    if tuning not in TUNINGS:
        known = ", ".join(sorted(TUNINGS))
        msg = f"unknown tuning {tuning!r}; known tunings are {known}"
        raise InputError([Problem("parameters", None, "reference_dp.tuning", msg)])
    merged = _deep_merge(TUNINGS[tuning], raw)
    try:
        return ReferenceDPConfig.model_validate(merged)
    except ValidationError as err:
        problems = [
            Problem("parameters", None, format_loc(("reference_dp", *e["loc"])), e["msg"])
            for e in err.errors()
        ]
        raise InputError(problems) from err


def with_parameter(config: ReferenceDPConfig, name: str, value: Any) -> ReferenceDPConfig:
    """The configuration with one dotted field changed (OperatorCommand "parameter").

    `name` is e.g. "controller.bandwidth.3" (index into a DOF vector) or
    "signal.wild_point_gate". Raises InputError for an unknown field or a bad value.
    """
    data = config.model_dump()
    parts = name.split(".")
    node: Any = data
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, dict) and part in node:
            if last:
                node[part] = value
            else:
                node[part] = list(node[part]) if isinstance(node[part], tuple) else node[part]
                node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
        else:
            msg = f"unknown parameter {name!r}"
            raise InputError([Problem("operator command", None, "parameter.name", msg)])
    try:
        return ReferenceDPConfig.model_validate(data)
    except ValidationError as err:
        problems = [
            Problem("operator command", None, format_loc(e["loc"]), e["msg"]) for e in err.errors()
        ]
        raise InputError(problems) from err
