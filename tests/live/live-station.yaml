# A short station-keeping case with manual actions, for the live console's tests.
extends: ../../testcases/fmea/_minerva-dp.yaml
id: live-station
title: Minerva holding station, faults by hand
duration: 30 s
manual:
  - name: freeze_hipap
    label: Freeze the HiPAP
    sensor_fault: {sensor: hipap, kind: freeze, duration: 10}
  - name: lose_thruster
    label: Lose thruster 1
    thruster_failure: {thruster: 1, mode: loss}
  - name: move
    label: Move the setpoint
    command: {setpoint: {north: 2, east: 1, depth: 100, heading: 0}}
    editable: [setpoint.north, setpoint.east]
  - name: more_current
    label: Current to 0.3 m/s
    environment: {current: {model: constant, speed: 0.3, direction: 90}}
criteria:
  - name: position error below 3 m
    expect: max(hypot(truth.north - cmd.setpoint.north, truth.east - cmd.setpoint.east)) < 3 m
    after: 5 s
