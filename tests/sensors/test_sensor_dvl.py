"""DVL: lever arm and mounting angle, noise, four beams over flat and sloping seabeds."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sensorkit import run, suite_of

from hilbench.frames import Rzyx

BETA = math.radians(30.0)
CLEAN = {
    "kind": "dvl",
    "name": "dvl",
    "rate": 5.0,
    "noise": 0.0,
    "water_noise": 0.0,
    "altitude_noise": 0.0,
    "beam_angle": 30.0,
    "position": [-0.79, 0.0, -0.10],
    "orientation": [0.0, 0.0, 45.0],
}


def one(cfg: dict[str, object], **kw: object) -> object:
    msgs = run(suite_of(cfg), 0.2, **kw)
    return msgs[0]


def test_pure_yaw_gives_sway_at_the_lever_arm() -> None:
    # v_point = omega x r = (-r y, r x, 0) = (0, -0.79 r, 0); in the DVL frame (yaw 45 deg)
    # v_dvl = R_z(45)^T v_point = (-0.79 r sin 45, -0.79 r cos 45, 0)
    r = 0.2
    m = one(CLEAN, nu=(0, 0, 0, 0, 0, r))
    s = math.sin(math.radians(45.0))
    assert (m.u_b, m.v_b, m.w_b) == pytest.approx((-0.79 * r * s, -0.79 * r * s, 0.0), abs=1e-12)
    aligned = one({**CLEAN, "orientation": [0, 0, 0]}, nu=(0, 0, 0, 0, 0, r))
    assert aligned.v_b == pytest.approx(-0.79 * r, abs=1e-12)  # the turning peaks of fig. 5.21


def test_mounting_angle_gives_a_constant_sway_offset_in_straight_motion() -> None:
    # figure 5.9: u forward, no turn -> v_dvl = -u sin 45 deg, u_dvl = u cos 45 deg
    for u in (0.05, 0.1, 0.2):
        m = one(CLEAN, nu=(u, 0, 0, 0, 0, 0))
        assert m.v_b == pytest.approx(-u * math.sin(math.radians(45.0)), abs=1e-12)
        assert m.u_b == pytest.approx(u * math.cos(math.radians(45.0)), abs=1e-12)


def test_water_track_is_relative_to_the_current() -> None:
    # heading 90 deg, current 0.3 m/s north = 0.3 m/s to port in BODY: v_r = v - v_c
    m = one(
        {**CLEAN, "orientation": [0, 0, 0]},
        eta=(0, 0, 50.0, 0, 0, math.pi / 2),
        nu=(0.1, 0, 0, 0, 0, 0),
        current=(0.3, 0.0, 0.0),
    )
    assert (m.u_b, m.v_b) == pytest.approx((0.1, 0.0), abs=1e-12)
    assert (m.u_w, m.v_w, m.w_w) == pytest.approx((0.1, 0.3, 0.0), abs=1e-12)


def test_velocity_noise_std_within_five_percent() -> None:
    cfg = {**CLEAN, "rate": 20.0, "noise": 0.004, "water_noise": 0.01}
    msgs = run(suite_of(cfg), 300.0, h=0.05, nu=(0.3, 0, 0, 0, 0, 0))
    b = np.array([[m.u_b, m.v_b, m.w_b] for m in msgs])
    w = np.array([[m.u_w, m.v_w, m.w_w] for m in msgs])
    ideal = np.array([0.3 * math.cos(math.pi / 4), -0.3 * math.sin(math.pi / 4), 0.0])
    assert len(b) > 5000
    assert np.std(b - ideal) == pytest.approx(0.004, rel=0.05)
    assert np.std(w - ideal) == pytest.approx(0.01, rel=0.05)


def test_four_beams_over_a_flat_seabed_report_the_altitude() -> None:
    # DVL at 50 - 0.10 = 49.9 m, seabed at 70 m: every beam's range times cos(beta) is 20.1 m
    m = one(CLEAN)
    assert m.altitudes == pytest.approx((20.1,) * 4, abs=1e-9)
    assert m.altitude == pytest.approx(20.1, abs=1e-9)
    assert m.bottom_lock


def test_pitch_tilts_the_forward_and_aft_beams() -> None:
    # pitch theta: beams 1 (fwd) and 3 (aft) leave at beta +- theta from the vertical, so
    # lambda cos(beta) = H cos(beta) / cos(beta +- theta); beams 2, 4 at acos(cos b cos t)
    theta = math.radians(10.0)
    cfg = {**CLEAN, "position": [0, 0, 0], "orientation": [0, 0, 0]}
    m = one(cfg, eta=(0, 0, 50.0, 0, theta, 0))
    H, cb = 20.0, math.cos(BETA)
    assert m.altitudes[0] == pytest.approx(H * cb / math.cos(BETA + theta), abs=1e-9)
    assert m.altitudes[2] == pytest.approx(H * cb / math.cos(BETA - theta), abs=1e-9)
    assert m.altitudes[1] == pytest.approx(H / math.cos(theta), abs=1e-9)


def test_sloping_seabed() -> None:
    # depth grows northwards, s_n = 0.2: beam 1 (north) meets it at H / (cos b - s_n sin b)
    cfg = {**CLEAN, "position": [0, 0, 0], "orientation": [0, 0, 0]}
    m = one(cfg, seabed_slope=(0.2, 0.0))
    H, cb, sb = 20.0, math.cos(BETA), math.sin(BETA)
    assert m.altitudes[0] == pytest.approx(H * cb / (cb - 0.2 * sb), abs=1e-9)
    assert m.altitudes[2] == pytest.approx(H * cb / (cb + 0.2 * sb), abs=1e-9)
    assert m.altitudes[1] == pytest.approx(H, abs=1e-9)
    assert m.bottom_lock


def test_bottom_lock_lost_above_max_altitude_water_track_remains() -> None:
    cfg = {**CLEAN, "max_altitude": 30.0}
    assert one(cfg, seabed_depth=79.0).bottom_lock  # 29.1 m
    m = one(cfg, seabed_depth=81.0, nu=(0.1, 0, 0, 0, 0, 0))  # 31.1 m
    assert not m.bottom_lock
    assert math.isnan(m.u_b) and math.isnan(m.v_b)
    assert m.u_w == pytest.approx(0.1 * math.cos(math.pi / 4), abs=1e-12)
    assert m.altitudes == (0.0, 0.0, 0.0, 0.0)
    assert m.valid  # the instrument is fine, it just has no bottom


def test_bottom_lock_lost_at_steep_incidence() -> None:
    # slope 3 (72 deg): beam 1 never reaches the bottom, beams 2 and 4 meet it at 74 deg
    # incidence (> 65), only beam 3 is good: fewer than three beams, no lock
    cfg = {**CLEAN, "position": [0, 0, 0], "orientation": [0, 0, 0]}
    m = one(cfg, seabed_slope=(3.0, 0.0), seabed_depth=55.0)
    assert not m.bottom_lock
    assert m.altitudes[0] == 0.0 and m.altitudes[2] > 0.0


angles = st.floats(-180.0, 180.0)
small = st.floats(-1.0, 1.0)


@settings(max_examples=40, deadline=None)
@given(
    orientation=st.tuples(st.floats(-20, 20), st.floats(-20, 20), angles),
    position=st.tuples(small, small, small),
    nu=st.tuples(small, small, small, small, small, small),
)
def test_documented_inverse_recovers_the_body_velocity(
    orientation: tuple[float, float, float],
    position: tuple[float, float, float],
    nu: tuple[float, ...],
) -> None:
    # what a control system does with the mounting data: nu_1 = R_bs v_dvl - omega x r
    cfg = {**CLEAN, "orientation": list(orientation), "position": list(position)}
    m = one(cfg, nu=nu)
    R_bs = Rzyx(*(math.radians(a) for a in orientation))
    v = R_bs @ np.array([m.u_b, m.v_b, m.w_b]) - np.cross(nu[3:], position)
    assert v == pytest.approx(np.array(nu[:3]), abs=1e-9)


def test_lost_bottom_lock_with_a_resolution_does_not_break_quantisation() -> None:
    # the NaN of a missing bottom-track velocity must pass the rounding untouched
    m = one({**CLEAN, "resolution": 0.001, "max_altitude": 10.0}, nu=(0.1234, 0, 0, 0, 0, 0))
    assert not m.bottom_lock and math.isnan(m.u_b)
    assert m.u_w == pytest.approx(round(0.1234 * math.cos(math.pi / 4), 3), abs=1e-12)
