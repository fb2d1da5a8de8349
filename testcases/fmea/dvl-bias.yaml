extends: _minerva-dp.yaml
id: fmea-dvl-bias
title: DVL surge velocity biased by 5 cm/s
fmea: [FMEA-DVL-BIAS]
tags: [fmea, minerva, dvl]
duration: 120 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dvl_bias
    at: 30 s
    sensor_fault: {sensor: dvl, kind: bias, field: u_b, value: 0.05}
criteria:
  - name: position error below 1 m with HiPAP available
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dvl_bias
