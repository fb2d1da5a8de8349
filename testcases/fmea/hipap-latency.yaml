extends: _minerva-dp.yaml
id: fmea-hipap-latency
title: HiPAP fixes 2 s later than usual during a 20 m move
fmea: [FMEA-HIPAP-LATENCY]
requirements: [REQ-EST-LATENCY, REQ-DP-SETPOINT]
tags: [fmea, minerva, hipap, position_reference, latency]
requires:
  sensors: [hipap]  # the faulted sensor
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the vehicle capsized at 117 s in the base case's 0.1 m/s current as the delayed
    fixes drove the thrusters, docs/vehicles.md): a finding about that tuning, for a BlueROV2
    version of the case, not a limit to loosen
purpose: >
  From 10 s on, each HiPAP fix arrives 2 s later than usual (about 2.6 s after its
  measurement in all: a deep-water HiPAP at 2000 m slant range has 1.3 s of acoustic travel
  alone, plus the positioning system's processing). Each fix carries its measurement time,
  so the DP system must fuse it as of that time: a fix taken for "now" is a position the
  vehicle left v L ago, 0.8 m behind at the 0.3 m/s of this move, and the estimate and the
  vehicle lag by as much.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: late_fixes
    at: 10 s
    sensor_fault: {sensor: hipap, kind: latency, extra: 2.0, duration: 140 s}
  - name: move
    at: 30 s
    command: {setpoint: {north: 20}}
criteria:
  - name: the estimate within 0.5 m of the truth during the move
    expect: max(hypot(truth.north - cs.estimate.north, truth.east - cs.estimate.east)) < 0.5 m
    during: [move, move + 60 s]
  - name: settled within 0.5 m of the target no later than 90 s after the move
    description: 20 m at the working speed (below 0.26 m/s, REQ-DP-SETPOINT) is about 80 s, plus the approach into the band
    expect: settles(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), 0.5 m, within=90 s)
    after: move
