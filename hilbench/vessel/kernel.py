"""The fast path: eq. 3.17-3.18 and RK4 in compiled scalar code (numba).

Same physics as dynamics.py (the readable oracle), term for term; tests/vessel checks one
against the other. Parameters travel as one flat float64 array (offsets below) so a step
is a single compiled call without Python objects. Nothing here allocates per step except
the RK4 stage vectors.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

from hilbench.frames import RHO_SEAWATER, Mat6, Vec3, Vec6
from hilbench.vessel.params import Damping, MooringUmbilical, MorisonUmbilical, Umbilical

Vec = npt.NDArray[np.float64]

BREAKDOWN_TERMS: tuple[str, ...] = (
    "thrust",
    "damping_linear",
    "damping_nonlinear",
    "coriolis_rigid_body",
    "coriolis_added_mass",
    "restoring",
    "umbilical",
    "waves",
    "current_inertia",
    "environment_total",
)
(
    T_THRUST,
    T_DL,
    T_DNL,
    T_CRB,
    T_CA,
    T_G,
    T_UMB,
    T_WAVE,
    T_CUR,
    T_ENV,
) = range(len(BREAKDOWN_TERMS))
N_TERMS = len(BREAKDOWN_TERMS)

# offsets into the flat parameter array
P_MRB = 0  # 36, row-major
P_MA = 36  # 36
P_DL = 72  # 36
P_DNL = 108  # 6
P_W = 114
P_B = 115
P_RG = 116  # 3
P_RB = 119  # 3
P_FK = 122  # rho V, Froude-Krylov mass
P_KIRK = 123  # 1.0 when A.5 is selected
P_KIRK_C = 124  # 5: gain_surge, decay_fwd, decay_rev, gain_sway, decay_sway
P_UMB = 129  # 0 none, 1 Morison, 2 mooring
P_UMB_C = 130  # a 1/2 rho d C_d
P_UMB_R = 131  # 3, attachment
P_UMB_W = 134  # cable_weight_factor * w_cable, N per metre of depth
P_KCD = 135  # 36
P_BOUNDS = 171  # 4: max |pitch|, min down, max |u, v, w|, max |p, q, r|
P_HEIGHT = 175  # m, hull height for the submerged fraction at the surface; 0 = always submerged
N_PARAMS = 176

# waves travel as one (5, n) array: rows amplitude, omega, k, direction, phase
WAVE_ROWS = ("amplitude", "omega", "k", "direction", "phase")
# a current profile travels as one (n, 4) array: depth, north, east, down

UMB_NONE, UMB_MORISON, UMB_MOORING = 0.0, 1.0, 2.0

# status codes of rk4_step
OK = -1
BAD_STATE, BAD_TAU, BAD_CURRENT = 100, 200, 300


def pack_params(
    M_RB: Mat6,
    M_A: Mat6,
    D_L: Mat6,
    D_NL: Vec6,
    W: float,
    B: float,
    r_g: Vec3,
    r_b: Vec3,
    displaced_volume: float,
    damping: Damping,
    umbilical: Umbilical | None,
    bounds: tuple[float, float, float, float] = (1.4835, -1e9, 1e9, 1e9),
    height: float = 0.0,
    rho: float = RHO_SEAWATER,
) -> Vec:
    """The flat parameter array the kernel reads; bounds as P_BOUNDS (default: only the
    85 deg pitch limit)."""
    P = np.zeros(N_PARAMS)
    P[P_BOUNDS : P_BOUNDS + 4] = bounds
    P[P_HEIGHT] = height
    P[P_MRB : P_MRB + 36] = np.asarray(M_RB, dtype=float).ravel()
    P[P_MA : P_MA + 36] = np.asarray(M_A, dtype=float).ravel()
    P[P_DL : P_DL + 36] = np.asarray(D_L, dtype=float).ravel()
    P[P_DNL : P_DNL + 6] = D_NL
    P[P_W], P[P_B] = W, B
    P[P_RG : P_RG + 3], P[P_RB : P_RB + 3] = r_g, r_b
    P[P_FK] = rho * displaced_volume
    if damping.linear_model == "kirkeby_exponential":
        k = damping.kirkeby
        P[P_KIRK] = 1.0
        P[P_KIRK_C : P_KIRK_C + 5] = (
            k.gain_surge,
            k.decay_surge_forward,
            k.decay_surge_reverse,
            k.gain_sway,
            k.decay_sway,
        )
    if isinstance(umbilical, MorisonUmbilical):
        P[P_UMB] = UMB_MORISON
        P[P_UMB_C] = (
            umbilical.share_to_vehicle * 0.5 * rho * umbilical.diameter * umbilical.drag_coefficient
        )
        P[P_UMB_R : P_UMB_R + 3] = umbilical.attachment
        P[P_UMB_W] = umbilical.cable_weight_factor * umbilical.cable_weight_per_metre
    elif isinstance(umbilical, MooringUmbilical):
        P[P_UMB] = UMB_MOORING
        P[P_KCD : P_KCD + 36] = np.asarray(umbilical.K_cd, dtype=float).ravel()
    return P


@numba.njit(cache=True, inline="always")
def _sq(x: float) -> float:
    return abs(x) * x


@numba.njit(cache=True)
def _relative_square(profile: Vec, z: float, R: Vec, nu: Vec) -> tuple[float, float]:
    """|u_r| u_r and |v_r| v_r (BODY) against the profile current at depth z (clamped
    linear interpolation, as numpy.interp)."""
    n = profile.shape[0]
    if z <= profile[0, 0]:
        vn, ve, vd = profile[0, 1], profile[0, 2], profile[0, 3]
    elif z >= profile[n - 1, 0]:
        vn, ve, vd = profile[n - 1, 1], profile[n - 1, 2], profile[n - 1, 3]
    else:
        i = 1
        while profile[i, 0] < z:
            i += 1
        w = (z - profile[i - 1, 0]) / (profile[i, 0] - profile[i - 1, 0])
        vn = profile[i - 1, 1] + w * (profile[i, 1] - profile[i - 1, 1])
        ve = profile[i - 1, 2] + w * (profile[i, 2] - profile[i - 1, 2])
        vd = profile[i - 1, 3] + w * (profile[i, 3] - profile[i - 1, 3])
    ur = nu[0] - (R[0] * vn + R[3] * ve + R[6] * vd)
    vr = nu[1] - (R[1] * vn + R[4] * ve + R[7] * vd)
    return _sq(ur), _sq(vr)


@numba.njit(cache=True)
def _profile_square_integral(profile: Vec, h: float, R: Vec, nu: Vec) -> tuple[float, float]:
    """Trapezoidal int_0^h |V_r| V_r dz over the nodes 0, the samples inside (0, h), h."""
    if h <= 0.0:
        return 0.0, 0.0
    ix = iy = 0.0
    z_prev = 0.0
    fx_prev, fy_prev = _relative_square(profile, 0.0, R, nu)
    n = profile.shape[0]
    for j in range(n + 1):
        if j < n:
            z = profile[j, 0]
            if z <= 0.0 or z >= h:
                continue
        else:
            z = h
        fx, fy = _relative_square(profile, z, R, nu)
        ix += 0.5 * (fx_prev + fx) * (z - z_prev)
        iy += 0.5 * (fy_prev + fy) * (z - z_prev)
        z_prev, fx_prev, fy_prev = z, fx, fy
    return ix, iy


@numba.njit(cache=True)
def derivative(
    x: Vec,
    t: float,
    tau: Vec,
    vc: Vec,
    waves: Vec,
    ship_n: float,
    ship_e: float,
    profile: Vec,
    P: Vec,
    Minv: Vec,
    xdot: Vec,
    terms: Vec,
    work: Vec,
) -> None:
    """x_dot of eq. 3.17-3.18 into xdot (12,), the force terms into terms (N_TERMS, 6);
    work (>= 15) is scratch space."""
    phi, theta, psi = x[3], x[4], x[5]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    # R = Rzyx (eq. 3.3), row-major R[3 i + j]
    R = work[6:15]
    R[0], R[1], R[2] = cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st
    R[3], R[4], R[5] = sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf
    R[6], R[7], R[8] = -st, ct * sf, ct * cf
    nu = x[6:12]

    # current in BODY, nu_c1 = R^T v_c (eq. 3.10)
    cu = R[0] * vc[0] + R[3] * vc[1] + R[6] * vc[2]
    cv = R[1] * vc[0] + R[4] * vc[1] + R[7] * vc[2]
    cw = R[2] * vc[0] + R[5] * vc[1] + R[8] * vc[2]

    # wave particle velocity and acceleration (linear, deep water), NED then BODY
    wvn = wve = wvd = wan = wae = wad = 0.0
    # velocity gradient g_rc = d v_r / d x_c (x = north, east, down), for (v . grad) v
    g00 = g01 = g02 = g10 = g11 = g12 = g20 = g21 = g22 = 0.0
    depth = x[2] if x[2] > 0.0 else 0.0
    amp, om, kw, beta, phase = waves[0], waves[1], waves[2], waves[3], waves[4]
    for i in range(waves.shape[1]):
        cb, sb = math.cos(beta[i]), math.sin(beta[i])
        th = om[i] * t - kw[i] * (x[0] * cb + x[1] * sb) + phase[i]
        e = amp[i] * math.exp(-kw[i] * depth)
        c_th, s_th = math.cos(th), math.sin(th)
        U = om[i] * e
        hv = U * c_th
        ha = -om[i] * U * s_th
        wvn += hv * cb
        wve += hv * sb
        wvd += U * s_th
        wan += ha * cb
        wae += ha * sb
        wad += om[i] * U * c_th
        kU = kw[i] * U
        sn, se, sd = s_th * cb, s_th * sb, -c_th
        g00 += kU * cb * sn
        g10 += kU * cb * se
        g20 += kU * cb * sd
        g01 += kU * sb * sn
        g11 += kU * sb * se
        g21 += kU * sb * sd
        g02 -= kU * c_th * cb
        g12 -= kU * c_th * sb
        g22 -= kU * s_th
    # material acceleration Du/Dt = a_w + (v_w . grad) v_w (see dynamics.py)
    wan += g00 * wvn + g01 * wve + g02 * wvd
    wae += g10 * wvn + g11 * wve + g12 * wvd
    wad += g20 * wvn + g21 * wve + g22 * wvd
    wu = R[0] * wvn + R[3] * wve + R[6] * wvd
    wv = R[1] * wvn + R[4] * wve + R[7] * wvd
    ww = R[2] * wvn + R[5] * wve + R[8] * wvd
    au = R[0] * wan + R[3] * wae + R[6] * wad
    av = R[1] * wan + R[4] * wae + R[7] * wad
    aw = R[2] * wan + R[5] * wae + R[8] * wad

    nur = work[0:6]
    nur[0] = nu[0] - cu - wu
    nur[1] = nu[1] - cv - wv
    nur[2] = nu[2] - cw - ww
    nur[3], nur[4], nur[5] = nu[3], nu[4], nu[5]

    for j in range(6):
        terms[T_THRUST, j] = tau[j]

    # linear damping -D_L nu_r (eq. 3.11), or Kirkeby's A.5 in surge and sway
    for i in range(6):
        s = 0.0
        for j in range(6):
            s += P[P_DL + 6 * i + j] * nur[j]
        terms[T_DL, i] = -s
    if P[P_KIRK] > 0.5:
        u, v = nur[0], nur[1]
        decay = P[P_KIRK_C + 1] if u > 0.0 else P[P_KIRK_C + 2]
        terms[T_DL, 0] = -P[P_KIRK_C] * P[P_DNL] * math.exp(-decay * u * u) * u
        terms[T_DL, 1] = -P[P_KIRK_C + 3] * P[P_DNL + 1] * math.exp(-P[P_KIRK_C + 4] * v * v) * v

    # nonlinear damping -D_NL(nu_r) nu_r (eq. A.3)
    for i in range(6):
        terms[T_DNL, i] = -P[P_DNL + i] * abs(nur[i]) * nur[i]

    # Coriolis -C(v) v from an inertia matrix (eq. 3.6): C v = [-a x v2; -a x v1 - b x v2]
    for which in range(2):
        off = P_MRB if which == 0 else P_MA
        vv = nu if which == 0 else nur
        row = T_CRB if which == 0 else T_CA
        a0 = a1 = a2 = b0 = b1 = b2 = 0.0
        for j in range(6):
            a0 += P[off + j] * vv[j]
            a1 += P[off + 6 + j] * vv[j]
            a2 += P[off + 12 + j] * vv[j]
            b0 += P[off + 18 + j] * vv[j]
            b1 += P[off + 24 + j] * vv[j]
            b2 += P[off + 30 + j] * vv[j]
        v1, v2, v3, w1, w2, w3 = vv[0], vv[1], vv[2], vv[3], vv[4], vv[5]
        # -(C v) = [a x v2; a x v1 + b x v2]
        terms[row, 0] = a1 * w3 - a2 * w2
        terms[row, 1] = a2 * w1 - a0 * w3
        terms[row, 2] = a0 * w2 - a1 * w1
        terms[row, 3] = (a1 * v3 - a2 * v2) + (b1 * w3 - b2 * w2)
        terms[row, 4] = (a2 * v1 - a0 * v3) + (b2 * w1 - b0 * w3)
        terms[row, 5] = (a0 * v2 - a1 * v1) + (b0 * w2 - b1 * w1)

    # restoring -g(eta), CoG and CoB anywhere (Fossen 2011 eq. 4.6)
    W, B = P[P_W], P[P_B]
    H = P[P_HEIGHT]
    if H > 0.0:  # at the surface the buoyancy is that of the submerged part (dynamics.py)
        B *= min(1.0, max(0.0, (x[2] + 0.5 * H) / H))
    xg, yg, zg = P[P_RG], P[P_RG + 1], P[P_RG + 2]
    xb, yb, zb = P[P_RB], P[P_RB + 1], P[P_RB + 2]
    terms[T_G, 0] = -((W - B) * st)
    terms[T_G, 1] = (W - B) * ct * sf
    terms[T_G, 2] = (W - B) * ct * cf
    terms[T_G, 3] = (yg * W - yb * B) * ct * cf - (zg * W - zb * B) * ct * sf
    terms[T_G, 4] = -((zg * W - zb * B) * st + (xg * W - xb * B) * ct * cf)
    terms[T_G, 5] = (xg * W - xb * B) * ct * sf + (yg * W - yb * B) * st

    # umbilical (eq. 3.15 / A.6 Morison, or A.11-A.12 mooring)
    for j in range(6):
        terms[T_UMB, j] = 0.0
    model = P[P_UMB]
    if model == UMB_MORISON:
        h = depth
        if profile.shape[0] == 0:
            ur, vr = nu[0] - cu, nu[1] - cv
            ix, iy = h * _sq(ur), h * _sq(vr)
        else:
            ix, iy = _profile_square_integral(profile, h, R, nu)
        c = P[P_UMB_C]
        fx, fy, fz = -c * ix, -c * iy, P[P_UMB_W] * h
        rx, ry, rz = P[P_UMB_R], P[P_UMB_R + 1], P[P_UMB_R + 2]
        terms[T_UMB, 0], terms[T_UMB, 1], terms[T_UMB, 2] = fx, fy, fz
        terms[T_UMB, 3] = ry * fz - rz * fy
        terms[T_UMB, 4] = rz * fx - rx * fz
        terms[T_UMB, 5] = rx * fy - ry * fx
    elif model == UMB_MOORING:
        e0, e1, e2 = x[0] - ship_n, x[1] - ship_e, x[2]
        e3 = (x[3] + math.pi) % (2.0 * math.pi) - math.pi
        e4 = (x[4] + math.pi) % (2.0 * math.pi) - math.pi
        e5 = (x[5] + math.pi) % (2.0 * math.pi) - math.pi
        k = work[0:6]  # nu_r is no longer needed: reuse its space for K_cd (eta - eta_cd)
        for i in range(6):
            o = P_KCD + 6 * i
            k[i] = (
                P[o] * e0
                + P[o + 1] * e1
                + P[o + 2] * e2
                + P[o + 3] * e3
                + P[o + 4] * e4
                + P[o + 5] * e5
            )
        # -J^T k: R^T on the force, T^T on the moment (eq. 3.3)
        tt = st / ct
        for i in range(3):
            terms[T_UMB, i] = -(R[i] * k[0] + R[3 + i] * k[1] + R[6 + i] * k[2])
        terms[T_UMB, 3] = -k[3]
        terms[T_UMB, 4] = -(sf * tt * k[3] + cf * k[4] + sf / ct * k[5])
        terms[T_UMB, 5] = -(cf * tt * k[3] - sf * k[4] + cf / ct * k[5])

    # waves: M_A [a_w; 0] + Froude-Krylov rho V a_w at the CoB
    fk = P[P_FK]
    for i in range(6):
        terms[T_WAVE, i] = (
            P[P_MA + 6 * i] * au + P[P_MA + 6 * i + 1] * av + P[P_MA + 6 * i + 2] * aw
        )
    fkx, fky, fkz = fk * au, fk * av, fk * aw
    terms[T_WAVE, 0] += fkx
    terms[T_WAVE, 1] += fky
    terms[T_WAVE, 2] += fkz
    terms[T_WAVE, 3] += yb * fkz - zb * fky
    terms[T_WAVE, 4] += zb * fkx - xb * fkz
    terms[T_WAVE, 5] += xb * fky - yb * fkx

    # M_A [-omega x nu_c1; 0]: the water's velocity (current and waves) turning in BODY
    p, q, r = nu[3], nu[4], nu[5]
    su, sv, sw = cu + wu, cv + wv, cw + ww
    dcu = -(q * sw - r * sv)
    dcv = -(r * su - p * sw)
    dcw = -(p * sv - q * su)
    for i in range(6):
        terms[T_CUR, i] = (
            P[P_MA + 6 * i] * dcu + P[P_MA + 6 * i + 1] * dcv + P[P_MA + 6 * i + 2] * dcw
        )

    total = work[0:6]
    for i in range(6):
        s = 0.0
        for term in range(1, T_ENV):
            s += terms[term, i]
        terms[T_ENV, i] = s
        total[i] = s + tau[i]

    # eta_dot = J(eta) nu (eq. 3.17)
    u, v, w = nu[0], nu[1], nu[2]
    xdot[0] = R[0] * u + R[1] * v + R[2] * w
    xdot[1] = R[3] * u + R[4] * v + R[5] * w
    xdot[2] = R[6] * u + R[7] * v + R[8] * w
    tt = st / ct
    xdot[3] = p + sf * tt * q + cf * tt * r
    xdot[4] = cf * q - sf * r
    xdot[5] = (sf * q + cf * r) / ct
    # nu_dot = M^-1 (tau + environment) (eq. 3.18)
    for i in range(6):
        s = 0.0
        for j in range(6):
            s += Minv[i, j] * total[j]
        xdot[6 + i] = s


@numba.njit(cache=True)
def rk4_step(
    x: Vec,
    t: float,
    h: float,
    tau: Vec,
    vc: Vec,
    waves: Vec,
    ship_n: float,
    ship_e: float,
    profile: Vec,
    P: Vec,
    Minv: Vec,
    out: Vec,
    forces: Vec,
    nu_dot: Vec,
) -> int:
    """One RK4 step of eq. 3.17-3.18 into out; forces[0] and nu_dot at the step start
    (forces[1] is scratch).

    Returns OK, or where the step failed: BAD_STATE + i, BAD_TAU + i, BAD_CURRENT + i for a
    non-finite input entry i; i (0-11) for the first entry of the new state that is not
    finite or out of the bounds in P (|pitch|, down, |u, v, w|, |p, q, r|).
    """
    for i in range(12):
        if not math.isfinite(x[i]):
            return BAD_STATE + i
    for i in range(6):
        if not math.isfinite(tau[i]):
            return BAD_TAU + i
    for i in range(3):
        if not math.isfinite(vc[i]):
            return BAD_CURRENT + i
    buf = np.empty(76)
    k1, k2, k3, k4, xs, work = buf[0:12], buf[12:24], buf[24:36], buf[36:48], buf[48:60], buf[60:]
    args = (tau, vc, waves, ship_n, ship_e, profile, P, Minv)
    derivative(x, t, *args, k1, forces[0], work)
    for i in range(12):
        xs[i] = x[i] + 0.5 * h * k1[i]
    derivative(xs, t + 0.5 * h, *args, k2, forces[1], work)
    for i in range(12):
        xs[i] = x[i] + 0.5 * h * k2[i]
    derivative(xs, t + 0.5 * h, *args, k3, forces[1], work)
    for i in range(12):
        xs[i] = x[i] + h * k3[i]
    derivative(xs, t + h, *args, k4, forces[1], work)
    for i in range(12):
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    for i in range(6):
        nu_dot[i] = k1[6 + i]
    for i in range(12):
        if not math.isfinite(out[i]):
            return i
    if abs(out[4]) > P[P_BOUNDS]:
        return 4
    if out[2] < P[P_BOUNDS + 1]:
        return 2
    for i in range(6, 9):
        if abs(out[i]) > P[P_BOUNDS + 2]:
            return i
    for i in range(9, 12):
        if abs(out[i]) > P[P_BOUNDS + 3]:
            return i
    return OK


@numba.njit(cache=True)
def evaluate(
    x: Vec,
    t: float,
    tau: Vec,
    vc: Vec,
    waves: Vec,
    ship_n: float,
    ship_e: float,
    profile: Vec,
    P: Vec,
    Minv: Vec,
    forces: Vec,
    nu_dot: Vec,
) -> None:
    """The force terms (into forces[0]) and nu_dot at state x, without stepping."""
    buf = np.empty(28)
    derivative(
        x, t, tau, vc, waves, ship_n, ship_e, profile, P, Minv, buf[0:12], forces[0], buf[12:]
    )
    for i in range(6):
        nu_dot[i] = buf[6 + i]
