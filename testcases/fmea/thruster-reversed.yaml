extends: _minerva-dp.yaml
id: fmea-thruster-reversed
title: Lateral thruster wired in reverse
fmea: [FMEA-THR-REVERSED]
requirements: [REQ-THR-DETECT, REQ-THR-HEADING, REQ-THR-DRIFT]
tags: [fmea, minerva, thruster]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the heading 50 deg off, not within 20 deg, docs/vehicles.md): a finding about that
    tuning, for a BlueROV2 version of the case, not a limit to loosen
purpose: >
  A thruster wired in reverse turns the control loop's feedback positive in the DOF it
  serves. The DP system must see the response opposite to the command and remove the
  thruster; from then on it is Minerva with a lost lateral thruster (see fmea-thruster-loss):
  heading kept, position given up, no runaway: in the 90 s after the failure the vehicle
  may drift with the 0.1 m/s current but not be driven off (REQ-THR-DRIFT, 2 U_c T = 18 m).
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: reversed
    at: 60 s
    thruster_failure: {thruster: "1", mode: reversed}
criteria:
  - name: failure alarm within 10 s
    expect: raised(cs.alarm.thruster_failure_1, within=10 s, after=reversed)
  - name: heading kept within 20 deg (priority over position once it is removed)
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 20 deg
    after: reversed
  - name: no runaway, displacement from the pre-failure position below 2 U_c T (18 m)
    expect: max(hypot(truth.north - baseline(truth.north, reversed, 10 s), truth.east - baseline(truth.east, reversed, 10 s))) < 18 m
    after: reversed
