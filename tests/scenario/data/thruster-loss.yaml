extends: _base.yaml
id: thruster-loss
title: Loss of thruster ${thruster}
category: failure
fmea: ["FMEA-T-${thruster}"]
matrix:
  thruster: ["1", "2", "3"]
  seed: [1, 2]
seed: ${seed}
events:
  - name: dp_on
    at: 0
    command: {mode: dp, setpoint: {north: 0, east: 0, depth: 100, heading: 0}}
  - name: thruster_loss
    at: 60 s
    thruster_failure: {thruster: "${thruster}", mode: loss}
  - name: hipap_freeze
    when: truth.down > 120 m
    delay: 5 s
    sensor_fault: {sensor: hipap, kind: freeze, duration: 30}
criteria:
  - name: alarm
    expect: raised(cs.alarm.thruster_${thruster}, within=5 s, after=thruster_loss)
  - name: heading held
    expect: always(abs(wrap(truth.heading - cmd.setpoint.heading)) < 5 deg)
    unit: deg
    after: thruster_loss + 10 s
