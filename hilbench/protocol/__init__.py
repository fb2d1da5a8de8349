"""Bytes on the wire: NMEA, Navipac and ROV strings, the thruster telegram, transports."""
