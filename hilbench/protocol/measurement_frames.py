"""One sensor message as one data-link frame: an envelope line, then the thesis's sentences.

The thesis's strings carry values but not the bench's bookkeeping (which sensor, when the
quantity was measured, when it arrived, the sensor's validity flag), so each frame starts
with an envelope line and then carries the values in the NMEA and thesis formats:

  #<kind>,<sensor>,<t>,<t_arrival>,<valid>[,<extra>]\r\n      t, t_arrival: s, 6 decimals
  <sentence>\r\n ...                                          valid: 1 or 0

  kind      extra            sentences, in this order
  gps       -                $GPGGA, $GPZDA, $HEHDT, Navipac (N_s, E_s, psi_s only)
  hipap     -                $PSIMSSB (C,H: x_ship/y_ship), $PSIMSSB (C,N: north_rel/east_rel),
                             $GPZDA (date and time of the fix), Navipac (N, E, Z only)
  pressure  pressure, Pa     ROV string (d only)
  imu       -                ROV string (n_turns, phi_C, r, roll, pitch, p, q), $HEHDT (heading)
  dvl       bottom lock 0|1  Navipac (u_b .. w_w, a1 .. a4 only), ROV string (alt only)

A decoder demands exactly these lines; anything else is a ProtocolError naming the line.
A value that is not a finite number (a DVL without bottom lock gives NaN velocities) travels
as an empty field of the Navipac or ROV string and decodes as NaN.

Speed: the lockstep link encodes and decodes every frame on its critical path, so a frame in
its common form (all values finite, all fields filled) takes a template and a regex
(frame_fastpath, fix_fastpath); everything else, and every error, takes the readable codecs
here (encode_measurement_by_field, decode_measurement_by_field), which give the same bytes
and values (test_codec_identity.py).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from hilbench.protocol import fix_fastpath, frame_fastpath
from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.fields import SENSOR_NAME, ascii_text, format_float, parse_float, parse_int
from hilbench.protocol.navipac import NavipacString, decode_navipac, encode_navipac
from hilbench.protocol.nmea import (
    Gga,
    decode_gga,
    decode_hdt,
    decode_zda,
    encode_gga,
    encode_hdt,
    encode_zda,
)
from hilbench.protocol.psimssb import Psimssb, decode_psimssb, encode_psimssb
from hilbench.protocol.rov_string import RovString, decode_rov_string, encode_rov_string
from hilbench.sensors.messages import (
    AnyMeasurement,
    DepthReading,
    DvlReading,
    GpsFix,
    HipapFix,
    ImuReading,
)

_LINES = {"gps": 4, "hipap": 4, "pressure": 1, "imu": 2, "dvl": 2}
_EXTRA = {"pressure", "dvl"}


def _envelope(kind: str, m: AnyMeasurement, extra: str | None) -> str:
    if not SENSOR_NAME.fullmatch(m.sensor):
        raise ProtocolError(f"frame: sensor name {m.sensor[:40]!r} is not [A-Za-z0-9_.-]{{1,32}}")
    parts = [f"#{kind}", m.sensor, format_float(m.t, 6, "frame t")]
    parts += [format_float(m.t_arrival, 6, "frame t_arrival"), "1" if m.valid else "0"]
    return ",".join([*parts, *([extra] if extra is not None else [])]) + "\r\n"


def _gps(m: GpsFix) -> list[str]:
    gga = Gga(m.utc_seconds % 86400.0, m.latitude, m.longitude, m.fix_quality, m.satellites, m.hdop)
    ship = NavipacString(N_s=m.north, E_s=m.east, psi_s=m.heading)
    return [encode_gga(gga), encode_zda(m.utc_seconds), encode_hdt(m.heading), encode_navipac(ship)]


def _hipap(m: HipapFix) -> list[str]:
    tod = m.utc_seconds % 86400.0

    def ssb(orient: str, x: float, y: float) -> str:
        return encode_psimssb(
            Psimssb(
                tod,
                m.transponder,
                m.valid,
                "",
                "C",
                orient,
                "M",
                x,
                y,
                m.depth,
                m.expected_accuracy,
            )
        )

    return [
        ssb("H", m.y_ship, m.x_ship),
        ssb("N", m.east_rel, m.north_rel),
        encode_zda(m.utc_seconds),
        encode_navipac(NavipacString(N=m.north, E=m.east, Z=m.depth)),
    ]


def encode_measurement(m: AnyMeasurement, utc_epoch: float = 0.0) -> bytes:
    """The frame payload for one measurement (see the module docstring for the layout).

    `utc_epoch` (s since 1970-01-01T00:00:00Z) is the scenario's UTC at its time zero: the
    sentences carry real dates and times, utc_epoch + utc_seconds.
    """
    fast = _encode_fast(m, utc_epoch)
    return fast if fast is not None else encode_measurement_by_field(m, utc_epoch)


def encode_measurement_by_field(m: AnyMeasurement, utc_epoch: float = 0.0) -> bytes:
    """encode_measurement the readable way, each sentence by its module's codec field by
    field: the oracle of the fast path, and the path every frame outside it takes."""
    if isinstance(m, GpsFix | HipapFix):
        m = dataclasses.replace(m, utc_seconds=m.utc_seconds + utc_epoch)
    if isinstance(m, GpsFix):
        head, lines = _envelope("gps", m, None), _gps(m)
    elif isinstance(m, HipapFix):
        head, lines = _envelope("hipap", m, None), _hipap(m)
    elif isinstance(m, DepthReading):
        head = _envelope("pressure", m, format_float(m.pressure, 1, "frame pressure"))
        lines = [encode_rov_string(RovString(d=m.depth))]
    elif isinstance(m, ImuReading):
        rov = RovString(
            n_turns=m.n_turns, phi_C=m.phi_c, r=m.r, roll=m.roll, pitch=m.pitch, p=m.p, q=m.q
        )
        head, lines = _envelope("imu", m, None), [encode_rov_string(rov), encode_hdt(m.heading)]
    elif isinstance(m, DvlReading):
        a1, a2, a3, a4 = m.altitudes
        nav = NavipacString(
            u_b=m.u_b,
            v_b=m.v_b,
            w_b=m.w_b,
            u_w=m.u_w,
            v_w=m.v_w,
            w_w=m.w_w,
            a1=a1,
            a2=a2,
            a3=a3,
            a4=a4,
        )
        head = _envelope("dvl", m, "1" if m.bottom_lock else "0")
        lines = [encode_navipac(nav), encode_rov_string(RovString(alt=m.altitude))]
    else:
        raise ProtocolError(f"frame: no wire format for {type(m).__name__}")
    return (head + "".join(lines)).encode("ascii")


def _encode_fast(m: AnyMeasurement, utc_epoch: float) -> bytes | None:
    """Frames in their common form (frame_fastpath, fix_fastpath); None for all else."""
    if isinstance(m, ImuReading):
        return frame_fastpath.encode_imu(m)
    if isinstance(m, DvlReading):
        return frame_fastpath.encode_dvl(m)
    if isinstance(m, DepthReading):
        return frame_fastpath.encode_pressure(m)
    if isinstance(m, GpsFix):
        return fix_fastpath.encode_gps(m, utc_epoch)
    if isinstance(m, HipapFix):
        return fix_fastpath.encode_hipap(m, utc_epoch)
    return None


def _decode_fast(payload: bytes, utc_epoch: float) -> AnyMeasurement | None:
    """Frames in their common form (frame_fastpath, fix_fastpath); None for all else, which
    the readable path decodes or rejects with its precise message."""
    if not isinstance(payload, bytes):
        return None
    if payload.startswith(b"#imu,"):
        return frame_fastpath.decode_imu(payload)
    if payload.startswith(b"#dvl,"):
        return frame_fastpath.decode_dvl(payload)
    if payload.startswith(b"#pressure,"):
        return frame_fastpath.decode_pressure(payload)
    if payload.startswith(b"#gps,"):
        return fix_fastpath.decode_gps(payload, utc_epoch)
    if payload.startswith(b"#hipap,"):
        return fix_fastpath.decode_hipap(payload, utc_epoch)
    return None


def _need(value: float | None, what: str) -> float:
    """An empty field of the thesis strings is "no value" (a DVL without bottom lock): NaN."""
    return math.nan if value is None else float(value)


def _only(s: NavipacString | RovString, allowed: set[str], what: str) -> None:
    filled = {k for k, v in vars(s).items() if v is not None}
    if not filled <= allowed:
        raise ProtocolError(f"frame: {what} fills {sorted(filled - allowed)}, which it must not")


def decode_measurement(payload: bytes, utc_epoch: float = 0.0) -> AnyMeasurement:
    """The measurement back; utc_seconds relative to `utc_epoch` as encode_measurement's."""
    fast = _decode_fast(payload, utc_epoch)
    return fast if fast is not None else decode_measurement_by_field(payload, utc_epoch)


def decode_measurement_by_field(payload: bytes, utc_epoch: float = 0.0) -> AnyMeasurement:
    """decode_measurement the readable way (the oracle of the fast path): every malformed
    frame is rejected here, with the message naming its sentence and field."""
    m = _decode(payload)
    if isinstance(m, GpsFix | HipapFix):
        m = dataclasses.replace(m, utc_seconds=m.utc_seconds - utc_epoch)
    return m


def _decode(payload: bytes) -> AnyMeasurement:
    text = ascii_text(payload, "frame")
    if not text.endswith("\r\n"):
        raise ProtocolError("frame: does not end with CR LF")
    lines = [line + "\r\n" for line in text[:-2].split("\r\n")]
    head = lines[0][:-2].split(",")
    kind = head[0][1:] if head[0].startswith("#") else ""
    if kind not in _LINES:
        raise ProtocolError(f"frame: unknown envelope {head[0][:16]!r}; kinds: {sorted(_LINES)}")
    if len(head) != 5 + (kind in _EXTRA) or len(lines) != 1 + _LINES[kind]:
        raise ProtocolError(
            f"frame: {kind} needs {5 + (kind in _EXTRA)} envelope fields and "
            f"{_LINES[kind]} sentences, got {len(head)} and {len(lines) - 1}"
        )
    if not SENSOR_NAME.fullmatch(head[1]) or head[4] not in ("0", "1"):
        raise ProtocolError("frame: envelope sensor name or valid flag malformed")
    base: dict[str, Any] = {
        "sensor": head[1],
        "t": parse_float(head[2], "frame t"),
        "t_arrival": parse_float(head[3], "frame t_arrival"),
        "valid": head[4] == "1",
    }
    body = lines[1:]
    if kind == "gps":
        return _decode_gps(base, body)
    if kind == "hipap":
        return _decode_hipap(base, body)
    if kind == "pressure":
        rov = decode_rov_string(body[0])
        _only(rov, {"d"}, "pressure ROV string")
        return DepthReading(
            **base, pressure=parse_float(head[5], "frame pressure"), depth=_need(rov.d, "d")
        )
    if kind == "imu":
        return _decode_imu(base, body)
    return _decode_dvl(base, head[5], body)


def _decode_gps(base: dict[str, Any], body: list[str]) -> GpsFix:
    gga, utc, heading = decode_gga(body[0]), decode_zda(body[1]), decode_hdt(body[2])
    ship = decode_navipac(body[3])
    _only(ship, {"N_s", "E_s", "psi_s"}, "gps Navipac string")
    if abs((utc % 86400.0) - gga.seconds_of_day) > 0.0015:
        raise ProtocolError("frame: gps $GPZDA and $GPGGA times disagree")
    return GpsFix(
        **base,
        latitude=gga.latitude,
        longitude=gga.longitude,
        north=_need(ship.N_s, "N_s"),
        east=_need(ship.E_s, "E_s"),
        heading=heading,
        fix_quality=gga.fix_quality,
        satellites=gga.satellites,
        hdop=gga.hdop,
        utc_seconds=utc,
    )


def _decode_hipap(base: dict[str, Any], body: list[str]) -> HipapFix:
    h, n = decode_psimssb(body[0]), decode_psimssb(body[1])
    utc, nav = decode_zda(body[2]), decode_navipac(body[3])
    if (h.orientation, n.orientation, h.coordinate_system, n.coordinate_system) != (
        "H",
        "N",
        "C",
        "C",
    ):
        raise ProtocolError("frame: hipap needs $PSIMSSB C,H then C,N")
    _only(nav, {"N", "E", "Z"}, "hipap Navipac string")
    return HipapFix(
        **base,
        transponder=h.transponder,
        x_ship=h.y,
        y_ship=h.x,
        north_rel=n.y,
        east_rel=n.x,
        depth=h.depth,
        north=_need(nav.N, "N"),
        east=_need(nav.E, "E"),
        expected_accuracy=_need(h.expected_accuracy, "expected accuracy"),
        utc_seconds=utc,
    )


def _decode_imu(base: dict[str, Any], body: list[str]) -> ImuReading:
    rov, heading = decode_rov_string(body[0]), decode_hdt(body[1])
    _only(rov, {"n_turns", "phi_C", "r", "roll", "pitch", "p", "q"}, "imu ROV string")
    return ImuReading(
        **base,
        heading=heading,
        n_turns=_count(rov.n_turns),
        phi_c=_need(rov.phi_C, "phi_C"),
        roll=_need(rov.roll, "roll"),
        pitch=_need(rov.pitch, "pitch"),
        p=_need(rov.p, "p"),
        q=_need(rov.q, "q"),
        r=_need(rov.r, "r"),
    )


def _count(n_turns: int | None) -> int:
    if n_turns is None:
        raise ProtocolError("frame: imu ROV string has no n_turns")
    return n_turns


def _decode_dvl(base: dict[str, Any], lock: str, body: list[str]) -> DvlReading:
    nav, rov = decode_navipac(body[0]), decode_rov_string(body[1])
    if parse_int(lock, "frame bottom lock") not in (0, 1) or len(lock) != 1:
        raise ProtocolError(f"frame: dvl bottom lock must be 0 or 1, got {lock[:8]!r}")
    names = {"u_b", "v_b", "w_b", "u_w", "v_w", "w_w", "a1", "a2", "a3", "a4"}
    _only(nav, names, "dvl Navipac string")
    _only(rov, {"alt"}, "dvl ROV string")
    v = {k: _need(getattr(nav, k), k) for k in names}
    return DvlReading(
        **base,
        bottom_lock=lock == "1",
        u_b=v["u_b"],
        v_b=v["v_b"],
        w_b=v["w_b"],
        u_w=v["u_w"],
        v_w=v["v_w"],
        w_w=v["w_w"],
        altitudes=(v["a1"], v["a2"], v["a3"], v["a4"]),
        altitude=_need(rov.alt, "alt"),
    )
