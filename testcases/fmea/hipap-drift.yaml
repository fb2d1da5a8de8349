extends: _minerva-dp.yaml
id: fmea-hipap-drift
title: HiPAP north drifting at 5 cm/s
fmea: [FMEA-HIPAP-DRIFT]
requirements: [REQ-REF-DRIFT]
tags: [fmea, minerva, hipap, position_reference]
requires:
  sensors: [hipap]  # the faulted sensor
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (a 4.9 m position error, not below 3 m, docs/vehicles.md): a finding about that
    tuning, for a BlueROV2 version of the case, not a limit to loosen
purpose: >
  A drifting position reference pulls the vehicle with it until its disagreement with dead
  reckoning exceeds the innovation gate; the error must stay bounded.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: drift
    at: 60 s
    sensor_fault: {sensor: hipap, kind: drift, field: north, rate: 0.05}
criteria:
  - name: position error below 3 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 3 m
    after: drift
