"""Latitude/longitude <-> local NED about a geodetic origin (flat-earth, local ellipsoid radii).

The bench's NED frame is a local tangent plane at the scenario's origin. GPS reports the
ship's antenna as latitude/longitude, so the two are tied by the flat-earth mapping with the
WGS-84 radii of curvature at the origin (Fossen 2011 section 2.1.2; Farrell 2008 eq. 2.6):

    R_N = a / sqrt(1 - e^2 sin^2 mu_0)                 prime vertical radius
    R_M = R_N (1 - e^2) / (1 - e^2 sin^2 mu_0)         meridian radius
    mu  = mu_0 + north / (R_M + h_0)
    l   = l_0  + east  / ((R_N + h_0) cos mu_0)
    h   = h_0  - down

The mapping is linear, so the round trip is exact; against the exact tangent-plane (ECEF)
conversion it differs by the curvature the flat NED frame leaves out, to second order about
d^2 tan(mu_0) / (2 R) along a parallel and d^2 / (2 R) in height: under 1 mm within 50 m of
an origin at 63.5 deg N, 16 cm at 1 km. The GPS only needs the mapping to be consistent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, PlainSerializer

WGS84_A = 6_378_137.0  # m, semi-major axis
WGS84_F = 1.0 / 298.257_223_563  # flattening
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)  # first eccentricity squared


@dataclass(frozen=True)
class LocalRadii:
    """Radii of curvature of the WGS-84 ellipsoid at one latitude."""

    R_N: float  # m, prime vertical
    R_M: float  # m, meridian


def radii_of_curvature(latitude: float) -> LocalRadii:
    """R_N and R_M at a geodetic latitude (rad)."""
    s2 = math.sin(latitude) ** 2
    R_N = WGS84_A / math.sqrt(1.0 - WGS84_E2 * s2)
    return LocalRadii(R_N=R_N, R_M=R_N * (1.0 - WGS84_E2) / (1.0 - WGS84_E2 * s2))


def ned_to_geodetic(
    north: float,
    east: float,
    down: float,
    lat0: float,
    lon0: float,
    h0: float = 0.0,
) -> tuple[float, float, float]:
    """(latitude rad, longitude rad, ellipsoidal height m) of a NED point about the origin."""
    r = radii_of_curvature(lat0)
    lat = lat0 + north / (r.R_M + h0)
    lon = lon0 + east / ((r.R_N + h0) * math.cos(lat0))
    return lat, lon, h0 - down


def geodetic_to_ned(
    lat: float,
    lon: float,
    h: float,
    lat0: float,
    lon0: float,
    h0: float = 0.0,
) -> tuple[float, float, float]:
    """Inverse of ned_to_geodetic: (north, east, down) in m."""
    r = radii_of_curvature(lat0)
    dlon = (lon - lon0 + math.pi) % (2.0 * math.pi) - math.pi  # across the antimeridian
    return (lat - lat0) * (r.R_M + h0), dlon * (r.R_N + h0) * math.cos(lat0), h0 - h


def geodetic_to_ecef(lat: float, lon: float, h: float) -> tuple[float, float, float]:
    """Exact WGS-84 geodetic -> Earth-centred Earth-fixed (Fossen 2011 eq. 2.91).

    Kept as the oracle the flat-earth mapping is tested against.
    """
    R_N = radii_of_curvature(lat).R_N
    return (
        (R_N + h) * math.cos(lat) * math.cos(lon),
        (R_N + h) * math.cos(lat) * math.sin(lon),
        (R_N * (1.0 - WGS84_E2) + h) * math.sin(lat),
    )


def ecef_to_tangent_ned(
    x: float, y: float, z: float, lat0: float, lon0: float, h0: float = 0.0
) -> tuple[float, float, float]:
    """ECEF point in the exact tangent-plane NED frame at the origin (Fossen 2011 eq. 2.84)."""
    x0, y0, z0 = geodetic_to_ecef(lat0, lon0, h0)
    dx, dy, dz = x - x0, y - y0, z - z0
    sl, cl = math.sin(lat0), math.cos(lat0)
    so, co = math.sin(lon0), math.cos(lon0)
    north = -sl * co * dx - sl * so * dy + cl * dz
    east = -so * dx + co * dy
    down = -cl * co * dx - cl * so * dy - sl * dz
    return north, east, down


_AS_DEGREES = PlainSerializer(math.degrees, return_type=float)


class GeodeticOrigin(BaseModel):
    """Where the NED frame's origin lies on the Earth (YAML in degrees, held in radians)."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)

    latitude: Annotated[
        float, Field(ge=-89.0, le=89.0), AfterValidator(math.radians), _AS_DEGREES
    ] = Field(63.46, description="deg; default in the Trondheimsfjord off Munkholmen")
    longitude: Annotated[
        float, Field(ge=-180.0, le=180.0), AfterValidator(math.radians), _AS_DEGREES
    ] = Field(10.38, description="deg")
    height: float = Field(0.0, description="m, ellipsoidal height of the origin (sea level)")
