extends: _minerva-dp.yaml
id: fmea-depth-drift
title: Pressure gauge drifting at 1 cm/s
fmea: [FMEA-DEPTH-DRIFT]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, pressure]
requires:
  sensors: [hipap, pressure]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
purpose: The depth follows the drift (undetectable); horizontal station keeping is unaffected.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: depth_drift
    at: 60 s
    sensor_fault: {sensor: pressure, kind: drift, rate: 0.01}
criteria:
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: depth_drift
  - name: the depth drift adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), depth_drift, 20 s)) < 0.5 m
    after: depth_drift
