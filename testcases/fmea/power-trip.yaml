extends: _minerva-dp.yaml
id: fmea-power-trip
title: Surface supply trips for 30 s, then is restored
fmea: [FMEA-POWER-TRIP]
requirements: [REQ-POWER-RECOVER, REQ-BENCH-WATCHDOG]
tags: [fmea, minerva, power]
requires:
  sensors: [hipap]  # DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the vehicle capsized at 119 s, on the thrust that brings it back after the trip,
    docs/vehicles.md): a finding about that tuning, for a BlueROV2 version of the case, not a
    limit to loosen
purpose: >
  Every thruster loses power for 30 s. The control-system contract carries no power-system
  status (thesis 3.2.3: the PMS would provide it), and a single-fault thruster detector
  cannot explain all thrusters going at once, so no thruster alarm is asserted; the case
  asserts that the supply really removes all thrust (a self-check of the bench), and that position keeping recovers
  after the supply is restored.
duration: 200 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: trip
    at: 60 s
    power: trip
  - name: restore
    at: 90 s
    power: restore
criteria:
  - name: no thrust while tripped (self-check of the bench)
    expect: always(abs(thruster.4.thrust) + abs(thruster.5.thrust) < 1)
    during: [trip + 2 s, restore]
    kind: bench
  - name: position recovered within 2 m in 60 s
    expect: settles(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), 2 m, within=60 s)
    after: restore
