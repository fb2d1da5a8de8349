extends: _minerva-dp.yaml
id: fmea-dvl-lost
title: DVL lost
fmea: [FMEA-DVL-LOST]
requirements: [REQ-ALARM-LOST, REQ-FAULT-MINOR]
tags: [fmea, minerva, dvl]
requires:
  sensors: [dvl, hipap]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
  dvl_bottom_lock: true  # the DVL's bottom track is what the fault takes away
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dvl_dropout
    at: 60 s
    sensor_fault: {sensor: dvl, kind: dropout}
criteria:
  - name: DVL alarm within 5 s
    expect: raised(cs.alarm.sensor_lost_dvl, within=5 s, after=dvl_dropout)
  - name: within the 1 m footprint (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dvl_dropout
  - name: losing the DVL adds at most 0.5 m to the pre-fault error (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east) - baseline(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), dvl_dropout, 20 s)) < 0.5 m
    after: dvl_dropout
