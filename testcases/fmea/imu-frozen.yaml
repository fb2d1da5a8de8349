extends: _minerva-dp.yaml
id: fmea-imu-frozen
title: Compass heading frozen
fmea: [FMEA-IMU-FROZEN]
requirements: [REQ-ALARM-FROZEN, REQ-DR]
tags: [fmea, minerva, imu]
requires:
  sensors: [hipap, imu]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
  not_vessel: [bluerov2*]
  because: >-
    the reference system's BlueROV2 tuning misses this case's requirement on a BlueROV2 with a
    UGPS (the open-loop heading ran 180 deg off in 60 s, not 30 deg: 0.28 kg m^2 and 0.07 N m
    s/rad of yaw inertia and damping leave the prediction nothing to hold, docs/vehicles.md):
    a finding about that tuning, for a BlueROV2 version of the case, not a limit to loosen
purpose: >
  A frozen compass freezes heading and yaw rate together and Minerva has no second heading
  reference: once the freeze is detected the heading runs open loop on the observer's
  prediction. The case asserts the detection and that the heading drifts no more than
  30 deg in the minute after (REQ-DR: 0.5 deg/s, a turn the pilot sees and takes over from;
  a system steering on the frozen value turns without bound).
duration: 150 s
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: imu_freeze
    at: 60 s
    sensor_fault: {sensor: imu, kind: freeze}
criteria:
  - name: frozen alarm within 10 s
    expect: raised(cs.alarm.sensor_frozen_imu, within=10 s, after=imu_freeze)
  - name: heading error below 30 deg over 60 s
    expect: max(abs(wrap(truth.yaw - cmd.setpoint.heading))) < 30 deg
    unit: deg
    during: [imu_freeze, imu_freeze + 60 s]
