"""GPS latitude/longitude <-> NED about the origin (flat earth with local WGS-84 radii)."""

from __future__ import annotations

import math

import pytest

from hilbench.sensors.geodesy import (
    ecef_to_tangent_ned,
    geodetic_to_ecef,
    geodetic_to_ned,
    ned_to_geodetic,
    radii_of_curvature,
)

LAT0, LON0 = math.radians(63.46), math.radians(10.38)


@pytest.mark.parametrize("ned", [(0.0, 0.0, 0.0), (812.3, -455.1, -12.0), (-3000.0, 2500.0, 4.0)])
def test_round_trip_within_a_millimetre(ned: tuple[float, float, float]) -> None:
    lat, lon, h = ned_to_geodetic(*ned, LAT0, LON0)
    back = geodetic_to_ned(lat, lon, h, LAT0, LON0)
    assert back == pytest.approx(ned, abs=1e-3)


@pytest.mark.parametrize("ne", [(50.0, 0.0), (0.0, 50.0), (-35.0, 35.0), (0.0, -50.0)])
def test_matches_the_exact_tangent_plane_within_a_millimetre_near_the_origin(
    ne: tuple[float, float],
) -> None:
    # the flat-earth error is about d^2 tan(lat) / (2 R) (a parallel curves away from the
    # tangent plane's east axis): 0.4 mm at 50 m east at 63.46 deg N
    lat, lon, h = ned_to_geodetic(ne[0], ne[1], 0.0, LAT0, LON0)
    exact = ecef_to_tangent_ned(*geodetic_to_ecef(lat, lon, h), LAT0, LON0)
    assert exact[0] == pytest.approx(ne[0], abs=1e-3)
    assert exact[1] == pytest.approx(ne[1], abs=1e-3)


def test_flat_earth_error_grows_as_the_curvature_term() -> None:
    # 1 km east: the tangent plane sees the parallel d^2 tan(lat) / (2 R_N) = 0.157 m north
    lat, lon, h = ned_to_geodetic(0.0, 1000.0, 0.0, LAT0, LON0)
    exact = ecef_to_tangent_ned(*geodetic_to_ecef(lat, lon, h), LAT0, LON0)
    R_N = radii_of_curvature(LAT0).R_N
    assert exact[0] == pytest.approx(1000.0**2 * math.tan(LAT0) / (2 * R_N), rel=0.01)


def test_one_arc_minute_of_latitude_is_the_meridian_radius_times_it() -> None:
    # R_M at 63.46 deg from the WGS-84 formula; one arc-minute is about 1.857 km there
    r = radii_of_curvature(LAT0)
    lat, _, _ = ned_to_geodetic(r.R_M * math.radians(1 / 60), 0.0, 0.0, LAT0, LON0)
    assert math.degrees(lat - LAT0) * 60 == pytest.approx(1.0, rel=1e-12)
    assert 1850.0 < r.R_M * math.radians(1 / 60) < 1865.0
