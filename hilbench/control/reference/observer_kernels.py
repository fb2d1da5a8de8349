"""The Kalman filter's numeric core in compiled scalar code (numba).

The same equations as observer.py's readable numpy versions (`KalmanObserver.f_readable`,
`F_readable`, and the whole filter with `readable=True`), term for term; those are the oracles
and tests/control/test_observer_kernels.py checks these kernels against them to round-off
(compiled sums need not round as numpy's BLAS does). observer.py keeps the bookkeeping: the
force schedule, the gate, the history of posteriors and the out-of-sequence replay.

State x = [N, E, D, psi, u, v, w, r, b_N, b_E, b_D, b_psi] as in observer.py. The plant
travels as one flat float64 array (offsets below) so a call carries no Python objects.

The three the filter calls (predict, innovation, update) are compiled for the argument types
below when this module is imported (from numba's cache after the first time, ~4 s; the first
load costs a process ~0.3 s): a control system in its own process pays that at start-up, not
in its first step, where the lockstep step timeout runs. Arrays are C-contiguous float64
(rows int64), read-only where a kernel only reads them. The other kernels are compiled into
those three, and on their own at a first direct call (KalmanObserver.f and F, the tests).
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

from hilbench.control.reference.model import ControlPlant4

Vec = npt.NDArray[np.float64]
Rows = npt.NDArray[np.int64]

_f8, _void = numba.float64, numba.void
_vec_in = numba.types.Array(_f8, 1, "C", readonly=True)
_mat_in = numba.types.Array(_f8, 2, "C", readonly=True)
_rows_in = numba.types.Array(numba.int64, 1, "C", readonly=True)
_vec_out, _mat_out = _f8[::1], _f8[:, ::1]

NX = 12
_PSI, _U, _BN = 3, 4, 8

# offsets into the flat plant array
K_DL = 0  # 4, diagonal of D_L
K_DNL = 4  # 4, coefficients of D_NL = diag(d_i |nu_i|)
K_M = 8  # 4, diagonal of M = M_RB + M_A
K_G = 12  # 4, the net weight as a generalised force, [0, 0, W - B, 0]
N_PLANT = 16


def pack_plant(plant: ControlPlant4) -> Vec:
    """The flat plant array the kernels read."""
    out = np.zeros(N_PLANT)
    out[K_DL : K_DL + 4] = plant.d_l
    out[K_DNL : K_DNL + 4] = plant.d_nl
    out[K_M : K_M + 4] = plant.m
    out[K_G : K_G + 4] = plant.restoring()
    return out


@numba.njit(cache=True)
def rotation(roll: float, pitch: float, psi: float, R: Vec) -> None:
    """R(Theta) BODY -> NED into R (3, 3), as frames.Rzyx (thesis eq. 3.3)."""
    cphi, sphi = math.cos(roll), math.sin(roll)
    cth, sth = math.cos(pitch), math.sin(pitch)
    cpsi, spsi = math.cos(psi), math.sin(psi)
    R[0, 0] = cpsi * cth
    R[0, 1] = -spsi * cphi + cpsi * sth * sphi
    R[0, 2] = spsi * sphi + cpsi * cphi * sth
    R[1, 0] = spsi * cth
    R[1, 1] = cpsi * cphi + sphi * sth * spsi
    R[1, 2] = -cpsi * sphi + sth * spsi * cphi
    R[2, 0] = -sth
    R[2, 1] = cth * sphi
    R[2, 2] = cth * cphi


@numba.njit(cache=True)
def x_dot(x: Vec, tau: Vec, plant: Vec, R: Vec, out: Vec) -> None:
    """f(x, tau) into out: the 4-DOF control plant (model.py), biases constant; R is
    R(Theta) at x's heading (`rotation`)."""
    psi = x[_PSI]
    c, s = math.cos(psi), math.sin(psi)
    u, v, w = x[_U], x[_U + 1], x[_U + 2]
    # eta_dot = R(Theta) nu (thesis eq. 3.1, 3.3), psi_dot = r at small roll and pitch
    for i in range(3):
        out[i] = R[i, 0] * u + R[i, 1] * v + R[i, 2] * w
    out[_PSI] = x[_U + 3]
    # the NED bias in BODY, R4(psi)^T b
    bN, bE = x[_BN], x[_BN + 1]
    b_body = (c * bN + s * bE, -s * bN + c * bE, x[_BN + 2], x[_BN + 3])
    # M nu_dot = tau - D_L nu - D_NL(nu) nu + R4^T b + g_w (thesis eq. 3.18, diagonal)
    for j in range(4):
        nu = x[_U + j]
        damping = plant[K_DL + j] * nu + plant[K_DNL + j] * abs(nu) * nu
        out[_U + j] = (tau[j] - damping + b_body[j] + plant[K_G + j]) / plant[K_M + j]
    for i in range(_BN, NX):
        out[i] = 0.0


@numba.njit(cache=True)
def jacobian(x: Vec, plant: Vec, R: Vec, F: Vec) -> None:
    """F = df/dx of `x_dot` into F (12, 12), roll and pitch held (measured inputs)."""
    psi = x[_PSI]
    c, s = math.cos(psi), math.sin(psi)
    bN, bE = x[_BN], x[_BN + 1]
    m = plant[K_M : K_M + 4]
    F[:, :] = 0.0
    u, v, w = x[_U], x[_U + 1], x[_U + 2]
    for i in range(3):
        F[i, _U], F[i, _U + 1], F[i, _U + 2] = R[i, 0], R[i, 1], R[i, 2]
    # dR/dpsi nu = S(e_z) R nu: the position rate turned a quarter about down
    F[0, _PSI] = -(R[1, 0] * u + R[1, 1] * v + R[1, 2] * w)
    F[1, _PSI] = R[0, 0] * u + R[0, 1] * v + R[0, 2] * w
    F[_PSI, _U + 3] = 1.0
    for j in range(4):  # d(D_L nu + d |nu| nu)/dnu = d_l + 2 d |nu|
        nu = x[_U + j]
        F[_U + j, _U + j] = -(plant[K_DL + j] + 2.0 * plant[K_DNL + j] * abs(nu)) / m[j]
    # R4(psi)^T b: its psi derivative and the rotation itself
    F[_U, _PSI] = (-s * bN + c * bE) / m[0]
    F[_U, _BN], F[_U, _BN + 1] = c / m[0], s / m[0]
    F[_U + 1, _PSI] = (-c * bN - s * bE) / m[1]
    F[_U + 1, _BN], F[_U + 1, _BN + 1] = -s / m[1], c / m[1]
    F[_U + 2, _BN + 2] = 1.0 / m[2]
    F[_U + 3, _BN + 3] = 1.0 / m[3]


@numba.njit(cache=True)
def _AB(A: Vec, B: Vec, out: Vec) -> None:
    """out = A B (A n x k, B k x m); B may be a transposed view (A B^T, as in Phi P Phi^T)."""
    for i in range(A.shape[0]):
        for j in range(B.shape[1]):
            acc = 0.0
            for k in range(A.shape[1]):
                acc += A[i, k] * B[k, j]
            out[i, j] = acc


@numba.njit(
    _f8(_vec_out, _mat_out, _f8, _f8, _f8, _vec_in, _vec_in, _f8, _f8, _f8, _vec_in), cache=True
)
def predict(
    x: Vec,
    P: Vec,
    t: float,
    t_target: float,
    t_change: float,
    tau: Vec,
    plant: Vec,
    roll: float,
    pitch: float,
    max_step: float,
    Qc: Vec,
) -> float:
    """Euler sub-steps of x and P in place from t towards t_target under the force tau,
    which holds until t_change; returns the time reached (t_target, or at or past t_change:
    the caller looks up the next force).

    Phi = I + F dt, x+ = x + f(x, tau) dt, P+ = Phi P Phi^T + Qc dt: the continuous model
    and its noise discretised to first order in dt (max_step keeps dt small against the
    plant's time constants). Qc holds the diagonal of the process-noise intensity.
    """
    R, dx = np.empty((3, 3)), np.empty(NX)
    F, Phi = np.empty((NX, NX)), np.empty((NX, NX))
    A, P_next = np.empty((NX, NX)), np.empty((NX, NX))
    while t < t_target - 1e-12:
        dt = min(max_step, t_target - t, t_change - t)
        if dt <= 1e-12:  # within round-off of the change: a whole step
            dt = min(max_step, t_target - t)
        rotation(roll, pitch, x[_PSI], R)
        jacobian(x, plant, R, F)  # at the prior x, before it moves
        x_dot(x, tau, plant, R, dx)
        for i in range(NX):
            for j in range(NX):
                Phi[i, j] = F[i, j] * dt
            Phi[i, i] += 1.0
            x[i] += dx[i] * dt
        _AB(Phi, P, A)
        _AB(A, Phi.T, P_next)
        for i in range(NX):
            for j in range(NX):
                P[i, j] = P_next[i, j]
            P[i, i] += Qc[i] * dt
        t += dt
        if t >= t_change:
            break
    return t


@numba.njit(cache=True)
def _solve(S: Vec, B: Vec) -> Vec:
    """X with S X = B: Gaussian elimination with partial pivoting, the method of LAPACK's
    gesv that numpy.linalg.solve calls (equal to round-off); S is n x n, B n x m, neither
    changed."""
    n, m = B.shape
    LU, X = S.copy(), B.copy()
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(LU[i, k]) > abs(LU[p, k]):
                p = i
        if p != k:
            for j in range(n):
                LU[k, j], LU[p, j] = LU[p, j], LU[k, j]
            for j in range(m):
                X[k, j], X[p, j] = X[p, j], X[k, j]
        for i in range(k + 1, n):
            lik = LU[i, k] / LU[k, k]
            for j in range(k + 1, n):
                LU[i, j] -= lik * LU[k, j]
            for j in range(m):
                X[i, j] -= lik * X[k, j]
    for k in range(n - 1, -1, -1):
        for j in range(m):
            acc = X[k, j]
            for i in range(k + 1, n):
                acc -= LU[k, i] * X[i, j]
            X[k, j] = acc / LU[k, k]
    return X


@numba.njit(cache=True)
def _innovation_covariance(P: Vec, rows: Rows, R_z: Vec) -> Vec:
    """S = H P H^T + R_z, H selecting `rows`."""
    n = rows.shape[0]
    S = np.empty((n, n))
    for a in range(n):
        for b in range(n):
            S[a, b] = P[rows[a], rows[b]] + R_z[a, b]
    return S


@numba.njit(_f8(_vec_in, _mat_in, _rows_in, _vec_in, _mat_in, _vec_out), cache=True)
def innovation(x: Vec, P: Vec, rows: Rows, z: Vec, R_z: Vec, e: Vec) -> float:
    """The innovation e = z - H x (into e) and its squared Mahalanobis distance
    d2 = e^T S^-1 e, S = H P H^T + R_z (H selecting `rows`)."""
    n = rows.shape[0]
    for a in range(n):
        e[a] = z[a] - x[rows[a]]
    y = _solve(_innovation_covariance(P, rows, R_z), e.reshape((n, 1)))
    d2 = 0.0
    for a in range(n):
        d2 += e[a] * y[a, 0]
    return d2


@numba.njit(_void(_vec_out, _mat_out, _rows_in, _vec_in, _mat_in), cache=True)
def update(x: Vec, P: Vec, rows: Rows, e: Vec, R_z: Vec) -> None:
    """The measurement update of x and P in place with innovation e: K = P H^T S^-1,
    x+ = x + K e, and P in Joseph form, P+ = (I - K H) P (I - K H)^T + K R_z K^T, which
    stays symmetric and positive definite under round-off (H selecting `rows`)."""
    n = rows.shape[0]
    HP = np.empty((n, NX))
    for a in range(n):
        for j in range(NX):
            HP[a, j] = P[rows[a], j]
    Kt = _solve(_innovation_covariance(P, rows, R_z), HP)  # K^T = S^-1 H P (S, P symmetric)
    for i in range(NX):
        Ke = 0.0
        for a in range(n):
            Ke += Kt[a, i] * e[a]
        x[i] += Ke
    I_KH = np.zeros((NX, NX))
    for i in range(NX):
        I_KH[i, i] = 1.0
    for a in range(n):  # H selects rows: K H puts K's column a into column rows[a]
        for i in range(NX):
            I_KH[i, rows[a]] -= Kt[a, i]
    A = np.empty((NX, NX))
    _AB(I_KH, P, A)
    _AB(A, I_KH.T, P)
    KR = np.zeros((NX, n))  # K R_z
    for i in range(NX):
        for a in range(n):
            for b in range(n):
                KR[i, a] += Kt[b, i] * R_z[b, a]
    for i in range(NX):
        for j in range(NX):
            acc = 0.0
            for a in range(n):
                acc += KR[i, a] * Kt[a, j]
            P[i, j] += acc
