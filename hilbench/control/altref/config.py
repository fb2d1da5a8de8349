"""AltDP's tuning: pydantic, every field with its unit and the reason for its default.

The defaults are chosen from the physics of the vehicle and the sensor pack, not fitted to
test results: docs/altref.md gives the reasoning for each. A test case's
`control: {parameters: {altref: {...}}}` deep-merges into them; a bad field is an
InputError naming it.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from hilbench.yamlload import InputError, Problem

Four = tuple[float, float, float, float]


class Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Navigation(Section):
    position_time_constant: float = Field(
        20.0, gt=0, description="s; horizontal position filter while a DVL aids the velocity"
    )
    water_time_constant: float = Field(
        10.0, gt=0, description="s; 1 / omega of the position-and-current filter on water track"
    )
    depth_time_constant: float = Field(2.0, gt=0, description="s; depth filter with DVL aiding")
    unaided_bandwidth: tuple[float, float] = Field(
        (0.12, 0.6),
        description="rad/s; third-order observer poles, horizontal and depth, "
        "while no DVL aids the velocity",
    )
    current_time_constant: float = Field(
        60.0, gt=0, description="s; current estimate from bottom minus water track"
    )
    velocity_blend: float = Field(
        0.5, gt=0, le=1, description="share of each DVL sample's velocity error corrected"
    )
    force_bias_time_constant: float = Field(
        20.0, gt=0, description="s; disturbance force learnt from the DVL-measured velocity"
    )
    heading_time_constant: float = Field(
        1.0, gt=0, description="s; compass correction of the gyro-integrated heading"
    )
    yaw_rate_filter: float = Field(
        0.0,
        ge=0,
        description="s; low-pass of the gyro yaw rate (0: none; its 0.3 deg/s noise "
        "makes under 1 N m through Kd, and a filter's lag costs yaw phase margin)",
    )
    dvl_fresh: float = Field(0.6, gt=0, description="s; a DVL sample older than this is stale")


class Gate(Section):
    wild_min: float = Field(1.5, gt=0, description="m; smallest single-fix wild-point gate")
    wild_sigmas: float = Field(4.0, gt=0, description="fix standard deviations in the gate")
    median_of: int = Field(5, ge=1, description="innovations whose median centres the gate")
    level_window: int = Field(10, ge=3, description="fixes in the level (drift) test")
    level_min: float = Field(0.25, ge=0, description="m; level test threshold floor")
    position_reference_sigma: float = Field(
        0.15, ge=0, description="m; the ship's position error every fix carries (DGPS)"
    )
    dead_reckoning_drift: Four = Field(
        (0.005, 0.02, 0.1, 0.1),
        description="m/s; growth of the dead-reckoning error with bottom track, water "
        "track, model only, and (unused slot) reserved",
    )


class Guidance(Section):
    speed: float = Field(0.4, gt=0, description="m/s; horizontal DP transit speed")
    acceleration: float = Field(0.05, gt=0, description="m/s^2; horizontal")
    approach_gain: float = Field(0.2, gt=0, description="1/s; final approach")
    heave_speed: float = Field(0.25, gt=0, description="m/s")
    heave_acceleration: float = Field(0.04, gt=0, description="m/s^2")
    heave_gain: float = Field(0.25, gt=0, description="1/s")
    yaw_rate: float = Field(10.0, gt=0, description="deg/s")
    yaw_acceleration: float = Field(3.0, gt=0, description="deg/s^2")
    yaw_gain: float = Field(0.5, gt=0, description="1/s")
    velocity_time_constant: float = Field(1.0, gt=0, description="s; desired-velocity lag")
    path_acceleration: float = Field(0.1, gt=0, description="m/s^2; along a path")
    path_max_lag: float = Field(3.0, gt=0, description="m; the carrot waits beyond this lag")
    lookahead: float = Field(10.0, gt=0, description="m; LOS lookahead Delta (Fossen 10.73)")


class Controller(Section):
    bandwidth: Four = Field(
        (0.25, 0.25, 0.4, 0.6), description="rad/s; closed-loop omega, surge sway heave yaw"
    )
    damping_ratio: float = Field(1.0, gt=0, description="zeta of the oscillatory pole pair")
    integral_pole: float = Field(0.25, gt=0, description="the real pole a as a share of omega")
    integral_share: float = Field(
        0.7, gt=0, le=1, description="bound of |Ki z| as a share of the DOF's weaker thrust"
    )
    integral_zone: Four = Field(
        (4.0, 4.0, 1.5, 20.0),
        description="m, m, m, deg; integrate only within this error (Kp times the zone is at "
        "least the integral's bound, so a disturbance the bound allows is always integrated)",
    )
    recovery_band: float = Field(
        0.1,
        gt=0,
        le=1,
        description="after a thruster is dropped, no integration until every error is back "
        "within this share of the integral zone, or has stopped falling",
    )
    recovery_stall: float = Field(
        3.0, gt=0, description="s without a new smallest error that ends the recovery"
    )
    Kp: Four | None = None
    Kd: Four | None = None
    Ki: Four | None = None


class Allocation(Section):
    priority: Four = Field(
        (1.0, 1.0, 1e6, 1e6),
        description="weights on the unmet X, Y, Z, N (N per N m of 1 m arm): heading and "
        "depth before position",
    )
    regularisation: float = Field(1e-6, gt=0, description="relative weight on thrust")


class Detection(Section):
    enabled: bool = True
    filter_time_constant: float = Field(1.0, gt=0, description="s; residual filter")
    velocity_prefilter: float = Field(0.3, gt=0, description="s; low-pass of nu_r")
    thruster_time_constant: float = Field(0.25, gt=0, description="s; shaft response")
    window: float = Field(6.0, gt=0, description="s; the fit window")
    baseline_gap: float = Field(8.0, gt=0, description="s; the baseline ends this long ago")
    baseline_span: float = Field(30.0, gt=0, description="s; the baseline's length at most")
    baseline_min: float = Field(10.0, gt=0, description="s; the shortest baseline judged on")
    after_declaration: float = Field(
        15.0, ge=0, description="s; the reallocation's transient, not evidence"
    )
    arm: float = Field(0.5, gt=0, description="m; a yaw moment weighed as a force at this arm")
    missing_min: float = Field(0.5, gt=0, description="smallest missing fraction declared")
    strained_missing_min: float = Field(
        1.5, gt=0, description="smallest missing fraction declared while saturated"
    )
    supply_heave_min: float = Field(
        2.0, gt=0, description="N RMS of vertical thrust needed to judge a supply loss"
    )
    missing_max: float = Field(3.5, gt=0, description="largest (reversed 2, stuck more)")
    explained_min: float = Field(0.6, gt=0, le=1, description="residual energy explained")
    margin: float = Field(0.2, ge=0, description="explained share over the best rival")
    impulse_min: float = Field(30.0, gt=0, description="N s of expected thrust in the window")
    load_max: float = Field(
        0.8,
        gt=0,
        le=1,
        description="no evidence while a thruster is above this share of "
        "its limit (the bollard thrust model is worst at high load and in inflow)",
    )
    residual_min: float = Field(4.0, gt=0, description="N RMS of the residual in the window")


class Alarms(Section):
    timeout_periods: float = Field(3.0, gt=0, description="nominal periods without a message")
    timeout_min: float = Field(1.0, gt=0, description="s")
    freeze_repeats: dict[str, int] = Field(
        default_factory=lambda: {"hipap": 2, "gps": 3, "imu": 10, "pressure": 8, "dvl": 5},
        description="identical valid messages after the first that make a sensor frozen",
    )
    wild_point_hold: float = Field(5.0, gt=0, description="s the wild-point alarm stays on")
    position_error: float = Field(3.0, gt=0, description="m")
    heading_error: float = Field(20.0, gt=0, description="deg")
    dead_reckoning_limit: tuple[float, float, float] = Field(
        (120.0, 60.0, 20.0),
        description="s of dead reckoning before heading_depth_hold: bottom track, water "
        "track, model only",
    )


class AltTuning(Section):
    navigation: Navigation = Navigation()
    gate: Gate = Gate()
    guidance: Guidance = Guidance()
    controller: Controller = Controller()
    allocation: Allocation = Allocation()
    detection: Detection = Detection()
    alarms: Alarms = Alarms()


def tuning_from(parameters: dict[str, Any]) -> AltTuning:
    """The tuning from ControlConfig.parameters (its `altref` mapping, when present)."""
    raw = parameters.get("altref", {})
    if not isinstance(raw, dict):
        raise InputError([Problem("control.parameters", None, "altref", "must be a mapping")])
    try:
        return AltTuning.model_validate(raw)
    except ValidationError as exc:
        problems = [
            Problem(
                "control.parameters",
                None,
                ".".join(["altref", *(str(p) for p in err["loc"])]),
                err["msg"],
            )
            for err in exc.errors()
        ]
        raise InputError(problems) from None
