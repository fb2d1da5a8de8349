extends: _minerva-dp.yaml
id: fmea-thruster-stuck
title: Port aft thruster stuck at 30 % shaft speed
fmea: [FMEA-THR-STUCK]
requirements: [REQ-THR-DETECT, REQ-THR-HEADING]
tags: [fmea, minerva, thruster]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the heading 96 deg off, not within 20 deg, docs/vehicles.md): a finding about that
    tuning, for a BlueROV2 version of the case, not a limit to loosen
purpose: >
  A thruster stuck at 30 % shaft speed cannot be removed: it keeps pushing (about 32 N and a
  yaw moment). Minerva's two other horizontal thrusters cannot cancel a force and a moment
  and also hold position in three horizontal DOF, so under the documented priority the
  DP system detects the failure, keeps heading and depth, and gives up horizontal position.
  The heading is judged from the moment the thruster sticks: the transient before detection
  is part of what the failure does (REQ-THR-HEADING, 20 deg).
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: stuck
    at: 60 s
    thruster_failure: {thruster: "4", mode: stuck, params: {speed_fraction: 0.3}}
criteria:
  - name: failure alarm within 15 s
    expect: raised(cs.alarm.thruster_failure_4, within=15 s, after=stuck)
  - name: heading kept within 20 deg, the transient included
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 20 deg
    after: stuck
    description: >-
      Seed margin: the stuck thruster's 32 N at 0.335 m from the centre line (an 11 Nm yaw
      moment) acts from the first instant, before any detector can remove anything; the
      transient is the physics of the failure and of the heading loop's speed (16-18 deg on
      the reference over 20 seeds), not of the noise.
  - name: depth kept within 0.5 m
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    after: stuck
