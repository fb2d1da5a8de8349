"""Fixed thrusters: command -> shaft speed -> thrust, and tau = T f (thesis 3.1.9, 3.2.2).

One step of the model, per thruster, in this order (docs/thrusters.md):

  1. command c clipped to [-1, 1]; |c| below the dead band is 0
  2. commanded shaft speed n_c = c n_max: the command is a shaft-speed command, as Njord's
     (thesis 4.4: the simulator "will get the commanded thrust in propeller speed"), so
     bollard thrust is c |c| T_max and a control system sends c = sign(f) sqrt(|f| / T_max)
  3. rate limit on the reference: |n_ref,k+1 - n_ref,k| <= R h
  4. first-order shaft dynamics T n_dot = n_ref - n, exact over the step:
     n_{k+1} = n_ref + (n_k - n_ref) e^{-h/T}
  5. thrust T = rho D^4 K_T(J) |n| n, K_T forward or reverse by the sign of n, with the
     advance ratio J = V_a / (|n| D) from the axial inflow V_a of the water at the thruster:
     K_T(J) = K_T0 - a max(J, 0), never below 0 (Fossen 2011 ch. 12; Carlton, Marine
     Propellers and Propulsion)
  6. shaft torque Q = rho D^5 K_Q |n| n, shaft power P = 2 pi n Q, electrical P / eta

Without supply power the drive is off: the reference drops to 0, the shaft coasts down with
its time constant and draws nothing.

`ThrusterBank.step` runs every plant step, so it calls one compiled kernel (`_step_kernel`,
numba) that loops over the thrusters in scalars. The readable numpy form of each stage
(`commanded_speed`, `axial_inflow`, `thrust_from_speed`, `shaft_power_from_speed`) stays
beside it as the oracle; tests/vessel/test_thrusters.py checks the kernel against it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numba
import numpy as np
import numpy.typing as npt

from hilbench.control.contract import ThrusterInfo
from hilbench.frames import RHO_SEAWATER
from hilbench.project import FixtureError, resolve_fixture, shipped_fixtures
from hilbench.vessel.thruster_failures import NOMINAL, Effect, effect_of, parse_params
from hilbench.vessel.thruster_params import PropulsionParams, ThrusterParams
from hilbench.yamlload import InputError, Problem, load_model

Array = npt.NDArray[np.float64]

PROPULSION_DIR = shipped_fixtures() / "propulsion"  # the shipped ones; see hilbench.project


def load_propulsion(name_or_path: str | Path) -> PropulsionParams:
    """A propulsion fixture by name (along hilbench.project's search path) or by path (a
    test case's is resolved with its context first and given here as a Path)."""
    try:
        path = resolve_fixture("propulsion", name_or_path)
    except FixtureError as exc:
        raise InputError([Problem(str(name_or_path), None, "", str(exc))]) from None
    return load_model(PropulsionParams, path)


def unit_direction(t: ThrusterParams) -> Array:
    d = np.asarray(t.direction, dtype=float)
    return d / np.linalg.norm(d)


def thrust_configuration(thrusters: list[ThrusterParams]) -> Array:
    """T(alpha), 6 x n: column i is [d_i; r_i x d_i] (Fossen 2011 ch. 12), tau = T f."""
    columns = []
    for t in thrusters:
        d = unit_direction(t)
        r = np.asarray(t.position, dtype=float)
        columns.append(np.concatenate([d, np.cross(r, d)]))
    return np.column_stack(columns)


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
        self._rho_D3 = rho * self.D**3

        n = len(thrusters)
        self.t = 0.0  # s, the bank's own clock, advanced by step()
        # kernel inputs: parameter rows (_P_* below), failure effects, state, cached decay
        rows = [self.n_max, self.dead_band, self.rate_limit, self.K_T_forward, self.K_T_reverse]
        rows += [self.K_Q_forward, self.K_Q_reverse, self.inflow_slope, self.D, self.efficiency]
        self._P = np.array(rows)
        self._E = np.zeros((_E_ROWS, n))  # failure effects, see _refresh_effects
        self._S = np.zeros((2, n))  # state: rate-limited reference n_ref, shaft speed
        self._time_constant = self.time_constant.copy()  # with any 'slow' factor applied
        self._decay_h, self._decay = math.nan, np.ones(n)  # exp(-h / T), cached per h
        # after each step (rows of a fresh array every step, so they are safe to keep):
        self.speed = np.zeros(n)  # rev/s, shaft speed n (with an oscillating/noisy failure)
        self.thrust = np.zeros(n)  # N, along each thruster's direction
        self.shaft_power = np.zeros(n)  # W, P = 2 pi n Q
        self.electrical_power = np.zeros(n)  # W, drawn from the supply: P / eta, 0 drive off
        self._V_a = np.zeros(n)  # m/s, axial inflow
        self._failures: dict[str, tuple[str, float]] = {}  # id -> (mode, t injected)
        self._effects: list[Effect] = [NOMINAL] * n
        self._disturbed = False  # an oscillating or noisy failure is active
        self._noise = np.zeros(n)  # rev/s, state of each noisy thruster's noise process
        self.failure_events: list[tuple[float, str, str]] = []  # (t, id, "begin <mode>"|...)
        self._refresh_effects()

    @property
    def reference(self) -> Array:
        """rev/s, the rate-limited speed reference n_ref."""
        return self._S[0].copy()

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
        return c * self.n_max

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
        n, V_a = self.speed, self._V_a
        absn = np.abs(n)
        spinning = absn > 1e-9
        return np.where(spinning, np.sign(n) * V_a / (np.where(spinning, absn, 1.0) * self.D), 0.0)

    def step(self, h: float, commands: Array, nu_r: Array, powered: bool) -> Array:
        """Advance every thruster over h; returns thrust [N] in `ids` order.

        commands: normalised [-1, 1] in id order; nu_r: BODY velocity relative to the water.
        """
        commands = np.asarray(commands, dtype=float)
        if commands.shape != self.n_max.shape:
            raise ValueError(f"expected {len(self.ids)} thruster commands, got {commands.shape}")
        if h <= 0.0:
            raise ValueError(f"step h must be positive, got {h}")
        if not all(math.isfinite(x) for x in commands.tolist()):
            bad = [self.ids[i] for i in np.flatnonzero(~np.isfinite(commands))]
            raise ValueError(f"non-finite command for thruster(s) {', '.join(bad)}")
        if h != self._decay_h:
            self._decay_h, self._decay = h, np.exp(-h / self._time_constant)
        self.t += h
        if self._disturbed:
            self._E[_E_DISTURBANCE] = [
                self._disturbance(i, e, h) for i, e in enumerate(self._effects)
            ]
        out = np.empty((5, len(self.ids)))
        _step_kernel(
            h, commands, np.asarray(nu_r, dtype=float), bool(powered), self._P, self._E,
            self.T, self._decay, self._S, out, self.rho,
        )  # fmt: skip
        self.speed, self.thrust, self.shaft_power, self.electrical_power, self._V_a = out
        return self.thrust

    def _disturbance(self, i: int, e: Effect, h: float) -> float:
        """rev/s added to the shaft speed at the end of this step by an oscillating or noisy
        failure (self.t is already the end of the step)."""
        if e.oscillation_amplitude > 0.0:
            t0 = self._failures[self.ids[i]][1]
            phase = 2.0 * math.pi * e.oscillation_frequency * (self.t - t0)
            return e.oscillation_amplitude * math.sin(phase)
        if e.noise_std > 0.0:
            # exact first-order Gauss-Markov with stationary std noise_std (as eq. 3.20)
            phi = math.exp(-e.noise_mu * h)
            w = float(self._rng.standard_normal())
            self._noise[i] = phi * self._noise[i] + e.noise_std * math.sqrt(1.0 - phi * phi) * w
            return float(self._noise[i])
        return 0.0

    def log_row(self) -> dict[str, float]:
        """Per-thruster signals beside the loop's speed and thrust columns (SI units)."""
        row: dict[str, float] = {}
        ref, J = self._S[0], self.advance_ratio
        for i, tid in enumerate(self.ids):
            row[f"thruster.{tid}.reference"] = float(ref[i])
            row[f"thruster.{tid}.advance_ratio"] = float(J[i])
            row[f"thruster.{tid}.shaft_power"] = float(self.shaft_power[i])
            row[f"thruster.{tid}.electrical_power"] = float(self.electrical_power[i])
        return row

    @property
    def tau(self) -> Array:
        """Generalised thrust force tau = T f from the last step's thrust (thesis eq. 3.16)."""
        return self.T @ self.thrust

    # -- failures -----------------------------------------------------------------------
    def check_failure(self, id: str, mode: str, params: dict[str, Any]) -> None:
        """Raise ValueError (naming the thruster, mode or parameter) if inject() would; for
        a test-case builder to report a bad failure event before the run starts."""
        self._require(id)
        parse_params(mode, params)

    def inject(self, id: str, mode: str, params: dict[str, Any], t: float) -> None:
        """Start failure `mode` on thruster `id` at time t (replaces any active one)."""
        i = self._require(id)
        parsed = parse_params(mode, params)
        if id in self._failures:
            self.failure_events.append((t, id, f"end {self._failures[id][0]}"))
        self._effects[i] = effect_of(
            mode, parsed, float(self.n_max[i]), float(self._S[1, i]), float(self._S[0, i])
        )
        self._noise[i] = 0.0
        self._failures[id] = (mode, t)
        self._refresh_effects()
        self.failure_events.append((t, id, f"begin {mode}"))

    def clear(self, id: str, t: float) -> None:
        """End the failure on thruster `id` at time t; the nominal model continues from here."""
        i = self._require(id)
        if id not in self._failures:
            raise ValueError(f"thruster {id!r} has no active failure to clear")
        mode, _ = self._failures.pop(id)
        self._effects[i] = NOMINAL
        self._noise[i] = 0.0
        self._refresh_effects()
        self.failure_events.append((t, id, f"end {mode}"))

    def _refresh_effects(self) -> None:
        """Pack the active failures' effects into the kernel's rows (see _E_* below)."""
        fx = self._effects
        self._E[_E_HOLD] = [e.hold_reference for e in fx]
        self._E[_E_SIGN] = [e.command_sign for e in fx]
        self._E[_E_DRIVE_OFF] = [1.0 if e.drive_off else 0.0 for e in fx]
        self._E[_E_STUCK] = [e.stuck_speed for e in fx]
        self._E[_E_THRUST_FACTOR] = [e.thrust_factor for e in fx]
        self._E[_E_DISTURBANCE] = 0.0
        self._disturbed = any(e.oscillation_amplitude > 0 or e.noise_std > 0 for e in fx)
        self._time_constant = self.time_constant * np.array([e.time_constant_factor for e in fx])
        self._decay_h = math.nan

    def active_failures(self) -> dict[str, str]:
        return {tid: mode for tid, (mode, _) in self._failures.items()}

    def _require(self, id: str) -> int:
        if id not in self._index:
            raise ValueError(f"unknown thruster {id!r}; known thrusters are {', '.join(self.ids)}")
        return self._index[id]


# rows of the kernel's parameter array P (in __init__) and failure-effect array E
_P_N_MAX, _P_DEAD_BAND, _P_RATE, _P_KT_FWD, _P_KT_REV = 0, 1, 2, 3, 4
_P_KQ_FWD, _P_KQ_REV, _P_INFLOW, _P_D, _P_EFF = 5, 6, 7, 8, 9
_E_HOLD, _E_SIGN, _E_DRIVE_OFF, _E_STUCK, _E_THRUST_FACTOR, _E_DISTURBANCE = range(6)
_E_ROWS = 6


@numba.njit(cache=True)
def _step_kernel(h, c, nu_r, powered, P, E, T, decay, S, out, rho):  # type: ignore[no-untyped-def]
    """One step of every thruster, stages 1-6 of the module docstring, in scalars.

    S (state: reference, shaft) is updated in place; out receives speed, thrust, shaft
    power, electrical power and V_a. The caller has checked that c is finite.
    """
    for i in range(c.shape[0]):
        # 1-2: clip, dead band, command -> commanded shaft speed
        ci = min(max(c[i], -1.0), 1.0)
        if abs(ci) < P[_P_DEAD_BAND, i]:
            ci = 0.0
        n_c = ci * P[_P_N_MAX, i]
        # failures before the rate limit: held reference, reversed wiring, drive off
        if not math.isnan(E[_E_HOLD, i]):
            n_c = E[_E_HOLD, i]
        n_c *= E[_E_SIGN, i]
        drive_off = E[_E_DRIVE_OFF, i] != 0.0
        if drive_off:
            n_c = 0.0
        # 3: rate limit (no supply: drive off, no reference)
        if powered:
            step_max = P[_P_RATE, i] * h
            S[0, i] += min(max(n_c - S[0, i], -step_max), step_max)
        else:
            S[0, i] = 0.0
        # 4: first-order shaft lag, exact over the step
        S[1, i] = S[0, i] + (S[1, i] - S[0, i]) * decay[i]
        if powered and not math.isnan(E[_E_STUCK, i]):
            S[1, i] = E[_E_STUCK, i]
        n_max = P[_P_N_MAX, i]
        n = min(max(S[1, i] + E[_E_DISTURBANCE, i], -n_max), n_max)
        # 5: thrust with inflow loss, T = rho D^3 n max(K_T0 D |n| - a max(sign(n) V_a, 0), 0)
        V_a = 0.0
        for j in range(6):
            V_a += T[j, i] * nu_r[j]  # V_a = T^T nu_r
        D = P[_P_D, i]
        if n >= 0.0:
            K_T0, K_Q = P[_P_KT_FWD, i], P[_P_KQ_FWD, i]
        else:
            K_T0, K_Q = P[_P_KT_REV, i], P[_P_KQ_REV, i]
        unloading = 0.0
        if n > 0.0:
            unloading = max(V_a, 0.0)
        elif n < 0.0:
            unloading = max(-V_a, 0.0)
        K_T_D_n = max(K_T0 * D * abs(n) - P[_P_INFLOW, i] * unloading, 0.0)
        thrust = rho * D**3 * n * K_T_D_n * E[_E_THRUST_FACTOR, i]
        # 6: shaft power 2 pi n Q, Q = rho D^5 K_Q |n| n
        P_shaft = 0.0
        if powered and not drive_off:
            P_shaft = 2.0 * math.pi * n * (rho * D**5 * K_Q * abs(n) * n)
        out[0, i] = n
        out[1, i] = thrust
        out[2, i] = P_shaft
        out[3, i] = P_shaft / P[_P_EFF, i]
        out[4, i] = V_a
