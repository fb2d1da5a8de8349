"""The thesis's Navipac and ROV strings (section 4.4.1): field order, units, empty fields."""

from __future__ import annotations

import math

import pytest

from hilbench.protocol.errors import ProtocolError
from hilbench.protocol.navipac import NavipacString, decode_navipac, encode_navipac
from hilbench.protocol.rov_string import RovString, decode_rov_string, encode_rov_string


def test_navipac_field_order_and_units():
    s = NavipacString(
        1.5, -2.25, 100.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 7, 8, 9, 10, 11, 12, math.radians(45.0)
    )
    assert encode_navipac(s) == (
        "!init;1.500;-2.250;100.000;0.1000;0.2000;0.3000;0.4000;0.5000;0.6000;"
        "7.000;8.000;9.000;10.000;11.000;12.000;45.000\r\n"
    )
    back = decode_navipac(encode_navipac(s))
    assert back.psi_s == pytest.approx(math.radians(45.0), abs=1e-15)
    assert (back.N, back.E, back.a4, back.E_s) == (1.5, -2.25, 10.0, 12.0)


def test_navipac_empty_fields_are_not_updated():
    text = encode_navipac(NavipacString(N=3.0, E=4.0, Z=5.0))
    assert text == "!init;3.000;4.000;5.000;;;;;;;;;;;;;\r\n"
    assert decode_navipac(text) == NavipacString(N=3.0, E=4.0, Z=5.0)


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("init;1;2;3;;;;;;;;;;;;;", "start"),
        ("!init;1;2;3;;;;;;;;;;;;", "17 fields"),
        ("!init;1;2;x;;;;;;;;;;;;;", "Navipac Z"),
        ("!init;;;;;;;;;;;;;;;;400", "psi_s"),
    ],
)
def test_navipac_rejects(text: str, fragment: str):
    with pytest.raises(ProtocolError, match=fragment):
        decode_navipac(text)


def test_rov_string_thesis_form_and_filled_tail():
    thesis = RovString(d=250.5, alt=12.0, n_turns=-1, phi_C=math.pi, r=math.radians(2.0))
    assert encode_rov_string(thesis) == "250.500,12.000,-1,180.0000,2.0000,,,,\r\n"
    back = decode_rov_string("250.500,12.000,-1,180.0000,2.0000,,,,")
    assert back.n_turns == -1 and back.phi_C == pytest.approx(math.pi, abs=1e-15)
    full = decode_rov_string("1,2,3,4,5,6,7,8,9\r\n")
    assert full.q == pytest.approx(math.radians(9.0))


@pytest.mark.parametrize(
    "text", ["1,2,3,4,5,,,", "1,2,3.5,4,5,,,,", "1,2,3,400,5,,,,", "a,,,,,,,,"]
)
def test_rov_string_rejects(text: str):
    with pytest.raises(ProtocolError):
        decode_rov_string(text)
