"""The plant against numbers the physics fixes (thesis eq. 3.17-3.18)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from hilbench.frames import G, Rzyx
from hilbench.vessel.params import load_vessel
from hilbench.vessel.plant import BREAKDOWN_TERMS, DEFAULT_STEP, Plant, PlantDiverged

NO_CURRENT = np.zeros(3)


def run(
    plant: Plant,
    x: np.ndarray,
    seconds: float,
    tau: np.ndarray,
    current: np.ndarray = NO_CURRENT,
    h: float = DEFAULT_STEP,
) -> np.ndarray:
    for i in range(round(seconds / h)):
        x = plant.step(x, i * h, h, tau, current)
    return x


def test_steady_surge_speed_matches_quadratic_damping_balance() -> None:
    # T = d_l u + d_nl |u| u  =>  u = (-d_l + sqrt(d_l^2 + 4 d_nl T)) / (2 d_nl)
    rov = Plant(load_vessel("minerva-kirkeby-master", {"umbilical": None, "net_buoyancy": 0.0}))
    thrust = 100.0
    x = run(rov, rov.initial_state([0, 0, 50, 0, 0, 0]), 300.0, np.array([thrust, 0, 0, 0, 0, 0]))
    d_l, d_nl = rov.D_L[0, 0], rov.D_NL[0]
    assert x[6] == pytest.approx(
        (-d_l + math.sqrt(d_l**2 + 4 * d_nl * thrust)) / (2 * d_nl), abs=1e-4
    )


def test_umbilical_drag_adds_to_the_quadratic_damping_in_surge() -> None:
    # uniform water: the cable adds a rho d C_d h / 2 to d_nl (eq. 3.15), h the depth. Its
    # moment trims the nose up by about 2 deg, so the vehicle climbs slowly: take h at the end.
    vessel = load_vessel(
        "minerva-kirkeby-master",
        {"net_buoyancy": 0.0, "umbilical": {"cable_weight_per_metre": 0.0}},
    )
    rov = Plant(vessel)
    depth, thrust = 200.0, 100.0
    x = run(
        rov, rov.initial_state([0, 0, depth, 0, 0, 0]), 300.0, np.array([thrust, 0, 0, 0, 0, 0])
    )
    u = vessel.umbilical
    d_cable = 0.5 * 0.5 * 1025 * u.diameter * u.drag_coefficient * x[2]
    d_l, d_nl = rov.D_L[0, 0], rov.D_NL[0] + d_cable
    expected = (-d_l + math.sqrt(d_l**2 + 4 * d_nl * thrust)) / (2 * d_nl)
    assert x[6] == pytest.approx(expected, abs=1e-4)
    assert 190.0 < x[2] < depth


def test_initial_heave_acceleration_from_rest_is_net_weight_over_heave_mass() -> None:
    # nu_dot = M^-1 (-g(eta)); heave decoupled in A.1-A.2: (W - B) / (m + Z_wdot), down
    # positive, plus A.6's cable weight 1.2 w_cable h at depth h
    v = load_vessel("minerva-kirkeby-master")
    rov = Plant(v)
    depth = 50.0
    rov.step(rov.initial_state([0, 0, depth, 0, 0, 0]), 0.0, DEFAULT_STEP, np.zeros(6), NO_CURRENT)
    cable = 1.2 * -2.83e-3 * depth
    assert rov.nu_dot[2] == pytest.approx((v.W - v.B + cable) / (460.0 + 326.0), rel=1e-12)
    assert rov.nu_dot[2] < 0  # 5 N net buoyancy: it rises
    neutral = Plant(load_vessel("minerva-kirkeby-master", {"umbilical": None}))
    neutral.step(neutral.initial_state([0, 0, depth, 0, 0, 0]), 0.0, 0.05, np.zeros(6), NO_CURRENT)
    assert neutral.nu_dot[2] == pytest.approx(-5.0 / 786.0, rel=1e-12)
    np.testing.assert_allclose(neutral.nu_dot[[0, 1, 3, 4, 5]], 0.0, atol=1e-15)


def test_breakdown_sums_to_mass_times_acceleration() -> None:
    rov = Plant(load_vessel("sf30k-berg"))
    x = rov.initial_state([0, 0, 30, 0.05, 0.1, 1.0], [0.4, -0.2, 0.1, 0.02, -0.03, 0.1])
    tau = np.array([300.0, -100, 50, 0, 0, 40])
    rov.step(x, 0.0, DEFAULT_STEP, tau, np.array([0.3, 0.2, 0.0]), None, (10.0, 0.0))
    b = rov.breakdown
    assert tuple(b.keys()) == BREAKDOWN_TERMS
    np.testing.assert_allclose(b["thrust"], tau)
    np.testing.assert_allclose(rov.M @ rov.nu_dot, b["thrust"] + b["environment_total"], atol=1e-9)
    others = sum(
        (b[t] for t in BREAKDOWN_TERMS if t not in ("thrust", "environment_total")), np.zeros(6)
    )
    np.testing.assert_allclose(b["environment_total"], others, atol=1e-12)


def test_neutral_vehicle_without_thrust_drifts_with_the_current() -> None:
    rov = Plant(load_vessel("minerva-kirkeby-master", {"net_buoyancy": 0.0, "umbilical": None}))
    current = np.array([0.3, -0.2, 0.0])
    x = run(rov, rov.initial_state([0, 0, 50, 0, 0, 0.7]), 400.0, np.zeros(6), current)
    v_ned = Rzyx(*x[3:6]) @ x[6:9]
    np.testing.assert_allclose(v_ned, current, atol=1e-4)


def linear_roll_pitch_period(rov: Plant, dof: int) -> float:
    # linearised about rest: M [nu_dot] = -G eta with coupling sway-roll (dof 3) or surge-pitch
    # (dof 4); G has the restoring stiffness z_g W - z_b B on the angle and (W - B) in
    # sway/surge, the (3,4) block of eq. 3.12 differentiated.
    lin = 1 if dof == 3 else 0
    K = rov.r_g[2] * rov.W - rov.r_b[2] * rov.B
    Minv = np.linalg.inv(rov.M[np.ix_([lin, dof], [lin, dof])])
    column = np.array([-(rov.W - rov.B) if dof == 3 else (rov.W - rov.B), K])
    omega2 = (Minv @ column)[1]
    return 2 * math.pi / math.sqrt(omega2)


@pytest.mark.parametrize("dof", [3, 4])
@pytest.mark.parametrize("name", ["minerva-kirkeby-master", "minerva-kirkeby-project-corrected"])
def test_small_roll_and_pitch_periods_match_restoring_over_effective_inertia(
    name: str, dof: int
) -> None:
    zero = [[0.0] * 6 for _ in range(6)]
    rov = Plant(load_vessel(name, {"umbilical": None, "damping": {"D_L": zero, "D_NL": [0.0] * 6}}))
    eta0 = [0, 0, 50, 0, 0, 0]
    eta0[dof] = math.radians(1.0)
    x = rov.initial_state(eta0)
    h, angle, times = 0.01, [], []
    for i in range(int(30 / h)):
        x = rov.step(x, i * h, h, np.zeros(6), NO_CURRENT)
        angle.append(x[dof])
        times.append((i + 1) * h)
    a = np.array(angle)
    # upward zero crossings, linearly interpolated
    idx = np.flatnonzero((a[:-1] < 0) & (a[1:] >= 0))
    crossings = [times[i] + (times[i + 1] - times[i]) * (-a[i]) / (a[i + 1] - a[i]) for i in idx]
    measured = (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    assert len(crossings) >= 5
    assert measured == pytest.approx(linear_roll_pitch_period(rov, dof), rel=0.02)


def manoeuvre(plant: Plant, h: float) -> np.ndarray:
    """120 s: surge and turn, sway and heave, reverse and turn back, coast; current on."""
    x = plant.initial_state([0, 0, 50, 0, 0, 0])
    current = np.array([0.3, -0.2, 0.0])
    for i in range(round(120 / h)):
        t = i * h
        phase = int((t + 1e-9) // 30)
        tau = [
            np.array([100.0, 0, 0, 0, 0, 10]),
            np.array([0, 80.0, 20, 0, 0, 0]),
            np.array([-60.0, 0, 0, 0, 0, -10]),
            np.zeros(6),
        ][phase]
        x = plant.step(x, t, h, tau, current, None, (5.0, 5.0))
    return x


@pytest.mark.parametrize(
    "name", ["minerva-kirkeby-master", "minerva-kirkeby-project", "sf30k-berg"]
)
def test_halving_the_default_step_changes_a_120_s_manoeuvre_by_less_than_a_millimetre(
    name: str,
) -> None:
    plant = Plant(load_vessel(name))
    a, b = manoeuvre(plant, DEFAULT_STEP), manoeuvre(plant, DEFAULT_STEP / 2)
    assert np.linalg.norm(a[:3] - b[:3]) < 1e-3
    assert np.linalg.norm(a[:3]) > 10.0  # it did move


def test_the_default_step_is_the_largest_that_converges() -> None:
    # doubling it breaks the 1 mm criterion for the Kirkeby project model (docs/models.md)
    plant = Plant(load_vessel("minerva-kirkeby-project"))
    h = 2 * DEFAULT_STEP
    assert np.linalg.norm(manoeuvre(plant, h)[:3] - manoeuvre(plant, h / 2)[:3]) > 1e-3


def test_divergence_names_the_state_and_the_time() -> None:
    rov = Plant(load_vessel("minerva-kirkeby-master"))
    x = rov.initial_state([0, 0, 50, 0, math.radians(84.0), 0], [0, 0, 0, 0, 1.0, 0])
    with pytest.raises(PlantDiverged, match=r"t = 0\.\d+ s: pitch = ") as err:
        for i in range(100):
            x = rov.step(x, i * DEFAULT_STEP, DEFAULT_STEP, np.zeros(6), NO_CURRENT)
    assert err.value.state == "pitch" and err.value.t < 1.0
    with pytest.raises(PlantDiverged, match="u = nan"):
        rov.step(
            rov.initial_state([0, 0, 50, 0, 0, 0], [math.nan, 0, 0, 0, 0, 0]),
            0.0,
            0.05,
            np.zeros(6),
            NO_CURRENT,
        )
    with pytest.raises(PlantDiverged, match="above the surface"):
        rov.step(rov.initial_state([0, 0, -5, 0, 0, 0]), 0.0, 0.05, np.zeros(6), NO_CURRENT)


def test_step_does_not_mutate_its_input_and_is_repeatable() -> None:
    rov = Plant(load_vessel("minerva-kirkeby-master"))
    x = rov.initial_state([0, 0, 50, 0, 0, 0], [0.2, 0, 0, 0, 0, 0])
    x0 = x.copy()
    a = rov.step(x, 0.0, 0.05, np.ones(6), np.array([0.1, 0, 0]))
    b = rov.step(x, 0.0, 0.05, np.ones(6), np.array([0.1, 0, 0]))
    np.testing.assert_array_equal(x, x0)
    np.testing.assert_array_equal(a, b)
    assert rov.initial_state([1, 2, 3, 0, 0, 0]).shape == (12,)


def regular_wave(amplitude: float = 1.0, period: float = 5.0) -> SimpleNamespace:
    omega = 2 * math.pi / period
    return SimpleNamespace(
        amplitude=np.array([amplitude]),
        omega=np.array([omega]),
        k=np.array([omega**2 / G]),  # deep water
        direction=np.array([0.0]),
        phase=np.array([0.0]),
    )


def test_a_neutral_point_body_follows_the_particle_orbit_and_the_stokes_drift() -> None:
    # Froude-Krylov only (rho V = m, no added mass, no damping, no moments): the body is a
    # water particle. Linear theory: a closed orbit of radius a e^{-k d} and, to second
    # order, a mean drift along the waves at the Stokes speed omega k a^2 e^{-2 k d}.
    tiny = [[1e-9 if i == j else 0.0 for j in range(6)] for i in range(6)]
    zero = [[0.0] * 6 for _ in range(6)]
    body = load_vessel(
        "minerva-fernandes-1",
        {
            "net_buoyancy": 0.0,
            "umbilical": None,
            "cog": [0, 0, 1e-3],
            "cob": [0, 0, 0],
            "M_A": tiny,
            "damping": {"D_L": zero, "D_NL": [0.0] * 6},
        },
    )
    rov, waves = Plant(body), regular_wave()
    a, omega, k = 1.0, waves.omega[0], waves.k[0]
    d0 = 3.0
    x = rov.initial_state([0, 0, d0, 0, 0, 0], [omega * a * math.exp(-k * d0), 0, 0, 0, 0, 0])
    h, north, down = 0.02, [], []
    for i in range(round(60 / h)):
        x = rov.step(x, i * h, h, np.zeros(6), NO_CURRENT, waves)
        north.append(x[0])
        down.append(x[2])
    n, d = np.array(north[-round(30 / h) :]), np.array(down[-round(30 / h) :])
    d_mean = d.mean()
    assert (d.max() - d.min()) / 2 == pytest.approx(a * math.exp(-k * d_mean), rel=0.03)
    assert abs(np.mean(down[: round(10 / h)]) - d_mean) < 0.01  # no vertical drift
    drift = np.polyfit(np.arange(len(n)) * h, n, 1)[0]
    assert drift == pytest.approx(omega * k * a**2 * math.exp(-2 * k * d_mean), rel=0.1)


def test_waves_move_the_vehicle_near_the_surface_and_not_at_60_m() -> None:
    # thesis 5.4: 1 m amplitude, 5 s period near the surface must visibly move the ROV
    waves = regular_wave()
    k = waves.k[0]
    moved = {}
    for depth in (3.0, 60.0):
        rov = Plant(load_vessel("minerva-kirkeby-master", {"net_buoyancy": 0.0, "umbilical": None}))
        x = rov.initial_state([0, 0, depth, 0, 0, 0])
        north = []
        for i in range(round(60 / DEFAULT_STEP)):
            x = rov.step(x, i * DEFAULT_STEP, DEFAULT_STEP, np.zeros(6), NO_CURRENT, waves)
            north.append(x[0])
        last = np.array(north[-round(10 / DEFAULT_STEP) :])
        moved[depth] = (last.max() - last.min()) / 2
    assert moved[3.0] > 0.5 * math.exp(-k * 3.0)  # of the order of the orbit radius, 0.62 m
    assert moved[60.0] < 1e-3  # e^{-k 60} = 6e-5


def test_kirkeby_exponential_damping_sets_the_steady_surge_speed() -> None:
    # A.5 in surge: T = 0.8 d_1 exp(-2 u^2) u + d_1 u^2 (u > 0), solved for u by bisection
    rov = Plant(
        load_vessel(
            "minerva-kirkeby-master",
            {
                "umbilical": None,
                "net_buoyancy": 0.0,
                "damping": {"linear_model": "kirkeby_exponential"},
            },
        )
    )
    thrust, d1 = 40.0, rov.D_NL[0]

    def residual(u: float) -> float:
        return 0.8 * d1 * math.exp(-2 * u * u) * u + d1 * u * u - thrust

    lo, hi = 0.0, 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if residual(mid) < 0 else (lo, mid)
    x = run(rov, rov.initial_state([0, 0, 50, 0, 0, 0]), 200.0, np.array([thrust, 0, 0, 0, 0, 0]))
    assert x[6] == pytest.approx(lo, abs=1e-4)
    standard = (-rov.D_L[0, 0] + math.sqrt(rov.D_L[0, 0] ** 2 + 4 * d1 * thrust)) / (2 * d1)
    assert abs(lo - standard) > 0.01  # the two models differ here: the test can tell them apart


def test_mooring_umbilical_holds_the_vehicle_where_thrust_balances_K_cd() -> None:
    # A.11 at level attitude pulls with -0.3 (N - N_ship) and -0.12 d; in equilibrium the
    # surge thrust T_x = 0.3 (N - N_ship) and the heave thrust T_z = (B - W) + 0.12 d
    vessel = load_vessel("minerva-kirkeby-project-corrected")
    rov = Plant(vessel)
    ship = (5.0, -2.0)
    tau = np.array([3.0, 0.0, vessel.B - vessel.W + 0.12 * 40.0, 0, 0, 0])
    x = rov.initial_state([ship[0], ship[1], 40.0, 0, 0, 0])
    h = DEFAULT_STEP
    for i in range(round(2500 / h)):
        x = rov.step(x, i * h, h, tau, NO_CURRENT, None, ship)
    assert x[0] == pytest.approx(ship[0] + 3.0 / 0.3, abs=0.02)
    assert x[1] == pytest.approx(ship[1], abs=1e-6)
    assert x[2] == pytest.approx(40.0, abs=0.02)


def test_sf30k_settles_at_the_trim_its_cob_offset_implies() -> None:
    # g(eta) = 0 (Fossen eq. 4.6) with W = B and the CoG at the origin:
    # tan(phi) = -y_b / -z_b, tan(theta) = x_b cos(phi) / -z_b (about 12 deg nose-up)
    vessel = load_vessel("sf30k-berg", {"net_buoyancy": 0.0, "umbilical": None})
    x_b, y_b, z_b = vessel.cob
    phi = math.atan2(-y_b, -z_b)
    theta = math.atan2(x_b * math.cos(phi), -z_b)
    rov = Plant(vessel)
    x = run(rov, rov.initial_state([0, 0, 50, 0, 0, 0]), 120.0, np.zeros(6))
    assert x[3] == pytest.approx(phi, abs=1e-4)
    assert x[4] == pytest.approx(theta, abs=1e-4)
    assert math.degrees(theta) == pytest.approx(12.0, abs=0.05)  # as the fixture's notes say


def test_a_positively_buoyant_vehicle_without_thrust_floats_at_the_surface() -> None:
    # B s = W with s = (d + H/2) / H the submerged fraction of the hull height H:
    # it floats with its origin at d = H (W / B - 1/2), not flying out of the water
    v = load_vessel("minerva-kirkeby-project-corrected", {"umbilical": None})  # B - W = 50 N
    rov = Plant(v)
    H = v.dimensions.height
    x = run(rov, rov.initial_state([0, 0, 10.0, 0, 0, 0]), 400.0, np.zeros(6))
    assert x[2] == pytest.approx(H * (v.W / v.B - 0.5), abs=1e-3)
    assert abs(x[8]) < 1e-4
