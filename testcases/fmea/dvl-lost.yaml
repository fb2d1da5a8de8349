extends: _minerva-dp.yaml
id: fmea-dvl-lost
title: DVL lost
fmea: [FMEA-DVL-LOST]
tags: [fmea, minerva, dvl]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dvl_dropout
    at: 30 s
    sensor_fault: {sensor: dvl, kind: dropout}
criteria:
  - name: DVL alarm within 5 s
    expect: raised(cs.alarm.sensor_lost_dvl, within=5 s, after=dvl_dropout)
  - name: position error below 1 m on HiPAP alone
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dvl_dropout
