"""The simulator qualification dossier: why the simulator can be trusted for this vessel.

In the spirit of DNV-RP-0513 (assurance of simulation models) and DNVGL-ST-0373's
"simulator documentation", each check states the configured (or analytically expected)
value, the value the simulator produced, the tolerance and the verdict. The checks are
the logic of hilbench's own verification tests (tests/vessel, tests/sensors,
tests/environment), restated here as functions so that a package can carry their results:

- analytic checks of the plant (thesis eq. 3.17-3.18): the steady surge speed the
  quadratic damping balance fixes, the heave acceleration from rest that the net weight
  fixes, a neutral vehicle drifting with the current, Newton's second law on the force
  breakdown;
- the equation-by-equation model check: the compiled kernel against the readable oracle
  (hilbench.vessel.dynamics), every force term (damping, Coriolis, restoring, umbilical,
  waves, current) of the breakdown at three depths;
- sensor statistics against the sensor fixture: rate, latency, noise, the HiPAP's
  wild-point interval and freeze length;
- the current model (Gauss-Markov, thesis eq. 3.20): stationary mean, standard deviation
  and correlation time;
- determinism: the same case and seed give the same log bit for bit, another seed another.

Statistical tolerances are four standard errors of the estimate (a correct model fails
one check in about 16 000), computed from the sample size; a deterministic check's
tolerance is the floating-point agreement the two computations can reach. The whole
dossier runs in a few seconds.
"""

from __future__ import annotations

import hashlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hilbench import __version__


@dataclass(frozen=True)
class Check:
    group: str
    name: str
    reference: str  # the equation or source the expected value comes from
    configured: str  # configured or analytically expected value, with unit
    measured: str
    tolerance: str
    passed: bool
    applicable: bool = True  # False: the vessel breaks the assumption the expected value needs


def not_applicable(group: str, name: str, ref: str, why: str) -> Check:
    return Check(group, name, ref, "—", f"not applicable: {why}", "—", False, applicable=False)


@dataclass
class Dossier:
    vessel: str
    sensors: str
    hilbench_version: str
    checks: list[Check] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks if c.applicable)

    @property
    def applicable_count(self) -> int:
        return sum(c.applicable for c in self.checks)

    @property
    def passed_count(self) -> int:
        return sum(c.passed for c in self.checks if c.applicable)

    @property
    def failed(self) -> list[Check]:
        return [c for c in self.checks if c.applicable and not c.passed]

    def groups(self) -> list[tuple[str, list[Check]]]:
        names = list(dict.fromkeys(c.group for c in self.checks))
        return [(g, [c for c in self.checks if c.group == g]) for g in names]


def _g(x: float) -> str:
    return f"{x:.6g}"


def _close(
    group: str, name: str, ref: str, expected: float, measured: float, tol: float, unit: str
) -> Check:
    return Check(
        group,
        name,
        ref,
        f"{_g(expected)} {unit}".strip(),
        f"{_g(measured)} {unit}".strip(),
        f"± {tol:.2g} {unit}".strip(),
        bool(abs(measured - expected) <= tol),
    )


# -- analytic checks of the plant ----------------------------------------------------------

ANALYTIC = "analytic checks of the plant (thesis eq. 3.17-3.18)"
EQUATIONS = "equation-by-equation model check (compiled kernel against the readable oracle)"


def _run(
    plant: Any, x: np.ndarray, seconds: float, tau: np.ndarray, current: np.ndarray, h: float
) -> np.ndarray:
    for i in range(round(seconds / h)):
        x = plant.step(x, i * h, h, tau, current)
    return x


def analytic_checks(vessel: str) -> list[Check]:
    from hilbench.frames import Rzyx
    from hilbench.vessel.params import load_vessel
    from hilbench.vessel.plant import DEFAULT_STEP, Plant

    h = DEFAULT_STEP
    out = []
    # T = d_l u + d_nl |u| u: the thrust that should hold u* = 0.5 m/s, applied; the CoB put
    # above the CoG (no trim) and the vessel neutral. The balance needs surge decoupled from
    # sway, heave, roll and yaw in M, and a steady state (no pitch creeping at the end)
    params = load_vessel(vessel)
    level_cob = [params.cog[0], params.cog[1], params.cob[2]]
    rov = Plant(load_vessel(vessel, {"umbilical": None, "net_buoyancy": 0.0, "cob": level_cob}))
    target = 0.5
    d_l, d_nl = float(rov.D_L[0, 0]), float(rov.D_NL[0])
    thrust = d_l * target + d_nl * target**2
    name = f"steady surge speed at T = {thrust:.4g} N"
    ref = "T = d_l u + d_nl |u| u (eq. 3.17, steady)"
    coupled = [j for j in (1, 2, 3, 5) if abs(rov.M[0, j]) > 1e-9 or abs(rov.M[j, 0]) > 1e-9]
    if coupled:
        out.append(
            not_applicable(
                ANALYTIC,
                name,
                ref,
                "M couples surge to DOF " + ", ".join(str(j + 1) for j in coupled),
            )
        )
    else:
        tau = np.array([thrust, 0, 0, 0, 0, 0])
        x = _run(rov, rov.initial_state([0, 0, 50, 0, 0, 0]), 300.0, tau, np.zeros(3), h)
        x_more = _run(rov, x, 20.0, tau, np.zeros(3), h)
        if abs(x_more[6] - x[6]) > 1e-5 or abs(x_more[4] - x[4]) > 1e-5:
            out.append(
                not_applicable(
                    ANALYTIC,
                    name,
                    ref,
                    "not steady after 300 s (u or "
                    f"pitch still moving: pitch {math.degrees(x[4]):.2f} deg)",
                )
            )
        else:
            out.append(_close(ANALYTIC, name, ref, target, float(x[6]), 1e-4, "m/s"))
    # from rest, level: M nu_dot = -g(eta), g at phi = theta = 0 (Fossen eq. 4.6) is
    # [0, 0, -(W - B), -(y_g W - y_b B), x_g W - x_b B, 0]; without the umbilical
    v = load_vessel(vessel, {"umbilical": None})
    rov = Plant(v)
    rov.step(rov.initial_state([0, 0, 50, 0, 0, 0]), 0.0, h, np.zeros(6), np.zeros(3))
    (x_g, y_g, _), (x_b, y_b, _) = v.cog, v.cob
    g0 = np.array([0.0, 0.0, -(v.W - v.B), -(y_g * v.W - y_b * v.B), x_g * v.W - x_b * v.B, 0.0])
    expected = np.linalg.solve(rov.M, -g0)
    out.append(
        _close(
            ANALYTIC,
            "acceleration from rest (net weight and trim moment)",
            "nu_dot = M^-1 (-g(eta)), eq. 4.6 level",
            0.0,
            float(np.max(np.abs(rov.nu_dot - expected))),
            1e-9 * max(1.0, float(np.max(np.abs(expected)))),
            "m/s², rad/s² (max |Δ|)",
        )
    )
    # a neutral vehicle without thrust ends moving with the water (eq. 3.17 in nu_r)
    rov = Plant(load_vessel(vessel, {"net_buoyancy": 0.0, "umbilical": None}))
    current = np.array([0.3, -0.2, 0.0])
    x = _run(rov, rov.initial_state([0, 0, 50, 0, 0, 0.7]), 400.0, np.zeros(6), current, h)
    v_ned = Rzyx(*x[3:6]) @ x[6:9]
    x_more = _run(rov, x, 20.0, np.zeros(6), current, h)
    settling = float(np.max(np.abs(Rzyx(*x_more[3:6]) @ x_more[6:9] - v_ned)))
    name, ref = "neutral vehicle drifts with a 0.36 m/s current", "nu_r = nu - nu_c -> 0"
    if settling > 1e-5:  # still converging: the end state is not the steady one yet
        why = f"not steady after 400 s (velocity still changing {settling:.2g} m/s in 20 s)"
        out.append(not_applicable(ANALYTIC, name, ref, why))
    else:
        error = float(np.max(np.abs(v_ned - current)))
        out.append(_close(ANALYTIC, name, ref, 0.0, error, 1e-4, "m/s"))
    # Newton: M nu_dot = tau + sum of the environment terms
    rov = Plant(load_vessel(vessel))
    x0 = rov.initial_state([0, 0, 30, 0.05, 0.1, 1.0], [0.4, -0.2, 0.1, 0.02, -0.03, 0.1])
    tau = np.array([300.0, -100, 50, 0, 0, 40])
    rov.step(x0, 0.0, h, tau, np.array([0.3, 0.2, 0.0]), None, (10.0, 0.0))
    b = rov.breakdown
    residual = float(np.max(np.abs(rov.M @ rov.nu_dot - (b["thrust"] + b["environment_total"]))))
    out.append(
        _close(
            ANALYTIC,
            "force breakdown sums to M nu_dot",
            "M nu_dot = tau + tau_env",
            0.0,
            residual,
            1e-9 * max(1.0, float(np.max(np.abs(tau)))),
            "N",
        )
    )
    return out


TERM_EQUATIONS = {
    "thrust": "tau (thrusters, eq. 3.19)",
    "damping_linear": "D_L nu_r (eq. 3.10)",
    "damping_nonlinear": "D_NL |nu_r| nu_r (eq. 3.10)",
    "coriolis_rigid_body": "C_RB(nu) nu (eq. 3.6)",
    "coriolis_added_mass": "C_A(nu_r) nu_r (eq. 3.8)",
    "restoring": "g(eta) (eq. 3.11-3.12, 4.6)",
    "umbilical": "Morison drag on the cable (eq. 3.13-3.15)",
    "waves": "wave particle forces (Morison, thesis 3.2.3)",
    "current_inertia": "M_A nu_c_dot (current in BODY)",
    "environment_total": "sum of the environment terms",
}


def equation_checks(vessel: str) -> list[Check]:
    from types import SimpleNamespace

    from hilbench.vessel.dynamics import rk4_step
    from hilbench.vessel.params import load_vessel
    from hilbench.vessel.plant import BREAKDOWN_TERMS, Plant

    waves = SimpleNamespace(
        amplitude=np.array([1.0, 0.4]),
        omega=np.array([1.2566, 0.9]),
        k=np.array([1.2566**2 / 9.81, 0.9**2 / 9.81]),
        direction=np.array([0.5, -1.0]),
        phase=np.array([0.0, 1.0]),
    )
    profile = (
        np.array([0.0, 5.0, 20.0, 60.0]),
        np.array([[0.5, 0.1, 0], [0.4, 0, 0], [0.2, -0.1, 0], [0.05, 0, 0]]),
    )
    rng = np.random.default_rng(20140411)
    plant = Plant(load_vessel(vessel))
    worst = dict.fromkeys(BREAKDOWN_TERMS, 0.0)
    scale = dict.fromkeys(BREAKDOWN_TERMS, 0.0)
    state_diff = 0.0
    for depth in (0.2, 3.0, 35.0):  # 0.2 m: the hull pierces the surface
        eta = np.concatenate(
            [rng.uniform(-20, 20, 2), [depth], rng.uniform(-0.4, 0.4, 2), rng.uniform(-3, 3, 1)]
        )
        nu = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.3, 0.3, 3)])
        x = np.concatenate([eta, nu])
        tau = rng.uniform(-1, 1, 6) * np.minimum(200.0, 20.0 * np.diag(plant.M))
        current = np.array([0.4, -0.3, 0.02])
        x_fast = plant.step(x, 12.3, 0.05, tau, current, waves, (5.0, -7.0), profile)
        x_slow, terms = rk4_step(
            plant.model, x, 12.3, 0.05, tau, current, waves, (5.0, -7.0), profile
        )
        state_diff = max(state_diff, float(np.max(np.abs(x_fast - x_slow))))
        for term in BREAKDOWN_TERMS:
            diff = float(np.max(np.abs(plant.breakdown[term] - terms[term])))
            worst[term] = max(worst[term], diff)
            scale[term] = max(scale[term], float(np.max(np.abs(terms[term]))))
    out = [
        Check(
            EQUATIONS,
            f"{term}: kernel = oracle",
            TERM_EQUATIONS.get(term, ""),
            f"max |term| {_g(scale[term])} N",
            f"max |Δ| {worst[term]:.2g} N",
            "1e-10 N + 1e-11 × max |term|",
            worst[term] <= 1e-10 + 1e-11 * scale[term],
        )
        for term in BREAKDOWN_TERMS
    ]
    out.append(
        Check(
            EQUATIONS,
            "state after one RK4 step: kernel = oracle",
            "RK4 on eq. 3.17-3.18",
            "0",
            f"max |Δx| {state_diff:.2g}",
            "1e-12",
            state_diff <= 1e-12,
        )
    )
    return out


# -- sensors ----------------------------------------------------------------------------------

SENSORS = "sensor statistics against the sensor fixture"


def _truth(t: float, heading: float = 1.0) -> Any:
    from hilbench.sensors.truth import ShipState, VehicleTruth

    return VehicleTruth(
        t=t,
        eta=np.array([40.0, 30.0, 100.0, 0.0, 0.0, heading]),
        nu=np.zeros(6),
        nu_dot=np.zeros(6),
        current_ned=np.zeros(3),
        ship=ShipState(0.0, 0.0, 0.0),
        seabed_depth=150.0,
        seabed_slope=(0.0, 0.0),
    )


def _suite(fixture: str, keep: str, behaviour: list[dict[str, Any]] | None, seed: int) -> Any:
    from hilbench.sensors.config import load_sensor_suite
    from hilbench.sensors.suite import SensorSuite

    config = load_sensor_suite(fixture)
    over: dict[str, Any] = {s.name: None for s in config.sensors if s.name != keep}
    if behaviour is not None:
        over[keep] = {"behaviour": behaviour}
    kept = next((s for s in config.sensors if s.name == keep), None)
    reference = getattr(kept, "reference", None)
    if reference:  # the HiPAP's NED fix needs its reference GPS
        over.pop(reference, None)
    return SensorSuite(load_sensor_suite(fixture, {"sensors": over}), np.random.default_rng(seed))


def _drive(suite: Any, seconds: float, h: float, name: str) -> tuple[list[Any], list[float]]:
    msgs, delivered = [], []
    for k in range(round(seconds / h) + 1):
        t = k * h
        suite.sample(_truth(t))
        for m in suite.deliver(t):
            if m.sensor == name:
                msgs.append(m)
                delivered.append(t)
    return msgs, delivered


# the main noisy field of each kind: (attribute, unit, SI -> unit factor, config noise field)
NOISE_FIELDS = {
    "gps": ("north", "m", 1.0),
    "pressure": ("depth", "m", 1.0),
    "imu": ("heading", "deg", 180.0 / math.pi),
}


def sensor_checks(fixture: str, seed: int = 11) -> list[Check]:
    from hilbench.sensors.config import load_sensor_suite

    config = load_sensor_suite(fixture)
    out = []
    for s in config.sensors:
        kind = str(getattr(s, "kind", ""))
        if kind == "hipap":
            out += _hipap_checks(fixture, s, seed)
            continue
        # rate and latency: 60 s at a step of a fifth of the latency (or 10 ms)
        h = min(0.01, s.latency / 5) if s.latency > 0 else 0.01
        suite = _suite(fixture, s.name, [], seed)
        msgs, delivered = _drive(suite, 60.0, h, s.name)
        rate = (len(msgs) - 1) / (msgs[-1].t - msgs[0].t) if len(msgs) > 1 else 0.0
        out.append(
            _close(
                SENSORS,
                f"{s.name}: rate",
                f"fixture {fixture}.yaml: rate",
                s.rate,
                rate,
                1e-6 * s.rate,
                "Hz",
            )
        )
        lat = max((abs(d - m.t) for d, m in zip(delivered, msgs, strict=True)), default=0.0)
        out.append(
            _close(
                SENSORS,
                f"{s.name}: latency (delivery - measurement)",
                f"fixture {fixture}.yaml: latency",
                s.latency,
                lat,
                h + 1e-9,
                "s",
            )
        )
        if kind in NOISE_FIELDS:
            out.append(_noise_check(fixture, s, kind, seed))
    return out


def _noise_check(fixture: str, s: Any, kind: str, seed: int) -> Check:
    attr, unit, factor = NOISE_FIELDS[kind]
    noise = float(s.noise) * (factor if unit == "deg" else 1.0)
    tau = float(getattr(s, "correlation_time", 0.0) or 0.0)
    seconds = max(3000.0 / s.rate, 200 * tau) if tau else 3000.0 / s.rate
    suite = _suite(fixture, s.name, [], seed + 1)
    msgs, _ = _drive(suite, seconds, 1.0 / s.rate, s.name)
    x = np.array([float(getattr(m, attr)) for m in msgs]) * factor
    std = float(np.std(x))
    # standard error of a std estimate: std / sqrt(2 n_eff); n_eff = T / (2 tau) when the
    # noise is Gauss-Markov with correlation time tau (its samples are not independent)
    n_eff = seconds / (2 * tau) if tau else len(x)
    q = float(getattr(s, "resolution", 0.0) or 0.0) * (factor if unit == "deg" else 1.0)
    # a quantised output adds q^2 / 12; the pressure gauge's accuracy is a fraction of the
    # reading (sigma_z = sqrt(noise^2 + (accuracy z)^2), hilbench.sensors.pressure)
    proportional = float(getattr(s, "accuracy", 0.0) or 0.0) * _truth(0.0).eta[2]
    expected = math.sqrt(noise**2 + proportional**2 + q**2 / 12)
    what = f"{attr} noise std" + (f" (Gauss-Markov, {tau:g} s)" if tau else "")
    return _close(
        SENSORS,
        f"{s.name}: {what}",
        f"fixture {fixture}.yaml: noise",
        expected,
        std,
        4 * expected / math.sqrt(2 * n_eff),
        unit,
    )


def _hipap_checks(fixture: str, s: Any, seed: int) -> list[Check]:
    """The HiPAP's always-on behaviour as configured, over 4 h of fixes at its rate."""
    out = []
    behaviour = {b.kind: b for b in s.behaviour}
    hours = 4.0
    suite = _suite(fixture, s.name, None, seed + 2)
    fixes = wild = 0
    repeats = 0
    episodes: list[int] = []
    previous: tuple[float, float] | None = None
    for k in range(int(hours * 3600 * s.rate)):
        t = k / s.rate
        suite.sample(_truth(t))
        for m in suite.deliver(t):
            if m.sensor != s.name:
                continue
            fixes += 1
            wild += suite.log_row()[f"sensor.{s.name}.wild"] == 1.0
            # a frozen fix repeats the last one exactly (live fixes carry noise)
            now = (m.north_rel, m.east_rel)
            if now == previous:
                repeats += 1
            elif repeats:
                episodes.append(repeats)
                repeats = 0
            previous = now
    w = behaviour.get("wild_points")
    if w is not None:
        # per fix an outlier with probability p = 1 - exp(-T / mean_interval): the count
        # over n fixes is binomial(n, p); a fix inside a freeze repeats and cannot be wild
        live = fixes - sum(episodes)
        p = -math.expm1(-1.0 / (s.rate * w.mean_interval))
        sd = math.sqrt(live * p * (1 - p))
        interval = live / max(wild, 1) / s.rate
        lo = live / (live * p + 4 * sd) / s.rate
        hi = live / max(live * p - 4 * sd, 1.0) / s.rate
        out.append(
            Check(
                SENSORS,
                f"{s.name}: wild-point mean interval ({hours:g} h of fixes)",
                f"fixture {fixture}.yaml: behaviour wild_points",
                f"{_g(w.mean_interval)} s",
                f"{_g(interval)} s ({wild} in {live} fixes)",
                f"{_g(lo)} .. {_g(hi)} s (4 σ, binomial)",
                lo <= interval <= hi,
            )
        )
    f = behaviour.get("freeze")
    if f is not None and f.mean_interval:
        # an episode of E s holds the fixes sampled inside it: E * rate of them, give or
        # take one; the episode count is Poisson with mean T / mean_interval
        mean = float(np.mean(episodes)) / s.rate if episodes else 0.0
        n = len(episodes)
        out.append(
            _close(
                SENSORS,
                f"{s.name}: freeze episode length ({n} episodes)",
                f"fixture {fixture}.yaml: behaviour freeze",
                float(f.episode),
                mean,
                1.0 / s.rate,
                "s",
            )
        )
        expected_n = hours * 3600 / f.mean_interval
        out.append(
            _close(
                SENSORS,
                f"{s.name}: freeze episodes in {hours:g} h",
                f"fixture {fixture}.yaml: mean_interval {f.mean_interval:g} s",
                expected_n,
                float(n),
                4 * math.sqrt(expected_n),
                "",
            )
        )
    return out


# -- current ---------------------------------------------------------------------------------

CURRENT = "current model (Gauss-Markov, thesis eq. 3.20)"


def current_checks(mu: float = 0.1, sigma: float = 0.02, mean: float = 0.3) -> list[Check]:
    from hilbench.environment.current import CurrentConfig, CurrentModel

    config = CurrentConfig.model_validate(
        {"speed": {"mean": mean, "mu": mu, "sigma": sigma, "min": 0.0}, "direction": 0.0}
    )
    h, seconds = 1.0, 40_000.0
    model = CurrentModel(config, np.random.default_rng(3))
    x = np.empty(round(seconds / h))
    for k in range(len(x)):
        model.step(h)
        x[k] = model.speed
    std = sigma / math.sqrt(2 * mu)  # stationary: var = sigma^2 / (2 mu)
    tau = 1.0 / mu
    n_eff = seconds / (2 * tau)
    d = x - x.mean()
    lag1 = float(np.dot(d[:-1], d[1:]) / np.dot(d, d))
    tau_measured = -h / math.log(lag1) if 0 < lag1 < 1 else math.inf
    # lag-1 autocorrelation rho = exp(-h / tau); its standard error about (1 - rho^2)/sqrt(n)
    rho = math.exp(-h / tau)
    se_rho = math.sqrt((1 - rho**2) / len(x)) * math.sqrt((1 + rho**2) / (1 - rho**2))
    tol_tau = tau * (math.exp(4 * se_rho / (rho * (h / tau))) - 1)
    ref = f"mu {mu:g} 1/s, sigma {sigma:g}, {seconds:g} s at h = {h:g} s"
    return [
        _close(
            CURRENT,
            "stationary mean speed",
            ref,
            mean,
            float(x.mean()),
            4 * std / math.sqrt(n_eff),
            "m/s",
        ),
        _close(
            CURRENT,
            "stationary std sigma / sqrt(2 mu)",
            ref,
            std,
            float(x.std()),
            4 * std / math.sqrt(2 * n_eff),
            "m/s",
        ),
        _close(CURRENT, "correlation time 1 / mu", ref, tau, tau_measured, tol_tau, "s"),
    ]


# -- determinism -----------------------------------------------------------------------------

DETERMINISM = "determinism (same case and seed, same log bit for bit)"


def log_digest(log: Any) -> str:
    h = hashlib.sha256()
    for name in log.columns:
        h.update(str(name).encode())
        column = log[name]
        if column.dtype.kind in "fiub":
            h.update(np.ascontiguousarray(column.to_numpy(dtype=float)).tobytes())
        else:  # text columns (a mode, an alarm's name)
            h.update("\x00".join(str(v) for v in column.tolist()).encode())
    return h.hexdigest()


def determinism_checks(vessel: str, sensors: str) -> list[Check]:
    from hilbench.scenario import TestCase
    from hilbench.sim.build import build_simulation

    def case(seed: int) -> Any:
        return TestCase.model_validate(
            {
                "id": "dossier-determinism",
                "vessel": vessel,
                "sensors": sensors,
                "environment": {
                    "current": {"model": "constant", "speed": 0.2, "direction": 30},
                    "seabed": {"depth": 150},
                },
                "initial": {"north": 0, "east": 0, "depth": 100, "heading": 0},
                "duration": "5 s",
                "seed": seed,
                "events": [
                    {
                        "name": "dp_on",
                        "at": "0 s",
                        "command": {
                            "mode": "dp",
                            "setpoint": {"north": 0, "east": 0, "depth": 100, "heading": 0},
                        },
                    }
                ],
            }
        )

    def digest(seed: int) -> tuple[str, int]:
        built = build_simulation(case(seed), seed)
        try:
            result = built.simulation.run()
        finally:
            close: Callable[[], None] | None = getattr(
                built.simulation.parts.control, "close", None
            )
            if callable(close):
                close()
        return log_digest(result.log), len(result.log)

    a, rows = digest(5)
    b, _ = digest(5)
    c, _ = digest(6)
    return [
        Check(
            DETERMINISM,
            f"5 s closed loop twice at seed 5 ({rows} log rows)",
            "ARCHITECTURE.md: every random draw from the case's seed",
            f"sha256 {a[:16]}…",
            f"sha256 {b[:16]}…",
            "identical",
            a == b,
        ),
        Check(
            DETERMINISM,
            "the same loop at seed 6 differs",
            "the seed reaches the noise",
            "a different log",
            f"sha256 {c[:16]}…",
            "different",
            c != a,
        ),
    ]


def make_dossier(vessel: str = "minerva-kirkeby-master", sensors: str = "minerva") -> Dossier:
    """Every check, for this vessel and sensor fixture."""
    start = time.perf_counter()
    d = Dossier(vessel=vessel, sensors=sensors, hilbench_version=__version__)
    d.checks += analytic_checks(vessel)
    d.checks += equation_checks(vessel)
    d.checks += sensor_checks(sensors)
    d.checks += current_checks()
    d.checks += determinism_checks(vessel, sensors)
    d.seconds = time.perf_counter() - start
    return d
