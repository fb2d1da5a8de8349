"""The plant the closed loop steps: a vessel parameter set, its uncertainty, RK4 on eq. 3.17-3.18.

State x = [eta, nu] (12,), eta in NED, nu in BODY. `Plant.step` advances one fixed step h
with thrust, current (NED, held over the step), waves and the ship's position for the
umbilical held constant; after it, `breakdown` and `nu_dot` describe the forces and the
acceleration at the state the step started from (time t).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import numpy.typing as npt

from hilbench.control.contract import NominalModel
from hilbench.environment.umbilical import CurrentProfile, umbilical_mooring, umbilical_morison
from hilbench.frames import RHO_SEAWATER, G, Mat6, Vec3, Vec6
from hilbench.vessel import kernel
from hilbench.vessel.dynamics import PlantModel, UmbilicalForce, WaveComponents
from hilbench.vessel.params import MooringUmbilical, MorisonUmbilical, VesselParams
from hilbench.vessel.uncertainty import UncertaintyFactors

Vec = npt.NDArray[np.float64]

BREAKDOWN_TERMS: tuple[str, ...] = kernel.BREAKDOWN_TERMS
"""Force terms on the vehicle, BODY, each 6 components [X, Y, Z, K, M, N] (N, N m), signed as
forces acting on the vehicle (right-hand side of eq. 3.18):

- thrust: tau from the thrusters
- damping_linear: -D_L nu_r (or -A.5 in surge/sway when selected)
- damping_nonlinear: -D_NL(nu_r) nu_r
- coriolis_rigid_body: -C_RB(nu) nu
- coriolis_added_mass: -C_A(nu_r) nu_r
- restoring: -g(eta)
- umbilical: tau_umbilical
- waves: tau_wave, Froude-Krylov plus added-mass inertia of the wave particle acceleration
- current_inertia: M_A [-omega x nu_c1; 0], the water's velocity (current plus wave
  particle velocity) turning in BODY as the vehicle turns (part of M_A nu_r_dot)
- environment_total: the sum of all terms but thrust (the thesis's figure 5.28, with signs)

So (M_RB + M_A) nu_dot = thrust + environment_total.
"""

DEFAULT_STEP = 0.05  # s; chosen by the convergence test in tests/vessel (see docs/models.md)

MAX_PITCH = math.radians(85.0)  # Tzyx is singular at 90 deg
MAX_SPEED = 20.0  # m/s, no ROV moves at this speed
MAX_RATE = 20.0  # rad/s
STATE_NAMES = ("north", "east", "down", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r")


class PlantDiverged(RuntimeError):  # noqa: N818 (the name the sim loop expects)
    """The state left physical bounds or became non-finite."""

    def __init__(self, state: str, value: float, t: float, reason: str) -> None:
        self.state, self.value, self.t = state, value, t
        super().__init__(f"plant diverged at t = {t:.3f} s: {state} = {value:.6g} ({reason})")


class ForceBreakdown:
    """Read-only, dict-like view of the force terms (rows of a preallocated array)."""

    def __init__(self, array: Vec) -> None:
        self._array = array  # a view into the plant's buffer, overwritten by each step

    @property
    def array(self) -> Vec:
        """Shape (len(BREAKDOWN_TERMS), 6), row order BREAKDOWN_TERMS. Overwritten each step."""
        return self._array

    def __getitem__(self, term: str) -> Vec:
        return self._array[BREAKDOWN_TERMS.index(term)]

    def __iter__(self) -> Iterator[str]:
        return iter(BREAKDOWN_TERMS)

    def __len__(self) -> int:
        return len(BREAKDOWN_TERMS)

    def keys(self) -> tuple[str, ...]:
        return BREAKDOWN_TERMS

    def items(self) -> Iterator[tuple[str, Vec]]:
        return zip(BREAKDOWN_TERMS, self._array, strict=True)

    def as_dict(self) -> dict[str, list[float]]:
        return {name: row.tolist() for name, row in self.items()}


def apply_uncertainty(vessel: VesselParams, f: UncertaintyFactors) -> dict[str, Any]:
    """The plant's parameters: the vessel's, each multiplied by its factor."""
    return {
        "M_RB": f.mass * vessel.M_RB_matrix(),
        "M_A": f.M_A * vessel.M_A_matrix(),
        "D_L": f.D_L * vessel.D_L_matrix(),
        "D_NL": f.D_NL * vessel.D_NL_coefficients(),
        "W": f.mass * vessel.W,
        "B": f.buoyancy * vessel.B,
    }


def nominal_model(vessel: VesselParams) -> NominalModel:
    """The vessel as a control system may know it (no uncertainty)."""
    return NominalModel(
        name=vessel.name,
        M_RB=vessel.M_RB_matrix(),
        M_A=vessel.M_A_matrix(),
        D_L=vessel.D_L_matrix(),
        D_NL=vessel.D_NL_coefficients(),
        W=vessel.W,
        B=vessel.B,
        r_g=vessel.r_g,
        r_b=vessel.r_b,
    )


class Plant:
    """The simulated vehicle. Holds parameters only; the state is passed in and returned."""

    def __init__(self, vessel: VesselParams, factors: UncertaintyFactors | None = None) -> None:
        self.vessel = vessel
        self.factors = factors if factors is not None else UncertaintyFactors()
        p = apply_uncertainty(vessel, self.factors)
        self.M_RB: Mat6 = p["M_RB"]
        self.M_A: Mat6 = p["M_A"]
        self.M: Mat6 = self.M_RB + self.M_A
        if np.linalg.eigvalsh(0.5 * (self.M + self.M.T)).min() <= 0:
            raise ValueError(
                f"{vessel.name}: M_RB + M_A is not positive definite after the uncertainty "
                "factors; narrow the spread"
            )
        self.D_L: Mat6 = p["D_L"]
        self.D_NL: Vec6 = p["D_NL"]
        self.W: float = p["W"]
        self.B: float = p["B"]
        self.r_g: Vec3 = vessel.r_g
        self.r_b: Vec3 = vessel.r_b
        self.default_step: float = DEFAULT_STEP
        # m above the surface the vehicle may rise before PlantDiverged (fixed at construction)
        self.surface_margin: float = vessel.dimensions.height
        self.model = self._oracle_model()
        self._params = kernel.pack_params(
            self.M_RB,
            self.M_A,
            self.D_L,
            self.D_NL,
            self.W,
            self.B,
            self.r_g,
            self.r_b,
            self.B / (RHO_SEAWATER * G),
            vessel.damping,
            vessel.umbilical,
            bounds=(MAX_PITCH, -self.surface_margin, MAX_SPEED, MAX_RATE),
            height=vessel.dimensions.height,
        )
        self._Minv = np.linalg.inv(self.M)
        # forces[0]: the breakdown of the last step; forces[1]: the kernel's scratch
        self._forces = np.zeros((2, len(BREAKDOWN_TERMS), 6))
        self._breakdown = ForceBreakdown(self._forces[0])
        # BODY acceleration at the start of the last step (zeros before the first step);
        # written in place by the kernel
        self.nu_dot: Vec6 = np.zeros(6)
        self._no_waves = np.zeros((len(kernel.WAVE_ROWS), 0))
        self._no_profile = np.zeros((0, 4))
        self._waves_source: tuple[Any, ...] = ()
        self._waves_packed = self._no_waves

    @property
    def breakdown(self) -> ForceBreakdown:
        """Force terms at the start of the last step (zeros before the first step); a view
        that the next step overwrites (copy what you keep)."""
        return self._breakdown

    @staticmethod
    def initial_state(eta0: Any, nu0: Any = None) -> Vec:
        """x = [eta, nu], shape (12,)."""
        eta = np.asarray(eta0, dtype=float).reshape(6)
        nu = np.zeros(6) if nu0 is None else np.asarray(nu0, dtype=float).reshape(6)
        return np.concatenate([eta, nu])

    def step(
        self,
        x: Vec,
        t: float,
        h: float,
        tau: Vec6,
        current_ned: Vec3,
        waves: WaveComponents | None = None,
        ship_ne: tuple[float, float] = (0.0, 0.0),
        current_profile: CurrentProfile | None = None,
    ) -> Vec:
        """Advance x from t to t + h by RK4 (compiled kernel); returns the new state.

        waves: components with arrays amplitude, omega, k, direction, phase (or None); they
        are packed for the kernel again whenever the object's arrays are replaced (not when
        an array is changed in place: wave components are constant over a run).
        current_profile (optional): depths (n,) and NED currents (n, 3) for the umbilical's
        drag integral; without it the current at the vehicle is taken over the whole cable.
        Raises PlantDiverged when an input or the new state is non-finite or out of bounds.
        """
        packed_waves = self._no_waves if waves is None else self._pack_waves(waves)
        profile = self._profile_array(current_profile)
        out = np.empty(12)
        status = kernel.rk4_step(
            np.asarray(x, dtype=np.float64),
            float(t),
            float(h),
            np.asarray(tau, dtype=np.float64),
            np.asarray(current_ned, dtype=np.float64),
            packed_waves,
            float(ship_ne[0]),
            float(ship_ne[1]),
            profile,
            self._params,
            self._Minv,
            out,
            self._forces,
            self.nu_dot,
        )
        if status != kernel.OK:
            raise self._diverged(status, x, tau, current_ned, out, t, h)
        return out

    def evaluate(
        self,
        x: Vec,
        t: float,
        tau: Vec6,
        current_ned: Vec3,
        waves: WaveComponents | None = None,
        ship_ne: tuple[float, float] = (0.0, 0.0),
        current_profile: CurrentProfile | None = None,
    ) -> None:
        """Set breakdown and nu_dot for the state x at time t, without stepping (e.g. to log
        the forces at the end of a step rather than at its start)."""
        kernel.evaluate(
            np.asarray(x, dtype=np.float64),
            float(t),
            np.asarray(tau, dtype=np.float64),
            np.asarray(current_ned, dtype=np.float64),
            self._no_waves if waves is None else self._pack_waves(waves),
            float(ship_ne[0]),
            float(ship_ne[1]),
            self._profile_array(current_profile),
            self._params,
            self._Minv,
            self._forces,
            self.nu_dot,
        )

    def _profile_array(self, current_profile: CurrentProfile | None) -> Vec:
        if current_profile is None:
            return self._no_profile
        depths = np.asarray(current_profile[0], dtype=np.float64).reshape(-1, 1)
        return np.ascontiguousarray(np.hstack([depths, current_profile[1]]), dtype=np.float64)

    def _pack_waves(self, waves: WaveComponents) -> Vec:
        """The (5, n) array the kernel reads, rebuilt only when the component arrays change
        (wave components are constant over a run; rebuilding costs more than the step)."""
        source = tuple(getattr(waves, name) for name in kernel.WAVE_ROWS)
        if len(source) != len(self._waves_source) or any(
            a is not b for a, b in zip(source, self._waves_source, strict=True)
        ):
            self._waves_packed = np.ascontiguousarray(np.vstack(source), dtype=np.float64)
            self._waves_source = source
        return self._waves_packed

    def _diverged(
        self, status: int, x: Vec, tau: Vec6, current: Vec3, out: Vec, t: float, h: float
    ) -> PlantDiverged:
        """The exception for a kernel status: which state (or input), its value, why."""
        if status >= kernel.BAD_CURRENT:
            i = status - kernel.BAD_CURRENT
            name = f"current_ned.{('north', 'east', 'down')[i]}"
            return PlantDiverged(name, float(current[i]), t, "not finite at the step start")
        if status >= kernel.BAD_TAU:
            i = status - kernel.BAD_TAU
            name = f"tau.{('X', 'Y', 'Z', 'K', 'M', 'N')[i]}"
            return PlantDiverged(name, float(tau[i]), t, "not finite at the step start")
        if status >= kernel.BAD_STATE:
            i = status - kernel.BAD_STATE
            return PlantDiverged(STATE_NAMES[i], float(x[i]), t, "not finite at the step start")
        value, t_end = float(out[status]), t + h
        if not math.isfinite(value):
            reason = "not finite"
        elif status == 4:
            reason = "|pitch| > 85 deg, J(eta) singular at 90"
        elif status == 2:
            reason = f"more than {self.surface_margin} m above the surface"
        elif status < 9:
            reason = f"|speed| > {MAX_SPEED} m/s"
        else:
            reason = f"|rate| > {MAX_RATE} rad/s"
        return PlantDiverged(STATE_NAMES[status], value, t_end, reason)

    def _oracle_model(self) -> PlantModel:
        """The same plant for the readable oracle (dynamics.py), used by tests."""
        u = self.vessel.umbilical
        umbilical: UmbilicalForce | None = None
        if isinstance(u, MorisonUmbilical):
            mor = u

            def umbilical(
                eta: Vec6, nu: Vec6, c: Vec3, ship: tuple[float, float], prof: Any
            ) -> Vec6:
                return umbilical_morison(
                    eta,
                    nu,
                    c,
                    mor.diameter,
                    mor.drag_coefficient,
                    mor.share_to_vehicle,
                    np.array(mor.attachment),
                    mor.cable_weight_per_metre,
                    mor.cable_weight_factor,
                    prof,
                )

        elif isinstance(u, MooringUmbilical):
            K = np.array(u.K_cd, dtype=float)

            def umbilical(
                eta: Vec6, nu: Vec6, c: Vec3, ship: tuple[float, float], prof: Any
            ) -> Vec6:
                return umbilical_mooring(eta, K, ship)

        d = self.vessel.damping
        kirk = d.kirkeby
        return PlantModel(
            M_RB=self.M_RB,
            M_A=self.M_A,
            D_L=self.D_L,
            D_NL=self.D_NL,
            W=self.W,
            B=self.B,
            r_g=self.r_g,
            r_b=self.r_b,
            displaced_volume=self.B / (RHO_SEAWATER * G),
            kirkeby=(
                (
                    kirk.gain_surge,
                    kirk.decay_surge_forward,
                    kirk.decay_surge_reverse,
                    kirk.gain_sway,
                    kirk.decay_sway,
                )
                if d.linear_model == "kirkeby_exponential"
                else None
            ),
            umbilical=umbilical,
            height=self.vessel.dimensions.height,
        )
