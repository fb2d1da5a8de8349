"""The Navipac string the bench sends to the control system (thesis section 4.4.1).

  !init;N;E;Z;u_b;v_b;w_b;u_w;v_w;w_w;a1;a2;a3;a4;N_s;E_s;psi_s

17 fields separated by ';', the first the literal `!init` (it imitates EIVA NaviPac's output).
  N, E, Z        m, ROV position in NED (Z = depth, positive down), from HiPAP and GPS
  u_b, v_b, w_b  m/s, DVL bottom-fixed velocity;  u_w, v_w, w_w  m/s, water-fixed velocity
  a1 .. a4       m, the DVL's four beam altitudes
  N_s, E_s       m, surface-vessel position in NED;  psi_s  degrees [0, 360), its heading
Numbers are plain decimals (hilbench emits 3 decimals for metres and degrees, 4 for m/s);
an empty field means "not updated in this string" (the thesis: the HIL system does not
update every field every time). The string ends with CR LF when sent on a byte stream.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.fields import ascii_text, format_optional, parse_optional_float

HEADER = "!init"
MAX_NAVIPAC_CHARS = 600


@dataclass(frozen=True)
class NavipacString:
    N: float | None = None
    E: float | None = None
    Z: float | None = None
    u_b: float | None = None
    v_b: float | None = None
    w_b: float | None = None
    u_w: float | None = None
    v_w: float | None = None
    w_w: float | None = None
    a1: float | None = None
    a2: float | None = None
    a3: float | None = None
    a4: float | None = None
    N_s: float | None = None
    E_s: float | None = None
    psi_s: float | None = None  # rad inside; degrees on the wire


_NAMES = [f.name for f in fields(NavipacString)]
_VELOCITIES = {"u_b", "v_b", "w_b", "u_w", "v_w", "w_w"}
# per field, in order: (name, decimals, the error prefix), built once
_FIELDS = [(n, 4 if n in _VELOCITIES else 3, f"Navipac {n}") for n in _NAMES]


def encode_navipac(s: NavipacString) -> str:
    parts = [HEADER]
    for name, decimals, what in _FIELDS:
        value = getattr(s, name)
        if name == "psi_s" and value is not None:
            value = math.degrees(value) % 360.0
        text = format_optional(value, decimals, what)
        parts.append("0.000" if name == "psi_s" and text == "360.000" else text)
    return ";".join(parts) + "\r\n"


def decode_navipac(data: str | bytes) -> NavipacString:
    text = ascii_text(data, "Navipac") if isinstance(data, bytes) else data
    if len(text) > MAX_NAVIPAC_CHARS:
        raise ProtocolError(f"Navipac: string longer than {MAX_NAVIPAC_CHARS} characters")
    text = text.removesuffix("\r\n")
    parts = text.split(";")
    if parts[0] != HEADER:
        raise ProtocolError(f"Navipac: string must start with '{HEADER};', got {text[:12]!r}")
    if len(parts) != 1 + len(_NAMES):
        raise ProtocolError(f"Navipac: expected {1 + len(_NAMES)} fields, got {len(parts)}")
    values = {
        name: parse_optional_float(part, what)
        for (name, _, what), part in zip(_FIELDS, parts[1:], strict=True)
    }
    psi = values["psi_s"]
    if psi is not None:
        if not 0.0 <= psi < 360.0:
            raise ProtocolError(f"Navipac psi_s: {psi} degrees outside [0, 360)")
        values["psi_s"] = math.radians(psi)
    return NavipacString(**values)
