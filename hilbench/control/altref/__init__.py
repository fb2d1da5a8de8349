"""AltDP: a second known-good DP control system, of a deliberately different design.

Where the reference system (`hilbench.control.reference`) uses an extended Kalman filter,
a third-order reference model and a generalised-momentum failure detector, AltDP uses
fixed-gain complementary filters with latency compensation by the fix's time stamp
(`navigation.py`, `heading.py`), a median and level innovation gate (`gate.py`), a
braking-curve reference (`guidance.py`), a PID placed as a whole third-order pole set with
conditional integration (`controller.py`), a box-constrained weighted least-squares
allocation (`allocation.py`) and a windowed least-squares thruster-effectiveness test on the
DVL's water-track velocity (`detection.py`). Written from docs/control.md alone; its design
and tuning, with reasons, are in docs/altref.md.

    control:
      module: "hilbench.control.altref:AltDP"
      parameters: {altref: {controller: {bandwidth: [0.25, 0.25, 0.4, 0.5]}}}
"""

from hilbench.control.altref.system import AltDP

__all__ = ["AltDP"]
