extends: _ardusub.yaml
id: ardusub-dvl-dropout
title: DVL dropout in POSHOLD - ArduSub's EKF reports it, depth is kept
tags: [ardusub, sitl, dvl, fmea]
purpose: >
  The DVL stops delivering (hilbench's DVL model, dropout) while ArduSub holds position in
  POSHOLD on it: no VISION_POSITION_DELTA reaches ArduSub. Its EKF must flag the loss of
  horizontal aiding, and the vehicle must keep its depth (the barometer is unaffected).
preconditions:
  - an ArduSub SITL build; the vehicle holding position at 5 m in POSHOLD
duration: 120 s
events:
  - name: depth_target
    at: 10 s
    command:
      setpoint: {depth: 5}
  - name: dp_on
    at: 50 s
    command: {mode: dp}
  - name: dvl_dropout
    at: 80 s
    sensor_fault: {sensor: dvl, kind: dropout}
criteria:
  - name: position held while the DVL works
    expect: max(hypot(truth.north, truth.east)) < 1 m
    during: [dp_on, dvl_dropout]
  - name: EKF flags the lost aiding within 10 s
    expect: >-
      raised(cs.alarm.ekf_velocity_lost, within=10 s, after=dvl_dropout)
      or raised(cs.alarm.ekf_position_lost, within=10 s, after=dvl_dropout)
    after: dp_on
  - name: no DVL message after the dropout
    expect: max(cs.signal.dvl.sent) - min(cs.signal.dvl.sent) <= 1
    after: dvl_dropout + 0.5 s
  - name: depth kept
    expect: max(abs(truth.down - cmd.setpoint.depth)) < 0.5 m
    after: dvl_dropout
