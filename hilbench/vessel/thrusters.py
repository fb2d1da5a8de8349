"""Fixed thrusters: command -> shaft speed -> thrust, and tau = T f (thesis 3.1.9, 3.2.2).

One step of the model, per thruster, in this order (docs/thrusters.md):

  1. command c clipped to [-1, 1]; |c| below the dead band is 0
  2. commanded shaft speed n_c = sign(c) sqrt(|c|) n_max, so bollard thrust is linear in c
     (a control system allocates force f and sends c = f / f_max)
  3. rate limit on the reference: |n_ref,k+1 - n_ref,k| <= R h
  4. first-order shaft dynamics T n_dot = n_ref - n, exact over the step:
     n_{k+1} = n_ref + (n_k - n_ref) e^{-h/T}
  5. thrust T = rho D^4 K_T(J) |n| n, K_T forward or reverse by the sign of n, with the
     advance ratio J = V_a / (|n| D) from the axial inflow V_a of the water at the thruster:
     K_T(J) = K_T0 - a max(J, 0), never below 0 (Fossen 2011 section 6.7; Carlton ch. 6)
  6. shaft torque Q = rho D^5 K_Q |n| n, shaft power P = 2 pi n Q, electrical P / eta

Without supply power the drive is off: the reference drops to 0, the shaft coasts down with
its time constant and draws nothing.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hilbench.control.contract import ThrusterInfo
from hilbench.frames import RHO_SEAWATER
from hilbench.vessel.thruster_failures import NOMINAL, Effect, effect_of, parse_params
from hilbench.vessel.thruster_params import PropulsionParams, ThrusterParams
from hilbench.yamlload import InputError, Problem, load_model

Array = npt.NDArray[np.float64]

PROPULSION_DIR = Path(__file__).resolve().parents[2] / "fixtures" / "propulsion"


def load_propulsion(name_or_path: str | Path) -> PropulsionParams:
    """A propulsion fixture by name (file stem under fixtures/propulsion/) or by path."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or len(p.parts) > 1:
        return load_model(PropulsionParams, p)
    path = PROPULSION_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        known = ", ".join(sorted(f.stem for f in PROPULSION_DIR.glob("*.yaml")))
        message = f"unknown propulsion fixture {str(name_or_path)!r}; known fixtures are {known}"
        raise InputError([Problem(str(name_or_path), None, "", message)])
    return load_model(PropulsionParams, path)


def unit_direction(t: ThrusterParams) -> Array:
    d = np.asarray(t.direction, dtype=float)
    return d / np.linalg.norm(d)


def thrust_configuration(thrusters: list[ThrusterParams]) -> Array:
    """T(alpha), 6 x n: column i is [d_i; r_i x d_i] (Fossen 2011 eq. 11.6), tau = T f."""
    columns = []
    for t in thrusters:
        d = unit_direction(t)
        r = np.asarray(t.position, dtype=float)
        columns.append(np.concatenate([d, np.cross(r, d)]))
    return np.column_stack(columns)


def bollard_thrust(D: float, K_T: float, n: float, rho: float = RHO_SEAWATER) -> float:
    """N, T = rho D^4 K_T |n| n at J = 0."""
    return rho * D**4 * K_T * abs(n) * n


class ThrusterBank:
    """All thrusters of a vessel, stepped together; arrays are in `ids` order."""

    def __init__(
        self, thrusters: list[ThrusterParams], rng: np.random.Generator, rho: float = RHO_SEAWATER
    ) -> None:
        if not thrusters:
            raise ValueError("a thruster bank needs at least one thruster")
        ids = [t.id for t in thrusters]
        if len(set(ids)) != len(ids):
            raise ValueError(f"thruster ids must be unique, got {ids}")
        self.params = list(thrusters)
        self.ids: list[str] = ids
        self._index = {tid: i for i, tid in enumerate(ids)}
        self._rng = rng
        self.rho = rho
        self.T = thrust_configuration(self.params)
        self.directions = self.T[:3, :].T.copy()  # n x 3, unit
        self.positions = np.array([t.position for t in thrusters], dtype=float)  # n x 3

        def col(name: str) -> Array:
            return np.array([getattr(t, name) for t in thrusters], dtype=float)

        self.D, self.n_max, self.rate_limit = col("diameter"), col("max_speed"), col("rate_limit")
        self.time_constant, self.dead_band = col("time_constant"), col("dead_band")
        self.K_T_forward, self.K_T_reverse = col("K_T_forward"), col("K_T_reverse")
        self.K_Q_forward, self.K_Q_reverse = col("K_Q_forward"), col("K_Q_reverse")
        self.inflow_slope, self.efficiency = col("inflow_slope"), col("efficiency")
        self.max_thrust_forward = rho * self.D**4 * self.K_T_forward * self.n_max**2
        self.max_thrust_reverse = rho * self.D**4 * self.K_T_reverse * self.n_max**2

        n = len(thrusters)
        self.t = 0.0  # s, the bank's own clock, advanced by step()
        self.reference = np.zeros(n)  # rev/s, rate-limited speed reference n_ref
        self._shaft = np.zeros(n)  # rev/s, the first-order shaft state
        self.speed = np.zeros(n)  # rev/s, actual shaft speed (with oscillation/noise)
        self.thrust = np.zeros(n)  # N
        self._V_a = np.zeros(n)  # m/s, axial inflow in the last step
        self._rho_D3 = rho * self.D**3
        self._time_constant = self.time_constant.copy()  # with any 'slow' factor applied
        self._decay_h, self._decay = math.nan, np.ones(n)  # exp(-h / T), cached per h
        self.shaft_power = np.zeros(n)  # W
        self.electrical_power = np.zeros(n)  # W
        self._failures: dict[str, tuple[str, float]] = {}  # id -> (mode, t injected)
        self._effects: list[Effect] = [NOMINAL] * n
        self._noise = np.zeros(n)  # rev/s, state of each noisy thruster's noise process
        self.failure_events: list[tuple[float, str, str]] = []  # (t, id, "begin <mode>"|...)

    # -- what a control system may know -------------------------------------------------
    def info(self) -> tuple[ThrusterInfo, ...]:
        return tuple(
            ThrusterInfo(
                id=tid,
                position=self.positions[i].copy(),
                direction=self.directions[i].copy(),
                max_thrust_forward=float(self.max_thrust_forward[i]),
                max_thrust_reverse=float(self.max_thrust_reverse[i]),
            )
            for i, tid in enumerate(self.ids)
        )

    # -- the model ------------------------------------------------------------------------
    def commanded_speed(self, commands: Array) -> Array:
        """Stages 1-2: normalised command -> commanded shaft speed n_c (rev/s)."""
        c = np.minimum(np.maximum(commands, -1.0), 1.0)
        c = c * (np.abs(c) >= self.dead_band)
        return np.sign(c) * np.sqrt(np.abs(c)) * self.n_max

    def axial_inflow(self, nu_r: Array) -> Array:
        """m/s, V_a = d . (v_r + omega x r) of each thruster through the water.

        d . (v + omega x r) = d . v + omega . (r x d), which is column i of T(alpha) applied
        to nu_r: V_a = T^T nu_r.
        """
        return self.T.T @ nu_r

    def thrust_from_speed(self, n: Array, V_a: Array) -> Array:
        """Stage 5: T = rho D^4 K_T(J) |n| n with K_T(J) = max(K_T0 - a max(J, 0), 0).

        J = sign(n) V_a / (|n| D): inflow along the thrust unloads the propeller. Multiplying
        out, rho D^4 K_T(J) |n| n = rho D^3 n max(K_T0 D |n| - a max(sign(n) V_a, 0), 0),
        the form used here because it stays finite as n -> 0.
        """
        K_T0 = np.where(n >= 0.0, self.K_T_forward, self.K_T_reverse)
        unloading = np.maximum(np.sign(n) * V_a, 0.0)
        K_T_D_n = np.maximum(K_T0 * self.D * np.abs(n) - self.inflow_slope * unloading, 0.0)
        return self._rho_D3 * n * K_T_D_n

    def shaft_power_from_speed(self, n: Array) -> Array:
        """Stage 6: P = 2 pi n Q, Q = rho D^5 K_Q |n| n (bollard K_Q)."""
        K_Q = np.where(n >= 0.0, self.K_Q_forward, self.K_Q_reverse)
        Q = self.rho * self.D**5 * K_Q * np.abs(n) * n
        return 2.0 * math.pi * n * Q

    @property
    def advance_ratio(self) -> Array:
        """J = sign(n) V_a / (|n| D) of the last step (0 where the shaft stands still)."""
        absn = np.abs(self.speed)
        spinning = absn > 1e-9
        return np.where(
            spinning,
            np.sign(self.speed) * self._V_a / (np.where(spinning, absn, 1.0) * self.D),
            0.0,
        )

    def step(self, h: float, commands: Array, nu_r: Array, powered: bool) -> Array:
        """Advance every thruster over h; returns thrust [N] in `ids` order.

        commands: normalised [-1, 1] in id order; nu_r: BODY velocity relative to the water.
        """
        commands = np.asarray(commands, dtype=float)
        if commands.shape != self.n_max.shape:
            raise ValueError(f"expected {len(self.ids)} thruster commands, got {commands.shape}")
        if not math.isfinite(float(commands.sum())):
            self._refuse_non_finite(commands)
        if h <= 0.0:
            raise ValueError(f"step h must be positive, got {h}")
        n_c = self.commanded_speed(commands)
        if self._failures:
            n_c = self._failed_commands(n_c)
        if powered:
            step_max = self.rate_limit * h  # stage 3
            dn = np.minimum(np.maximum(n_c - self.reference, -step_max), step_max)
            self.reference = self.reference + dn
        else:
            self.reference = np.zeros_like(self.reference)  # drive off: no reference
        if h != self._decay_h:
            self._decay_h, self._decay = h, np.exp(-h / self._time_constant)
        self._shaft = self.reference + (self._shaft - self.reference) * self._decay  # stage 4
        self.t += h
        n: Array = self._shaft
        thrust_factor: Array | float = 1.0
        drive_off: Array | bool = not powered
        if self._failures:
            n, thrust_factor, drive_off = self._failed_shaft(h, powered)
        self.speed = np.minimum(np.maximum(n, -self.n_max), self.n_max)
        self._V_a = self.axial_inflow(np.asarray(nu_r, dtype=float))
        self.thrust = self.thrust_from_speed(self.speed, self._V_a) * thrust_factor
        self.shaft_power = np.where(drive_off, 0.0, self.shaft_power_from_speed(self.speed))
        self.electrical_power = self.shaft_power / self.efficiency
        return self.thrust.copy()

    def _refuse_non_finite(self, commands: Array) -> None:
        bad = [self.ids[i] for i in np.flatnonzero(~np.isfinite(commands))]
        if bad:
            raise ValueError(f"non-finite command for thruster(s) {', '.join(bad)}")

    def _failed_commands(self, n_c: Array) -> Array:
        """Failures acting before the rate limit: held reference, reversal, drive off."""
        n_c = n_c.copy()
        for i, e in enumerate(self._effects):
            if not math.isnan(e.hold_reference):
                n_c[i] = e.hold_reference
            n_c[i] *= e.command_sign
            if e.drive_off:
                n_c[i] = 0.0
        return n_c

    def _failed_shaft(self, h: float, powered: bool) -> tuple[Array, Array, Array]:
        """Failures acting on the shaft and the thrust: stuck, disturbances, reduced, loss."""
        n = self._shaft.copy()
        thrust_factor = np.ones_like(n)
        drive_off = np.full(n.shape, not powered)
        for i, e in enumerate(self._effects):
            if e is NOMINAL:
                continue
            if not math.isnan(e.stuck_speed) and powered:
                self._shaft[i] = n[i] = e.stuck_speed
            n[i] += self._disturbance(i, e, h)
            thrust_factor[i] = e.thrust_factor
            drive_off[i] |= e.drive_off
        return n, thrust_factor, drive_off

    def _disturbance(self, i: int, e: Effect, h: float) -> float:
        """rev/s added to the shaft speed by an oscillating or noisy failure."""
        if e.oscillation_amplitude > 0.0:
            t0 = self._failures[self.ids[i]][1]
            return e.oscillation_amplitude * math.sin(
                2.0 * math.pi * e.oscillation_frequency * (self.t - t0)  # t: end of step
            )
        if e.noise_std > 0.0:
            # exact first-order Gauss-Markov with stationary std noise_std (as eq. 3.20)
            phi = math.exp(-e.noise_mu * h)
            self._noise[i] = phi * self._noise[i] + e.noise_std * math.sqrt(
                1.0 - phi * phi
            ) * float(self._rng.standard_normal())
            return float(self._noise[i])
        return 0.0

    @property
    def tau(self) -> Array:
        """Generalised thrust force tau = T f from the last step's thrust (thesis eq. 3.16)."""
        return self.T @ self.thrust

    # -- failures -----------------------------------------------------------------------
    def inject(self, id: str, mode: str, params: dict[str, Any], t: float) -> None:
        """Start failure `mode` on thruster `id` at time t (replaces any active one)."""
        i = self._require(id)
        parsed = parse_params(mode, params)
        if id in self._failures:
            self.failure_events.append((t, id, f"end {self._failures[id][0]}"))
        self._effects[i] = effect_of(
            mode, parsed, float(self.n_max[i]), float(self._shaft[i]), float(self.reference[i])
        )
        self._noise[i] = 0.0
        self._failures[id] = (mode, t)
        self._refresh_time_constants()
        self.failure_events.append((t, id, f"begin {mode}"))

    def clear(self, id: str, t: float) -> None:
        """End the failure on thruster `id` at time t; the nominal model continues from here."""
        i = self._require(id)
        if id not in self._failures:
            raise ValueError(f"thruster {id!r} has no active failure to clear")
        mode, _ = self._failures.pop(id)
        self._effects[i] = NOMINAL
        self._noise[i] = 0.0
        self._refresh_time_constants()
        self.failure_events.append((t, id, f"end {mode}"))

    def _refresh_time_constants(self) -> None:
        factors = np.array([e.time_constant_factor for e in self._effects])
        self._time_constant = self.time_constant * factors
        self._decay_h = math.nan

    def active_failures(self) -> dict[str, str]:
        return {tid: mode for tid, (mode, _) in self._failures.items()}

    def _require(self, id: str) -> int:
        if id not in self._index:
            raise ValueError(f"unknown thruster {id!r}; known thrusters are {', '.join(self.ids)}")
        return self._index[id]
