"""Vessel parameter sets (thesis appendix A) as validated data: `fixtures/vessels/<name>.yaml`.

A fixture gives the rigid-body inertia either as the printed matrix M_RB or as mass, CoG and
inertia (eq. 3.9); the added mass M_A; the damping D_L, D_NL (eq. 3.7, 3.11) with a scale
factor (A.9-A.10) or Kirkeby's exponential linear damping (A.5); weight, buoyancy, CoG and
CoB for the restoring forces g(eta) (Fossen 2011 eq. 4.6); and the umbilical (eq. 3.15, A.6,
or the mooring form A.11-A.12). Units are SI; matrices are 6x6 lists of rows.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PositiveFloat,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from hilbench.frames import RHO_SEAWATER, G, Mat3, Mat6, Vec3, Vec6, skew
from hilbench.project import FixtureError, resolve_fixture, shipped_fixtures
from hilbench.yamlload import InputError, Problem, read_yaml, validate

FIXTURE_DIR = shipped_fixtures() / "vessels"  # the shipped ones; see hilbench.project

SYMMETRY_TOLERANCE = 1e-6  # relative to the largest entry of the matrix
CONSISTENCY_TOLERANCE = 0.02  # relative mismatch between a printed M_RB and m, r_g, I_b

Row6 = tuple[float, float, float, float, float, float]
Matrix6 = tuple[Row6, Row6, Row6, Row6, Row6, Row6]
Row3 = tuple[float, float, float]
Matrix3 = tuple[Row3, Row3, Row3]


def _invalid(message: str) -> PydanticCustomError:
    """A validation error whose text is exactly `message` (no "Value error, " prefix)."""
    return PydanticCustomError("vessel_parameters", "{message}", {"message": message})


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Dimensions(_Strict):
    """Main dimensions of the vehicle (its bounding box)."""

    length: PositiveFloat = Field(description="m, along x (surge)")
    breadth: PositiveFloat = Field(description="m, along y (sway)")
    height: PositiveFloat = Field(description="m, along z (heave)")


class KirkebyLinearDamping(_Strict):
    """Exponentially decaying linear damping in surge and sway (thesis eq. A.5).

    tau_DL(1) = k_u d_NL,1 exp(-c u_r^2) u_r, with c = decay_surge_forward for u_r > 0 and
    decay_surge_reverse for u_r < 0; tau_DL(2) = k_v d_NL,2 exp(-c_v v_r^2) v_r. Heave, roll,
    pitch and yaw keep D_L. Defaults are A.5's numbers.
    """

    gain_surge: float = Field(0.8, ge=0, description="k_u, fraction of d_NL,1")
    decay_surge_forward: float = Field(2.0, ge=0, description="s^2/m^2, for u_r > 0")
    decay_surge_reverse: float = Field(1.0, ge=0, description="s^2/m^2, for u_r < 0")
    gain_sway: float = Field(0.5, ge=0, description="k_v, fraction of d_NL,2")
    decay_sway: float = Field(8.0, ge=0, description="s^2/m^2")


class Damping(_Strict):
    """Hydrodynamic damping D(nu_r) = D_L + D_NL(nu_r) (thesis eq. 3.7, 3.11)."""

    D_L: Matrix6 = Field(description="N s/m and N m s/rad, linear damping matrix as printed")
    D_NL: Row6 = Field(
        description="diagonal coefficients d_i of D_NL(nu_r) = diag(d_i |nu_r,i|), N s^2/m^2"
    )
    scale: float = Field(
        1.0, gt=0, description="factor on both D_L and D_NL (A.9-A.10 print 0.3); 1 = as given"
    )
    linear_model: Literal["standard", "kirkeby_exponential"] = Field(
        "standard", description="standard: D_L nu_r; kirkeby_exponential: A.5 in surge and sway"
    )
    kirkeby: KirkebyLinearDamping = Field(
        default_factory=lambda: KirkebyLinearDamping.model_validate({}),
        description="constants of A.5",
    )

    @field_validator("D_L")
    @classmethod
    def _dissipative(cls, D_L: Matrix6) -> Matrix6:
        D = np.array(D_L, dtype=float)
        for i in range(6):
            if D[i, i] < 0:
                raise _invalid(f"[{i}][{i}] = {D[i, i]:g}: must be >= 0 (damping dissipates)")
        smallest = float(np.linalg.eigvalsh(0.5 * (D + D.T)).min())
        if smallest < -1e-9 * max(1.0, float(np.abs(D).max())):
            raise _invalid(f"must be positive semi-definite; smallest eigenvalue {smallest:g}")
        return D_L

    @field_validator("D_NL")
    @classmethod
    def _non_negative(cls, D_NL: Row6) -> Row6:
        if any(d < 0 for d in D_NL):
            raise _invalid("coefficients must be >= 0 (damping dissipates energy)")
        return D_NL


class MorisonUmbilical(_Strict):
    """Morison drag on the umbilical integrated over its length (thesis eq. 3.13-3.15, A.6)."""

    model: Literal["morison"] = "morison"
    diameter: PositiveFloat = Field(description="m; Minerva 0.022 (A.1.1), SF 30k 0.027 (A.3)")
    drag_coefficient: PositiveFloat = Field(1.2, description="C_d, dimensionless (A.1.1, A.3)")
    share_to_vehicle: float = Field(
        0.5, ge=0, le=1, description="a, fraction of the cable's drag the vehicle carries (A.6)"
    )
    attachment: Row3 = Field(
        description="m, attachment point in BODY relative to the body origin; A.6's z_arm "
        "is its distance above the origin, so z = -z_arm (z down)"
    )
    cable_weight_per_metre: float = Field(
        0.0,
        description="w_cable of A.6 (N/m in water, negative = buoyant); A.1.1 prints -2.83e-3",
    )
    cable_weight_factor: float = Field(1.2, ge=0, description="the factor 1.2 of A.6's heave row")


class MooringUmbilical(_Strict):
    """The umbilical as a mooring line to the surface end (thesis eq. A.11-A.12)."""

    model: Literal["mooring"] = "mooring"
    K_cd: Matrix6 = Field(description="cable drag matrix of A.12, N/m and N m/rad")

    @field_validator("K_cd")
    @classmethod
    def _restoring(cls, K_cd: Matrix6) -> Matrix6:
        if any(K_cd[i][i] < 0 for i in range(6)):
            raise _invalid("diagonal entries must be >= 0 (a line pulls back)")
        return K_cd


Umbilical = MorisonUmbilical | MooringUmbilical


class VesselParams(_Strict):
    """One vessel parameter set. Derived matrices are methods; the fixture stays as printed.

    Field order matters: each check runs on a field after the fields it depends on.
    """

    name: str = Field(description="id, equal to the fixture's file stem")
    title: str = Field("", description="human name, e.g. 'ROV Minerva, Kirkeby master model'")
    source: str = Field(description="where the numbers come from, e.g. 'thesis A.1.1'")
    notes: str = Field(description="what was found checking the set for physical sense")
    propulsion: str = Field(
        description="propulsion fixture holding the thrusters: a name, or a path relative to "
        "this file"
    )
    sensors: str = Field(
        description="default sensor fixture: a name, or a path relative to this file"
    )
    dimensions: Dimensions
    mass: PositiveFloat = Field(description="kg, m; weight W = m g")
    net_buoyancy: float = Field(description="N, B - W (the appendix's 'Buoyancy')")
    cog: Row3 = Field(description="m, r_g: centre of gravity in BODY (z down)")
    cob: Row3 = Field(description="m, r_b: centre of buoyancy in BODY (z down)")
    inertia: Matrix3 | None = Field(
        None, description="kg m^2, inertia tensor; builds M_RB when M_RB is not given"
    )
    inertia_about: Literal["origin", "cog"] = Field(
        "origin",
        description="origin: inertia is I_b about the body origin (eq. 3.9); cog: about the "
        "CoG, moved to the origin by the parallel-axis theorem I_b = I_g - m S(r_g)^2",
    )
    declared_inconsistent: bool = Field(
        False,
        description="true when the printed M_RB disagrees with mass/CoG/inertia and the notes "
        "say why it is kept as printed",
    )
    M_RB: Matrix6 | None = Field(
        None, description="kg, kg m, kg m^2: rigid-body inertia as printed (else built, eq. 3.9)"
    )
    M_A: Matrix6 = Field(description="kg, kg m, kg m^2: added mass, positive entries")
    damping: Damping
    umbilical: Umbilical | None = Field(None, discriminator="model")

    # --- derived quantities (SI) -------------------------------------------------------

    @property
    def W(self) -> float:
        """N, weight in air W = m g."""
        return self.mass * G

    @property
    def B(self) -> float:
        """N, buoyancy B = W + (B - W)."""
        return self.W + self.net_buoyancy

    @property
    def displaced_volume(self) -> float:
        """m^3, V = B / (rho g), for the Froude-Krylov wave force."""
        return self.B / (RHO_SEAWATER * G)

    @property
    def r_g(self) -> Vec3:
        return np.array(self.cog, dtype=float)

    @property
    def r_b(self) -> Vec3:
        return np.array(self.cob, dtype=float)

    def inertia_at_origin(self) -> Mat3 | None:
        """I_b about the body origin, or None when only a printed M_RB is given."""
        return _inertia_at_origin(self.inertia, self.inertia_about, self.mass, self.cog)

    def M_RB_matrix(self) -> Mat6:
        """M_RB as printed, else from m, r_g and I_b (eq. 3.9)."""
        if self.M_RB is not None:
            return np.array(self.M_RB, dtype=float)
        I_b = self.inertia_at_origin()
        assert I_b is not None  # guaranteed by validation
        return _M_RB_eq_3_9(self.mass, self.r_g, I_b)

    def M_A_matrix(self) -> Mat6:
        return np.array(self.M_A, dtype=float)

    def D_L_matrix(self) -> Mat6:
        """Linear damping with the set's scale factor applied."""
        return self.damping.scale * np.array(self.damping.D_L, dtype=float)

    def D_NL_coefficients(self) -> Vec6:
        """Nonlinear damping coefficients d_i with the set's scale factor applied."""
        return self.damping.scale * np.array(self.damping.D_NL, dtype=float)

    def metacentric_moment(self) -> float:
        """z_g W - z_b B (N m/rad): roll and pitch restoring stiffness at level attitude.

        Positive means CoB above CoG in NED (statically stable; eq. 3.12, Fossen eq. 4.6).
        """
        return _metacentric_moment(self.mass, self.net_buoyancy, self.cog, self.cob)

    def consistency_report(self) -> list[str]:
        """Where a printed M_RB disagrees with the mass, CoG and inertia given beside it."""
        if self.M_RB is None:
            return []
        return _consistency_report(
            np.array(self.M_RB, dtype=float), self.mass, self.cog, self.inertia_at_origin()
        )

    # --- validation (each error lands on its field, so on its line in the file) ---------

    @field_validator("cog", "cob")
    @classmethod
    def _inside_the_box(cls, r: Row3, info: ValidationInfo) -> Row3:
        dims = info.data.get("dimensions")
        if dims is not None:
            half = (dims.length / 2, dims.breadth / 2, dims.height / 2)
            if any(abs(c) > h for c, h in zip(r, half, strict=True)):
                raise _invalid(
                    f"{list(r)} lies outside the vehicle's box +-{list(half)} m: "
                    "a unit error (cm for m)?"
                )
        return r

    @field_validator("cob")
    @classmethod
    def _statically_stable(cls, cob: Row3, info: ValidationInfo) -> Row3:
        cog = info.data.get("cog")
        if cog is None:
            return cob
        if cob[2] >= cog[2]:
            raise _invalid(
                f"z = {cob[2]} is not above the CoG (z = {cog[2]}; z down, NED): the vehicle "
                "would be unstable in roll and pitch; if the source uses z up, flip the sign "
                "and say so in notes"
            )
        mass, net = info.data.get("mass"), info.data.get("net_buoyancy")
        if mass is not None and net is not None and _metacentric_moment(mass, net, cog, cob) <= 0:
            raise _invalid("z_g W - z_b B must be > 0 for roll/pitch stability (eq. 3.12)")
        return cob

    @field_validator("inertia")
    @classmethod
    def _inertia_symmetric(cls, inertia: Matrix3 | None) -> Matrix3 | None:
        if inertia is not None:
            _check_symmetric_positive(np.array(inertia, dtype=float), definite=True)
        return inertia

    @field_validator("M_RB")
    @classmethod
    def _M_RB_valid(cls, M_RB: Matrix6 | None, info: ValidationInfo) -> Matrix6 | None:
        if M_RB is None:
            return None
        M = np.array(M_RB, dtype=float)
        _check_symmetric_positive(M, definite=True)
        mass, cog = info.data.get("mass"), info.data.get("cog")
        if mass is None or cog is None:
            return M_RB
        I_b = _inertia_at_origin(
            info.data.get("inertia"), info.data.get("inertia_about", "origin"), mass, cog
        )
        mismatch = _consistency_report(M, mass, cog, I_b)
        if mismatch and not info.data.get("declared_inconsistent", False):
            raise _invalid(
                "disagrees with mass/cog/inertia: "
                + "; ".join(mismatch[:3])
                + ". If the source prints it so, set declared_inconsistent: true and say why "
                "in notes"
            )
        return M_RB

    @field_validator("M_A")
    @classmethod
    def _M_A_valid(cls, M_A: Matrix6, info: ValidationInfo) -> Matrix6:
        M = np.array(M_A, dtype=float)
        _check_symmetric_positive(M, definite=False)
        M_RB = info.data.get("M_RB")
        if M_RB is not None:
            total = np.array(M_RB, dtype=float) + M
        else:
            I_b = _inertia_at_origin(
                info.data.get("inertia"),
                info.data.get("inertia_about", "origin"),
                info.data.get("mass", 0.0),
                info.data.get("cog", (0.0, 0.0, 0.0)),
            )
            if I_b is None:
                return M_A  # reported by _rigid_body_given
            total = _M_RB_eq_3_9(info.data.get("mass", 0.0), np.array(info.data["cog"]), I_b) + M
        smallest = float(np.linalg.eigvalsh(0.5 * (total + total.T)).min())
        if smallest <= 0:
            raise _invalid(f"M_RB + M_A must be positive definite; eigenvalue {smallest:g}")
        return M_A

    @model_validator(mode="after")
    def _rigid_body_given(self) -> VesselParams:
        if self.M_RB is None and self.inertia is None:
            raise _invalid("give either M_RB (6x6) or inertia (3x3) to build it (eq. 3.9)")
        return self


def _metacentric_moment(mass: float, net_buoyancy: float, cog: Row3, cob: Row3) -> float:
    W = mass * G
    return cog[2] * W - cob[2] * (W + net_buoyancy)


def _inertia_at_origin(
    inertia: Matrix3 | None, about: str, mass: float, cog: Row3 | Vec3
) -> Mat3 | None:
    if inertia is None:
        return None
    I = np.array(inertia, dtype=float)
    if about == "cog":
        S = skew(np.asarray(cog, dtype=float))
        I = I - mass * S @ S  # parallel-axis theorem I_b = I_g - m S(r_g)^2
    return I


def _M_RB_eq_3_9(m: float, r_g: Vec3, I_b: Mat3) -> Mat6:
    """Thesis eq. 3.9 (the same as dynamics.M_RB_from_mass, kept here to avoid a cycle)."""
    out = np.zeros((6, 6))
    out[:3, :3] = m * np.eye(3)
    out[:3, 3:] = -m * skew(r_g)
    out[3:, :3] = m * skew(r_g)
    out[3:, 3:] = I_b
    return out


def _consistency_report(M: Mat6, mass: float, cog: Row3, I_b: Mat3 | None) -> list[str]:
    built = _M_RB_eq_3_9(
        mass, np.asarray(cog, dtype=float), np.zeros((3, 3)) if I_b is None else I_b
    )
    found = []
    for i in range(6):
        for j in range(6):
            if i >= 3 and j >= 3 and I_b is None:
                continue  # no inertia given beside the matrix: nothing to compare
            printed, expected = M[i, j], built[i, j]
            if abs(printed - expected) > CONSISTENCY_TOLERANCE * max(abs(expected), 1.0):
                found.append(f"M_RB[{i}][{j}] = {printed:g} but eq. 3.9 gives {expected:g}")
    return found


def _check_symmetric_positive(M: npt.NDArray[np.float64], definite: bool) -> None:
    scale = max(1.0, float(np.abs(M).max()))
    if np.abs(M - M.T).max() > SYMMETRY_TOLERANCE * scale:
        i, j = np.unravel_index(int(np.argmax(np.abs(M - M.T))), M.shape)
        raise _invalid(
            f"must be symmetric (eq. 3.4): [{i}][{j}] = {M[i, j]:g} but [{j}][{i}] = {M[j, i]:g}"
        )
    smallest = float(np.linalg.eigvalsh(0.5 * (M + M.T)).min())
    if definite and smallest <= 0:
        raise _invalid(f"must be positive definite; smallest eigenvalue {smallest:g}")
    if not definite and smallest < -SYMMETRY_TOLERANCE * scale:
        raise _invalid(f"must be positive semi-definite; smallest eigenvalue {smallest:g}")


def known_vessels() -> list[str]:
    """Names of the shipped vessel fixtures."""
    return sorted(p.stem for p in FIXTURE_DIR.glob("*.yaml"))


def _deep_merge(base: Any, overrides: dict[str, Any]) -> Any:
    """Overrides merged into base: mappings recursively, anything else replaced."""
    if not isinstance(base, dict):
        return copy.deepcopy(overrides)
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def resolve_vessel_path(name_or_path: str | Path) -> Path:
    """A fixture name (along the search path of hilbench.project) or a path to a YAML file
    (relative to the current directory)."""
    try:
        return resolve_fixture("vessel", name_or_path)
    except FixtureError as exc:
        raise InputError([Problem(str(name_or_path), None, "", str(exc))]) from None


def load_vessel(name_or_path: str | Path, overrides: dict[str, Any] | None = None) -> VesselParams:
    """Load and validate a vessel fixture; overrides are deep-merged before validation.

    A test case's fixture is resolved first (hilbench.project.resolve_fixture, with the
    case's context) and given here as a Path. Errors raise InputError naming
    file:line:col: field: message.
    """
    loaded = read_yaml(resolve_vessel_path(name_or_path))
    data = loaded.data
    if not isinstance(data, dict):
        raise InputError([Problem(loaded.file, None, "", "a vessel fixture must be a mapping")])
    if overrides:
        data = _deep_merge(data, overrides)
    return validate(VesselParams, loaded, data)
