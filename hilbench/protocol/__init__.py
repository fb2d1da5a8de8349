"""Bytes on the wire: NMEA, Navipac and ROV strings, the thruster telegram, transports.

What other rooms use (docs/protocol.md has the byte-level description):
  make_link(config, cs, rng) -> Link       the switch `link: inprocess | tcp | serial`
  LinkConfig, LinkFaultSpec                 pydantic, for the test-case schema
  RemoteControlSystem                       the bench side of a separate-process system
  serve_control_system, control_main        the control-system side (`hilbench control`)
  RealTimePacer, TwoLoopPacer               real-time pacing with lateness recorded
  realtime_priority()                       opt-in SCHED_FIFO for a paced block (with privilege)
  ProtocolError, LinkError                  malformed bytes; a peer that cannot be worked with
"""

from hilbench.protocol.config import LinkConfig, LinkFaultSpec
from hilbench.protocol.errors import LinkError, ProtocolError
from hilbench.protocol.link import Link, make_link
from hilbench.protocol.pacing import RealTimePacer, TwoLoopPacer, realtime_priority
from hilbench.protocol.remote import RemoteControlSystem
from hilbench.protocol.serve import control_main, serve_control_system

__all__ = [
    "Link",
    "LinkConfig",
    "LinkError",
    "LinkFaultSpec",
    "ProtocolError",
    "RealTimePacer",
    "RemoteControlSystem",
    "TwoLoopPacer",
    "control_main",
    "make_link",
    "realtime_priority",
    "serve_control_system",
]
