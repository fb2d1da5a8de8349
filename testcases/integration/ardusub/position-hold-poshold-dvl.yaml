extends: _ardusub.yaml
id: ardusub-position-hold-poshold-dvl
title: ArduSub holds position in POSHOLD on the DVL against a current
tags: [ardusub, sitl, dvl, station_keeping]
purpose: >
  With the DVL as its only horizontal aiding (VISION_POSITION_DELTA, EK3_SRC1_VELXY 6),
  ArduSub's POSHOLD holds the vehicle where it was engaged when a 0.1 m/s current sets in.
preconditions:
  - an ArduSub SITL build; ArduSub's EKF3 dead-reckons on the DVL from the EKF origin
  - the vehicle at 5 m in ALT_HOLD, no current until it is in POSHOLD
duration: 150 s
events:
  - name: depth_target
    at: 10 s
    command:
      setpoint: {depth: 5}
  - name: dp_on
    at: 50 s
    command: {mode: dp}
  - name: current_on
    at: 70 s
    environment:
      current: {model: constant, speed: 0.1, direction: 45}
criteria:
  - name: POSHOLD within 5 s
    expect: eventually(cs.mode == 'POSHOLD', within=5 s)
    after: dp_on
  - name: horizontal excursion
    expect: max(hypot(truth.north, truth.east)) < 1 m
    marginal: 0.7 m
    after: dp_on
  - name: horizontal position RMS in the current
    expect: rms(hypot(truth.north, truth.east)) < 0.5 m
    marginal: 0.3 m
    after: current_on + 20 s
  - name: EKF keeps its horizontal velocity (the DVL is fused)
    expect: max(cs.alarm.ekf_velocity_lost) < 0.5
    after: dp_on
  - name: the DVL reaches ArduSub (4 Hz, about 400 messages by the end)
    expect: final(cs.signal.dvl.sent) > 300
  - name: depth held
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.3 m
    after: dp_on
