extends: _minerva-dp.yaml
id: fmea-dvl-bottom-lock
title: DVL without bottom lock (seabed beyond its range)
fmea: [FMEA-DVL-BOTTOMLOCK]
requirements: [REQ-DP-STATION]
tags: [fmea, minerva, dvl]
requires:
  sensors: [dvl, hipap]  # the HiPAP: station keeping rests on it here
  dvl_bottom_lock: false  # the case is about a DVL out of its bottom-lock range
purpose: >
  150 m above a 250 m seabed the DVL (range 90 m) has water track only: its bottom-track
  velocities must not be fused, and station keeping rests on the HiPAP.
environment:
  current: {model: constant, speed: 0.1, direction: 45}
  seabed: {depth: 250}
duration: 120 s
criteria:
  - name: position within the 1 m footprint on HiPAP (REQ-DP-STATION)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dp_on + 60 s
  - name: the DVL reports no bottom lock (self-check of the sensor model)
    expect: always(sensor.dvl.bottom_lock < 1)
    after: dp_on + 5 s
    kind: bench
