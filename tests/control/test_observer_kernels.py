"""The compiled Kalman-filter kernels equal the readable numpy filter to round-off."""

from __future__ import annotations

import numpy as np
from harness import minerva_nominal

from hilbench.control.reference import observer_kernels as kernels
from hilbench.control.reference.config import ObserverConfig
from hilbench.control.reference.model import control_plant
from hilbench.control.reference.observer import (
    HEADING_AND_RATE,
    LINEAR_VELOCITY,
    POSITION,
    D,
    KalmanObserver,
    Observation,
)

# compiled sums need not round as numpy's BLAS does: a few ulps per step, kept small by the
# filter (P is pulled back by every update), so 1e-12 after hundreds of cycles
RTOL = 1e-12
SCALE = np.array([50, 50, 100, 3, 1, 1, 0.5, 0.3, 80, 80, 40, 10])


def observer(readable: bool = False) -> KalmanObserver:
    kf = KalmanObserver(control_plant(minerva_nominal()), ObserverConfig(), readable=readable)
    kf.start(0.0, np.array([5.0, -3.0, 50.0] + [0.0] * 9), np.array([25.0] * 3 + [0.1] * 9))
    return kf


def test_f_and_F_equal_the_readable_ones() -> None:
    kf = observer()
    rng = np.random.default_rng(7)
    for _ in range(200):
        kf.attitude = (float(rng.normal(0, 0.1)), float(rng.normal(0, 0.1)))
        x = rng.normal(0, 1, 12) * SCALE
        tau = rng.normal(0, 100, 4)
        np.testing.assert_allclose(kf.f(x, tau), kf.f_readable(x, tau), rtol=RTOL, atol=0)
        np.testing.assert_allclose(kf.F(x), kf.F_readable(x), rtol=RTOL, atol=0)


def test_solve_is_numpys_solve() -> None:
    rng = np.random.default_rng(11)
    for n in (1, 2, 3):
        for _ in range(50):
            L = rng.normal(0, 1, (n, n))
            S = L @ L.T + 0.1 * np.eye(n)  # an innovation covariance: symmetric, positive
            B = rng.normal(0, 1, (n, 12))
            np.testing.assert_allclose(
                kernels._solve(S, B), np.linalg.solve(S, B), rtol=1e-10, atol=1e-12
            )


def messages(rng: np.random.Generator, seconds: float) -> list[tuple[float, Observation]]:
    """(arrival, observation) of a vehicle turning at 0.01 rad/s from heading 0.3 rad at
    0.06 m/s surge, from the origin: IMU 10 Hz, DVL 5 Hz, pressure 5 Hz, HiPAP 1 Hz arriving
    1.1 s late (fused by roll-back and replay), one wild point."""
    out: list[tuple[float, Observation]] = []
    for k in range(int(seconds * 10)):
        t = 0.1 * k + 0.013  # off the control instants: a sub-step ends at each
        psi = 0.3 + 0.01 * t
        north, east = 6.0 * (np.sin(psi) - np.sin(0.3)), -6.0 * (np.cos(psi) - np.cos(0.3))
        z_heading = np.array([psi + rng.normal(0, 0.01), 0.01 + rng.normal(0, 0.01)])
        out.append((t, Observation("heading", t, HEADING_AND_RATE, z_heading, np.eye(2) * 1e-4)))
        if k % 2 == 0:
            z_dvl = rng.normal([0.06, 0.0, 0.0], 0.02)
            out.append((t, Observation("velocity", t, LINEAR_VELOCITY, z_dvl, np.eye(3) * 4e-4)))
            z_depth = np.array([50.0 + rng.normal(0, 0.05)])
            out.append((t, Observation("depth", t, (D,), z_depth, np.eye(1) * 2.5e-3)))
        if k % 10 == 4:
            z = np.array([north, east]) + rng.normal(0, 0.3, 2)
            if k == 154:
                z += 20.0  # a wild point, refused by the gate in both
            out.append((t + 1.1, Observation("position", t, POSITION, z, np.eye(2) * 0.09, 13.8)))
    return sorted(out, key=lambda m: m[0])


def run(kf: KalmanObserver, seconds: float, seed: int = 3) -> list[tuple[np.ndarray, ...]]:
    """The control loop's use of the filter at 10 Hz: fuse what arrived, predict to now,
    command a new force; returns x, P and the position innovation of every period."""
    rng = np.random.default_rng(seed)
    inbox = messages(rng, seconds)
    states: list[tuple[np.ndarray, ...]] = []
    for k in range(1, int(seconds * 10)):
        t = 0.1 * k
        while inbox and inbox[0][0] <= t:
            kf.fuse(inbox.pop(0)[1])
        kf.predict_to(t)
        kf.attitude = (0.02 * np.sin(0.5 * t), 0.1 + 0.02 * np.cos(0.3 * t))
        kf.set_tau(kf.t, np.array([30.0 * np.sin(0.1 * t), 10.0, -5.0, 2.0]))
        inn = kf.last_innovation.get("position")
        d2 = np.array([inn.d2, float(inn.accepted)] if inn else [0.0, 1.0])
        states.append((kf.x.copy(), kf.P.copy(), d2))
    return states


def test_the_compiled_filter_is_the_readable_one_over_many_cycles() -> None:
    compiled, readable = run(observer(), 30.0), run(observer(readable=True), 30.0)
    assert len(compiled) == 299
    for (x, P, d2), (x_ref, P_ref, d2_ref) in zip(compiled, readable, strict=True):
        np.testing.assert_allclose(x, x_ref, rtol=RTOL, atol=RTOL * np.abs(x_ref).max())
        np.testing.assert_allclose(P, P_ref, rtol=RTOL, atol=RTOL * np.abs(P_ref).max())
        np.testing.assert_allclose(d2, d2_ref, rtol=1e-9)
    # the wild point measured at 15.413 s arrives at 16.513 s, is refused in the period that
    # ends at 16.6 s (index 165) and is the last position innovation until the next fix is
    # fused at 17.6 s (index 175); every other fix passes the gate
    assert [k for k, (_, _, d2) in enumerate(compiled) if d2[1] == 0.0] == list(range(165, 175))


def test_the_same_inputs_give_the_same_bits() -> None:
    first, second = run(observer(), 12.0), run(observer(), 12.0)
    for a, b in zip(first, second, strict=True):
        for u, v in zip(a, b, strict=True):
            assert (u == v).all()
