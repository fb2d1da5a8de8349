extends: _minerva-dp.yaml
id: fmea-dvl-lost-during-move
title: DVL lost during a 20 m move north in a 0.3 m/s current
fmea: [FMEA-DVL-LOST]
requirements: [REQ-ALARM-LOST, REQ-DR, REQ-DP-SETPOINT]
tags: [fmea, minerva, dvl, thruster]
requires:
  sensors: [dvl, hipap]  # the faulted sensor; the HiPAP: DP holds position on an absolute position reference (HiPAP or another USBL)
  dvl_bottom_lock: true  # the DVL's bottom track is what the fault takes away
  not_vessel: [bluerov2*]
  because: >-
    on a BlueROV2 (Wu 2018) a current at 100 m of 0.2 m/s or more capsizes the vehicle as
    modelled: the tether's drag and the horizontal thrust act 0.10 m above and 0.085 m below
    its centre of buoyancy against 2.3 N m/rad of righting moment (pitch past 85 deg,
    docs/vehicles.md)
purpose: >
  The DVL drops out for 60 s while the vehicle moves 20 m north across a 0.3 m/s current.
  Without velocity aiding the observer's velocity is its model's and its bias absorbs the
  model's error at speed; when the DVL returns, nu_hat and the bias jump back. Thruster
  failure detection must take no evidence while the velocity is unaided and must start its
  residual again when bottom track returns: that jump is no missing thrust (before the fix,
  thruster 5 was declared failed at 103.6 s and the vehicle drifted 15 m off in 80 s).
  Dead reckoning on HiPAP alone overshoots the end of the move by about 2.3 m. The
  position fixes stay trusted: with the velocity unaided the filter's velocity noise must
  grow, or the honest HiPAP fixes of the move fall outside its gate as wild points: what
  the case requires is the consequence, the estimate within 2 m of the truth throughout
  (a system refusing good fixes drifts off; whether a rejection alarm is raised is the
  system's affair). The move is judged when it is due at Minerva's working speed
  (0.25 m/s, below 0.5 kn: 80 s for 20 m, plus the ramps), not at a transit speed of the
  reference's choosing.
environment:
  current: {model: constant, speed: 0.3, direction: 90}
duration: 210 s
seed: 7
events:
  - name: dp_on
    at: 0 s
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: move
    at: 60 s
    command: {setpoint: {north: 20}}
  - name: dvl_out
    at: 70 s
    sensor_fault: {sensor: dvl, kind: dropout, duration: 60 s}
criteria:
  - name: DVL lost alarm within 5 s
    expect: raised(cs.alarm.sensor_lost_dvl, within=5 s, after=dvl_out)
  - name: no false failure of the aft thrusters
    expect: always(not cs.alarm.thruster_failure_4 and not cs.alarm.thruster_failure_5)
  - name: no false failure of the lateral thruster
    expect: always(not cs.alarm.thruster_failure_1)
  - name: the estimate within 2 m of the truth throughout (the major-failure footprint)
    expect: max(hypot(truth.north - cs.estimate.north, truth.east - cs.estimate.east)) < 2 m
  - name: the move done within 3 m when due (90 s for 20 m at the working speed of 0.25 m/s), and kept
    expect: settles(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east), 3 m, within=90 s)
    after: move
  - name: within 1 m of the target from 30 s after the DVL is back
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 1 m
    after: dvl_out + 90 s
