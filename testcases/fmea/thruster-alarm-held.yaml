extends: _minerva-dp.yaml
id: fmea-thruster-alarm-held
title: A thruster-failure alarm stays on while the thruster is lost
fmea: [FMEA-ALARM-LIFECYCLE]
requirements: [REQ-ALARM-HELD]
tags: [fmea, minerva, thruster, alarm]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (no failure alarm in 10 s: the detector's evidence, scaled to a 51 N T200, was not
    reached, docs/vehicles.md): a finding about that tuning, for a BlueROV2 version of the
    case, not a limit to loosen
purpose: >
  Lateral thruster 1 is lost at 30 s and stays lost. Its failure alarm must come within
  10 s and stay on for as long as the thruster is lost: an alarm that clears itself while
  its cause lasts (an auto-acknowledge wired to the alarm's state) tells the operator the
  vehicle is whole again.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: thruster_loss
    at: 30 s
    thruster_failure: {thruster: "1", mode: loss}
criteria:
  - name: failure alarm within 10 s, not before
    expect: raised(cs.alarm.thruster_failure_1, within=10 s, after=thruster_loss)
  - name: the alarm held from 10 s after the loss to the end
    expect: always(cs.alarm.thruster_failure_1)
    after: thruster_loss + 10 s
