"""The raw NMEA streams over UDP (appendix B.2.1): what a control system that bypasses
Navipac reads. GpsFix -> $GPGGA, $GPRMC, $GPZDA, $HEHDT; HipapFix -> $PSIMSSB (C, H).
One datagram per sentence, to every configured target."""

from __future__ import annotations

import contextlib
import socket
from collections.abc import Sequence

from hilbench.protocol.errors import LinkError
from hilbench.protocol.nmea import Gga, Rmc, encode_gga, encode_hdt, encode_rmc, encode_zda
from hilbench.protocol.psimssb import Psimssb, encode_psimssb
from hilbench.protocol.streams import parse_address
from hilbench.sensors.messages import AnyMeasurement, GpsFix, HipapFix


def nmea_sentences(m: AnyMeasurement, utc_epoch: float = 0.0) -> list[str]:
    """The sentences a real GPS/gyro or HiPAP would put out for this message ([] if none);
    times are utc_epoch + utc_seconds (s since 1970-01-01T00:00:00Z)."""
    if isinstance(m, GpsFix):
        utc = utc_epoch + m.utc_seconds
        tod = utc % 86400.0
        return [
            encode_gga(Gga(tod, m.latitude, m.longitude, m.fix_quality, m.satellites, m.hdop)),
            encode_rmc(Rmc(utc, m.valid and m.fix_quality > 0, m.latitude, m.longitude)),
            encode_zda(utc),
            encode_hdt(m.heading),
        ]
    if isinstance(m, HipapFix):
        tod = (utc_epoch + m.utc_seconds) % 86400.0
        fix = Psimssb(
            tod,
            m.transponder,
            m.valid,
            "",
            "C",
            "H",
            "M",
            m.y_ship,
            m.x_ship,
            m.depth,
            m.expected_accuracy,
        )
        return [encode_psimssb(fix)]
    return []


class NmeaUdpSender:
    def __init__(self, targets: Sequence[str], utc_epoch: float = 0.0) -> None:
        self.targets = [parse_address(t) for t in targets]
        self.utc_epoch = utc_epoch
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sent = 0

    def send(self, m: AnyMeasurement) -> None:
        for sentence in nmea_sentences(m, self.utc_epoch):
            data = sentence.encode("ascii")
            for target in self.targets:
                try:
                    self._sock.sendto(data, target)
                except OSError as exc:
                    raise LinkError("closed", f"UDP to {target[0]}:{target[1]}: {exc}") from None
                self.sent += 1

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self._sock.close()
