extends: _minerva-dp.yaml
id: fmea-dvl-bias
title: DVL surge velocity biased by 2 cm/s
fmea: [FMEA-DVL-BIAS]
requirements: [REQ-FAULT-MINOR]
tags: [fmea, minerva, dvl]
requires:
  sensors: [dvl, hipap]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
  dvl_bottom_lock: true  # the DVL's bottom track is what the fault takes away
purpose: >
  A 2 cm/s surge bias (five times the DVL's 0.4 cm/s accuracy, a misalignment of about 2 deg
  at 0.5 m/s) must not pull the vehicle off station while the HiPAP is available. The
  reference system has no DVL bias states: a 5 cm/s bias outvotes the HiPAP (3 m off) — a
  finding recorded in the FMEA worksheet.
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: dvl_bias
    at: 60 s
    sensor_fault: {sensor: dvl, kind: bias, field: u_b, value: 0.02}
criteria:
  - name: within the 1 m footprint with HiPAP available (REQ-FAULT-MINOR)
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dvl_bias
